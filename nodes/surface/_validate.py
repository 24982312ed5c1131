"""Does a face's Scribble cluster project onto its patch? (open3d ray casting)"""
from __future__ import annotations

import numpy as np


def patch_normal(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(3,) unit area-weighted mean normal of a patch (the best-fit plane's if that is ~0)."""
    a, b, c = vertices[triangles[:, 0]], vertices[triangles[:, 1]], vertices[triangles[:, 2]]
    total = np.cross(b - a, c - a).sum(axis=0)
    norm = np.linalg.norm(total)
    if norm > 1e-9 * max(float(np.ptp(vertices, axis=0).max()) ** 2, 1e-300):
        return total / norm
    used = vertices[np.unique(triangles)]
    return np.linalg.svd(used - used.mean(axis=0), full_matrices=False)[2][-1]


def scribble_coverage(vertices: np.ndarray, triangles: np.ndarray, points: np.ndarray, *, distance: float) -> float:
    """Fraction of *points* whose line along the patch normal meets the patch within *distance*.

    One ray per point, from ``p − distance · n`` along ``+n`` (n: :func:`patch_normal`), counts
    when its first hit is at most ``2 · distance`` away, i.e. the patch crosses the segment
    ``p ± distance · n``. Cast with open3d's ``RaycastingScene`` in float32, relative to the
    patch's centroid so that metre-scale coordinates keep sub-micrometre precision.

    Parameters
    ----------
    vertices : (v, 3) float64, metres
    triangles : (t, 3) int64
    points : (k, 3) float64, metres
    distance : float, metres

    Returns
    -------
    float in [0, 1] (0 when there are no points).
    """
    import open3d as o3d  # imported here: it takes ~0.8 s, which every CLI start would pay

    if len(points) == 0 or len(triangles) == 0:
        return 0.0
    normal = patch_normal(vertices, triangles)
    centre = vertices[np.unique(triangles)].mean(axis=0)
    scene = o3d.t.geometry.RaycastingScene(nthreads=1)
    scene.add_triangles(o3d.core.Tensor(np.ascontiguousarray(vertices - centre, np.float32)),
                        o3d.core.Tensor(np.ascontiguousarray(triangles, np.uint32)))
    origins = points - centre - distance * normal
    rays = np.concatenate([origins, np.broadcast_to(normal, origins.shape)], axis=1).astype(np.float32)
    t_hit = scene.cast_rays(o3d.core.Tensor(rays), nthreads=1)["t_hit"].numpy()
    return float(np.mean(t_hit <= 2.0 * distance))
