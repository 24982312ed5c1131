"""Thinning a point cloud evenly in space: one point per occupied cube of a grid.

Every-k-th-point thinning keeps each region's share of the points, so a region drawn over
many times stays as dense as before relative to the rest; a grid keeps at most one point per
cube wherever the points are, so dense regions lose points and sparse ones keep theirs. The
kept point of a cube is the one nearest the cube's centre (the first of them in the input's
order on a tie), so it is a point of the input with its own normal: open3d's
``voxel_down_sample`` averages a cube's points and normals instead, which puts a point
between two strokes that cross in a cube and cancels canvas normals of opposite signs.
The grid search and the per-cube choice are numpy sorts (hand-written: no library keeps
one *input* point per cube under a bound on their number).
"""
from __future__ import annotations

import numpy as np

#: Bisection steps of the cube edge within a factor-2 bracket: the edge found is within a
#: factor 2^(2^-6) (about 1 %) of the smallest one the bisection can tell apart.
BISECTIONS = 6
#: Most halvings of the edge from the cloud's extent (2^-40 of it is below any spacing a
#: sketch has; it keeps the cube indices well inside int64).
MAX_HALVINGS = 40


def thinned_on_grid(points: np.ndarray, *, max_points: int) -> np.ndarray:
    """Indices of at most ``max_points`` points, one per occupied cube of an even grid.

    The grid is anchored at the points' smallest coordinates; its cube edge is found by
    halving from twice the cloud's extent (one cube holds everything) until more than
    ``max_points`` cubes are occupied, then by bisection (geometric, :data:`BISECTIONS`
    steps) between the last two edges; the final bracket's coarser edge, the one that leaves
    at most ``max_points`` occupied cubes, is used. A cloud already within ``max_points`` is
    returned whole.

    Parameters
    ----------
    points : (N, 3) float64, metres
        Finite points.
    max_points : int
        Most points to keep, >= 1.

    Returns
    -------
    (M,) int64
        Increasing indices into ``points`` (the input's order is kept), M <= ``max_points``;
        each is the point nearest the centre of its cube.

    Raises
    ------
    ValueError
        For points that are not a finite (N, 3) array, or ``max_points`` not an integer >= 1.
    """
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3 or not np.all(np.isfinite(points)):
        raise ValueError(f"expected finite points of shape (N, 3), got shape {points.shape}")
    if isinstance(max_points, bool) or not isinstance(max_points, (int, np.integer)) or max_points < 1:
        raise ValueError(f"expected an integer max_points >= 1, got {max_points!r}")
    if len(points) <= max_points:
        return np.arange(len(points), dtype=np.int64)
    origin = points.min(axis=0)
    extent = float(np.ptp(points, axis=0).max())
    if extent == 0:  # every point at one position: one cube whatever its edge
        return np.zeros(1, dtype=np.int64)
    edge = _cube_edge(points, origin, extent, int(max_points))
    return _nearest_centre_per_cube(points, origin, edge)


def _cube_edge(points: np.ndarray, origin: np.ndarray, extent: float, max_points: int) -> float:
    """The edge of the finest grid the search finds with at most *max_points* occupied cubes."""
    coarse = 2.0 * extent  # one cube: within any max_points >= 1
    fine = coarse / 2
    for _ in range(MAX_HALVINGS):
        if _occupied(points, origin, fine) > max_points:
            break
        coarse, fine = fine, fine / 2
    else:  # so many repeated positions that no grid exceeds max_points: the finest tried
        return coarse
    for _ in range(BISECTIONS):
        middle = float(np.sqrt(coarse * fine))
        if _occupied(points, origin, middle) <= max_points:
            coarse = middle
        else:
            fine = middle
    return coarse


def _cells(points: np.ndarray, origin: np.ndarray, edge: float) -> np.ndarray:
    """(N, 3) int64 cube index of each point."""
    return np.floor((points - origin) / edge).astype(np.int64)


def _occupied(points: np.ndarray, origin: np.ndarray, edge: float) -> int:
    cells = _cells(points, origin, edge)
    ordered = cells[np.lexsort(cells.T[::-1])]
    return 1 + int(np.count_nonzero(np.any(ordered[1:] != ordered[:-1], axis=1)))


def _nearest_centre_per_cube(points: np.ndarray, origin: np.ndarray, edge: float) -> np.ndarray:
    cells = _cells(points, origin, edge)
    offset = np.sum((points - (origin + (cells + 0.5) * edge)) ** 2, axis=1)
    order = np.lexsort((offset, cells[:, 2], cells[:, 1], cells[:, 0]))  # stable: ties keep input order
    ordered = cells[order]
    first = np.concatenate([[True], np.any(ordered[1:] != ordered[:-1], axis=1)])
    return np.sort(order[first]).astype(np.int64)
