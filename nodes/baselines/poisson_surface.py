"""Screened Poisson reconstruction of a stroke point cloud, cropped by density (a baseline).

The paper compares its surfaces with Poisson reconstructions of the sketch's point cloud at
octree depth 8 (Comparison Against Point Cloud Surfacing); we run open3d's wrapper of
Kazhdan's screened Poisson code (``create_from_point_cloud_poisson``), its other parameters at
their defaults (scale 1.1, 1.5 samples per node, point weight 2, no linear fit).

* **Normals** — the canvas normals the sketch records, as the paper had them: each is the
  normal of the canvas the stroke was drawn on, with that canvas's sign, so two walls of a
  box may face the same way. Without canvas normals (or with ``normals="estimated"``) they
  are estimated and oriented (see :func:`nodes.baselines.baseline_surface.open3d_cloud`).
* **Crop** — Poisson returns a closed surface, also where there are no points; each vertex's
  density is the octree depth (sample support) behind it, and vertices whose density is
  below the ``density_quantile`` quantile of all densities are removed with their
  triangles (the usual open3d recipe: "cropped by density").
* **Determinism** — with its default ``n_threads=-1`` the reconstruction is *not*
  repeatable: two calls on the same cloud in one process gave different vertex arrays
  (open3d 0.20, 2 cores; ``open3d.utility.set_max_threads(1)`` does not change that, the
  Poisson code has its own thread pool). With ``n_threads=1``, which we always pass, the
  arrays are byte-identical across calls and processes.
"""
from __future__ import annotations

import numpy as np

from s2s_graph.constraints import Annotated, Interval, check_parameters

from .baseline_surface import (
    BaselineSurface,
    check_normal_parameters,
    checked_cloud,
    open3d_cloud,
    surface_from_arrays,
)
from .stroke_point_cloud import StrokePointCloud


def poisson_surface(
    cloud: StrokePointCloud,
    *,
    depth: Annotated[int, Interval(1, 12, integer=True)] = 8,
    density_quantile: Annotated[float, Interval(0, 1, closed="left")] = 0.05,
    normals: str = "canvas",
    knn: int = 30,
) -> BaselineSurface:
    """Screened Poisson surface of the cloud, without its lowest-density vertices.

    Parameters
    ----------
    cloud : StrokePointCloud
        ``points`` (N, 3) metres, N >= 4; ``normals`` (N, 3) or None.
    depth : int
        Largest octree depth (grid of at most 2^depth cells a side), in 1..12. The paper: 8.
    density_quantile : float
        Vertices of density below this quantile of the densities are removed, in [0, 1)
        (0 keeps the closed surface). Our choice: 0.05.
    normals : {"canvas", "estimated"}
        Where the points' normals come from: the canvas normals (estimated when the cloud
        has none), or always estimated.
    knn : int
        Neighbours of the normal estimation and orientation, >= 3 (used only when normals
        are estimated). open3d's default: 30.

    Returns
    -------
    BaselineSurface
        ``method="poisson"``; ``note`` gives the normal source and the density threshold.

    Raises
    ------
    ValueError
        For invalid parameters, or a cloud of fewer than 4 points or of one repeated point.
    """
    check_parameters(poisson_surface, locals())
    check_normal_parameters(normals, knn)
    n = checked_cloud(cloud, "poisson_surface")

    import open3d as o3d  # imported here: it takes ~0.8 s, which every CLI start would pay

    with o3d.utility.VerbosityContextManager(o3d.utility.VerbosityLevel.Error):
        pcd, normal_note = open3d_cloud(cloud, normals, knn)
        mesh, density = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(pcd, depth=int(depth), n_threads=1)
    vertices = np.asarray(mesh.vertices, np.float64)
    triangles = np.asarray(mesh.triangles, np.int64)
    density = np.asarray(density, np.float64)
    note = f"{normal_note}; depth {int(depth)}"
    if len(density):
        threshold = float(np.quantile(density, density_quantile))
        keep = density >= threshold
        triangles = triangles[keep[triangles].all(axis=1)]
        note += (f"; density crop at quantile {float(density_quantile):g} (density >= {threshold:.6g}): "
                 f"{int((~keep).sum())} of {len(density)} vertices removed")
    if not len(triangles):
        note += "; no triangle left"
    return surface_from_arrays(vertices, triangles, "poisson", n, note)
