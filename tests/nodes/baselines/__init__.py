"""Tests of the point-cloud surface baselines; the fixture clouds they share are defined here."""
from __future__ import annotations

import numpy as np

from nodes.baselines.stroke_point_cloud import StrokePointCloud


def sphere_points(n: int = 3000, seed: int = 0) -> np.ndarray:
    """(n, 3) random points on the unit sphere (their outward normals are the points)."""
    p = np.random.default_rng(seed).normal(size=(n, 3))
    return p / np.linalg.norm(p, axis=1, keepdims=True)


def sphere_cloud(n: int = 3000, *, normals: bool = True) -> StrokePointCloud:
    p = sphere_points(n)
    return StrokePointCloud(p, p.copy() if normals else None)


def box_cloud(n: int = 4000, seed: int = 0) -> StrokePointCloud:
    """Random points on the surface of the unit cube centred at 0 (area 6), outward normals."""
    rng = np.random.default_rng(seed)
    p = rng.uniform(-0.5, 0.5, size=(n, 3))
    axis, side = rng.integers(0, 3, n), rng.choice([-0.5, 0.5], n)
    p[np.arange(n), axis] = side
    normals = np.zeros((n, 3))
    normals[np.arange(n), axis] = np.sign(side)
    return StrokePointCloud(p, normals)


def flat_cloud(n: int = 400, seed: int = 0) -> StrokePointCloud:
    """Random points of the unit square in z = 0 (area 1), without normals."""
    xy = np.random.default_rng(seed).uniform(0, 1, size=(n, 2))
    return StrokePointCloud(np.column_stack([xy, np.zeros(n)]))


def box_distance(points: np.ndarray) -> np.ndarray:
    """(n,) distance of each point to the surface of the unit cube centred at 0."""
    q = np.abs(points) - 0.5
    outside = np.linalg.norm(np.maximum(q, 0), axis=1)
    return np.where(np.all(q <= 0, axis=1), -q.max(axis=1), outside)
