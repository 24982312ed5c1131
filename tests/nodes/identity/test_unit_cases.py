"""The hand-made clean networks come back as themselves: the curves and junctions they are, within half a width."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import BSpline
from scipy.spatial import cKDTree

from nodes.classify.all_shape_types import all_shape_types
from nodes.identity.unit_cases import UNIT_CASES, unit_case_sketch
from nodes.network.cluster_shape_strokes import cluster_shape_strokes
from nodes.network.consolidate_clusters import consolidate_clusters
from nodes.network.preprocess_shape_strokes import preprocess_shape_strokes
from nodes.network.recover_topology import recover_topology

W = 0.01


def _network(sketch, **fit):
    strokes = preprocess_shape_strokes(sketch, all_shape_types(sketch))
    curves = consolidate_clusters(strokes, cluster_shape_strokes(strokes), **fit)
    return recover_topology(curves, **fit)


def _deviation(sketch, network) -> float:
    """Largest distance, either way, between the input samples and the network's curves, metres."""
    curves = np.concatenate([BSpline(np.asarray(network.knots[c]), np.asarray(network.control_points[c]), 3)(
        np.linspace(0.0, 1.0, 20000)) for c in range(network.n_curves)])
    return max(float(cKDTree(curves).query(sketch.positions)[0].max()),
               float(cKDTree(sketch.positions).query(curves)[0].max()))


@pytest.mark.parametrize("name", list(UNIT_CASES))
def test_a_clean_network_comes_back_as_itself(name):
    sketch = unit_case_sketch(name, width=W)
    network = _network(sketch)
    degree = np.bincount(network.curve_nodes.ravel(), minlength=len(network.node_positions))
    assert network.n_curves == UNIT_CASES[name]["curves"]
    assert int(np.sum(degree >= 3)) == UNIT_CASES[name]["junctions"]
    assert int(np.sum(degree == 1)) == UNIT_CASES[name]["free_ends"]
    assert _deviation(sketch, network) <= 0.5 * W


@pytest.mark.parametrize("name", ["rounded_rectangle", "circle", "helix"])
def test_the_papers_four_control_points_cannot_follow_them(name):
    sketch = unit_case_sketch(name, width=W)
    paper = _network(sketch, max_fit_error=0.0)
    assert all(len(c) == 4 for c in paper.control_points)
    assert _deviation(sketch, paper) > 5 * W


def test_cases_are_exact_shape_strokes():
    for name in UNIT_CASES:
        sketch = unit_case_sketch(name, width=W)
        assert (sketch.label == 1).all() and sketch.ground_truth is None and sketch.has("inkWidth")
        steps = np.linalg.norm(np.diff(sketch.stroke(0), axis=0), axis=1)
        assert steps.max() <= 0.25 * W * 1.01
    closed = unit_case_sketch("circle").stroke(0)
    np.testing.assert_allclose(closed[0], closed[-1], atol=1e-12)


@pytest.mark.parametrize("kwargs, match", [({"name": "square"}, r"expected a case in \[.*\], got 'square'"),
                                           ({"name": "circle", "width": 0.0}, "expected width > 0")])
def test_invalid_cases(kwargs, match):
    with pytest.raises(ValueError, match=match):
        unit_case_sketch(**kwargs)


def test_examples():
    import doctest

    import nodes.identity.unit_cases

    assert doctest.testmod(nodes.identity.unit_cases).failed == 0
