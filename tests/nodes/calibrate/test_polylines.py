"""Closest points on a polyline with their arc parameter, and orienting a path like a stroke."""
from __future__ import annotations

import numpy as np
import pytest

from nodes.calibrate.polylines import arc_length, orient_like, project_onto_polyline

L_SHAPE = np.array([[0.0, 0, 0], [1, 0, 0], [1, 2, 0]])


def test_arc_length_is_cumulative():
    np.testing.assert_allclose(arc_length(L_SHAPE), [0.0, 1.0, 3.0])


def test_projection_gives_distance_and_arc():
    points = np.array([[0.5, 0.3, 0], [1.4, 1.0, 0], [-1.0, 0, 0], [1, 3, 0], [1, 0, 0.2]])
    distance, arc = project_onto_polyline(points, L_SHAPE)
    np.testing.assert_allclose(distance, [0.3, 0.4, 1.0, 1.0, 0.2])
    np.testing.assert_allclose(arc, [0.5, 2.0, 0.0, 3.0, 1.0])


def test_projection_onto_a_single_point_and_in_blocks():
    distance, arc = project_onto_polyline(np.array([[3.0, 4, 0]]), np.zeros((1, 3)))
    assert distance.tolist() == [5.0] and arc.tolist() == [0.0]
    many = np.column_stack([np.linspace(0, 0.85, 1000), np.full(1000, 0.1), np.zeros(1000)])
    distance, arc = project_onto_polyline(many, L_SHAPE)  # more points than one block
    np.testing.assert_allclose(distance, 0.1, atol=1e-12)
    np.testing.assert_allclose(arc, many[:, 0], atol=1e-12)


@pytest.mark.parametrize("points, polyline, match", [
    (np.zeros((2, 3)), np.zeros((0, 3)), "expected points"),
    (np.zeros((2, 2)), np.zeros((3, 3)), "expected points"),
    (np.zeros(3), np.zeros((3, 3)), "expected points"),
])
def test_projection_rejects_bad_shapes(points, polyline, match):
    with pytest.raises(ValueError, match=match):
        project_onto_polyline(points, polyline)


def test_open_path_follows_the_stroke():
    stroke = np.array([[1.1, 2.0, 0], [1.0, 1.0, 0], [0.1, 0.0, 0]])
    np.testing.assert_array_equal(orient_like(L_SHAPE, stroke), L_SHAPE[::-1])
    np.testing.assert_array_equal(orient_like(L_SHAPE, stroke[::-1]), L_SHAPE)


def test_closed_path_follows_the_stroke_from_its_start():
    angles = np.linspace(0, 2 * np.pi, 41)
    circle = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(41)])
    clockwise = circle[::-1] * 1.01
    np.testing.assert_allclose(orient_like(circle, clockwise), circle[::-1])
    np.testing.assert_allclose(orient_like(circle, circle * 0.99), circle)
