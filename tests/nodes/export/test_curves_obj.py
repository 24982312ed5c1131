"""Tests of the curves.obj export: polylines sampled on the B-splines, welded at the nodes."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import BSpline

from nodes.export.curves_obj import curves_obj

from .helpers import three_node_network, wall_case


def _parse(data: bytes) -> tuple[np.ndarray, dict[str, list[int]]]:
    vertices, lines, current = [], {}, None
    for line in data.decode("ascii").splitlines():
        if line.startswith("v "):
            vertices.append([float(x) for x in line.split()[1:]])
        elif line.startswith("g "):
            current = line[2:]
        elif line.startswith("l "):
            lines[current] = [int(x) - 1 for x in line.split()[1:]]
    return np.array(vertices).reshape(-1, 3), lines


@pytest.mark.parametrize("samples", [2, 5, 64])
def test_polylines_are_samples_of_the_splines_from_start_to_end_node(samples):
    net = three_node_network()
    vertices, lines = _parse(curves_obj(net, samples=samples))
    assert len(vertices) == 3 + 2 * (samples - 2)
    assert np.array_equal(vertices[:3], net.node_positions)
    assert list(lines) == ["curve_0", "curve_1"]
    for c, name in enumerate(lines):
        ids = lines[name]
        assert len(ids) == samples
        assert [ids[0], ids[-1]] == net.curve_nodes[c].tolist()  # shares the node vertices
        expected = BSpline(net.knots[c], net.control_points[c], 3)(np.linspace(0, 1, samples))
        assert np.allclose(vertices[ids], expected, atol=1e-12)
        assert np.array_equal(vertices[ids[1:-1]], expected[1:-1])  # interior samples exactly (decimal round trip)


def test_default_samples_and_determinism():
    net = wall_case().network
    data = curves_obj(net)
    vertices, lines = _parse(data)
    assert len(lines) == net.n_curves and all(len(ids) == 64 for ids in lines.values())
    assert len(vertices) == len(net.node_positions) + net.n_curves * 62
    assert data == curves_obj(net, samples=64)


@pytest.mark.parametrize("samples, match", [
    (1, r"expected samples an integer >= 2, got 1"),
    (0, r"expected samples an integer >= 2, got 0"),
    (2.5, r"expected samples an integer >= 2, got 2.5"),
    (True, r"expected samples an integer >= 2, got True"),
])
def test_invalid_samples_are_rejected(samples, match):
    with pytest.raises(ValueError, match=match):
        curves_obj(three_node_network(), samples=samples)
