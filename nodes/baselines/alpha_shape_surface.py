"""Alpha shape of a stroke point cloud (a baseline).

open3d's ``create_from_point_cloud_alpha_shape`` (Edelsbrunner and Mücke 1994) tetrahedralizes
the points (qhull's Delaunay, options ``d Qbb Qt``), keeps the tetrahedra of circumradius at
most α and returns the boundary of their union: triangles used by exactly one kept
tetrahedron. α is given relative to the diagonal of the cloud's axis-aligned bounding box.
It is a *solid's* boundary: a hollow shell of points (a sphere) gives nothing until α reaches
the shell's radius, and then its convex hull; points on one plane give flat tetrahedra of
unbounded circumradius. Normals are not used.

* **Degenerate input** — qhull refuses points that are all coplanar or cospherical; that
  gives an empty surface with the reason in ``note`` (a ValueError would fail the whole
  sketch's evaluation for a property of the method, not of the input).
* **Determinism** — qhull runs sequentially (its joggle is not used); two calls in one
  process and calls in separate processes gave byte-identical arrays (open3d 0.20).
"""
from __future__ import annotations

import numpy as np

from .baseline_surface import BaselineSurface, checked_cloud, surface_from_arrays
from .stroke_point_cloud import StrokePointCloud


def alpha_shape_surface(cloud: StrokePointCloud, *, alpha: float = 0.05) -> BaselineSurface:
    """Alpha-shape surface of the cloud.

    Parameters
    ----------
    cloud : StrokePointCloud
        ``points`` (N, 3) metres, N >= 4 (normals unused).
    alpha : float
        Largest circumradius of a kept tetrahedron, × the diagonal of the points' bounding
        box, > 0 (large enough, the convex hull). Our choice: 0.05.

    Returns
    -------
    BaselineSurface
        ``method="alpha_shape"``; ``note`` gives α in metres, and why the surface is empty
        when it is.

    Raises
    ------
    ValueError
        For a non-positive or non-finite ``alpha``, or a cloud of fewer than 4 points or of
        one repeated point.
    """
    if isinstance(alpha, bool) or not isinstance(alpha, (int, float, np.integer, np.floating)) \
            or not (np.isfinite(alpha) and alpha > 0):
        raise ValueError(f"expected a finite alpha > 0 (× the bounding-box diagonal), got {alpha!r}")
    n = checked_cloud(cloud, "alpha_shape_surface")
    points = np.ascontiguousarray(cloud.points, np.float64)
    diagonal = float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
    absolute = float(alpha) * diagonal
    note = f"alpha {absolute:.6g} m ({float(alpha):g} of the {diagonal:.6g} m diagonal)"

    import open3d as o3d  # imported here: it takes ~0.8 s, which every CLI start would pay

    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    try:
        # Error level: open3d warns once per flat tetrahedron, thousands of times on a sketch.
        with o3d.utility.VerbosityContextManager(o3d.utility.VerbosityLevel.Error):
            mesh = o3d.geometry.TriangleMesh.create_from_point_cloud_alpha_shape(pcd, absolute)
    except RuntimeError as exc:
        if "QH" not in str(exc):  # not qhull's refusal of degenerate input
            raise
        reason = str(exc).strip().splitlines()[0][:200]
        return surface_from_arrays(np.zeros((0, 3)), np.zeros((0, 3), np.int64), "alpha_shape", n,
                                    f"{note}; no triangle: qhull cannot tetrahedralize the points ({reason})")
    triangles = np.asarray(mesh.triangles, np.int64)
    if not len(triangles):
        note += "; no triangle: no tetrahedron has a circumradius within alpha"
    return surface_from_arrays(np.asarray(mesh.vertices, np.float64), triangles, "alpha_shape", n, note)
