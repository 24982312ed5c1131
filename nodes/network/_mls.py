"""Euclidean minimum spanning trees and Lee (2000) moving-least-squares thinning, in 3D.

Private helpers of :func:`~nodes.network.consolidate_clusters.consolidate_clusters`.
"""
from __future__ import annotations

import numpy as np
from scipy import sparse
from scipy.sparse.csgraph import connected_components, minimum_spanning_tree
from scipy.spatial import cKDTree

# Edge length stored for coincident points: csgraph treats a 0 entry as "no edge".
_ZERO_LENGTH = 1e-30


def emst(points: np.ndarray, radius: float) -> sparse.csr_matrix:
    """Exact Euclidean minimum spanning tree of ``points`` as a symmetric (n, n) CSR matrix.

    The MST of the KD-tree radius graph (all pairs within ``radius``) is a spanning forest
    whose trees are the connected components of that graph. Every pair in different
    components is farther apart than ``radius``, i.e. longer than every edge already used,
    so (cut property) the EMST is this forest plus the MST of the components joined by
    their closest pairs. The closest pair of each two components is found with one KD-tree
    per component queried by all points (C queries; C is 1 for well-sampled clusters,
    the caller picks a radius above the sampling spacing). Coincident points are joined by
    edges of length 1e-30.
    """
    points = np.asarray(points, dtype=np.float64)
    n = len(points)
    if n < 2:
        return sparse.csr_matrix((n, n))
    kd = cKDTree(points)
    pairs = kd.query_pairs(radius, output_type="ndarray")
    i, j = (pairs[:, 0], pairs[:, 1]) if len(pairs) else (np.zeros(0, np.int64), np.zeros(0, np.int64))
    d = np.maximum(np.linalg.norm(points[i] - points[j], axis=1), _ZERO_LENGTH)
    forest = minimum_spanning_tree(sparse.coo_matrix((d, (i, j)), shape=(n, n)).tocsr()).tocoo()
    rows, cols, vals = [forest.row], [forest.col], [forest.data]
    n_comp, labels = connected_components(forest, directed=False)
    if n_comp > 1:
        ends = np.zeros((n_comp, n_comp, 2), np.int64)
        between = np.zeros((n_comp, n_comp))
        for c in range(n_comp):
            members = np.flatnonzero(labels == c)
            dist, nearest = cKDTree(points[members]).query(points)
            outside = labels != c
            # closest point of every other component to component c: sort by (label, dist)
            idx = np.flatnonzero(outside)
            order = idx[np.lexsort((dist[idx], labels[idx]))]
            first = order[np.r_[True, labels[order][1:] != labels[order][:-1]]]
            between[c, labels[first]] = np.maximum(dist[first], _ZERO_LENGTH)
            ends[c, labels[first], 0] = members[nearest[first]]
            ends[c, labels[first], 1] = first
        joins = minimum_spanning_tree(sparse.csr_matrix(np.triu(between))).tocoo()
        rows.append(ends[joins.row, joins.col, 0])
        cols.append(ends[joins.row, joins.col, 1])
        vals.append(joins.data)
    r, c, v = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    tree = sparse.coo_matrix((np.r_[v, v], (np.r_[r, c], np.r_[c, r])), shape=(n, n)).tocsr()
    tree.sort_indices()
    return tree


def tree_neighbourhoods(points: np.ndarray, tree: sparse.csr_matrix, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Lee's neighbourhoods: for every point p, the points within ``radius`` of p reached
    from p along tree edges without leaving the ball.

    Vectorised over all points at once (no library does this): the nodes of an auxiliary
    graph are the pairs (p, q) with |p − q| <= radius, and (p, u)–(p, v) are joined when
    u–v is a tree edge; the neighbourhood of p is the component of (p, p).

    Returns
    -------
    centre, member : (P,) int64
        Pair ``k`` says ``member[k]`` is in the neighbourhood of ``centre[k]`` (each point
        is in its own); sorted by (centre, member).
    """
    n = len(points)
    kd = cKDTree(points)
    near = kd.query_pairs(radius, output_type="ndarray").reshape(-1, 2).astype(np.int64)
    self_ = np.arange(n, dtype=np.int64)
    a = np.concatenate([near[:, 0], near[:, 1], self_])
    q = np.concatenate([near[:, 1], near[:, 0], self_])
    key = a * n + q
    order = np.argsort(key, kind="stable")
    a, q, key = a[order], q[order], key[order]
    indptr, indices = tree.indptr, tree.indices
    degree = np.diff(indptr)[q]
    source = np.repeat(np.arange(len(q)), degree)
    starts = np.repeat(indptr[q], degree)
    within = np.arange(len(source)) - np.repeat(np.cumsum(degree) - degree, degree)
    v = indices[starts + within]
    target_key = a[source] * n + v
    hit = np.searchsorted(key, target_key)
    hit = np.minimum(hit, len(key) - 1)
    ok = key[hit] == target_key
    graph = sparse.coo_matrix(
        (np.ones(int(ok.sum())), (source[ok], hit[ok])), shape=(len(key), len(key))
    )
    _, label = connected_components(graph, directed=False)
    self_pair = np.searchsorted(key, self_ * n + self_)
    keep = label == label[self_pair][a]
    return a[keep], q[keep]


def _weights(r: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Lee's weight 2r³/H³ − 3r²/H² + 1 for r < H, else 0."""
    s = r / h
    return np.where(s < 1.0, 2.0 * s**3 - 3.0 * s**2 + 1.0, 0.0)


def mls_thin(
    points: np.ndarray,
    h: np.ndarray,
    centre: np.ndarray,
    member: np.ndarray,
    *,
    iterations: int,
    tolerance: float,
) -> tuple[np.ndarray, int]:
    """Move every point onto its local MLS curve (Lee 2000, extended to 3D), batched.

    For every point p* (current position) and its fixed neighbourhood of original points:
    weights from the distance to the current p*; weighted PCA line (centroid c, main axis
    e1; batched ``numpy.linalg.eigh`` of the 3×3 weighted covariances); local coordinates
    x along e1 measured from the projection of p*, y, z along the two other eigenvectors;
    weighted least-squares quadratics y(x), z(x) (batched 3×3 normal equations, x scaled
    by H); p* moves to c + x*·e1 + y(0)·e2 + z(0)·e3. With fewer than 3 neighbours of
    positive weight, or an ill-conditioned quadratic system (all neighbours at about the
    same x), p* is projected onto the line instead. Repeats ``iterations`` times or until
    every move is below ``tolerance × H``. The neighbourhoods stay those of the original
    cloud (Lee moves each point against the original cloud, not the partially thinned one).

    Returns the thinned points and the number of iterations run.
    """
    original = np.asarray(points, dtype=np.float64)
    current = original.copy()
    n = len(original)
    q = original[member]
    hc = h[centre]
    done = 0
    for _ in range(iterations):
        done += 1
        w = _weights(np.linalg.norm(q - current[centre], axis=1), hc)
        total = np.bincount(centre, w, minlength=n)
        count = np.bincount(centre, (w > 0).astype(np.float64), minlength=n)
        safe = np.where(total > 0, total, 1.0)
        mean = np.stack([np.bincount(centre, w * q[:, k], minlength=n) for k in range(3)], axis=1) / safe[:, None]
        dq = q - mean[centre]
        cov = np.empty((n, 3, 3))
        for r in range(3):
            for c in range(r, 3):
                cov[:, r, c] = cov[:, c, r] = np.bincount(centre, w * dq[:, r] * dq[:, c], minlength=n)
        _, vectors = np.linalg.eigh(cov / safe[:, None, None])  # ascending eigenvalues
        e1, e2, e3 = vectors[:, :, 2], vectors[:, :, 1], vectors[:, :, 0]
        x_star = np.einsum("ij,ij->i", current - mean, e1)
        x = (np.einsum("ij,ij->i", dq, e1[centre]) - x_star[centre]) / hc
        y = np.einsum("ij,ij->i", dq, e2[centre])
        z = np.einsum("ij,ij->i", dq, e3[centre])
        basis = np.stack([np.ones_like(x), x, x * x], axis=1)
        normal = np.zeros((n, 3, 3))
        rhs = np.zeros((n, 3, 2))
        for r in range(3):
            for c in range(r, 3):
                normal[:, r, c] = normal[:, c, r] = np.bincount(centre, w * basis[:, r] * basis[:, c], minlength=n)
            rhs[:, r, 0] = np.bincount(centre, w * basis[:, r] * y, minlength=n)
            rhs[:, r, 1] = np.bincount(centre, w * basis[:, r] * z, minlength=n)
        normal /= safe[:, None, None]
        rhs /= safe[:, None, None]
        smallest = np.linalg.eigvalsh(normal)[:, 0]
        quadratic = (count >= 3) & (smallest > 1e-8)
        offset = np.zeros((n, 2))
        if quadratic.any():
            offset[quadratic] = np.linalg.solve(normal[quadratic], rhs[quadratic])[:, 0, :]
        moved = mean + x_star[:, None] * e1 + offset[:, :1] * e2 + offset[:, 1:] * e3
        moved[total <= 0] = current[total <= 0]
        step = np.linalg.norm(moved - current, axis=1)
        current = moved
        if np.all(step < tolerance * h):
            break
    return current, done
