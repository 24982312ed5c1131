"""Longest-edge bisection of a patch's interior edges, its boundary edges kept whole.

Hand-written: open3d's ``subdivide_midpoint`` / ``subdivide_loop`` split every edge, boundary
edges included, which would put vertices on a patch's boundary that the neighbouring patch
across the same curve does not have and break the weld; they also split uniformly rather than
down to a length. Here only edges shared by two triangles of the patch are split.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

#: Passes of simultaneous splits before giving up (each pass halves the longest edges of
#: the triangles whose longest-edge path ends inside; ~log2(size / length) passes suffice).
MAX_PASSES = 64


def refine_interior(positions: np.ndarray, uv: np.ndarray, triangles: np.ndarray, *, max_length: float,
                    lift: Callable[[np.ndarray], np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split interior edges longer than *max_length* (Rivara's longest-edge bisection).

    Each pass splits every *terminal* edge longer than *max_length*: an edge shared by two
    triangles that is the longest edge of both (longest by length, ties by edge index). Every
    triangle has one longest edge, so the splits of one pass touch disjoint triangles and can
    be done at once; a triangle whose longest edge is not terminal reaches, through
    neighbours with ever longer edges, a terminal edge (split in this pass) or a boundary
    edge (never split). So when the boundary edges are no longer than *max_length*, no
    interior edge is left longer either. The new vertex of edge (a, b) is placed at
    ``lift((uv_a + uv_b) / 2)`` (the midpoint in the chart, put onto the surface); both
    triangles (a, b, c) become (a, m, c) and (m, b, c), which keeps their orientation.

    Parameters
    ----------
    positions : (v, 3) float64, metres
    uv : (v, 2) float64
        Chart coordinates of every vertex.
    triangles : (t, 3) int64
        Consistently oriented, indices into *positions*.
    max_length : float, metres
    lift : callable
        (k, 2) chart coordinates → (k, 3) positions.

    Returns
    -------
    positions, uv, triangles
        With the new vertices appended after the given ones (input arrays not modified).
    """
    positions, uv, triangles = positions.copy(), uv.copy(), triangles.copy()
    for _ in range(MAX_PASSES):
        t = len(triangles)
        corner_pairs = np.stack([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]], axis=1)
        keys = np.sort(corner_pairs, axis=2).reshape(-1, 2)
        code, edge_of, count = np.unique(keys[:, 0] * len(positions) + keys[:, 1], return_inverse=True,
                                         return_counts=True)  # 1D keys: far faster than unique(axis=0)
        unique = np.column_stack([code // len(positions), code % len(positions)])
        edge_of = edge_of.reshape(t, 3)
        length = np.linalg.norm(positions[unique[:, 0]] - positions[unique[:, 1]], axis=1)
        rank = np.empty(len(unique), dtype=np.int64)
        rank[np.lexsort((np.arange(len(unique)), length))] = np.arange(len(unique))
        slot = np.argmax(rank[edge_of], axis=1)  # each triangle's longest edge
        longest = edge_of[np.arange(t), slot]
        votes = np.bincount(longest, minlength=len(unique))
        split = (count == 2) & (votes == 2) & (length > max_length)
        if not split.any():
            break
        edges = np.flatnonzero(split)
        new_id = np.full(len(unique), -1, dtype=np.int64)
        new_id[edges] = len(positions) + np.arange(len(edges))
        mid_uv = 0.5 * (uv[unique[edges, 0]] + uv[unique[edges, 1]])
        positions = np.concatenate([positions, lift(mid_uv)])
        uv = np.concatenate([uv, mid_uv])
        hit = split[longest]
        rolled = triangles[hit]
        s = slot[hit]
        # Rotate each split triangle so its longest edge is (v0, v1) and v2 is opposite.
        rolled = np.stack([rolled[np.arange(len(s)), (s + j) % 3] for j in range(3)], axis=1)
        m = new_id[longest[hit]]
        first = np.stack([rolled[:, 0], m, rolled[:, 2]], axis=1)
        second = np.stack([m, rolled[:, 1], rolled[:, 2]], axis=1)
        triangles = np.concatenate([triangles[~hit], first, second])
    return positions, uv, triangles
