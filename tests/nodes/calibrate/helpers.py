"""Hand-made intended curves for the calibration tests."""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from nodes.calibrate.intended_curves import CASSIE_GRAPH, IntendedCurves
from s2s_graph.artifacts import Ragged


def intended(paths: Sequence[np.ndarray], *, junctions: Sequence[Sequence[float]] = (), diagonal: float = 2.0,
             stroke_junctions: Sequence[Sequence[int]] | None = None,
             stroke_curves: Sequence[Sequence[int]] | None = None,
             coverage: Sequence[Sequence[float]] | None = None, n_curves: int | None = None) -> IntendedCurves:
    """Intended curves with the given per-stroke *paths*; by default one curve per stroke, fully covered,
    and every junction on every stroke."""
    n = len(paths)
    curves = [[i] for i in range(n)] if stroke_curves is None else stroke_curves
    cover = [[1.0] * len(c) for c in curves] if coverage is None else coverage
    c = n if n_curves is None else n_curves
    on = [list(range(len(junctions)))] * n if stroke_junctions is None else stroke_junctions
    return IntendedCurves(
        sketch_id="features-test", source=CASSIE_GRAPH, stroke_id=np.arange(n, dtype=np.int64), diagonal=diagonal,
        curves=Ragged.from_list([np.zeros((2, 3))] * c, dtype=np.float64, width=(3,)), curve_length=np.ones(c),
        junctions=np.asarray(junctions, np.float64).reshape(-1, 3),
        paths=Ragged.from_list([np.asarray(p, np.float64).reshape(-1, 3) for p in paths], dtype=np.float64, width=(3,)),
        stroke_curves=Ragged.from_list([np.asarray(x, np.int64) for x in curves], dtype=np.int64),
        stroke_coverage=Ragged.from_list([np.asarray(x, np.float64) for x in cover], dtype=np.float64),
        stroke_junctions=Ragged.from_list([np.asarray(x, np.int64) for x in on], dtype=np.int64),
    )
