"""Tests of the ground-truth evaluation of a curve network, on a hand-made unit square."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import make_lsq_spline

from nodes.network.curve_network import FREE_END, JUNCTION, CurveNetwork
from nodes.network.evaluate_network import evaluate_network
from nodes.network.preprocessed_strokes import PreprocessedStrokes
from nodes.network.shape_clusters import ShapeClusters
from nodes.sketch.model import NOISE, SCRIBBLE, SHAPE, GroundTruth, Sketch
from s2s_graph.artifacts import Ragged

W = 0.01  # inkWidth, metres; τ = 2 W = 0.02
SQUARE = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=np.float64)
SQUARE_EDGES = np.array([[0, 1], [1, 2], [2, 3], [3, 0]], dtype=np.int64)


def _line(a, b, n: int = 21) -> np.ndarray:
    return np.linspace(np.asarray(a, float), np.asarray(b, float), n)


def _ground_truth(vertices, edge_vertices, polylines, stroke_edges) -> GroundTruth:
    e = len(edge_vertices)
    return GroundTruth(
        vertices=np.asarray(vertices, np.float64),
        edge_vertices=np.asarray(edge_vertices, np.int64),
        edges=Ragged.from_list(polylines, dtype=np.float64, width=(3,)),
        edge_curved=np.zeros(e, bool),
        face_cycles=Ragged.from_list([np.arange(e)], dtype=np.int64),
        hole_cycles=Ragged.from_list([], dtype=np.int64),
        hole_face=np.zeros(0, np.int64),
        face_canvas_type=np.zeros(1, np.int8),
        face_canvas_transform=np.eye(4)[None],
        mesh_vertices=np.zeros((0, 3)),
        mesh_triangles=np.zeros((0, 3), np.int64),
        mesh_face=np.zeros(0, np.int64),
        stroke_edges=Ragged.from_list([np.asarray(s, np.int64) for s in stroke_edges], dtype=np.int64),
        stroke_face=np.full(len(stroke_edges), -1, np.int64),
    )


def _sketch(strokes, labels, stroke_edges, *, gt: bool = True, vertices=SQUARE, edge_vertices=SQUARE_EDGES,
            polylines=None) -> Sketch:
    """A sketch with stroke ids 100, 101, … over the given ground truth."""
    n = len(strokes)
    if polylines is None:
        polylines = [_line(vertices[a], vertices[b]) for a, b in edge_vertices]
    return Sketch(
        sketch_id="sq",
        offsets=np.concatenate([[0], np.cumsum([len(s) for s in strokes])]).astype(np.int64),
        positions=np.concatenate(strokes).astype(np.float64),
        stroke_id=np.arange(100, 100 + n, dtype=np.int64),
        ink_width=np.full(n, W),
        present={"inkWidth": True, "label": True},
        label=np.asarray(labels, np.int8),
        ground_truth=_ground_truth(vertices, edge_vertices, polylines, stroke_edges) if gt else None,
    )


def _square_sketch(*, gt: bool = True) -> Sketch:
    """Two Shape strokes per square edge (0..7), a scribble (8), a noise stroke (9), and two
    strokes over two edges each: 10 mostly on edge 0 (listed as [1, 0]), 11 mostly on edge 1
    (listed as [0, 1])."""
    strokes, labels, edges = [], [], []
    for e, (a, b) in enumerate(SQUARE_EDGES):
        for offset in (0.002, -0.002):
            strokes.append(_line(SQUARE[a], SQUARE[b]) + [0, 0, offset])
            labels.append(SHAPE)
            edges.append([e])
    strokes += [_line([0.2, 0.2, 0], [0.8, 0.8, 0]), _line([0.5, 0.5, 0], [0.6, 0.4, 0])]
    labels += [SCRIBBLE, NOISE]
    edges += [[], []]
    strokes.append(np.concatenate([_line([0.1, 0, 0], [1, 0, 0], 18), _line([1, 0.05, 0], [1, 0.2, 0], 4)]))
    labels.append(SHAPE)
    edges.append([1, 0])
    strokes.append(np.concatenate([_line([0.8, 0, 0], [0.95, 0, 0], 4), _line([1, 0, 0], [1, 0.9, 0], 18)]))
    labels.append(SHAPE)
    edges.append([0, 1])
    return _sketch(strokes, labels, edges, gt=gt)


def _clusters(stroke_ids, labels) -> ShapeClusters:
    labels = np.asarray(labels, np.int64)
    return ShapeClusters(
        stroke_id=np.asarray(stroke_ids, np.int64), cluster=labels,
        n_clusters=int(labels.max()) + 1 if labels.size else 0, eps=0.1, eps_source="given",
        pairs=np.zeros((0, 2), np.int64), scores=np.zeros(0), n_candidates=0,
    )


def _pieces(clusters: ShapeClusters, sketch: Sketch, cuts: dict[int, list[int]] | None = None) -> PreprocessedStrokes:
    """One row per row of *clusters*: the stroke's vertices, or the pieces of the stroke cut at
    the vertex indices ``cuts[stroke id]`` (its rows in *clusters* consecutive, in piece order)."""
    ids = np.asarray(clusters.stroke_id, np.int64)
    rows, piece, seen = [], [], {}
    for sid in ids:
        found = np.flatnonzero(sketch.stroke_id == sid)
        vertices = sketch.stroke(int(found[0])) if len(found) else np.zeros((2, 3))  # unknown ids stay
        ends = [0, *(cuts or {}).get(int(sid), []), len(vertices) - 1]
        k = seen.get(int(sid), 0)
        seen[int(sid)] = k + 1
        rows.append(vertices[ends[k]: ends[k + 1] + 1])
        piece.append(k)
    m = len(ids)
    index = np.array([int(np.flatnonzero(sketch.stroke_id == sid)[0]) if sid in sketch.stroke_id else -1
                      for sid in ids], np.int64)
    return PreprocessedStrokes(
        stroke_id=ids, stroke_index=index, piece=np.asarray(piece, np.int64), width=np.full(m, W),
        length=np.array([np.linalg.norm(np.diff(r, axis=0), axis=1).sum() for r in rows]),
        points=Ragged.from_list(rows, dtype=np.float64, width=(3,)),
        tangents=Ragged.from_list(rows, dtype=np.float64, width=(3,)),
        knots=Ragged.from_list([np.zeros(8)] * m, dtype=np.float64),
        coefficients=Ragged.from_list([np.zeros((4, 3))] * m, dtype=np.float64, width=(3,)),
        canvas_id=np.full(m, -1, np.int64),
    )


def _evaluate(network: CurveNetwork, clusters: ShapeClusters, sketch: Sketch, **kwargs):
    """evaluate_network with one piece per clustered stroke."""
    return evaluate_network(network, clusters, _pieces(clusters, sketch), sketch, **kwargs)


def _good_clusters() -> ShapeClusters:
    """Strokes 0..7 by edge, 10 with edge 0, 11 with edge 1."""
    return _clusters([100 + i for i in range(8)] + [110, 111], [0, 0, 1, 1, 2, 2, 3, 3, 0, 1])


def _network(nodes, curves, *, width: float = W, kinds=None) -> CurveNetwork:
    """Straight cubic curves (collinear control points) between the given nodes."""
    nodes = np.asarray(nodes, np.float64)
    curves = np.asarray(curves, np.int64).reshape(-1, 2)
    knots = [np.array([0, 0, 0, 0, 1, 1, 1, 1], float) for _ in curves]
    control = [np.linspace(nodes[a], nodes[b], 4) for a, b in curves]
    degree = np.bincount(curves.ravel(), minlength=len(nodes))
    return CurveNetwork(
        node_positions=nodes,
        node_kind=np.asarray(kinds if kinds is not None else np.where(degree == 1, FREE_END, JUNCTION), np.int8),
        curve_nodes=curves,
        knots=Ragged.from_list(knots, dtype=np.float64),
        control_points=Ragged.from_list(control, dtype=np.float64, width=(3,)),
        width=np.full(len(curves), width),
        strokes=Ragged.from_list([np.array([i]) for i in range(len(curves))], dtype=np.int64),
    )


def _square_network(nodes=SQUARE, curves=SQUARE_EDGES) -> CurveNetwork:
    return _network(nodes, curves)


def test_perfect_network_scores_one():
    r = _evaluate(_square_network(), _good_clusters(), _square_sketch())
    assert r["tau"] == pytest.approx(2 * W)
    assert (r["n_gt_vertices"], r["n_gt_edges"], r["n_nodes"], r["n_curves"], r["n_chains"]) == (4, 4, 4, 4, 4)
    for key in ("junction_precision", "junction_recall", "junction_f1", "edge_precision", "edge_recall", "edge_f1",
                "cluster_ari", "cluster_purity"):
        assert r[key] == pytest.approx(1.0), key
    assert r["curve_deviation"] == pytest.approx(0.0, abs=1e-9)
    assert r["curve_deviation_max"] == pytest.approx(0.0, abs=1e-9)
    assert (r["n_matched_junctions"], r["n_found_edges"], r["n_clustered_strokes"]) == (4, 4, 10)
    assert r["n_misclassified_in_clusters"] == 0


def test_result_is_json_like():
    r = _evaluate(_square_network(), _good_clusters(), _square_sketch())
    assert all(type(v) in (int, float) for v in r.values()), {k: type(v) for k, v in r.items()}


def test_missing_curve_lowers_edge_recall():
    r = _evaluate(_square_network(curves=SQUARE_EDGES[:3]), _good_clusters(), _square_sketch())
    assert r["edge_recall"] == pytest.approx(3 / 4)
    assert r["edge_precision"] == pytest.approx(1.0)
    assert r["edge_f1"] == pytest.approx(2 * 0.75 / 1.75)
    assert r["junction_f1"] == pytest.approx(1.0)


def test_displaced_node_is_unmatched_and_its_edges_not_found():
    nodes = SQUARE.copy()
    nodes[2] += [0.05, 0.05, 0]  # > τ = 0.02
    r = _evaluate(_square_network(nodes=nodes), _good_clusters(), _square_sketch())
    assert r["junction_recall"] == pytest.approx(3 / 4)
    assert r["junction_precision"] == pytest.approx(3 / 4)
    assert r["n_found_edges"] == 2  # edges 1 and 2 end at the displaced node
    assert r["edge_recall"] == pytest.approx(2 / 4)


def test_node_displaced_within_tau_still_matches():
    nodes = SQUARE.copy()
    nodes[2] += [0.01, 0.0, 0]  # < τ
    r = _evaluate(_square_network(nodes=nodes), _good_clusters(), _square_sketch())
    assert r["junction_f1"] == pytest.approx(1.0)
    assert r["edge_f1"] == pytest.approx(1.0)


def _wobbly_square_sketch(offset: float) -> Sketch:
    """One Shape stroke per square edge, each *offset* metres off its edge (out of the plane)."""
    strokes = [_line(SQUARE[a], SQUARE[b]) + [0, 0, offset] for a, b in SQUARE_EDGES]
    return _sketch(strokes, [SHAPE] * 4, [[e] for e in range(4)])


def test_imprecision_tolerance_follows_the_strokes_distance_to_their_edges():
    # strokes 0.05 m (5 W) off their edges: τ = 2 × 0.05 instead of 2 W
    sketch = _wobbly_square_sketch(0.05)
    clusters = _clusters([100, 101, 102, 103], [0, 1, 2, 3])
    nodes = SQUARE + [0.04, 0.04, 0.04]  # 0.069 m from the GT vertices: beyond 2 W, within 0.1
    ink = _evaluate(_square_network(nodes=nodes), clusters, sketch)
    imprecise = _evaluate(_square_network(nodes=nodes), clusters, sketch, tolerance="imprecision")
    assert ink["tau"] == pytest.approx(2 * W) and ink["junction_f1"] == 0.0
    assert imprecise["imprecision"] == pytest.approx(0.05) and imprecise["tau"] == pytest.approx(0.1)
    assert imprecise["junction_f1"] == pytest.approx(1.0)
    assert imprecise["edge_f1"] == pytest.approx(1.0)


def test_imprecision_tolerance_is_the_ink_one_for_precise_strokes():
    sketch = _wobbly_square_sketch(0.002)  # below the inkWidth
    clusters = _clusters([100, 101, 102, 103], [0, 1, 2, 3])
    ink = _evaluate(_square_network(), clusters, sketch)
    imprecise = _evaluate(_square_network(), clusters, sketch, tolerance="imprecision")
    assert imprecise == ink


def test_edge_drawn_as_two_curves_through_degree_two_node_is_found():
    nodes = np.vstack([SQUARE, [[0.5, 0.0, 0.0]]])
    curves = np.array([[0, 4], [4, 1], [1, 2], [2, 3], [3, 0]])
    r = _evaluate(_square_network(nodes=nodes, curves=curves), _good_clusters(), _square_sketch())
    assert r["n_chains"] == 4
    assert r["edge_recall"] == pytest.approx(1.0)
    assert r["edge_precision"] == pytest.approx(1.0)
    assert r["junction_precision"] == pytest.approx(4 / 5)  # the mid node matches no GT vertex
    assert r["junction_recall"] == pytest.approx(1.0)


def test_chain_with_reversed_curve_is_found():
    nodes = np.vstack([SQUARE, [[0.5, 0.0, 0.0]]])
    curves = np.array([[0, 4], [1, 4], [2, 1], [2, 3], [0, 3]])  # mixed directions
    r = _evaluate(_square_network(nodes=nodes, curves=curves), _good_clusters(), _square_sketch())
    assert r["edge_f1"] == pytest.approx(1.0)


def test_duplicate_curve_counts_once():
    curves = np.vstack([SQUARE_EDGES, [[0, 1]]])
    r = _evaluate(_square_network(curves=curves), _good_clusters(), _square_sketch())
    assert r["n_chains"] == 5
    assert r["edge_recall"] == pytest.approx(1.0)
    assert r["edge_precision"] == pytest.approx(4 / 5)


def test_curve_offset_by_fraction_of_width():
    offset = 0.3 * W  # out of the square's plane: exactly 0.3 W from the nearest edge everywhere
    r = _evaluate(_square_network(nodes=SQUARE + [0, 0, offset]), _good_clusters(), _square_sketch())
    assert r["curve_deviation"] == pytest.approx(0.3, rel=1e-6)
    assert r["curve_deviation_max"] == pytest.approx(0.3, rel=1e-6)
    assert r["edge_f1"] == pytest.approx(1.0)  # 0.3 W < τ


def test_curve_deviation_in_ink_widths_does_not_follow_the_curve_width():
    nodes = SQUARE + [0, 0, 0.005]  # every curve 0.005 m (half an inkWidth) off its edge
    narrow = _evaluate(_network(nodes, SQUARE_EDGES), _good_clusters(), _square_sketch())
    wide = _evaluate(_network(nodes, SQUARE_EDGES, width=4 * W), _good_clusters(), _square_sketch())
    assert narrow["curve_deviation"] == pytest.approx(0.5) and wide["curve_deviation"] == pytest.approx(0.125)
    assert narrow["curve_deviation_ink"] == pytest.approx(0.5) and wide["curve_deviation_ink"] == pytest.approx(0.5)


def test_curve_offset_beyond_tau_is_not_found():
    r = _evaluate(_square_network(nodes=SQUARE + [0, 0, 3 * W]), _good_clusters(), _square_sketch())
    assert r["curve_deviation"] == pytest.approx(3.0, rel=1e-6)
    assert r["junction_f1"] == 0.0
    assert r["edge_f1"] == 0.0


def test_curved_away_curve_fails_deviation_although_ends_match():
    # Curve 0 bows out by 0.1 m between matched nodes: its mean deviation exceeds τ.
    net = _square_network()
    control = [np.asarray(net.control_points[c]).copy() for c in range(4)]
    control[0][1:3, 1] -= 0.13
    net = CurveNetwork(net.node_positions, net.node_kind, net.curve_nodes, net.knots,
                       Ragged.from_list(control, dtype=np.float64, width=(3,)), net.width, net.strokes)
    r = _evaluate(net, _good_clusters(), _square_sketch())
    assert r["n_found_edges"] == 3
    assert r["curve_deviation_max"] > 2.0


def test_free_ends_count_as_nodes_and_match_degree_one_vertices():
    # GT: an open path of three edges (vertices 0 and 3 are free ends); network: the same path.
    edges = SQUARE_EDGES[:3]
    sketch = _sketch([_line(SQUARE[a], SQUARE[b]) for a, b in edges], [SHAPE] * 3, [[0], [1], [2]], edge_vertices=edges)
    net = _square_network(curves=edges)
    assert list(net.node_kind) == [FREE_END, JUNCTION, JUNCTION, FREE_END]
    r = _evaluate(net, _clusters([100, 101, 102], [0, 1, 2]), sketch)
    assert r["n_gt_vertices"] == 4
    assert r["junction_f1"] == pytest.approx(1.0)
    assert r["edge_f1"] == pytest.approx(1.0)


def test_isolated_gt_vertex_is_not_counted():
    vertices = np.vstack([SQUARE, [[5.0, 5.0, 5.0]]])
    sketch = _sketch([_line(SQUARE[0], SQUARE[1])], [SHAPE], [[0]], vertices=vertices)
    r = _evaluate(_square_network(), _clusters([100], [0]), sketch)
    assert r["n_gt_vertices"] == 4


def test_closed_edge_matched_by_closed_curve():
    theta = np.linspace(0.0, 2 * np.pi, 201)
    circle = np.stack([np.cos(theta), np.sin(theta), np.zeros_like(theta)], axis=1)
    t = np.concatenate([np.zeros(3), np.linspace(0, 1, 11), np.ones(3)])
    spline = make_lsq_spline(theta / (2 * np.pi), circle, t, 3)
    net = CurveNetwork(
        node_positions=circle[:1].copy(), node_kind=np.array([JUNCTION], np.int8),
        curve_nodes=np.array([[0, 0]]), knots=Ragged.from_list([t], dtype=np.float64),
        control_points=Ragged.from_list([np.asarray(spline.c)], dtype=np.float64, width=(3,)),
        width=np.array([W]), strokes=Ragged.from_list([np.array([0])], dtype=np.int64),
    )
    sketch = _sketch([circle], [SHAPE], [[0]], vertices=circle[:1], edge_vertices=np.array([[0, 0]]),
                     polylines=[circle])
    r = _evaluate(net, _clusters([100], [0]), sketch)
    assert (r["n_gt_vertices"], r["n_chains"]) == (1, 1)
    assert r["junction_f1"] == pytest.approx(1.0)
    assert r["edge_f1"] == pytest.approx(1.0)
    assert r["curve_deviation"] < 0.1


def _closed_curve_network(knots, control):
    """One closed curve (its first and last control points the same) from and to one node."""
    return CurveNetwork(
        node_positions=control[:1].copy(), node_kind=np.array([JUNCTION], np.int8),
        curve_nodes=np.array([[0, 0]]), knots=Ragged.from_list([knots], dtype=np.float64),
        control_points=Ragged.from_list([control], dtype=np.float64, width=(3,)),
        width=np.array([W]), strokes=Ragged.from_list([np.array([0])], dtype=np.int64),
    )


@pytest.mark.parametrize("seam", [np.pi / 2, 0.0])
def test_a_closed_curves_seam_matches_a_closed_edges_vertex_anywhere_on_the_loop(seam):
    # the GT ring starts at angle 0; the closed curve's seam lies a quarter turn on (or at 0)
    theta = np.linspace(0.0, 2 * np.pi, 201)
    circle = np.stack([np.cos(theta), np.sin(theta), np.zeros_like(theta)], axis=1)
    turned = np.stack([np.cos(theta + seam), np.sin(theta + seam), np.zeros_like(theta)], axis=1)
    t = np.concatenate([np.zeros(3), np.linspace(0, 1, 11), np.ones(3)])
    control = np.asarray(make_lsq_spline(theta / (2 * np.pi), turned, t, 3).c)
    control[-1] = control[0]
    net = _closed_curve_network(t, control)
    sketch = _sketch([circle], [SHAPE], [[0]], vertices=circle[:1], edge_vertices=np.array([[0, 0]]),
                     polylines=[circle])
    r = _evaluate(net, _clusters([100], [0]), sketch)
    assert r["junction_f1"] == pytest.approx(1.0) and r["edge_f1"] == pytest.approx(1.0)


def test_a_seam_node_away_from_a_corner_vertex_does_not_match():
    # a closed triangle's GT corner is a real vertex (two edges): a seam a quarter of a side away misses it
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0.5, 0.8, 0]], np.float64)
    edge_vertices = np.array([[0, 1], [1, 2], [2, 0]])
    loop = np.concatenate([_line([0.25, 0, 0], [1, 0, 0]), _line([1, 0, 0], [0.5, 0.8, 0])[1:],
                           _line([0.5, 0.8, 0], [0, 0, 0])[1:], _line([0, 0, 0], [0.25, 0, 0])[1:]])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(loop, axis=0), axis=1))])
    t = np.concatenate([np.zeros(3), np.linspace(0, 1, 31), np.ones(3)])
    control = np.asarray(make_lsq_spline(s / s[-1], loop, t, 3).c)
    control[-1] = control[0]
    net = _closed_curve_network(t, control)
    sketch = _sketch([loop], [SHAPE], [[0, 1, 2]], vertices=vertices, edge_vertices=edge_vertices)
    r = _evaluate(net, _clusters([100], [0]), sketch)
    assert r["n_matched_junctions"] == 0 and r["edge_f1"] == 0.0


def test_empty_network_gives_zeros():
    empty = CurveNetwork(np.zeros((0, 3)), np.zeros(0, np.int8), np.zeros((0, 2), np.int64),
                         Ragged.from_list([], dtype=np.float64), Ragged.from_list([], dtype=np.float64, width=(3,)),
                         np.zeros(0), Ragged.from_list([], dtype=np.int64))
    r = _evaluate(empty, _clusters([], []), _square_sketch())
    assert (r["n_nodes"], r["n_curves"], r["n_chains"], r["n_gt_edges"], r["n_gt_vertices"]) == (0, 0, 0, 4, 4)
    for key in ("junction_precision", "junction_recall", "junction_f1", "edge_precision", "edge_recall", "edge_f1",
                "cluster_ari", "cluster_purity", "curve_deviation", "curve_deviation_max"):
        assert r[key] == 0.0, key


def test_perfect_clusters():
    r = _evaluate(_square_network(), _good_clusters(), _square_sketch())
    assert r["cluster_ari"] == pytest.approx(1.0)
    assert r["cluster_purity"] == pytest.approx(1.0)


def test_merged_clusters_lower_ari_and_purity():
    # Edges 0 and 1 (strokes 0..3, 10, 11) in one cluster.
    clusters = _clusters([100 + i for i in range(8)] + [110, 111], [0, 0, 0, 0, 1, 1, 2, 2, 0, 0])
    r = _evaluate(_square_network(), clusters, _square_sketch())
    assert r["cluster_ari"] < 1.0
    assert r["cluster_purity"] == pytest.approx(7 / 10)


def test_stroke_over_two_edges_counts_for_the_edge_it_covers_most():
    # Swapping strokes 10 and 11 between their edges' clusters breaks the partition only if
    # they count for the edges they cover most (10: edge 0 listed second; 11: edge 1 listed second).
    swapped = _clusters([100 + i for i in range(8)] + [110, 111], [0, 0, 1, 1, 2, 2, 3, 3, 1, 0])
    r = _evaluate(_square_network(), swapped, _square_sketch())
    assert r["cluster_ari"] < 1.0
    assert r["cluster_purity"] == pytest.approx(8 / 10)
    alone = _clusters([110, 111, 100, 102], [0, 1, 0, 1])
    assert _evaluate(_square_network(), alone, _square_sketch())["cluster_ari"] == pytest.approx(1.0)


def test_pieces_of_a_cut_stroke_count_for_their_own_edges():
    # Stroke 10 cut at its corner (vertex 17: the end of its part on edge 0) into a piece on
    # edge 0 and one on edge 1; the stroke counts with its longest piece's cluster.
    sketch = _square_sketch()
    ids = [100 + i for i in range(8)] + [110, 110]
    right = _clusters(ids, [0, 0, 1, 1, 2, 2, 3, 3, 0, 1])
    r = evaluate_network(_square_network(), right, _pieces(right, sketch, {110: [17]}), sketch)
    assert (r["n_pieces"], r["n_clustered_strokes"]) == (10, 9)
    assert r["piece_ari"] == pytest.approx(1.0)
    assert r["cluster_ari"] == pytest.approx(1.0)
    wrong = _clusters(ids, [0, 0, 1, 1, 2, 2, 3, 3, 0, 0])  # the short piece with edge 0
    r = evaluate_network(_square_network(), wrong, _pieces(wrong, sketch, {110: [17]}), sketch)
    assert r["piece_ari"] < 1.0
    assert r["piece_purity"] == pytest.approx(9 / 10)
    assert r["cluster_ari"] == pytest.approx(1.0)


def test_clusters_of_other_pieces_are_rejected():
    sketch = _square_sketch()
    clusters = _good_clusters()
    other = _pieces(_clusters([100, 101], [0, 0]), sketch)
    with pytest.raises(ValueError, match="expected clusters of the 2 pieces"):
        evaluate_network(_square_network(), clusters, other, sketch)


def test_misclassified_strokes_are_excluded_and_counted():
    clusters = _clusters([100 + i for i in range(10)] + [110, 111], [0, 0, 1, 1, 2, 2, 3, 3, 1, 2, 0, 1])
    r = _evaluate(_square_network(), clusters, _square_sketch())
    assert r["n_misclassified_in_clusters"] == 2  # the scribble and the noise stroke
    assert r["n_clustered_strokes"] == 10
    assert r["cluster_ari"] == pytest.approx(1.0)
    assert r["cluster_purity"] == pytest.approx(1.0)


def test_deterministic_and_independent_of_numbering():
    nodes = SQUARE.copy()
    nodes[2] += [0.05, 0.05, 0]
    nodes = np.vstack([nodes, [[0.5, 0.0, 0.0]]])
    curves = np.array([[0, 4], [4, 1], [1, 2], [2, 3], [3, 0], [0, 1]])
    sketch, clusters = _square_sketch(), _good_clusters()
    first = _evaluate(_square_network(nodes=nodes, curves=curves), clusters, sketch)
    assert _evaluate(_square_network(nodes=nodes, curves=curves), clusters, sketch) == first
    perm = np.array([3, 0, 4, 2, 1])  # new node i is old node perm[i]
    inverse = np.argsort(perm)
    shuffled = _square_network(nodes=nodes[perm], curves=inverse[curves][::-1])
    again = _evaluate(shuffled, clusters, sketch)
    assert again.keys() == first.keys()
    for key in first:
        assert again[key] == pytest.approx(first[key]), key


def test_sketch_without_ground_truth_raises():
    with pytest.raises(ValueError, match=r"expected a sketch with ground truth, got none \(sketch sq\)"):
        _evaluate(_square_network(), _good_clusters(), _square_sketch(gt=False))


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"tau_scale": 0.0}, "tau_scale > 0"),
    ({"tau_scale": float("nan")}, "tau_scale > 0"),
    ({"samples": 1}, "expected samples an integer >= 2"),
    ({"samples": 2.5}, "expected samples an integer >= 2"),
    ({"tolerance": "width"}, r"expected tolerance in \(.ink., .imprecision.\), got .width."),
])
def test_invalid_parameters_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        _evaluate(_square_network(), _good_clusters(), _square_sketch(), **kwargs)


def test_unknown_cluster_stroke_raises():
    with pytest.raises(ValueError, match=r"unknown ids \[7\]"):
        _evaluate(_square_network(), _clusters([100, 7], [0, 1]), _square_sketch())


def test_non_positive_curve_width_raises():
    with pytest.raises(ValueError, match="positive finite curve widths"):
        _evaluate(_network(SQUARE, SQUARE_EDGES, width=0.0), _good_clusters(), _square_sketch())


def test_unlabelled_sketch_raises():
    sketch = _square_sketch()
    unlabelled = Sketch(**{**sketch.__dict__, "label": None})
    with pytest.raises(ValueError, match="expected a labelled sketch"):
        _evaluate(_square_network(), _good_clusters(), unlabelled)


def test_polyline_index_is_exact():
    from nodes.network.matching import PolylineIndex, segment_distances

    rng = np.random.default_rng(3)
    polylines = [np.cumsum(rng.normal(scale=0.3, size=(k, 3)), axis=0) for k in (2, 7, 15, 1)]
    points = rng.normal(scale=1.5, size=(300, 3))
    a = np.concatenate([p[:-1] if len(p) > 1 else p for p in polylines])
    b = np.concatenate([p[1:] if len(p) > 1 else p for p in polylines])
    expected = segment_distances(points, a, b).min(axis=1)
    for spacing in (0.01, 0.2, 5.0):
        np.testing.assert_allclose(PolylineIndex(polylines, spacing).nearest(points), expected, rtol=0, atol=1e-12)
