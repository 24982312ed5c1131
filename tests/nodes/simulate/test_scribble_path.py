from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon

from nodes.simulate.scribble_path import MIN_SWEEPS, _zig_zag, scribble_path

WINDOWED = Polygon([(0, 0), (4, 0), (4, 3), (0, 3)], [[(1.5, 1), (2.5, 1), (2.5, 2), (1.5, 2)]])


@pytest.mark.parametrize("seed", range(8))
def test_stays_inside_and_leaves_openings_empty(seed):
    width = 0.03
    corners = scribble_path(WINDOWED, np.random.default_rng(seed), width=width, pitch=0.08, fill=0.8)
    assert len(corners) >= 2
    grown = WINDOWED.buffer(width)
    assert all(grown.contains(shapely.Point(p)) for p in corners)
    hole = Polygon(WINDOWED.interiors[0]).buffer(-width)
    assert not LineString(corners).intersects(hole)


def test_many_turns_and_a_multi_directional_stroke():
    corners = scribble_path(WINDOWED, np.random.default_rng(0), width=0.02, pitch=0.05, fill=0.9)
    turns = np.diff(np.sign(np.diff(corners, axis=0) @ np.array([0.3, 0.95])))
    assert np.count_nonzero(turns) >= 10


def test_fill_must_be_a_fraction():
    with pytest.raises(ValueError, match="0 < fill <= 1"):
        scribble_path(WINDOWED, np.random.default_rng(0), width=0.02, fill=1.5)


STRIP = Polygon([(0, 0), (6, 0), (6, 0.4), (0, 0.4)])  # a fascia: long and narrow
TOWER = Polygon([(0, 0), (3, 0), (3, 14), (0, 14)],
                [[(1.0, y), (2.0, y), (2.0, y + 1.2), (1.0, y + 1.2)] for y in np.arange(0.8, 13, 2.0)])


def _turns(corners: np.ndarray, across: np.ndarray) -> int:
    """Reversals of the motion along *across* (the zig-zag's turning points)."""
    along = np.diff(corners, axis=0) @ across
    along = along[np.abs(along) > 1e-9]
    return int(np.count_nonzero(np.diff(np.sign(along))))


@pytest.mark.parametrize("seed", range(10))
def test_a_narrow_face_is_zig_zagged_across_its_short_side(seed):
    # pitch 0.12 × sqrt(area) = 0.19 m: a random sweep direction along the 0.4 m side used to give
    # two sweeps, i.e. one straight 6 m line
    corners = scribble_path(STRIP, np.random.default_rng(seed), width=0.02, pitch=0.12, fill=0.5)
    assert _turns(corners, np.array([0.0, 1.0])) >= 8
    steps = np.linalg.norm(np.diff(corners, axis=0), axis=1)
    assert steps.max() < 1.0  # short cross-wise moves, no line along the 6 m strip


@pytest.mark.parametrize("seed", range(10))
def test_a_wide_pen_on_a_small_face_still_zig_zags(seed):
    # ink width 0.1 m on a 1.9 m × 0.95 m face: sweeps overlap rather than stop after two
    face = Polygon([(0, 0), (1.9, 0), (1.9, 0.95), (0, 0.95)])
    corners = scribble_path(face, np.random.default_rng(seed), width=0.1, pitch=0.1, fill=0.55)
    assert len(corners) >= 5


@pytest.mark.parametrize("seed", range(10))
def test_beside_openings_the_zig_zag_carries_on(seed):
    width = 0.04
    corners = scribble_path(TOWER, np.random.default_rng(seed), width=width, pitch=0.08, fill=0.6)
    assert len(corners) >= 12  # used to stall at 2-3 turns when a sweep line met a window
    for hole in TOWER.interiors:
        assert not LineString(corners).intersects(Polygon(hole).buffer(-width))


def test_compact_faces_are_still_scribbled_in_any_direction():
    square = Polygon([(0, 0), (2, 0), (2, 2), (0, 2)])
    angles = []
    for seed in range(30):
        c = scribble_path(square, np.random.default_rng(seed), width=0.02, pitch=0.08, fill=0.7)
        lines = np.diff(c, axis=0)
        longest = lines[np.argmax(np.linalg.norm(lines, axis=1))]
        angles.append(np.arctan2(longest[1], longest[0]) % np.pi)
    assert np.histogram(angles, bins=4, range=(0, np.pi))[0].min() >= 3


def test_a_zig_zag_stalled_by_openings_is_started_again():
    # coarse pitch on a tower face with a column of windows: some first attempts stall after one
    # turn (seed 2 here), which used to end as a 2-point dash
    tower = Polygon([(0, 0), (3.86, 0), (3.86, 14.1), (0, 14.1)],
                    [[(1.3, y), (2.5, y), (2.5, y + 1.2), (1.3, y + 1.2)] for y in np.arange(0.8, 13, 2.2)])
    inner = tower.buffer(-0.02)
    first = [len(_zig_zag(tower, inner, np.random.default_rng(s), 0.043, 0.104, 0.41, True)) for s in range(60)]
    assert min(first) < MIN_SWEEPS  # the situation arises
    for seed in range(60):
        corners = scribble_path(tower, np.random.default_rng(seed), width=0.043, pitch=0.104, fill=0.41)
        assert len(corners) >= MIN_SWEEPS
