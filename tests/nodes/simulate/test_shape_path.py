from __future__ import annotations

import numpy as np

from nodes.simulate.shape_path import shape_path


def _distance_to_segment(p, a, b):
    t = np.clip((p - a) @ (b - a) / np.dot(b - a, b - a), 0, 1)
    return np.linalg.norm(p - (a + t[:, None] * (b - a)), axis=1)


def test_stays_near_the_edge_within_the_stated_magnitudes():
    a, b = np.array([0.0, 0.0]), np.array([2.0, 0.0])
    width = 0.02
    for seed in range(20):
        path = shape_path(np.linspace(a, b, 30), np.random.default_rng(seed), width=width, lateral_dev=0.6,
                          end_error=1.5, hook_prob=0.0)
        assert _distance_to_segment(path, a - [1, 0], b + [1, 0]).max() <= 0.6 * width + 1e-12
        assert abs(path[0, 0] - a[0]) <= 1.5 * width + 1e-9 and abs(path[-1, 0] - b[0]) <= 1.5 * width + 1e-9


def test_hooks_bend_at_the_ends():
    path = shape_path(np.linspace([0.0, 0.0], [1.0, 0.0], 20), np.random.default_rng(0), width=0.02,
                      lateral_dev=0.0, end_error=0.0, hook_prob=1.0)
    for tip, base, outward in ((path[0], path[4], np.array([-1.0, 0.0])), (path[-1], path[-5], np.array([1.0, 0.0]))):
        d = (tip - base) / np.linalg.norm(tip - base)
        assert np.cos(5 * np.pi / 6) - 1e-9 <= d @ outward <= np.cos(np.pi / 4) + 1e-9  # bent by 45-150 degrees


def test_deterministic():
    line = np.linspace([0.0, 0.0], [1.0, 1.0], 20)
    assert np.array_equal(shape_path(line, np.random.default_rng(3), width=0.01),
                          shape_path(line, np.random.default_rng(3), width=0.01))
