"""Dynamic-programming triangulation of a closed 3D polygon (Barequet–Sharir 1995, Liepa 2003).

Hand-written: no installed library triangulates a non-planar polygon without a 2D projection
(shapely, scipy and open3d work in a plane or on point clouds).
"""
from __future__ import annotations

import numpy as np

#: Triangles whose quality ``4√3·A / Σℓ²`` (1 for equilateral, 0 for collinear corners) is
#: below this are degenerate: they count as a fold (dihedral π), so that three collinear
#: samples of one straight curve never form a (zero-area, hence otherwise free) triangle.
DEGENERATE_QUALITY = 1e-2


def triangulate_polygon(points: np.ndarray, *, dihedral_resolution: float = 1e-4) -> tuple[np.ndarray, float, float]:
    """Triangulate the polygon ``points[0], points[1], …, points[n − 1]`` without new vertices.

    Liepa's criterion: minimise, lexicographically, (the largest dihedral angle over the
    interior edges, the total area). The dihedral angle of an edge is the angle between the
    normals of its two triangles (0 flat, π folded back); a degenerate triangle (quality
    below :data:`DEGENERATE_QUALITY`) counts as π. Our variant: angles are compared in
    steps of *dihedral_resolution* (``floor(angle / resolution)``), so triangulations whose
    worst creases differ by less than that are ranked by area rather than by rounding noise
    (exact comparison would pick an arbitrary one among the triangulations of a near-planar
    polygon); 0 gives Liepa's exact order and a value above π the minimum-area
    triangulation. Like Liepa's, the dihedral angle between a triangle and a sub-polygon uses
    the apex stored with the sub-polygon's best solution, so the result is exact for minimum
    area and a (very good) approximation otherwise. O(n³) time, O(n²) memory; the inner
    minimum over the apex is vectorised over all sub-polygons of one size.

    Parameters
    ----------
    points : (n, 3) float64, metres
        Polygon vertices in order, n >= 3, the first not repeated at the end.
    dihedral_resolution : float
        Step in which dihedral angles are compared, radians, >= 0.

    Returns
    -------
    triangles : (n − 2, 3) int64
        Indices into *points*, each triangle (i, m, k) with i < m < k, so all triangles are
        oriented like the polygon's walk.
    max_dihedral : float
        The largest dihedral angle, radians.
    area : float
        The total area, square metres.
    """
    p = np.asarray(points, dtype=np.float64)
    n = len(p)
    if p.ndim != 2 or p.shape[1] != 3 or n < 3:
        raise ValueError(f"expected (n, 3) points with n >= 3, got shape {p.shape}")
    if np.isnan(dihedral_resolution) or dihedral_resolution < 0:
        raise ValueError(f"expected dihedral_resolution >= 0, got {dihedral_resolution}")
    worst = np.zeros((n, n))
    area = np.zeros((n, n))
    apex = np.full((n, n), -1, dtype=np.int64)
    top_normal = np.zeros((n, n, 3))
    sq = np.einsum("ijk,ijk->ij", p[:, None] - p[None], p[:, None] - p[None])  # squared distances
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    for d in range(2, n):
        i = np.arange(n - d)[:, None]
        k = i + d
        m = i + np.arange(1, d)[None, :]
        # Cross product of (p_m − p_i) × (p_k − p_i), by components (np.cross is slower here).
        ux, uy, uz = x[m] - x[i], y[m] - y[i], z[m] - z[i]
        vx, vy, vz = x[k] - x[i], y[k] - y[i], z[k] - z[i]
        cross = np.stack([uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx], axis=-1)
        twice = np.sqrt(np.einsum("ijk,ijk->ij", cross, cross))
        unit = cross / np.where(twice > 0, twice, np.inf)[..., None]
        degenerate = 2.0 * np.sqrt(3.0) * twice < DEGENERATE_QUALITY * (sq[i, m] + sq[m, k] + sq[i, k])
        # The larger of the two new dihedral angles is the arccos of the smaller cosine.
        cos_left = np.where(m - i >= 2, np.einsum("ijk,ijk->ij", unit, top_normal[i, m]), 1.0)
        cos_right = np.where(k - m >= 2, np.einsum("ijk,ijk->ij", unit, top_normal[m, k]), 1.0)
        new = np.arccos(np.clip(np.minimum(cos_left, cos_right), -1.0, 1.0))
        dihedral = np.maximum(np.maximum(worst[i, m], worst[m, k]), np.where(degenerate, np.pi, new))
        total = area[i, m] + area[m, k] + 0.5 * twice
        if dihedral_resolution == 0:
            rank = dihedral
        elif dihedral_resolution > np.pi:
            rank = np.zeros_like(dihedral)
        else:
            rank = np.floor(dihedral / dihedral_resolution)
        candidate = np.where(rank == rank.min(axis=1, keepdims=True), total, np.inf)
        best = np.argmin(candidate, axis=1)  # first minimum on ties: deterministic
        rows = np.arange(n - d)
        worst[rows, rows + d] = dihedral[rows, best]
        area[rows, rows + d] = total[rows, best]
        apex[rows, rows + d] = m[rows, best]
        top_normal[rows, rows + d] = unit[rows, best]
    triangles = []
    stack = [(0, n - 1)]
    while stack:
        i, k = stack.pop()
        if k - i < 2:
            continue
        m = int(apex[i, k])
        triangles.append((i, m, k))
        stack.append((m, k))
        stack.append((i, m))
    return np.array(triangles, dtype=np.int64).reshape(-1, 3), float(worst[0, n - 1]), float(area[0, n - 1])

