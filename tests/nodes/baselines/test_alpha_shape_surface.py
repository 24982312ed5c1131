"""Tests of the alpha-shape baseline on small box, sphere, shell and plane clouds."""
from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.spatial import cKDTree

from nodes.baselines.alpha_shape_surface import alpha_shape_surface
from nodes.baselines.stroke_point_cloud import StrokePointCloud

from . import box_cloud, box_distance, flat_cloud, sphere_cloud, sphere_points


def _shell_cloud(n: int = 4000, thickness: float = 0.05) -> StrokePointCloud:
    """Points filling the spherical shell between radii 1 - thickness and 1."""
    radius = np.random.default_rng(1).uniform(1 - thickness, 1, n)
    return StrokePointCloud(sphere_points(n) * radius[:, None])


def _spacing(cloud: StrokePointCloud) -> float:
    return float(np.median(cKDTree(cloud.points).query(cloud.points, k=2)[0][:, 1]))


def test_alpha_is_a_multiple_of_the_median_nearest_neighbour_distance():
    cloud = box_cloud()
    s = alpha_shape_surface(cloud, alpha_spacings=3.0)
    listed = float(re.search(r"alpha ([0-9.e-]+) m", s.note).group(1))
    np.testing.assert_allclose(listed, 3.0 * _spacing(cloud), rtol=1e-5)


def test_alpha_from_the_spacing_gives_both_sides_of_a_thin_shell():
    cloud = _shell_cloud()
    s = alpha_shape_surface(cloud, alpha_spacings=4.0)  # 0.13 m: spans the 0.05 m shell, not the 1.9 m hollow
    radius = np.linalg.norm(s.vertices[s.triangles].mean(axis=1), axis=1)
    assert radius.min() > 0.94 and radius.max() <= 1.0
    both = 4 * np.pi * (1.0 + 0.95 ** 2)  # the outer and inner spheres
    assert 0.9 < s.area() / both < 1.1


def test_a_large_multiple_gives_the_convex_hull():
    s = alpha_shape_surface(_shell_cloud(), alpha_spacings=1000.0)
    assert 0.95 < s.area() / (4 * np.pi) < 1.0
    box = alpha_shape_surface(box_cloud(), alpha_spacings=1000.0)
    assert box.n_points == 4000 and 0.98 < box.area() / 6.0 < 1.0
    np.testing.assert_allclose(box_distance(box.vertices), 0.0, atol=1e-12)  # vertices are points of the box


def test_the_same_multiple_gives_the_same_surface_at_any_scale():
    cloud = box_cloud(1000)
    small = alpha_shape_surface(cloud, alpha_spacings=8.0)
    large = alpha_shape_surface(StrokePointCloud(cloud.points * 100.0), alpha_spacings=8.0)
    assert small.n_triangles > 0
    np.testing.assert_array_equal(small.triangles, large.triangles)
    np.testing.assert_allclose(large.area(), 1e4 * small.area(), rtol=1e-9)


def test_a_hollow_sphere_gives_nothing_below_its_radius():
    # Delaunay tetrahedra of points on a sphere all have the sphere as circumsphere.
    cloud = sphere_cloud()
    spacing = _spacing(cloud)
    assert alpha_shape_surface(cloud, alpha_spacings=0.9 / spacing).n_triangles == 0
    s = alpha_shape_surface(cloud, alpha_spacings=1.1 / spacing)
    assert 0.9 < s.area() / (4 * np.pi) < 1.01


def test_coplanar_points_give_an_empty_surface_with_the_reason():
    s = alpha_shape_surface(flat_cloud(), alpha_spacings=1000.0)  # flat tetrahedra have no circumradius
    assert s.n_triangles == 0 and s.vertices.shape == (0, 3) and "flat ones have none" in s.note


def test_four_points_give_their_tetrahedron():
    s = alpha_shape_surface(StrokePointCloud(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)),
                             alpha_spacings=1.0)  # circumradius sqrt(3)/2 of spacing 1
    assert s.n_triangles == 4


def test_two_calls_give_identical_arrays():
    cloud = box_cloud()
    a, b = alpha_shape_surface(cloud), alpha_shape_surface(cloud)
    assert a.n_triangles > 0
    assert a.vertices.tobytes() == b.vertices.tobytes() and a.triangles.tobytes() == b.triangles.tobytes()


@pytest.mark.parametrize("alpha_spacings", [0.0, -0.1, float("nan"), float("inf"), True, "4"])
def test_invalid_alpha(alpha_spacings):
    with pytest.raises(ValueError, match="expected a finite alpha_spacings > 0"):
        alpha_shape_surface(box_cloud(100), alpha_spacings=alpha_spacings)


@pytest.mark.parametrize("points, match", [
    (sphere_points(3), "at least 4 points, got 3"), (np.zeros((0, 3)), "at least 4 points, got 0"),
    (np.ones((5, 3)), "more than one position"),
    (np.array([[0.0, 0, 0]] * 3 + [[1.0, 0, 0], [0, 1, 0]]), "median nearest-neighbour distance of 0"),
])
def test_clouds_it_cannot_start_from(points, match):
    with pytest.raises(ValueError, match=f"alpha_shape_surface: expected .*{match}"):
        alpha_shape_surface(StrokePointCloud(points))
