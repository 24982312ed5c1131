"""Intended curves from a hand-built CASSIE sketch graph: a T, an over-sketched stem, a stroke continued."""
from __future__ import annotations

import json

import numpy as np
import pytest

from nodes.calibrate.cassie_intended_curves import cassie_intended_curves
from nodes.calibrate.intended_curves import CASSIE_GRAPH
from tests.nodes.features.helpers import line, make_sketch

NODES = {"A": (0.0, 0, 0), "B": (0.5, 0, 0), "C": (0.5, 1, 0), "D": (0.503, 0.05, 0), "E": (0.503, 0.95, 0),
         "F": (1.0, 0, 0), "G": (2.0, 0, 0), "H": (2.0, 1, 0), "K": (2.0, 1.5, 0)}
NODE_ID = {name: 100 + k for k, name in enumerate(NODES)}
SEGMENTS = [  # (segment id, stroke id, Bézier pieces, end nodes)
    (0, 10, [[NODES["A"], (0.25, 0, 0)], [(0.25, 0, 0), NODES["B"]]], "AB"),  # two straight pieces
    (1, 10, [[NODES["B"], NODES["F"]]], "BF"),
    (2, 11, [[NODES["B"], (0.5, 0.3, 0), (0.5, 0.7, 0), NODES["C"]]], "BC"),  # a cubic
    (3, 12, [[NODES["D"], NODES["E"]]], "DE"),  # the stem drawn again, 3 mm beside it
    (4, 13, [[NODES["F"], NODES["G"]]], "FG"),  # stroke 10 continued straight on
    (5, 15, [[NODES["H"], NODES["K"]]], "HK"),  # a graph stroke the sketch does not have
]


def graph(segments=SEGMENTS) -> dict:
    strokes = sorted({s for _, s, _, _ in segments})
    return {
        "strokes": [{"id": s, "segments": [k for k, t, _, _ in segments if t == s]} for s in strokes],
        "segments": [{"id": k, "stroke_id": s, "ctrl_pts": [[list(p) for p in piece] for piece in pieces],
                      "nodes": [NODE_ID[a], NODE_ID[b]]} for k, s, pieces, (a, b) in segments],
        "nodes": [{"id": NODE_ID[n], "position": list(p), "neighbor_edges": []} for n, p in NODES.items()],
    }


def sketch():
    strokes = [line((1, 0.004, 0), (0, 0.004, 0), 21),  # stroke 10, drawn from F to A
               line((0.5, 0, 0), (0.5, 1, 0), 11), line((0.503, 0.05, 0), (0.503, 0.95, 0), 10),
               line((1, 0, 0), (2, 0, 0), 11), line((3, 3, 0), (4, 3, 0), 5)]
    s = make_sketch(strokes)
    return s.__class__(**{**s.__dict__, "stroke_id": np.array([10, 11, 12, 13, 14], np.int64)})


@pytest.fixture(scope="module")
def curves():
    return cassie_intended_curves(sketch(), json.dumps(graph()).encode())


def test_coinciding_and_continuing_segments_are_one_curve(curves):
    assert curves.source == CASSIE_GRAPH and curves.n_strokes == 5
    # curve 0: A-B; curve 1: B-F continued by F-G; curve 2: the stem and its second stroke
    assert [curves.stroke_curves[i].tolist() for i in range(5)] == [[0, 1], [2], [2], [1], []]
    assert curves.n_curves == 4  # and H-K, which no stroke of the sketch draws
    tolerance = 0.01 * curves.diagonal
    np.testing.assert_allclose(curves.curve_length, [0.5, 1.5, 1.0, 0.5], atol=2 * tolerance)
    np.testing.assert_allclose(curves.curves[2][[0, -1]], [NODES["B"], NODES["C"]])  # the longer one


def test_junctions_are_nodes_where_two_curves_of_two_strokes_meet(curves):
    np.testing.assert_allclose(curves.junctions, [NODES["B"]])  # not F: one curve goes on through it
    assert [curves.stroke_junctions[i].tolist() for i in range(5)] == [[0], [0], [], [], []]


def test_diagonal_is_the_graph_curves_box(curves):
    assert curves.diagonal == pytest.approx(np.linalg.norm([2.0, 1.5]))  # H-K belongs to the graph


def test_paths_follow_the_strokes_and_cover_their_curves(curves):
    np.testing.assert_allclose(curves.paths[0][[0, -1]], [NODES["F"], NODES["A"]])  # drawn from F to A
    assert len(curves.paths[0]) == 16 + 15 + 15  # three pieces of 16 samples, shared ends once
    bezier = curves.paths[1]
    np.testing.assert_allclose(bezier[:, 0], 0.5) and np.testing.assert_allclose(bezier[[0, -1], 1], [0, 1])
    assert len(curves.paths[4]) == 0
    np.testing.assert_allclose(curves.stroke_coverage[0], [1.0, 0.5 / curves.curve_length[1]])
    np.testing.assert_allclose(curves.stroke_coverage[2], [0.9], atol=1e-9)


def test_strokes_farther_apart_than_the_tolerance_are_two_curves():
    tight = cassie_intended_curves(sketch(), json.dumps(graph()).encode(), overlap_tolerance=0.001)  # 2.5 mm < 3 mm
    assert [tight.stroke_curves[i].tolist() for i in range(5)] == [[0, 1], [2], [3], [1], []]
    np.testing.assert_allclose(tight.junctions, [NODES["B"]])


def test_a_turn_at_a_node_is_a_junction_of_two_curves():
    document = graph([s if s[0] != 4 else (4, 13, [[NODES["F"], (1.0, 1, 0)]], "FG") for s in SEGMENTS])
    next(n for n in document["nodes"] if n["id"] == NODE_ID["G"])["position"] = [1.0, 1, 0]
    curves = cassie_intended_curves(sketch(), json.dumps(document).encode())
    assert [curves.stroke_curves[i].tolist() for i in range(5)] == [[0, 1], [2], [2], [3], []]
    np.testing.assert_allclose(curves.junctions, [NODES["B"], NODES["F"]])


def test_same_graph_same_artifact(curves, tmp_path):
    from s2s_graph.store import Store

    store = Store(str(tmp_path / "s"))
    assert store.put(curves) == store.put(cassie_intended_curves(sketch(), json.dumps(graph()).encode()))


def _broken(change) -> bytes:
    document = graph()
    change(document)
    return json.dumps(document).encode()


@pytest.mark.parametrize("data, match", [
    (b"{not json", "expected a CASSIE sketch_graph JSON"),
    (_broken(lambda d: d.pop("segments")), "expected a CASSIE sketch_graph JSON"),
    (_broken(lambda d: d["segments"][0].update(nodes=[1, 2])), "expected a CASSIE sketch_graph JSON"),
    (_broken(lambda d: d["segments"][0].update(ctrl_pts=[[[0, 0, 0]]])), "Bézier control points"),
    (_broken(lambda d: d["segments"][0].update(ctrl_pts=[])), "at least one Bézier piece"),
    (_broken(lambda d: d["nodes"][0].update(position=[float("nan"), 0, 0])), "finite coordinates"),
    (_broken(lambda d: d["strokes"][0].update(segments=[99])), "expected a CASSIE sketch_graph JSON"),
    (json.dumps({"strokes": [], "segments": [], "nodes": []}).encode(), "with segments, got none"),
])
def test_invalid_graphs(data, match):
    with pytest.raises(ValueError, match=match):
        cassie_intended_curves(sketch(), data)


@pytest.mark.parametrize("params, match", [
    ({"overlap_tolerance": 0.0}, "expected overlap_tolerance > 0, got 0.0"),
    ({"overlap_share": 0.0}, r"expected overlap_share in \(0, 1\], got 0.0"),
    ({"overlap_share": 1.5}, r"expected overlap_share in \(0, 1\], got 1.5"),
    ({"continuation_angle": np.pi}, r"expected continuation_angle in \[0, 3.14159\), got 3.14159"),
    ({"continuation_angle": -0.1}, r"expected continuation_angle in \[0, 3.14159\), got -0.1"),
    ({"samples_per_piece": 1}, "expected samples_per_piece an integer >= 2, got 1"),
    ({"samples_per_piece": 2.5}, "expected samples_per_piece an integer >= 2, got 2.5"),
])
def test_invalid_parameters(params, match):
    with pytest.raises(ValueError, match=match):
        cassie_intended_curves(sketch(), json.dumps(graph()).encode(), **params)
