"""Tests of the alpha-shape baseline on small box, sphere and plane clouds."""
from __future__ import annotations

import numpy as np
import pytest

from nodes.baselines.alpha_shape_surface import alpha_shape_surface
from nodes.baselines.stroke_point_cloud import StrokePointCloud

from . import box_cloud, box_distance, flat_cloud, sphere_cloud, sphere_points


def test_with_a_large_alpha_a_box_gives_its_surface():
    s = alpha_shape_surface(box_cloud(), alpha=1.0)  # the convex hull
    assert s.method == "alpha_shape" and s.n_points == 4000 and s.n_triangles > 4000
    np.testing.assert_allclose(box_distance(s.vertices), 0.0, atol=1e-12)  # vertices are points of the box
    centroids = s.vertices[s.triangles].mean(axis=1)
    assert box_distance(centroids).mean() < 0.01 and 0.95 < s.area() / 6.0 < 1.01
    assert "alpha 1.73205 m" in s.note


def test_a_small_alpha_keeps_part_of_the_box():
    small, large = alpha_shape_surface(box_cloud()), alpha_shape_surface(box_cloud(), alpha=1.0)
    assert 0 < small.area() < large.area()
    assert box_distance(small.vertices[small.triangles].mean(axis=1)).mean() < 0.05


def test_a_hollow_sphere_gives_nothing_below_its_radius():
    # Delaunay tetrahedra of points on a sphere all have the sphere as circumsphere.
    assert alpha_shape_surface(sphere_cloud(), alpha=0.2).n_triangles == 0  # 0.69 m < 1 m
    s = alpha_shape_surface(sphere_cloud(), alpha=0.3)  # 1.04 m
    assert 0.9 < s.area() / (4 * np.pi) < 1.01


def test_coplanar_points_give_an_empty_surface_with_the_reason():
    s = alpha_shape_surface(flat_cloud())
    assert s.n_triangles == 0 and s.vertices.shape == (0, 3) and "qhull" in s.note


def test_four_points_give_their_tetrahedron():
    s = alpha_shape_surface(StrokePointCloud(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)), alpha=1.0)
    assert s.n_triangles == 4


def test_two_calls_give_identical_arrays():
    cloud = box_cloud()
    a, b = alpha_shape_surface(cloud), alpha_shape_surface(cloud)
    assert a.vertices.tobytes() == b.vertices.tobytes() and a.triangles.tobytes() == b.triangles.tobytes()


@pytest.mark.parametrize("alpha", [0.0, -0.1, float("nan"), float("inf"), True, "0.05"])
def test_invalid_alpha(alpha):
    with pytest.raises(ValueError, match="expected a finite alpha > 0"):
        alpha_shape_surface(box_cloud(100), alpha=alpha)


@pytest.mark.parametrize("points, match", [
    (sphere_points(3), "at least 4 points, got 3"), (np.zeros((0, 3)), "at least 4 points, got 0"),
    (np.ones((5, 3)), "more than one position"),
])
def test_clouds_it_cannot_start_from(points, match):
    with pytest.raises(ValueError, match=f"alpha_shape_surface: expected .*{match}"):
        alpha_shape_surface(StrokePointCloud(points))
