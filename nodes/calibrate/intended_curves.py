"""The curves a sketch's strokes were meant to draw (the artifact type of the intended-curve nodes)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from s2s_graph.artifacts import Ragged

#: ``source`` of intended curves read from a simulated sketch's ground truth.
GROUND_TRUTH = "ground_truth"
#: ``source`` of intended curves read from a CASSIE ``sketch_graph``.
CASSIE_GRAPH = "cassie_graph"


@dataclass(frozen=True, eq=False)
class IntendedCurves:
    """What each stroke of one sketch was meant to draw.

    Attributes
    ----------
    sketch_id : str
    source : str
        :data:`GROUND_TRUTH` or :data:`CASSIE_GRAPH`.
    stroke_id : (n,) int64
        The sketch's stroke ids, in its order.
    diagonal : float, metres
        Bounding-box diagonal of the intended curves (the scale every statistic is relative to).
    curves : Ragged of (k, 3) float64, metres
        One polyline per intended curve (C curves).
    curve_length : (C,) float64, metres
        Length of each intended curve (for several coinciding pieces, of their union).
    junctions : (J, 3) float64, metres
        Where intended curves meet.
    paths : Ragged of (k, 3) float64, metres
        Per stroke, the intended curve(s) it draws as one polyline oriented the way the stroke
        was drawn; empty for a stroke with no intended curve.
    stroke_curves : Ragged of int64
        Per stroke, the ids of the intended curves it draws (empty when none).
    stroke_coverage : Ragged of float64
        Aligned with ``stroke_curves``: the fraction of that curve's length the stroke draws, in [0, 1].
    stroke_junctions : Ragged of int64
        Per stroke, the junctions lying on its path.
    """

    sketch_id: str
    source: str
    stroke_id: np.ndarray
    diagonal: float
    curves: Ragged
    curve_length: np.ndarray
    junctions: np.ndarray
    paths: Ragged
    stroke_curves: Ragged
    stroke_coverage: Ragged
    stroke_junctions: Ragged

    def __post_init__(self) -> None:
        n, c, j = len(self.stroke_id), len(self.curve_length), len(self.junctions)
        if self.source not in (GROUND_TRUTH, CASSIE_GRAPH):
            raise ValueError(f"expected source {GROUND_TRUTH!r} or {CASSIE_GRAPH!r}, got {self.source!r}")
        if not (np.isfinite(self.diagonal) and self.diagonal > 0):
            raise ValueError(f"expected a positive finite diagonal, got {self.diagonal}")
        if np.shape(self.junctions) != (j, 3) or len(self.curves) != c:
            raise ValueError(f"expected junctions (J, 3) and {c} curves, got {np.shape(self.junctions)} and "
                             f"{len(self.curves)} curves")
        for name in ("paths", "stroke_curves", "stroke_coverage", "stroke_junctions"):
            if len(getattr(self, name)) != n:
                raise ValueError(f"expected {n} rows in {name}, got {len(getattr(self, name))}")
        if not np.array_equal(self.stroke_curves.offsets, self.stroke_coverage.offsets):
            raise ValueError("expected stroke_coverage aligned with stroke_curves, got other offsets")
        ids, junctions = self.stroke_curves.values, self.stroke_junctions.values
        if (len(ids) and (ids.min() < 0 or ids.max() >= c)) or (len(junctions) and (junctions.min() < 0
                                                                                    or junctions.max() >= j)):
            raise ValueError(f"expected curve ids in 0..{c - 1} and junction ids in 0..{j - 1}, got others")

    @property
    def n_strokes(self) -> int:
        return int(len(self.stroke_id))

    @property
    def n_curves(self) -> int:
        return int(len(self.curve_length))
