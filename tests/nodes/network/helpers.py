"""Small builders of network-node inputs from hand-made polylines (shared by the tests)."""
from __future__ import annotations

import numpy as np

from nodes.network.preprocessed_strokes import PreprocessedStrokes
from nodes.network.shape_clusters import ShapeClusters
from s2s_graph.artifacts import Ragged

W = 0.005  # inkWidth, metres


def resample(polyline: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Points evenly spaced (by arc length) on a polyline, with unit tangents."""
    polyline = np.asarray(polyline, dtype=np.float64)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(polyline, axis=0), axis=1))])
    n = max(int(np.ceil(s[-1] / spacing)) + 1, 2)
    u = np.linspace(0.0, s[-1], n)
    points = np.stack([np.interp(u, s, polyline[:, c]) for c in range(3)], axis=1)
    tangents = np.gradient(points, axis=0)
    return points, tangents / np.linalg.norm(tangents, axis=1, keepdims=True)


def make_strokes(
    polylines: list[np.ndarray], *, width: float = W, spacing: float | None = None, first_id: int = 100
) -> PreprocessedStrokes:
    """PreprocessedStrokes from polylines resampled at ~width/2, with placeholder splines."""
    sampled = [resample(p, spacing or width / 2) for p in polylines]
    points = [p for p, _ in sampled]
    m = len(polylines)
    knots = [np.array([0, 0, 0, 0, 1, 1, 1, 1], float) for _ in range(m)]
    coefficients = [p[np.linspace(0, len(p) - 1, 4).round().astype(int)] for p in points]
    return PreprocessedStrokes(
        stroke_id=np.arange(first_id, first_id + m, dtype=np.int64),
        stroke_index=np.arange(m, dtype=np.int64),
        piece=np.zeros(m, dtype=np.int64),
        width=np.full(m, width),
        length=np.array([np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in points]),
        points=Ragged.from_list(points, dtype=np.float64, width=(3,)),
        tangents=Ragged.from_list([t for _, t in sampled], dtype=np.float64, width=(3,)),
        knots=Ragged.from_list(knots, dtype=np.float64),
        coefficients=Ragged.from_list(coefficients, dtype=np.float64, width=(3,)),
        canvas_id=np.full(m, -1, np.int64),
    )


def make_clusters(strokes: PreprocessedStrokes, labels) -> ShapeClusters:
    """ShapeClusters with the given labels (0..K−1) and no scored pairs."""
    labels = np.asarray(labels, dtype=np.int64)
    return ShapeClusters(
        stroke_id=np.asarray(strokes.stroke_id, np.int64).copy(),
        cluster=labels,
        n_clusters=int(labels.max()) + 1 if labels.size else 0,
        eps=0.1,
        eps_source="given",
        pairs=np.zeros((0, 2), np.int64),
        scores=np.zeros(0),
        n_candidates=0,
    )
