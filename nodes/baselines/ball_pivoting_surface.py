"""Ball-pivoting reconstruction of a stroke point cloud (a baseline).

open3d's ``create_from_point_cloud_ball_pivoting`` (Bernardini et al. 1999) rolls balls of
the given radii, smallest first, over the points; three points a ball touches with no point
inside become a triangle. The radii are given relative to the cloud's mean nearest-neighbour
distance d (scipy ``cKDTree``), so one setting fits sketches of any scale: our default
(1, 2, 4, 8) · d spans the along-stroke spacing (d ≈ the resampling step) up to gaps of a
few inkWidths between neighbouring strokes; a ball larger than a gap between strokes is
needed to bridge it, which only the larger radii do.

* **Normals** — the ball pivots on the side the point normals face and a triangle must
  agree with its vertices' normals, so normals are needed: the canvas normals by default
  (with their canvas's sign), else estimated and oriented, as for Poisson.
* **Determinism** — the pivoting is sequential; two calls in one process, calls in separate
  processes, and calls under ``open3d.utility.set_max_threads(1)`` or the default thread
  count gave byte-identical arrays (open3d 0.20, 2 cores, a 23k-point sketch cloud). Normal
  estimation is per point and the tangent-plane orientation a spanning tree over a Delaunay
  graph: both repeatable too.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .baseline_surface import (
    BaselineSurface,
    check_normal_parameters,
    checked_cloud,
    open3d_cloud,
    surface_from_arrays,
)
from .stroke_point_cloud import StrokePointCloud


def ball_pivoting_surface(
    cloud: StrokePointCloud,
    *,
    radii: tuple[float, ...] = (1.0, 2.0, 4.0, 8.0),
    normals: str = "canvas",
    knn: int = 30,
) -> BaselineSurface:
    """Ball-pivoting surface of the cloud.

    Parameters
    ----------
    cloud : StrokePointCloud
        ``points`` (N, 3) metres, N >= 4; ``normals`` (N, 3) or None.
    radii : tuple of float
        Ball radii, × the mean nearest-neighbour distance of the points; positive, finite,
        strictly increasing. Our choice: (1, 2, 4, 8).
    normals : {"canvas", "estimated"}
        Where the points' normals come from: the canvas normals (estimated when the cloud
        has none), or always estimated.
    knn : int
        Neighbours of the normal estimation and orientation, >= 3 (used only when normals
        are estimated). open3d's default: 30.

    Returns
    -------
    BaselineSurface
        ``method="ball_pivoting"``; ``note`` gives the normal source and the radii in metres.

    Raises
    ------
    ValueError
        For invalid parameters, or a cloud of fewer than 4 points or of one repeated point.
    """
    values = np.asarray(radii, dtype=np.float64) if isinstance(radii, (tuple, list)) and radii \
        and all(isinstance(r, (int, float, np.integer, np.floating)) and not isinstance(r, bool) for r in radii) \
        else None
    if values is None or values.ndim != 1 or not np.all(np.isfinite(values) & (values > 0)) \
            or np.any(np.diff(values) <= 0):
        raise ValueError(f"expected radii as a non-empty tuple of positive, finite, strictly increasing "
                         f"numbers, got {radii!r}")
    check_normal_parameters(normals, knn)
    n = checked_cloud(cloud, "ball_pivoting_surface")
    points = np.asarray(cloud.points, np.float64)
    gap, _ = cKDTree(points).query(points, k=2)
    spacing = float(gap[:, 1].mean())
    if spacing <= 0:
        raise ValueError(f"ball_pivoting_surface: expected distinct points, got a mean nearest-neighbour "
                         f"distance of 0 over {n} points")
    absolute = values * spacing

    import open3d as o3d  # imported here: it takes ~0.8 s, which every CLI start would pay

    with o3d.utility.VerbosityContextManager(o3d.utility.VerbosityLevel.Error):
        pcd, normal_note = open3d_cloud(cloud, normals, knn)
        mesh = o3d.geometry.TriangleMesh.create_from_point_cloud_ball_pivoting(
            pcd, o3d.utility.DoubleVector(absolute.tolist()))
    triangles = np.asarray(mesh.triangles, np.int64)
    note = (f"{normal_note}; mean nearest-neighbour distance {spacing:.6g} m; radii "
            f"{[float(f'{r:.6g}') for r in absolute]} m")
    if not len(triangles):
        note += "; no triangle: no ball touched three points with none inside"
    return surface_from_arrays(np.asarray(mesh.vertices, np.float64), triangles, "ball_pivoting", n, note)
