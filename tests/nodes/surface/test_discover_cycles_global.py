"""Tests of the global cycle search (no Scribbles)."""
from __future__ import annotations

import numpy as np
import pytest

from nodes.surface.discover_cycles_global import discover_cycles_global

from .helpers import (
    CUBE_FACES,
    cube,
    curved_wall,
    make_network,
    square,
    wall_with_window,
)

SPLIT_NODES = 0.4 * np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
SPLIT_CURVES = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 0), (1, 4)]


def _faces(result) -> list[frozenset[int]]:
    return [frozenset(result.cycle_curves[c].tolist()) for c in result.face_cycle]


def test_square_is_one_face():
    result = discover_cycles_global(square())
    assert _faces(result) == [frozenset({0, 1, 2, 3})]
    assert result.method == "global" and result.face_cluster.tolist() == [-1]
    np.testing.assert_allclose(result.face_cost, [1.6])


def test_cube_gets_all_six_faces_with_completion_and_five_without():
    net = cube()
    expected = {frozenset(i for i, (a, b) in enumerate(net.curve_nodes.tolist()) if a in f and b in f) for f in CUBE_FACES}
    assert set(_faces(discover_cycles_global(net))) == expected
    basis = _faces(discover_cycles_global(net, complete=False))
    assert len(basis) == 5 and set(basis) < expected


def test_completion_respects_the_capacity():
    # Every edge of the cube's missing face is used once by the basis: capacity 1 forbids it.
    assert discover_cycles_global(cube(), capacity=1).n_faces == 5
    faces = _faces(discover_cycles_global(cube(), capacity=2))
    assert np.bincount([c for f in faces for c in f], minlength=12).tolist() == [2] * 12


def test_outline_round_coplanar_faces_is_not_added():
    faces = _faces(discover_cycles_global(make_network(SPLIT_NODES, SPLIT_CURVES)))
    assert sorted(map(sorted, faces)) == [[0, 4, 5, 6], [1, 2, 3, 6]]


def test_window_is_filled_without_scribbles():
    # The baseline cannot tell an opening from a face: the window becomes a face of its own.
    faces = _faces(discover_cycles_global(wall_with_window()))
    assert frozenset({4, 5, 6, 7}) in faces and frozenset({0, 1, 2, 3}) in faces


def test_open_curves_are_pruned():
    net = make_network([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [(0, 1), (1, 2)])
    assert discover_cycles_global(net).n_faces == 0
    assert discover_cycles_global(curved_wall()).n_faces == 1


def test_deterministic():
    a, b = discover_cycles_global(cube()), discover_cycles_global(cube())
    np.testing.assert_array_equal(a.cycle_curves.values, b.cycle_curves.values)
    np.testing.assert_array_equal(a.cycle_reversed.values, b.cycle_reversed.values)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"capacity": 0}, "integer capacity >= 1"),
        ({"capacity": True}, "integer capacity >= 1"),
        ({"max_chains": 0}, "integer max_chains >= 1"),
        ({"max_cycles": 1.5}, "integer max_cycles >= 1"),
        ({"max_offset": -1.0}, "max_offset >= 0"),
    ],
)
def test_invalid_parameters(kw, match):
    with pytest.raises(ValueError, match=match):
        discover_cycles_global(square(), **kw)
