"""One smooth curve per intended edge (output of cluster consolidation)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from s2s_graph.artifacts import Ragged


@dataclass(frozen=True, eq=False)
class EdgeCurves:
    """Consolidated curves: each Shape cluster thinned, split at Y-junctions and fitted.

    Attributes
    ----------
    cluster : (c,) int64
        The Shape cluster each curve came from (a cluster split at a Y-junction gives several).
    knots : Ragged of (n_i,) float64
        Clamped knot vector of each curve's cubic B-spline, parameter in [0, 1].
    control_points : Ragged of (n_i − 4, 3) float64, metres
        Control points (``scipy.interpolate.BSpline(knots, control_points, 3)``).
    points : Ragged of (k_i, 3) float64, metres
        The ordered thinned points the curve was fitted to.
    width : (c,) float64, metres
        Mean inkWidth of the strokes of the curve's cluster.
    strokes : Ragged of (s_i,) int64
        Ids of the input strokes each curve came from.
    """

    cluster: np.ndarray
    knots: Ragged
    control_points: Ragged
    points: Ragged
    width: np.ndarray
    strokes: Ragged

    def __post_init__(self) -> None:
        c = len(self.cluster)
        if np.shape(self.width) != (c,):
            raise ValueError(f"expected width of shape ({c},), got {np.shape(self.width)}")
        for name in ("knots", "control_points", "points", "strokes"):
            if len(getattr(self, name)) != c:
                raise ValueError(f"expected {c} items in {name}, got {len(getattr(self, name))}")

    @property
    def n_curves(self) -> int:
        return int(len(self.cluster))
