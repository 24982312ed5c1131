"""Topology recovery: connect the consolidated edge curves into a curve network."""
from __future__ import annotations

import dataclasses

import numpy as np
from scipy import sparse
from scipy.sparse.csgraph import connected_components

from s2s_graph.artifacts import Ragged

from ._junctions import (
    clamped_knots,
    find_connections,
    fit_pinned,
    junction_point,
    sample_curves,
)
from .curve_network import FREE_END, JUNCTION, CurveNetwork
from .edge_curves import EdgeCurves


def recover_topology(
    curves: EdgeCurves,
    *,
    radius_scale: float = 1.5,
    samples_per_width: float = 4.0,
    endpoint_fraction: float = 0.05,
    n_control_points: int = 4,
    regularization: float = 1e-3,
    min_isolated_length: float = 6.0,
) -> CurveNetwork:
    """Join curves that nearly meet at junctions, split curves at T-junctions, refit them.

    **Sampling.** Each curve is sampled at uniform arc length with spacing
    ``w_i / samples_per_width`` (arc length tabulated on a finer parameter grid).

    **Connections.** The distance between curves *i* and *j* is the smallest distance
    between their samples (the paper's d_ij). One KD-tree over all samples, tagged by
    curve, lists the sample pairs within ``radius_scale × max(w)``; pairs of one curve are
    dropped, the rest kept when closer than ``r_ij = radius_scale × min(w_i, w_j)``, and the
    closest pair of samples per curve pair is its connection (at most one per pair, as in
    the paper; ties go to the lower sample index). A curve is never connected to itself.

    **Ends and splits.** On each side of a connection the closest sample lies at arc length
    *s* on a curve of length *L*. It is *near an end* when ``min(s, L − s) <=
    max(endpoint_fraction × L, radius_scale × w_i)`` (arc length; ``radius_scale × w_i`` is
    the curve's own connection radius, so no piece shorter than it is ever split off);
    the nearer end is then constrained to the connection, and the curve is cut at the
    closest point (a no-op for a curve ending short of the other, a trim of an overshoot
    otherwise; with several connections on one end the innermost cut wins). Otherwise the
    curve is split there (T-junction). Split points on one curve closer than
    ``radius_scale × w_i`` in arc length (chained) are merged into one at their mean arc
    length.

    **Junctions.** Constrained ends and split points are nodes of the "must meet" graph
    (one edge per connection); each connected component is one junction. Its point
    minimises, by BFGS from the mean of the p_i, ``Σ_i ‖(p − p_i) × t_i‖`` over the curve
    ends meeting there (a split point counts once for each of its two pieces), with p_i the
    end (cut or split) position and t_i the unit tangent there. This is the paper's plain
    norm, smoothed to ``sqrt(‖·‖² + ε²)`` with ε = 0.01 junction widths so BFGS has a
    gradient everywhere (lines through one point still have it as their exact minimum),
    plus ``regularization × ‖p − mean‖² / w`` (w: thinnest curve at the junction), which
    makes the minimum unique when the tangents are parallel and keeps it near the ends
    when they are almost parallel. As a safety net the point is pulled back onto the
    sphere of radius ``(max_i ‖p_i − mean‖ + 2 × radius_scale × w)`` around the mean if
    BFGS leaves it.

    **Refit.** Each (piece of a) curve is resampled between its cuts/splits; at a
    constrained end the samples before the one nearest the junction are dropped (trim)
    and the junction point is prepended/appended (extension, a straight segment). The
    resulting polyline is fitted, chord-length parameterised, by a clamped cubic B-spline
    with ``n_control_points`` control points on uniform knots in [0, 1]: the end control
    points are pinned to the end nodes (a clamped spline interpolates them exactly), the
    interior ones are the linear least-squares fit (the pinned variant of
    ``make_lsq_spline``, solved with the B-spline design matrix). Free ends stay where the
    input curve ended.

    **Marks.** A curve without any connection and shorter than ``min_isolated_length`` ×
    its width is left out of the network (listed in ``dropped``): a dot, tick or hatch
    the classifier called Shape (it knows only Shape and Scribble), not an edge. Our
    addition; the paper builds a curve from every cluster.

    **Output.** Nodes are numbered by first appearance over curve ends (curve 0 start,
    curve 0 end, curve 1 start, …) and then split points; curves keep the input order,
    the pieces of a split curve in parameter order, each keeping its curve's width and
    stroke ids.

    Parameters
    ----------
    curves : EdgeCurves
        The consolidated curves.
    radius_scale : float, default 1.5
        Connection radius as a multiple of the thinner curve's width (the paper's 1.5).
    samples_per_width : float, default 4.0
        Samples per width of arc length when measuring curve distances and refitting.
    endpoint_fraction : float, default 0.05
        Fraction of a curve's length within which a closest point counts as at the end
        (an assumption, the paper says "sufficiently close"); in [0, 0.5].
    n_control_points : int, default 4
        Control points of every output curve (>= 4; 4 is one cubic Bézier segment).
    regularization : float, default 1e-3
        Weight of the pull towards the mean of a junction's end positions, > 0.
    min_isolated_length : float, default 6.0
        Unconnected curves shorter than this × their width are dropped, >= 0 (0 keeps
        all). Our choice: longer than the marks people add among their strokes (a few
        widths) and shorter than an edge worth drawing.

    Returns
    -------
    CurveNetwork

    Raises
    ------
    ValueError
        A parameter out of range, or curves with non-positive widths or control points
        that are not (n_i − 4, 3) with n_i >= 8.
    """
    _check_parameters(radius_scale, samples_per_width, endpoint_fraction, n_control_points, regularization)
    if not (np.isfinite(min_isolated_length) and min_isolated_length >= 0):
        raise ValueError(f"expected min_isolated_length >= 0, got {min_isolated_length}")
    c_count = curves.n_curves
    width = np.asarray(curves.width, dtype=np.float64)
    if not np.all(np.isfinite(width) & (width > 0)):
        raise ValueError(f"expected positive finite widths, got {width[~(np.isfinite(width) & (width > 0))][:3]}")
    knots = [np.asarray(curves.knots[c], np.float64) for c in range(c_count)]
    control = [np.asarray(curves.control_points[c], np.float64) for c in range(c_count)]
    for c, (t, p) in enumerate(zip(knots, control)):
        if t.ndim != 1 or len(t) < 8 or p.shape != (len(t) - 4, 3) or not np.all(np.isfinite(p)):
            raise ValueError(f"curve {c}: expected knots (n >= 8,) and finite control points (n − 4, 3), "
                             f"got knots {t.shape} and control points {p.shape}")
    spacing = width / samples_per_width
    sampled = sample_curves(knots, control, spacing)
    pairs, samples = find_connections(sampled, width, radius_scale)
    if min_isolated_length > 0 and c_count:
        connected = np.zeros(c_count, bool)
        connected[pairs.ravel()] = True
        mark = ~connected & (sampled.length < min_isolated_length * width)
        if mark.any():
            # Dropping unconnected curves changes no connection: build the network without them.
            dropped = tuple(f"curve {c} (strokes {np.asarray(curves.strokes[c]).tolist()}): unconnected and "
                            f"{sampled.length[c]:.3g} m long, under {min_isolated_length:g} widths"
                            for c in np.flatnonzero(mark))
            network = recover_topology(
                _subset(curves, np.flatnonzero(~mark)), radius_scale=radius_scale,
                samples_per_width=samples_per_width, endpoint_fraction=endpoint_fraction,
                n_control_points=n_control_points, regularization=regularization, min_isolated_length=0.0,
            )
            return dataclasses.replace(network, dropped=dropped)

    # Ends and splits. Slots: 2c = start of curve c, 2c + 1 = its end, 2C + k = split k.
    own_radius = radius_scale * width
    threshold = np.maximum(endpoint_fraction * sampled.length, own_radius)
    cut = np.tile([0.0, 1.0], (c_count, 1))
    conn_slot = np.full(pairs.shape, -1, np.int64)
    split_records: list[list[tuple[float, int, int]]] = [[] for _ in range(c_count)]
    for k in range(len(pairs)):
        for side in (0, 1):
            c, g = int(pairs[k, side]), int(samples[k, side])
            s, u, length = float(sampled.s[g]), float(sampled.u[g]), float(sampled.length[c])
            if min(s, length - s) <= threshold[c]:
                end = 0 if s <= length - s else 1
                cut[c, end] = max(cut[c, 0], u) if end == 0 else min(cut[c, 1], u)
                conn_slot[k, side] = 2 * c + end
            else:
                split_records[c].append((s, k, side))
    split_u: list[float] = []
    curve_splits: list[list[int]] = [[] for _ in range(c_count)]
    for c in range(c_count):
        records = sorted(split_records[c])
        groups: list[list[tuple[float, int, int]]] = []
        for record in records:
            if groups and record[0] - groups[-1][-1][0] <= own_radius[c]:
                groups[-1].append(record)
            else:
                groups.append([record])
        for group in groups:
            slot = 2 * c_count + len(split_u)
            split_u.append(float(sampled.u_at(c, np.mean([r[0] for r in group]))))
            curve_splits[c].append(slot)
            for _, k, side in group:
                conn_slot[k, side] = slot
    n_slots = 2 * c_count + len(split_u)
    graph = sparse.csr_matrix((np.ones(len(conn_slot)), (conn_slot[:, 0], conn_slot[:, 1])), shape=(n_slots, n_slots))
    _, component = connected_components(graph, directed=False)
    constrained = np.zeros(n_slots, bool)
    constrained[conn_slot.ravel()] = True

    # Pieces (curve, u_start, u_end, slot_start, slot_end) and nodes.
    pieces: list[tuple[int, float, float, int, int]] = []
    for c in range(c_count):
        bounds = [cut[c, 0], *(split_u[s - 2 * c_count] for s in curve_splits[c]), cut[c, 1]]
        slots = [2 * c, *curve_splits[c], 2 * c + 1]
        pieces.extend((c, bounds[i], bounds[i + 1], slots[i], slots[i + 1]) for i in range(len(slots) - 1))
    node_of_slot = np.full(n_slots, -1, np.int64)
    kinds: list[int] = []
    node_of_component: dict[int, int] = {}
    for slot in range(n_slots):
        if constrained[slot]:
            comp = int(component[slot])
            if comp not in node_of_component:
                node_of_component[comp] = len(kinds)
                kinds.append(JUNCTION)
            node_of_slot[slot] = node_of_component[comp]
        else:
            node_of_slot[slot] = len(kinds)
            kinds.append(FREE_END)
    n_nodes = len(kinds)
    positions = np.zeros((n_nodes, 3))
    terms: list[list[tuple[np.ndarray, np.ndarray, float]]] = [[] for _ in range(n_nodes)]
    for c, ua, ub, sa, sb in pieces:
        spline = sampled.splines[c]
        for u, slot in ((ua, sa), (ub, sb)):
            node = int(node_of_slot[slot])
            if constrained[slot]:
                terms[node].append((spline(u), spline(u, nu=1), float(width[c])))
            else:
                positions[node] = spline(u)
    for node in range(n_nodes):
        if kinds[node] == JUNCTION:
            points = np.array([t[0] for t in terms[node]])
            scale = min(t[2] for t in terms[node])
            reach = float(np.linalg.norm(points - points.mean(axis=0), axis=1).max()) / scale
            positions[node], _ = junction_point(
                points, np.array([t[1] for t in terms[node]]), scale, regularization, reach + 2.0 * radius_scale,
            )

    # Refit every piece with its ends pinned to its nodes.
    knot_vector = clamped_knots(n_control_points)
    curve_nodes = np.zeros((len(pieces), 2), np.int64)
    out_control, out_width, out_strokes = [], np.zeros(len(pieces)), []
    for row, (c, ua, ub, sa, sb) in enumerate(pieces):
        start, end = positions[node_of_slot[sa]], positions[node_of_slot[sb]]
        h = float(spacing[c])
        s0, s1 = float(sampled.s_at(c, ua)), float(sampled.s_at(c, ub))
        n = max(int(np.ceil((s1 - s0) / h)) + 1, 2)
        u = np.asarray(sampled.u_at(c, np.linspace(s0, s1, n)), np.float64)
        u[0], u[-1] = ua, ub
        points = sampled.splines[c](u)
        half = n // 2
        k0 = int(np.argmin(np.linalg.norm(points[: half + 1] - start, axis=1))) if constrained[sa] else 0
        k1 = half + int(np.argmin(np.linalg.norm(points[half:] - end, axis=1))) if constrained[sb] else n - 1
        out_control.append(fit_pinned(points[k0 : k1 + 1], start, end, knot_vector, h))
        curve_nodes[row] = node_of_slot[sa], node_of_slot[sb]
        out_width[row] = width[c]
        out_strokes.append(np.asarray(curves.strokes[c], np.int64).copy())
    return CurveNetwork(
        node_positions=positions,
        node_kind=np.asarray(kinds, np.int8),
        curve_nodes=curve_nodes,
        knots=Ragged.from_list([knot_vector.copy() for _ in pieces], dtype=np.float64),
        control_points=Ragged.from_list(out_control, dtype=np.float64, width=(3,)),
        width=out_width,
        strokes=Ragged.from_list(out_strokes, dtype=np.int64),
    )


def _subset(curves: EdgeCurves, rows: np.ndarray) -> EdgeCurves:
    """The curves of *rows*, in order."""
    def pick(ragged: Ragged, dtype, width=()) -> Ragged:
        return Ragged.from_list([np.asarray(ragged[int(r)]) for r in rows], dtype=dtype, width=width)
    return EdgeCurves(
        cluster=np.asarray(curves.cluster)[rows], knots=pick(curves.knots, np.float64),
        control_points=pick(curves.control_points, np.float64, (3,)), points=pick(curves.points, np.float64, (3,)),
        width=np.asarray(curves.width)[rows], strokes=pick(curves.strokes, np.int64),
    )


def _check_parameters(
    radius_scale: float, samples_per_width: float, endpoint_fraction: float, n_control_points: int,
    regularization: float,
) -> None:
    if not (np.isfinite(radius_scale) and radius_scale > 0):
        raise ValueError(f"expected radius_scale > 0, got {radius_scale}")
    if not (np.isfinite(samples_per_width) and samples_per_width > 0):
        raise ValueError(f"expected samples_per_width > 0, got {samples_per_width}")
    if not (np.isfinite(endpoint_fraction) and 0 <= endpoint_fraction <= 0.5):
        raise ValueError(f"expected endpoint_fraction in [0, 0.5], got {endpoint_fraction}")
    if isinstance(n_control_points, bool) or not isinstance(n_control_points, (int, np.integer)) or n_control_points < 4:
        raise ValueError(f"expected an integer n_control_points >= 4, got {n_control_points!r}")
    if not (np.isfinite(regularization) and regularization > 0):
        raise ValueError(f"expected regularization > 0, got {regularization}")
