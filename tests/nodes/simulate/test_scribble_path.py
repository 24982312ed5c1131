from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon

from nodes.simulate.scribble_path import scribble_path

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
