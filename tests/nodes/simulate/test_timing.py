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
