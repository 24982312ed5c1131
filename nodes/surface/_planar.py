"""Best-fit planes and constrained Delaunay triangulation of 2D polygons with holes (shapely)."""
from __future__ import annotations

import numpy as np
import shapely


def best_fit_plane(points: np.ndarray, outer: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Least-squares plane of *points*, oriented by the walk of the *outer* polygon.

    Parameters
    ----------
    points : (n, 3) float64, metres
        All boundary points of a face (outer cycle and holes).
    outer : (k, 3) float64, metres
        The outer cycle, in walking order.

    Returns
    -------
    centre : (3,) float64
    frame : (3, 3) float64
        Rows e1, e2, normal: right-handed and orthonormal, the normal along the outer cycle's
        vector area (so the outer cycle runs counter-clockwise in (e1, e2)).
    deviation : float
        Largest distance of a point from the plane, metres.
    """
    centre = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - centre, full_matrices=False)
    normal = vt[2] if len(vt) == 3 else np.cross(vt[0], vt[1])
    area = 0.5 * np.cross(outer, np.roll(outer, -1, axis=0)).sum(axis=0)
    if np.dot(area, normal) < 0:
        normal = -normal
    e1 = vt[0]
    e2 = np.cross(normal, e1)
    deviation = float(np.abs((points - centre) @ normal).max())
    return centre, np.stack([e1, e2, normal]), deviation


def singular_values(points: np.ndarray) -> np.ndarray:
    """(3,) singular values of the centred points (all but the first ~0: collinear)."""
    s = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
    return np.concatenate([s, np.zeros(3 - len(s))])


def cdt(rings: list[np.ndarray]) -> np.ndarray | None:
    """Constrained Delaunay triangulation of a polygon with holes, in the rings' own indices.

    Parameters
    ----------
    rings : list of (k_j, 2) float64
        The outer ring, then the holes, each without the closing point repeated.

    Returns
    -------
    (t, 3) int64 or None
        Indices into the concatenated rings, each triangle oriented like the outer ring;
        None when the polygon is not valid (self-intersecting, holes outside), two ring
        vertices coincide, or the triangulation used a point that is not a ring vertex.
    """
    polygon = shapely.Polygon(rings[0], rings[1:])
    if not polygon.is_valid or polygon.area <= 0:
        return None
    parts = shapely.get_parts(shapely.constrained_delaunay_triangles(polygon))
    if len(parts) == 0:
        return None
    corners = shapely.get_coordinates(parts).reshape(len(parts), 4, 2)[:, :3].reshape(-1, 2)
    # GEOS adds no Steiner points and copies the input coordinates, so every corner equals
    # a ring vertex bit for bit: look the corners up exactly (a sorted view of the float64
    # pairs), no tolerance. Two ring vertices at one point would make that ambiguous.
    points = np.ascontiguousarray(np.concatenate(rings), dtype=np.float64)
    key = points.view(np.dtype((np.void, 16))).ravel()
    order = np.argsort(key, kind="stable")
    if np.any(key[order][1:] == key[order][:-1]):
        return None
    query = np.ascontiguousarray(corners).view(np.dtype((np.void, 16))).ravel()
    at = np.clip(np.searchsorted(key[order], query), 0, len(key) - 1)
    if not np.all(key[order][at] == query):
        return None
    triangles = order[at].reshape(-1, 3).astype(np.int64)
    a, b, c = points[triangles[:, 0]], points[triangles[:, 1]], points[triangles[:, 2]]
    signed = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    r = rings[0]
    outer = np.sum(r[:, 0] * np.roll(r[:, 1], -1) - np.roll(r[:, 0], -1) * r[:, 1])
    flip = np.sign(signed) != np.sign(outer)
    triangles[flip] = triangles[flip][:, ::-1]
    return triangles
