"""Tests of the ball-pivoting baseline on small sphere and plane clouds."""
from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.spatial import cKDTree

from nodes.baselines.ball_pivoting_surface import ball_pivoting_surface
from nodes.baselines.stroke_point_cloud import StrokePointCloud

from . import flat_cloud, sphere_cloud, sphere_points


@pytest.mark.parametrize("normals", [True, False])
def test_a_sphere_is_near_and_covered(normals):
    s = ball_pivoting_surface(sphere_cloud(normals=normals))
    assert s.method == "ball_pivoting" and s.n_triangles > 3000
    # Its vertices are the points: on the sphere; its flat triangles cut inside by < 1 %.
    np.testing.assert_allclose(np.linalg.norm(s.vertices, axis=1), 1.0)
    assert 0.9 < s.area() / (4 * np.pi) < 1.01
    assert ("canvas" if normals else "estimated") in s.note


def test_a_flat_cloud_without_normals_is_triangulated():
    s = ball_pivoting_surface(flat_cloud())
    np.testing.assert_allclose(s.vertices[:, 2], 0.0)
    assert 0.8 < s.area() < 1.0 and "least-variance axis" in s.note


def test_radii_are_relative_to_the_mean_nearest_neighbour_distance():
    cloud = sphere_cloud()
    spacing = cKDTree(cloud.points).query(cloud.points, k=2)[0][:, 1].mean()
    s = ball_pivoting_surface(cloud, radii=(2.0, 3.0))
    listed = [float(x) for x in re.search(r"radii \[([^]]*)\] m", s.note).group(1).split(",")]
    np.testing.assert_allclose(listed, [2 * spacing, 3 * spacing], rtol=1e-5)


def test_a_ball_too_small_to_touch_three_points_gives_an_empty_surface_with_a_note():
    s = ball_pivoting_surface(sphere_cloud(), radii=(0.05,))
    assert s.n_triangles == 0 and s.vertices.shape == (0, 3) and "no triangle" in s.note


def test_two_calls_give_identical_arrays():
    cloud = sphere_cloud(normals=False)
    a, b = ball_pivoting_surface(cloud), ball_pivoting_surface(cloud)
    assert a.vertices.tobytes() == b.vertices.tobytes() and a.triangles.tobytes() == b.triangles.tobytes()
    assert a.note == b.note


@pytest.mark.parametrize("kwargs, match", [
    ({"radii": ()}, "non-empty tuple"), ({"radii": (0.0,)}, "positive"), ({"radii": (-1.0, 2.0)}, "positive"),
    ({"radii": (2.0, 1.0)}, "strictly increasing"), ({"radii": (1.0, 1.0)}, "strictly increasing"),
    ({"radii": (float("nan"),)}, "finite"), ({"radii": 1.0}, "tuple"), ({"radii": (True,)}, "tuple"),
    ({"radii": ("1",)}, "tuple"), ({"normals": "outward"}, "normals in"), ({"knn": 1}, "knn >= 3"),
])
def test_invalid_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ball_pivoting_surface(sphere_cloud(100), **kwargs)


@pytest.mark.parametrize("points, match", [
    (sphere_points(3), "at least 4 points, got 3"), (np.zeros((0, 3)), "at least 4 points, got 0"),
    (np.ones((5, 3)), "more than one position"),
])
def test_clouds_it_cannot_start_from(points, match):
    with pytest.raises(ValueError, match=f"ball_pivoting_surface: expected .*{match}"):
        ball_pivoting_surface(StrokePointCloud(points))
