from __future__ import annotations

import numpy as np

from .canvas_mesh import canvas_mesh


def cast_onto_canvas(
    origins: np.ndarray, targets: np.ndarray, canvas_type: str, transform: np.ndarray, *, resolution: int = 96
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cast rays from the camera through tablet points onto a canvas (MR.Sketch's stroke formation).

    Parameters
    ----------
    origins : (n, 3) or (3,) float64, metres
        Ray origins (the camera position).
    targets : (n, 3) float64, metres
        A point on each ray (the 2D tablet sample lifted to the image plane).
    canvas_type : str
    transform : (4, 4) float64
    resolution : int
        Canvas tessellation (see :func:`canvas_mesh`).

    Returns
    -------
    points : (n, 3) float64, metres
        First hits, projected in float64 onto the hit triangle's plane (open3d casts in
        float32); NaN where the ray misses.
    normals : (n, 3) float64
        Unit normals of the hit triangles, facing the camera; NaN on a miss.
    hit : (n,) bool
    """
    import open3d as o3d  # imported here: it takes ~0.8 s, which every CLI start would pay

    vertices, triangles = canvas_mesh(canvas_type, transform, resolution=resolution)
    targets = np.asarray(targets, dtype=np.float64)
    origins = np.broadcast_to(np.asarray(origins, dtype=np.float64), targets.shape)
    direction = targets - origins
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(o3d.core.Tensor(vertices.astype(np.float32)), o3d.core.Tensor(triangles.astype(np.uint32)))
    rays = np.hstack([origins, direction]).astype(np.float32)
    result = scene.cast_rays(o3d.core.Tensor(rays))
    t_hit = result["t_hit"].numpy().astype(np.float64)
    prim = result["primitive_ids"].numpy().astype(np.int64)
    hit = np.isfinite(t_hit)
    points = np.full(targets.shape, np.nan)
    normals = np.full(targets.shape, np.nan)
    if hit.any():
        tri = vertices[triangles[prim[hit]]]  # (h, 3, 3)
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        p = origins[hit] + t_hit[hit, None] * direction[hit]
        p -= np.einsum("ij,ij->i", p - tri[:, 0], n)[:, None] * n  # onto the triangle's plane, in float64
        facing = np.einsum("ij,ij->i", n, direction[hit]) > 0
        n[facing] *= -1
        points[hit], normals[hit] = p, n
    return points, normals, hit
