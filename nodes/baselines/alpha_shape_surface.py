"""Alpha shape of a stroke point cloud (a baseline).

open3d's ``create_from_point_cloud_alpha_shape`` (Edelsbrunner and Mücke 1994) keeps the
Delaunay tetrahedra of circumradius at most α and returns the boundary of their union:
triangles used by exactly one kept tetrahedron. It is a *solid's* boundary: a hollow shell of
points (a sphere) gives nothing until α reaches the shell's radius, and then its convex hull;
points on one plane give flat tetrahedra, which have no circumradius and are never kept.
Normals are not used.

* **α from the spacing** — α is a multiple of the cloud's median nearest-neighbour distance
  d (scipy ``cKDTree``). On the evenly thinned cloud of
  :func:`~nodes.baselines.stroke_point_cloud.stroke_point_cloud`, d is the spacing of the
  points along a stroke, so one multiple fits sketches of any scale and density; the
  tetrahedra must also span the gaps between neighbouring strokes of a surface, many d wide,
  hence a large multiple (see ``alpha_spacings``).
* **Tetrahedralisation** — scipy's qhull Delaunay with joggled input (:data:`QHULL_OPTIONS`),
  passed to open3d: open3d's own call (options ``d Qbb Qt``) handles the large groups of
  coplanar and cospherical points of planar canvases exactly, an order of magnitude slower.
  Joggling also means qhull never refuses flat input: coplanar points give flat tetrahedra
  and so an empty surface, with the reason in ``note``.
* **Determinism** — qhull's joggle uses its fixed default seed and runs sequentially: two
  calls in one process and calls in separate processes give byte-identical arrays.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay, cKDTree

from .baseline_surface import BaselineSurface, checked_cloud, surface_from_arrays
from .stroke_point_cloud import StrokePointCloud

#: qhull's options of the Delaunay tetrahedralisation: ``QJ`` joggles the input (by a tiny
#: seeded random amount) so that no five points are cospherical, ``Qbb`` scales the lifted
#: coordinate for precision.
QHULL_OPTIONS = "QJ Qbb"


def alpha_shape_surface(cloud: StrokePointCloud, *, alpha_spacings: float = 48.0) -> BaselineSurface:
    """Alpha-shape surface of the cloud.

    Parameters
    ----------
    cloud : StrokePointCloud
        ``points`` (N, 3) metres, N >= 4 (normals unused).
    alpha_spacings : float
        α, the largest circumradius of a kept tetrahedron, in multiples of the median
        nearest-neighbour distance of the points, > 0 (large enough, the convex hull). Our
        choice: 48, the multiple of the lowest mean Chamfer distance on the simulated
        dataset among 4 to 96 (larger ones tend to the convex hull, smaller ones leave the
        gaps between strokes open).

    Returns
    -------
    BaselineSurface
        ``method="alpha_shape"``; ``note`` gives α and the median nearest-neighbour distance
        in metres, and why the surface is empty when it is.

    Raises
    ------
    ValueError
        For a non-positive or non-finite ``alpha_spacings``, or a cloud of fewer than 4
        points, of one repeated point, or whose median nearest-neighbour distance is 0 (more
        than half the points repeated).
    """
    if isinstance(alpha_spacings, bool) or not isinstance(alpha_spacings, (int, float, np.integer, np.floating)) \
            or not (np.isfinite(alpha_spacings) and alpha_spacings > 0):
        raise ValueError(f"expected a finite alpha_spacings > 0 (× the median nearest-neighbour distance), "
                         f"got {alpha_spacings!r}")
    n = checked_cloud(cloud, "alpha_shape_surface")
    points = np.ascontiguousarray(cloud.points, np.float64)
    gap, _ = cKDTree(points).query(points, k=2)
    spacing = float(np.median(gap[:, 1]))
    if spacing <= 0:
        raise ValueError(f"alpha_shape_surface: expected mostly distinct points, got a median nearest-neighbour "
                         f"distance of 0 over {n} points")
    absolute = float(alpha_spacings) * spacing
    note = f"alpha {absolute:.6g} m ({float(alpha_spacings):g} × the median nearest-neighbour distance {spacing:.6g} m)"

    # qhull's 3-d Delaunay needs five points; four are their own tetrahedron.
    tetrahedra = np.array([[0, 1, 2, 3]]) if n == 4 else Delaunay(points, qhull_options=QHULL_OPTIONS).simplices

    import open3d as o3d  # imported here: it takes ~0.8 s, which every CLI start would pay

    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    tetra_mesh = o3d.geometry.TetraMesh(o3d.utility.Vector3dVector(points),
                                        o3d.utility.Vector4iVector(np.ascontiguousarray(tetrahedra, np.int32)))
    # Error level: open3d warns once per flat tetrahedron, thousands of times on a sketch.
    with o3d.utility.VerbosityContextManager(o3d.utility.VerbosityLevel.Error):
        mesh = o3d.geometry.TriangleMesh.create_from_point_cloud_alpha_shape(pcd, absolute, tetra_mesh,
                                                                              list(range(n)))
    triangles = np.asarray(mesh.triangles, np.int64)
    if not len(triangles):
        note += "; no triangle: no tetrahedron has a circumradius within alpha (flat ones have none)"
    return surface_from_arrays(np.asarray(mesh.vertices, np.float64), triangles, "alpha_shape", n, note)
