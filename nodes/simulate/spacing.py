"""Smallest gaps between the vertices and between the edges of a blueprint."""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from nodes.simulate.blueprint import Blueprint


def spacing(blueprint: Blueprint) -> tuple[float, float]:
    """Minimum distance between distinct vertices and between edges that share no vertex.

    Edge distances are exact distances between the dense polylines (segment to segment). A
    ``cKDTree`` over all polyline points gives an upper bound (nearest points of non-adjacent
    edges among each point's neighbours); the segments around every pair of points within that
    bound plus one segment length are then measured exactly.

    Parameters
    ----------
    blueprint : Blueprint

    Returns
    -------
    vertex_gap : float, metres
        ``inf`` with fewer than two vertices.
    edge_gap : float, metres
        ``inf`` when every pair of edges shares a vertex.
    """
    vertices = np.asarray(blueprint.vertices, dtype=np.float64)
    vertex_gap = float(cKDTree(vertices).query(vertices, k=2)[0][:, 1].min()) if len(vertices) > 1 else float("inf")
    return vertex_gap, _edge_gap(blueprint)


def _edge_gap(blueprint: Blueprint) -> float:
    ev = np.asarray(blueprint.edge_vertices, dtype=np.int64)
    n_edges = len(ev)
    if n_edges < 2:
        return float("inf")
    incidence = np.zeros((n_edges, len(blueprint.vertices)), dtype=bool)
    incidence[np.arange(n_edges), ev[:, 0]] = True
    incidence[np.arange(n_edges), ev[:, 1]] = True
    adjacent = (incidence.astype(np.int64) @ incidence.T.astype(np.int64)) > 0  # includes e == e
    if adjacent.all():
        return float("inf")
    pts = np.vstack(blueprint.edges)
    owner = np.repeat(np.arange(n_edges), [len(p) for p in blueprint.edges])
    seg_ok = np.zeros(len(pts), dtype=bool)  # point i starts a segment i -> i + 1 of its edge
    seg_ok[:-1] = owner[:-1] == owner[1:]
    longest = float(np.linalg.norm(pts[1:] - pts[:-1], axis=1)[seg_ok[:-1]].max())
    extent = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))
    tree = cKDTree(pts)
    # an upper bound: each point's nearest polyline point of a non-adjacent edge, among its k nearest
    k = min(len(pts), 48)
    dist, idx = tree.query(pts, k=k)
    far = ~adjacent[owner[:, None], owner[idx]]
    bound = float(dist[far].min()) if far.any() else extent
    while True:  # every closer segment pair has points within bound + longest of each other
        pairs = tree.query_pairs(bound + 1.01 * longest, output_type="ndarray")
        pairs = pairs[~adjacent[owner[pairs[:, 0]], owner[pairs[:, 1]]]] if len(pairs) else pairs
        if len(pairs):
            gap = np.linalg.norm(pts[pairs[:, 0]] - pts[pairs[:, 1]], axis=1)
            # the closest segments have end points within (true gap + longest) <= (min gap + longest)
            best = _closest_segments(pts, seg_ok, pairs[gap <= gap.min() + 1.01 * longest])
            if best <= bound:
                return best
        if bound >= 2.0 * extent:
            return float("inf")
        bound *= 2.0


def _closest_segments(pts: np.ndarray, seg_ok: np.ndarray, pairs: np.ndarray) -> float:
    """Smallest distance between the segments around the points of each pair (i, j)."""
    sa = np.stack([pairs[:, 0] - 1, pairs[:, 0]], axis=1)[:, :, None].repeat(2, axis=2).reshape(-1)
    sb = np.stack([pairs[:, 1] - 1, pairs[:, 1]], axis=1)[:, None, :].repeat(2, axis=1).reshape(-1)
    valid = (sa >= 0) & (sb >= 0)
    sa, sb = sa[valid], sb[valid]
    valid = seg_ok[sa] & seg_ok[sb]
    key = np.unique(sa[valid] * len(pts) + sb[valid])
    sa, sb = key // len(pts), key % len(pts)
    return float(_segment_distance(pts[sa], pts[sa + 1], pts[sb], pts[sb + 1]).min())


def _segment_distance(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Distances (n,) between segments p1-q1 and p2-q2 (n, 3) (Ericson, Real-Time Collision Detection)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a = np.einsum("ij,ij->i", d1, d1)
    e = np.einsum("ij,ij->i", d2, d2)
    f = np.einsum("ij,ij->i", d2, r)
    c = np.einsum("ij,ij->i", d1, r)
    b = np.einsum("ij,ij->i", d1, d2)
    denom = a * e - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(denom > 1e-300, np.clip((b * f - c * e) / denom, 0.0, 1.0), 0.0)
        t = (b * s + f) / e
        s = np.where(t < 0.0, np.clip(-c / a, 0.0, 1.0), np.where(t > 1.0, np.clip((b - c) / a, 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    return np.linalg.norm(p1 + s[:, None] * d1 - p2 - t[:, None] * d2, axis=1)
