"""C0 corners of filtered Shape strokes, where a stroke is cut into pieces before clustering.

Fiorentino et al. 2003 segment a stroke at its primary points into pieces joined C0 or G1;
we cut only at the C0 ones (sharp corners), because a stroke that draws two edges of a box
around their corner would otherwise be one element of the clustering, and its consolidated
curve would have to bend round the corner. The direction change is measured with chords over a
fixed arc ``window`` on each side (not Fiorentino's speed-adaptive support: the redundancy
filter has already evened out the vertex spacing, and the window in inkWidths makes the test
independent of the drawing speed and the sampling rate). Written by hand: no library segments
polylines at corners.
"""
from __future__ import annotations

import numpy as np

from nodes.tolerance import ZERO_LENGTH

from ._arc import stroke_arc


def corner_splits(p: np.ndarray, owner: np.ndarray, n: int, window: np.ndarray, angle: float,
                  min_piece: np.ndarray) -> list[np.ndarray]:
    """Vertices (indices into *p*) at which each stroke is cut, per stroke rank.

    Parameters
    ----------
    p : (V, 3) float64, metres
        Filtered vertices of all strokes, stroke after stroke.
    owner : (V,) int64
        Stroke rank (0..n−1, non-decreasing) of each vertex.
    n : int
        Number of strokes.
    window : (n,) float64, metres
        Arc length of the chords on either side of a vertex.
    angle : float, radians
        A vertex is a corner candidate when the chords turn by more than this.
    min_piece : (n,) float64, metres
        Pieces shorter than this (arc length) lose their weaker corner, repeatedly.

    Returns
    -------
    list of (c_r,) int64
        Sorted cut vertices of stroke r, none within ``window`` (arc) of either end.

    Notes
    -----
    α_i = angle(p_i − p(a_i − w), p(a_i + w) − p_i), with p(a) the polyline point at arc a and
    w = ``window``, for vertices at least w from both ends. A corner is the vertex of largest
    α in every run of consecutive vertices with α_i > ``angle``.
    """
    out = [np.zeros(0, np.int64) for _ in range(n)]
    if len(p) < 3:
        return out
    _, arc = stroke_arc(p, owner)
    length = np.zeros(n)
    np.maximum.at(length, owner, arc)
    # One non-decreasing arc over all strokes (a unit gap between strokes) for np.interp.
    base = np.concatenate([[0.0], np.cumsum(length + 1.0)[:-1]])
    glob = arc + base[owner]
    w = window[owner]
    valid = (arc >= w) & (length[owner] - arc >= w)
    idx = np.flatnonzero(valid)
    if not len(idx):
        return out
    back = np.column_stack([np.interp(glob[idx] - w[idx], glob, p[:, c]) for c in range(3)])
    ahead = np.column_stack([np.interp(glob[idx] + w[idx], glob, p[:, c]) for c in range(3)])
    u, v = p[idx] - back, ahead - p[idx]
    nu, nv = np.linalg.norm(u, axis=1), np.linalg.norm(v, axis=1)
    ok = (nu > ZERO_LENGTH) & (nv > ZERO_LENGTH)
    cos = np.einsum("ij,ij->i", u, v) / np.where(ok, nu * nv, 1.0)
    alpha = np.where(ok, np.arccos(np.clip(cos, -1.0, 1.0)), 0.0)
    above = alpha > angle
    if not above.any():
        return out
    # Runs of consecutive candidate vertices (of one stroke), and the peak of each.
    cand = idx[above]
    a = alpha[above]
    new_run = np.concatenate([[True], (np.diff(cand) != 1) | (owner[cand][1:] != owner[cand][:-1])])
    run = np.cumsum(new_run) - 1
    order = np.lexsort((-a, run))  # by run, largest α first
    peaks = order[np.concatenate([[True], run[order][1:] != run[order][:-1]])]
    corner, strength = cand[peaks], a[peaks]
    for r in np.unique(owner[corner]):
        mine = owner[corner] == r
        c, s = corner[mine], strength[mine]
        # Merge pieces shorter than min_piece: drop the weaker corner bounding the shortest.
        while len(c):
            cuts = np.concatenate([[0.0], arc[c], [length[r]]])
            piece = np.diff(cuts)
            k = int(np.argmin(piece))
            if piece[k] >= min_piece[r]:
                break
            if k == 0:
                drop = 0
            elif k == len(c):
                drop = len(c) - 1
            else:
                drop = k - 1 if s[k - 1] < s[k] else k
            c, s = np.delete(c, drop), np.delete(s, drop)
        out[int(r)] = np.sort(c).astype(np.int64)
    return out
