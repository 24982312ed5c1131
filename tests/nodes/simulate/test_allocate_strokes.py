from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from nodes.canvas.canvas_transform import canvas_transform
from nodes.simulate.allocate_strokes import allocate_strokes
from nodes.simulate.blueprint import Blueprint, Canvas, FaceSpec
from nodes.simulate.style import participant_style


def _square_pair() -> Blueprint:
    """Two unit squares sharing an edge (an open book), plus one free edge."""
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [2, 2, 2]], dtype=float)
    e = np.array([[0, 1], [1, 2], [2, 3], [3, 0], [0, 4], [4, 5], [5, 1], [2, 6]])
    edges = tuple(np.linspace(v[a], v[b], 20) for a, b in e)
    floor = Canvas("plane", canvas_transform(np.array([0.5, 0.5, 0]), [1, 0, 0], [0, 1, 0], size=(2, 2, 1)))
    wall = Canvas("plane", canvas_transform(np.array([0.5, 0, 0.5]), [1, 0, 0], [0, 0, 1], size=(2, 2, 1)))
    faces = (FaceSpec((0, 1, 2, 3), (), floor), FaceSpec((0, 6, 5, 4), (), wall))
    return Blueprint("test", v, e, edges, np.zeros(len(e), bool), faces)


@pytest.mark.parametrize("n_shape, n_scribble", [(8, 2), (12, 7), (30, 11), (9, 0)])
def test_exact_counts_and_every_edge_drawn(n_shape, n_scribble):
    bp = _square_pair()
    for seed in range(10):
        style = participant_style(f"P{seed:02d}")
        alloc = allocate_strokes(bp, np.random.default_rng(seed), n_shape=n_shape, n_scribble=n_scribble, style=style)
        assert len(alloc.shape) == n_shape
        assert len(alloc.scribble_faces) == n_scribble
        drawn = {e for s in alloc.shape for e in s.edges}
        assert drawn == set(range(len(bp.edges)))
        for s in alloc.shape:
            assert 0.0 <= s.part[0] < s.part[1] <= 1.0
            if s.edges == (7,):
                assert s.face == -1  # the free edge has no face canvas
            else:
                assert all(e in bp.faces[s.face].outer for e in s.edges)
        per_face = Counter(alloc.scribble_faces)
        assert all(0 <= f < 2 for f in per_face)


def test_too_few_shape_strokes_is_an_error():
    with pytest.raises(ValueError, match="Shape strokes to draw 8 edges"):
        allocate_strokes(_square_pair(), np.random.default_rng(0), n_shape=2, n_scribble=0, style=participant_style("P01"))


def test_shared_edge_is_drawn_on_both_canvases_sometimes():
    bp = _square_pair()
    faces = set()
    for seed in range(30):
        alloc = allocate_strokes(bp, np.random.default_rng(seed), n_shape=24, n_scribble=0, style=participant_style("P03"))
        faces |= {s.face for s in alloc.shape if s.edges == (0,)}
    assert faces == {0, 1}


def test_at_most_four_strokes_per_edge_while_the_count_allows():
    bp = _square_pair()
    alloc = allocate_strokes(bp, np.random.default_rng(5), n_shape=30, n_scribble=0, style=participant_style("P02"))
    per_edge = Counter(e for s in alloc.shape for e in s.edges)
    assert max(per_edge.values()) <= 5  # four passes, one of which may be split in two halves
    assert len(alloc.shape) == 30
