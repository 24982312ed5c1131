from __future__ import annotations

import numpy as np
import pytest

from nodes.simulate.timing import timing


def test_min_jerk_is_slow_at_the_ends_and_keeps_the_path():
    path = np.column_stack([np.linspace(0, 2, 50), np.zeros(50)])
    samples, t = timing(path, speed=1.0, hz=120)
    assert np.all(np.diff(t) > 0) and t[0] == 0.0
    assert np.isclose(t[-1], 2.0) and np.allclose(samples[[0, -1]], path[[0, -1]])
    steps = np.linalg.norm(np.diff(samples, axis=0), axis=1)
    assert steps[:3].max() < 0.1 * steps.max()  # near-duplicate vertices where the pen is slow
    assert np.isclose(steps.sum(), 2.0)


def test_segmented_slows_at_every_turn():
    corners = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
    samples, t = timing(corners, speed=2.0, hz=240, t0=5.0, segmented=True)
    assert t[0] == 5.0 and np.all(np.diff(t) > 0)
    for corner in corners[1:-1]:
        near = np.linalg.norm(samples - corner, axis=1).argmin()
        step = np.linalg.norm(samples[near + 1] - samples[near])
        assert step < 0.01


def test_tiny_path_still_has_two_samples():
    samples, t = timing(np.array([[0.0, 0.0], [1e-6, 0.0]]), speed=1.0, hz=60)
    assert len(samples) >= 2 and np.all(np.diff(t) > 0)


@pytest.mark.parametrize("kwargs, match", [({"speed": 0, "hz": 60}, "positive"), ({"speed": 1, "hz": -1}, "positive")])
def test_rejects(kwargs, match):
    with pytest.raises(ValueError, match=match):
        timing(np.zeros((2, 2)), **kwargs)


def test_a_hand_cannot_reverse_faster_than_its_motor_limit():
    # 40 zig-zags of 0.1 m at 15 m/s would be 7 ms each; a hand needs at least min_movement each
    corners = np.column_stack([np.arange(41) * 0.01, np.tile([0.0, 0.1], 21)[:41]])
    samples, t = timing(corners, speed=15.0, hz=240, segmented=True, min_movement=0.06)
    assert t[-1] - t[0] >= 40 * 0.06 - 1e-9
    # the zig-zag survives: every turning point is visited
    assert all(np.linalg.norm(samples - c, axis=1).min() < 1e-3 for c in corners)
    fast, tf = timing(corners, speed=15.0, hz=240, segmented=True)  # no limit: sampling rate only
    assert tf[-1] - tf[0] < 0.5 * (t[-1] - t[0])


def test_a_deliberate_line_lasts_at_least_min_movement():
    path = np.column_stack([np.linspace(0, 1, 20), np.zeros(20)])
    _, t = timing(path, speed=20.0, hz=120, min_movement=0.2)
    assert np.isclose(t[-1] - t[0], 0.2)
    _, t = timing(path, speed=1.0, hz=120, min_movement=0.2)  # slower than the limit: unchanged
    assert np.isclose(t[-1] - t[0], 1.0)
