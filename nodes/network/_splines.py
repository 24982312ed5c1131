"""Validated lists of the cubic B-spline curves stored in an artifact (knots + control points)."""
from __future__ import annotations

import numpy as np

from s2s_graph.artifacts import Ragged


def checked_splines(knots: Ragged, control_points: Ragged) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Per curve: knots (n_i,) float64 and control points (n_i − 4, 3) float64, metres.

    Raises
    ------
    ValueError
        A curve whose knots are not 1-D with n >= 8 or whose control points are not a finite
        (n − 4, 3) array.
    """
    k = [np.asarray(knots[c], np.float64) for c in range(len(knots))]
    p = [np.asarray(control_points[c], np.float64) for c in range(len(control_points))]
    for c, (t, q) in enumerate(zip(k, p)):
        if t.ndim != 1 or len(t) < 8 or q.shape != (len(t) - 4, 3) or not np.all(np.isfinite(q)):
            raise ValueError(f"curve {c}: expected knots (n >= 8,) and finite control points (n − 4, 3), "
                             f"got knots {t.shape} and control points {q.shape}")
    return k, p
