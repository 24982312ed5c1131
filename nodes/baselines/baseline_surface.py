"""A surface reconstructed from a stroke point cloud by a baseline method (and their shared helpers)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .stroke_point_cloud import StrokePointCloud

#: Fewest points a baseline accepts: below four there is no tetrahedron, no plane fit with a
#: neighbour to spare, and nothing a surface reconstruction could mean.
MIN_POINTS = 4
#: The ``normals`` choices of the Poisson and ball-pivoting nodes.
NORMAL_SOURCES = ("canvas", "estimated")


@dataclass(frozen=True, eq=False)
class BaselineSurface:
    """One triangle mesh from a point-cloud reconstruction.

    Nothing time-related is stored (no seconds): the artifact is byte-identical for the same
    inputs; time a baseline outside the node.

    Attributes
    ----------
    vertices : (V, 3) float64, metres
        Only vertices used by a triangle, in the order the method produced them.
    triangles : (T, 3) int64
        Vertex indices (T = 0: the method produced no surface; ``note`` says why).
    method : str
        ``"poisson"``, ``"ball_pivoting"`` or ``"alpha_shape"``.
    n_points : int
        Points of the cloud the mesh was reconstructed from.
    note : str
        How it was made (normal source, radii, α, crop in absolute units) and why it is
        empty when it is.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    method: str
    n_points: int
    note: str = ""

    def __post_init__(self) -> None:
        v, t = len(self.vertices), len(self.triangles)
        if np.shape(self.vertices) != (v, 3) or np.shape(self.triangles) != (t, 3):
            raise ValueError(f"expected vertices (V, 3) and triangles (T, 3), got {np.shape(self.vertices)} "
                             f"and {np.shape(self.triangles)}")
        if t and (self.triangles.min() < 0 or self.triangles.max() >= v):
            raise ValueError(f"expected triangle vertex ids in 0..{v - 1}, got "
                             f"{self.triangles.min()}..{self.triangles.max()}")

    @property
    def n_triangles(self) -> int:
        return len(self.triangles)

    def area(self) -> float:
        """Total triangle area, square metres."""
        if not len(self.triangles):
            return 0.0
        a, b, c = (self.vertices[self.triangles[:, k]] for k in range(3))
        return float(0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum())


def checked_cloud(cloud: StrokePointCloud, method: str) -> int:
    """Number of points of *cloud*; ``ValueError`` when a reconstruction cannot start from it."""
    n = len(cloud.points)
    if n < MIN_POINTS:
        raise ValueError(f"{method}: expected a point cloud of at least {MIN_POINTS} points, got {n}")
    if np.all(np.ptp(cloud.points, axis=0) == 0):
        raise ValueError(f"{method}: expected points at more than one position, got {n} copies of one point")
    return n


def check_normal_parameters(normals: str, knn: int) -> None:
    if normals not in NORMAL_SOURCES:
        raise ValueError(f"expected normals in {NORMAL_SOURCES}, got {normals!r}")
    if isinstance(knn, bool) or not isinstance(knn, (int, np.integer)) or knn < 3:
        raise ValueError(f"expected an integer knn >= 3, got {knn!r}")


def open3d_cloud(cloud: StrokePointCloud, normals: str, knn: int) -> tuple[Any, str]:
    """(open3d PointCloud with normals, a note saying where they came from).

    ``normals="canvas"`` uses the cloud's canvas normals as they are (their sign is the
    canvas's, not oriented outward) and falls back to estimation when the cloud has none.
    Estimation: PCA over the ``knn`` nearest neighbours (``estimate_normals``, exact
    eigen-solver), then ``orient_normals_consistent_tangent_plane(knn)`` (Hoppe et al.'s
    propagation over a Riemannian graph; open3d builds it from a Delaunay tetrahedralization,
    which qhull refuses for coplanar or cospherical points — a sketch on one plane canvas — so
    those get every normal turned to the side of the cloud's least-variance axis whose largest
    component is positive).
    """
    import open3d as o3d  # imported here: it takes ~0.8 s, which every CLI start would pay

    points = np.ascontiguousarray(cloud.points, np.float64)
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    if normals == "canvas" and cloud.normals is not None:
        pcd.normals = o3d.utility.Vector3dVector(np.ascontiguousarray(cloud.normals, np.float64))
        return pcd, "normals: canvas"
    why = "requested" if normals == "estimated" else "the cloud has no canvas normals"
    k = int(min(knn, len(points) - 1))
    pcd.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(knn=k), fast_normal_computation=False)
    try:
        pcd.orient_normals_consistent_tangent_plane(k)
        how = f"oriented by tangent-plane propagation (k={k})"
    except RuntimeError as exc:
        if "QH" not in str(exc):  # not qhull's refusal of degenerate input
            raise
        axis = _least_variance_axis(points)
        pcd.orient_normals_to_align_with_direction(axis)
        how = f"turned towards the least-variance axis {np.round(axis, 6).tolist()} (qhull: degenerate input)"
    return pcd, f"normals: estimated ({why}; PCA over {k} neighbours, {how})"


def _least_variance_axis(points: np.ndarray) -> np.ndarray:
    _, _, vt = np.linalg.svd(points - points.mean(axis=0), full_matrices=False)
    axis = vt[-1]
    return axis if axis[np.argmax(np.abs(axis))] > 0 else -axis


def surface_from_arrays(vertices: np.ndarray, triangles: np.ndarray, method: str, n_points: int,
                        note: str) -> BaselineSurface:
    """A ``BaselineSurface`` of the triangles, keeping only the vertices they use (order kept)."""
    vertices = np.asarray(vertices, np.float64).reshape(-1, 3)
    triangles = np.asarray(triangles, np.int64).reshape(-1, 3)
    used = np.zeros(len(vertices), bool)
    used[triangles.ravel()] = True
    new_id = np.cumsum(used) - 1
    return BaselineSurface(vertices=np.ascontiguousarray(vertices[used]),
                           triangles=np.ascontiguousarray(new_id[triangles], np.int64),
                           method=method, n_points=int(n_points), note=note)
