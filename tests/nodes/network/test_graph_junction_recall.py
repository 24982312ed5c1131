"""graph_junction_recall: one-to-one matching of reference junctions to network nodes."""
from __future__ import annotations

import numpy as np
import pytest

from nodes.network.curve_network import FREE_END, JUNCTION, CurveNetwork
from nodes.network.graph_junction_recall import graph_junction_recall
from s2s_graph.artifacts import Ragged


def _network(positions, kinds) -> CurveNetwork:
    positions = np.asarray(positions, np.float64)
    n = len(positions)
    curves = np.array([[i, i + 1] for i in range(n - 1)], np.int64).reshape(-1, 2)
    return CurveNetwork(
        node_positions=positions, node_kind=np.asarray(kinds, np.int8), curve_nodes=curves,
        knots=Ragged.from_list([np.r_[np.zeros(4), np.ones(4)]] * len(curves), dtype=np.float64),
        control_points=Ragged.from_list([np.linspace(positions[a], positions[b], 4) for a, b in curves],
                                        dtype=np.float64, width=(3,)),
        width=np.full(len(curves), 0.01),
        strokes=Ragged.from_list([np.array([i]) for i in range(len(curves))], dtype=np.int64),
    )


def test_recall_counts_reference_junctions_with_a_node_within_the_radius():
    net = _network([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]], [FREE_END, JUNCTION, JUNCTION, FREE_END])
    graph = np.array([[0.005, 0, 0], [1.01, 0, 0], [2.05, 0, 0], [3, 0.01, 0], [5, 5, 5]])
    degree = np.array([2, 3, 2, 2, 1])
    r = graph_junction_recall(net, graph, degree)
    assert r["n_graph_junctions"] == 4
    assert r["junction_recall"] == pytest.approx(1 / 4)  # only (1, 0, 0): 2.05 is 5 cm off
    assert r["node_recall"] == pytest.approx(3 / 4)  # free ends count here
    assert graph_junction_recall(net, graph, degree, radius=0.1)["junction_recall"] == pytest.approx(2 / 4)


def test_matching_is_one_to_one():
    net = _network([[0, 0, 0], [0.3, 0, 0]], [JUNCTION, JUNCTION])
    graph = np.array([[0.0, 0.005, 0], [0.0, -0.005, 0]])
    assert graph_junction_recall(net, graph, np.array([2, 2]))["junction_recall"] == pytest.approx(0.5)


@pytest.mark.parametrize("nodes, degree, kwargs, match", [
    (np.zeros((2, 2)), np.array([2, 2]), {}, r"expected finite graph_nodes of shape \(n, 3\)"),
    (np.zeros((2, 3)), np.array([2]), {}, r"expected graph_degree of shape \(2,\)"),
    (np.zeros((2, 3)), np.array([2, 2]), {"radius": 0.0}, "expected radius > 0"),
    (np.zeros((2, 3)), np.array([2, 2]), {"min_degree": 0}, "expected min_degree an integer >= 1, got 0"),
])
def test_invalid_inputs(nodes, degree, kwargs, match):
    net = _network([[0, 0, 0], [1, 0, 0]], [FREE_END, FREE_END])
    with pytest.raises(ValueError, match=match):
        graph_junction_recall(net, nodes, degree, **kwargs)
