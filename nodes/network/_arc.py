"""Arc length along many polylines stored one after the other (a segmented cumulative sum).

Written by hand: numpy has no segmented scan; one ``cumsum`` minus its value at each
polyline's first vertex gives every polyline's own arc length at once.
"""
from __future__ import annotations

import numpy as np


def stroke_arc(p: np.ndarray, owner: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(first, arc): whether each vertex starts its polyline, and its arc length from that start.

    Parameters
    ----------
    p : (V, 3) float64, metres
        Vertices of all polylines, polyline after polyline.
    owner : (V,) int64
        Polyline of each vertex (non-decreasing).

    Returns
    -------
    first : (V,) bool
    arc : (V,) float64, metres
    """
    first = np.concatenate([[True], owner[1:] != owner[:-1]])
    d = np.linalg.norm(np.diff(p, axis=0), axis=1)
    d = np.concatenate([[0.0], np.where(first[1:], 0.0, d)])
    total = np.cumsum(d)
    start = np.maximum.accumulate(np.where(first, np.arange(len(d)), 0))
    return first, total - total[start]
