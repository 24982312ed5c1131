"""Polyline geometry shared by the calibration nodes: arc length and closest points with their arc parameter.

Hand-written: scipy's KD-trees give the nearest *vertex*, not the nearest point on a segment with
its arc parameter, which the along-curve statistics need.
"""
from __future__ import annotations

import numpy as np

#: Points projected per block (bounds the (points × segments × 3) temporary to a few MB).
_BLOCK = 256


def arc_length(polyline: np.ndarray) -> np.ndarray:
    """(k,) float64 cumulative arc length of a (k, d) polyline, starting at 0."""
    steps = np.linalg.norm(np.diff(np.asarray(polyline, dtype=np.float64), axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(steps)])


def project_onto_polyline(points: np.ndarray, polyline: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closest point on *polyline* of every point: its distance and its arc parameter.

    Parameters
    ----------
    points : (m, d) float64
    polyline : (k, d) float64, k >= 1

    Returns
    -------
    distance : (m,) float64
        Euclidean distance to the closest point of the polyline.
    arc : (m,) float64
        Arc length from the polyline's first vertex to that closest point, in [0, length].

    Raises
    ------
    ValueError
        An empty polyline or mismatched dimensions.
    """
    points = np.asarray(points, dtype=np.float64)
    polyline = np.asarray(polyline, dtype=np.float64)
    if polyline.ndim != 2 or len(polyline) == 0 or points.ndim != 2 or points.shape[1] != polyline.shape[1]:
        raise ValueError(f"expected points (m, d) and a polyline (k >= 1, d), got {points.shape} and {polyline.shape}")
    if len(polyline) == 1:
        return np.linalg.norm(points - polyline[0], axis=1), np.zeros(len(points))
    a, ab = polyline[:-1], np.diff(polyline, axis=0)
    length2 = np.einsum("ij,ij->i", ab, ab)
    s = arc_length(polyline)
    distance, arc = np.empty(len(points)), np.empty(len(points))
    for lo in range(0, len(points), _BLOCK):
        p = points[lo : lo + _BLOCK]
        ap = p[:, None, :] - a[None, :, :]
        t = np.clip(np.einsum("mkd,kd->mk", ap, ab) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
        d2 = np.einsum("mkd,mkd->mk", ap - t[..., None] * ab, ap - t[..., None] * ab)
        best = np.argmin(d2, axis=1)
        rows = np.arange(len(p))
        distance[lo : lo + len(p)] = np.sqrt(d2[rows, best])
        arc[lo : lo + len(p)] = s[best] + t[rows, best] * np.sqrt(length2[best])
    return distance, arc


def orient_like(path: np.ndarray, stroke: np.ndarray) -> np.ndarray:
    """*path* oriented so it runs the way *stroke* was drawn.

    An open path is reversed when the stroke's last point projects before its first one; a
    closed path (ends within 1e-6 of its length) when the point a quarter along the stroke
    projects onto the second half of the path (a closed stroke starts where its path starts).

    Parameters
    ----------
    path : (k, 3) float64, metres
    stroke : (m, 3) float64, metres

    Returns
    -------
    (k, 3) float64
        *path* or ``path[::-1]``.
    """
    s = arc_length(path)
    if len(path) < 2 or len(stroke) < 2 or s[-1] == 0.0:
        return path
    if np.linalg.norm(path[-1] - path[0]) <= 1e-6 * s[-1]:
        t = arc_length(stroke)
        quarter = np.array([[np.interp(0.25 * t[-1], t, stroke[:, d]) for d in range(stroke.shape[1])]])
        _, u = project_onto_polyline(quarter, path)
        return path if u[0] <= 0.5 * s[-1] else path[::-1]
    _, u = project_onto_polyline(stroke[[0, -1]], path)
    return path if u[1] >= u[0] else path[::-1]
