"""Tests of the even thinning of a point cloud on a grid."""
from __future__ import annotations

import numpy as np
import pytest

from nodes.baselines.grid_thinning import thinned_on_grid


def _segment(start, stop, n: int) -> np.ndarray:
    return np.linspace(start, stop, n)


def test_a_cloud_within_the_bound_is_kept_whole():
    points = _segment([0, 0, 0], [1, 0, 0], 50)
    np.testing.assert_array_equal(thinned_on_grid(points, max_points=50), np.arange(50))


def test_a_dense_cluster_loses_points_and_a_sparse_one_keeps_its_share_of_space():
    # 40 strokes drawn over one segment (4040 points) and one stroke over a parallel segment of
    # the same length (101 points): every-k-th-point thinning would keep 40 dense points for one
    # sparse one; on a grid both segments cross the same cubes.
    rng = np.random.default_rng(0)
    dense = np.concatenate([_segment([0, 0, 0], [1, 0, 0], 101) + rng.normal(0, 1e-4, (101, 3)) for _ in range(40)])
    sparse = _segment([0, 0.5, 0], [1, 0.5, 0], 101)
    points = np.concatenate([dense, sparse])
    keep = thinned_on_grid(points, max_points=120)
    kept = points[keep]
    on_sparse = int(np.sum(keep >= len(dense)))
    assert len(keep) <= 120
    assert on_sparse >= 40 and abs(on_sparse - (len(keep) - on_sparse)) <= 3
    assert np.all(np.diff(keep) > 0)  # increasing: stroke order kept
    np.testing.assert_array_equal(kept, points[keep])


def test_the_bound_is_met_closely_on_a_line():
    points = _segment([0, 0, 0], [1, 0, 0], 1001)
    keep = thinned_on_grid(points, max_points=100)
    assert 90 <= len(keep) <= 100
    step = np.diff(points[keep, 0])
    assert step.max() < 2.5 * step.min()  # evenly spread along the line


def test_each_kept_point_is_the_one_nearest_its_cubes_centre():
    # Three points share the first cube of any grid that leaves two cubes (its edge in
    # (0.9, 1]); of them, (0.45, 0.5, 0.5) is nearest the cube's centre, whatever the edge.
    points = np.array([[0.0, 0.0, 0.0], [0.45, 0.5, 0.5], [0.9, 0.9, 0.9], [2.0, 2.0, 2.0]])
    np.testing.assert_array_equal(thinned_on_grid(points, max_points=2), [1, 3])


def test_repeated_positions_give_one_point_each():
    points = np.repeat(np.array([[0.0, 0, 0], [1.0, 0, 0], [0.0, 1, 0]]), 10, axis=0)
    keep = thinned_on_grid(points, max_points=5)
    np.testing.assert_array_equal(keep, [0, 10, 20])  # the first of each group of equals


def test_one_position_gives_one_point():
    np.testing.assert_array_equal(thinned_on_grid(np.ones((10, 3)), max_points=4), [0])


def test_results_repeat_and_inputs_are_not_modified():
    points = np.random.default_rng(1).uniform(0, 1, (5000, 3))
    before = points.copy()
    a, b = thinned_on_grid(points, max_points=700), thinned_on_grid(points, max_points=700)
    assert a.tobytes() == b.tobytes() and a.dtype == np.int64 and len(a) <= 700
    np.testing.assert_array_equal(points, before)


@pytest.mark.parametrize("points, max_points, match", [
    (np.zeros((4, 2)), 2, r"points of shape \(N, 3\)"),
    (np.full((4, 3), np.nan), 2, "finite points"),
    (np.zeros((4, 3)), 0, "integer max_points >= 1"),
    (np.zeros((4, 3)), 2.0, "integer max_points >= 1"),
    (np.zeros((4, 3)), True, "integer max_points >= 1"),
])
def test_invalid_inputs(points, max_points, match):
    with pytest.raises(ValueError, match=match):
        thinned_on_grid(points, max_points=max_points)
