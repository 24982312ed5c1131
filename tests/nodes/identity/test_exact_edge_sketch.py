from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from nodes.identity.exact_edge_sketch import exact_edge_sketch
from nodes.sketch.model import SCRIBBLE, SHAPE

from ..surface.test_evaluate_surface import window_wall_sketch


def _labelled(widths, labels):
    sketch = window_wall_sketch()
    return dataclasses.replace(sketch, ink_width=np.asarray(widths, np.float64), label=np.asarray(labels, np.int8))


def test_one_exact_shape_stroke_per_gt_edge():
    sketch = _labelled([0.01, 0.03, 0.02, 0.5], [SHAPE, SHAPE, SHAPE, SCRIBBLE])
    exact = exact_edge_sketch(sketch)
    gt = sketch.ground_truth
    assert exact.n_strokes == gt.n_edges == 8 and exact.stroke_id.tolist() == list(range(8))
    for e in range(8):
        np.testing.assert_array_equal(exact.stroke(e), gt.edges[e])
        assert exact.ground_truth.stroke_edges[e].tolist() == [e]
    assert exact.ink_width.tolist() == [0.02] * 8  # the median Shape width; the Scribble's is left out
    assert (exact.label == SHAPE).all() and (exact.ground_truth.stroke_face == -1).all()
    assert exact.present["inkWidth"] and not any(v for k, v in exact.present.items() if k != "inkWidth")
    assert exact.meta["identity"] == "exact GT edges"
    np.testing.assert_array_equal(exact.ground_truth.vertices, gt.vertices)
    assert sketch.n_strokes == 4  # the input is not modified


def test_a_sketch_without_shape_strokes_takes_the_median_of_all():
    exact = exact_edge_sketch(_labelled([0.01, 0.03, 0.05, 0.07], [SCRIBBLE] * 4))
    assert exact.ink_width[0] == pytest.approx(0.04)


@pytest.mark.parametrize("change, match", [
    ({"ground_truth": None}, "expected a sketch with ground-truth edges, got wall with no ground truth"),
])
def test_invalid_sketches(change, match):
    with pytest.raises(ValueError, match=match):
        exact_edge_sketch(dataclasses.replace(window_wall_sketch(), **change))
