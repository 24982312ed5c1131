from __future__ import annotations

import numpy as np

from nodes.sketch.model import CANVAS_TYPES


def canvas_mesh(canvas_type: str, transform: np.ndarray, *, resolution: int = 96) -> tuple[np.ndarray, np.ndarray]:
    """The triangle mesh of a canvas, as MR.Sketch ray-casts against it.

    Parameters
    ----------
    canvas_type : {"plane", "cube", "sphere", "cylinder"}
    transform : (4, 4) float64
        Unit primitive to world (see :mod:`nodes.canvas`).
    resolution : int
        Segments around a sphere or cylinder (open3d's tessellation).

    Returns
    -------
    vertices : (v, 3) float64, metres
    triangles : (t, 3) int64, counter-clockwise seen from outside
    """
    import open3d as o3d  # imported here: it takes ~0.8 s, which every CLI start would pay

    if canvas_type == "plane":
        v = np.array([[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]], dtype=np.float64)
        f = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64)
    else:
        if canvas_type == "cube":
            mesh = o3d.geometry.TriangleMesh.create_box(1.0, 1.0, 1.0).translate((-0.5, -0.5, -0.5))
        elif canvas_type == "sphere":
            mesh = o3d.geometry.TriangleMesh.create_sphere(radius=0.5, resolution=resolution // 2)
        elif canvas_type == "cylinder":
            mesh = o3d.geometry.TriangleMesh.create_cylinder(radius=0.5, height=1.0, resolution=resolution, split=4)
        else:
            raise ValueError(f"expected a canvas type in {CANVAS_TYPES}, got {canvas_type!r}")
        v = np.asarray(mesh.vertices, dtype=np.float64)
        f = np.asarray(mesh.triangles, dtype=np.int64)
    t = np.asarray(transform, dtype=np.float64)
    world = v @ t[:3, :3].T + t[:3, 3]
    if np.linalg.det(t[:3, :3]) < 0:  # a mirroring transform flips the winding
        f = f[:, ::-1]
    return world, f
