from __future__ import annotations

import numpy as np
import pytest

from nodes.sketch._spacing import stroke_spacing


def _ragged(*strokes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    offsets = np.concatenate([[0], np.cumsum([len(s) for s in strokes])]).astype(np.int64)
    return offsets, np.concatenate(strokes)


def _line(a, b, k=50) -> np.ndarray:
    return np.linspace(np.asarray(a, float), np.asarray(b, float), k)


def test_two_parallel_strokes_are_their_distance_apart():
    offsets, positions = _ragged(_line([0, 0, 0], [1, 0, 0]), _line([0, 0.03, 0], [1, 0.03, 0]))
    assert stroke_spacing(offsets, positions) == pytest.approx(0.03)


def test_the_spacing_scales_with_the_sketch():
    offsets, positions = _ragged(_line([0, 0, 0], [1, 0, 0]), _line([0, 0.03, 0], [1, 0.03, 0]))
    assert stroke_spacing(offsets, 10 * positions) == pytest.approx(0.3)


def test_a_stroke_drawn_alone_is_left_out():
    # the third stroke is 0.5 m (> 0.05 of the diagonal) from the others
    offsets, positions = _ragged(_line([0, 0, 0], [1, 0, 0]), _line([0, 0.02, 0], [1, 0.02, 0]),
                                 _line([0, 0.6, 0], [1, 0.6, 0]))
    assert stroke_spacing(offsets, positions) == pytest.approx(0.02)


@pytest.mark.parametrize("strokes", [
    [_line([0, 0, 0], [1, 0, 0])],  # one stroke
    [_line([0, 0, 0], [1, 0, 0]), _line([0, 0.5, 0], [1, 0.5, 0])],  # two strokes far apart
    [np.zeros((3, 3)), np.zeros((2, 3))],  # zero extent
])
def test_no_spacing_without_strokes_beside_each_other(strokes):
    assert stroke_spacing(*_ragged(*strokes)) is None
