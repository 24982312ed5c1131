"""Intended curves from a hand-built ground truth: an open U of three edges and a circle."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from nodes.calibrate.ground_truth_intended_curves import ground_truth_intended_curves
from nodes.calibrate.intended_curves import GROUND_TRUTH
from nodes.sketch.model import NOISE, SCRIBBLE, SHAPE, GroundTruth
from s2s_graph.artifacts import Ragged
from tests.nodes.features.helpers import line, make_sketch

V = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [3.5, 0, 0]])
ANGLES = np.linspace(0, 2 * np.pi, 33)
CIRCLE = np.column_stack([3 + 0.5 * np.cos(ANGLES), 0.5 * np.sin(ANGLES), np.zeros(33)])
EDGES = [line(V[0], V[1], 11), line(V[1], V[2], 11), line(V[2], V[3], 11), CIRCLE]
STROKES = [  # (vertices, label, GT edges)
    (line((0, 0.01, 0), (1, 0.01, 0), 21), SHAPE, [0]),
    (line((1, 0.5, 0), (1, 0, 0), 11), SHAPE, [1]),  # half of edge 1, drawn towards vertex 1
    (np.vstack([line((0, 1, 0), (1, 1, 0), 11), line((1, 1, 0), (1, 0, 0), 11)[1:]]), SHAPE, [1, 2]),
    (line((0.2, 0.2, 0), (0.8, 0.8, 0), 9), SCRIBBLE, []),
    (CIRCLE[::-1] * [1, 1.02, 1], SHAPE, [3]),  # the circle, drawn the other way round
    (line((5, 5, 0), (6, 5, 0), 5), NOISE, []),
]


def ground_truth_sketch():
    sketch = make_sketch([s for s, _, _ in STROKES])
    empty = Ragged.from_list([], dtype=np.int64)
    gt = GroundTruth(
        vertices=V, edge_vertices=np.array([[0, 1], [1, 2], [2, 3], [4, 4]], np.int64),
        edges=Ragged.from_list(EDGES, dtype=np.float64, width=(3,)), edge_curved=np.array([False, False, False, True]),
        face_cycles=empty, hole_cycles=empty, hole_face=np.zeros(0, np.int64), face_canvas_type=np.zeros(0, np.int8),
        face_canvas_transform=np.zeros((0, 4, 4)), mesh_vertices=np.zeros((0, 3)),
        mesh_triangles=np.zeros((0, 3), np.int64), mesh_face=np.zeros(0, np.int64),
        stroke_edges=Ragged.from_list([np.array(e, np.int64) for _, _, e in STROKES], dtype=np.int64),
        stroke_face=np.full(len(STROKES), -1, np.int64),
    )
    return dataclasses.replace(sketch, label=np.array([lab for _, lab, _ in STROKES], np.int8), ground_truth=gt)


@pytest.fixture(scope="module")
def curves():
    return ground_truth_intended_curves(ground_truth_sketch())


def test_every_edge_is_a_curve_and_junctions_are_where_two_edges_meet(curves):
    assert curves.source == GROUND_TRUTH and curves.n_curves == 4 and curves.n_strokes == 6
    np.testing.assert_allclose(curves.curve_length, [1, 1, 1, np.pi], rtol=1e-2)
    # vertices 0 and 3 end one edge each, vertex 4 is the circle's seam: no junctions
    np.testing.assert_array_equal(curves.junctions, V[[1, 2]])
    assert curves.diagonal == pytest.approx(np.hypot(3.5, 1.5))


def test_paths_run_the_way_the_strokes_were_drawn(curves):
    np.testing.assert_allclose(curves.paths[0], EDGES[0])
    np.testing.assert_allclose(curves.paths[1], EDGES[1][::-1])
    chain = curves.paths[2]  # edges 1 and 2 chained, from vertex 3 to vertex 1
    np.testing.assert_allclose(chain[[0, -1]], V[[3, 1]])
    assert len(chain) == 21
    circle = curves.paths[4]
    np.testing.assert_allclose(circle, CIRCLE[::-1])


def test_curves_coverage_and_junctions_per_stroke(curves):
    assert [curves.stroke_curves[i].tolist() for i in range(6)] == [[0], [1], [1, 2], [], [3], []]
    np.testing.assert_allclose(curves.stroke_coverage[0], [1.0])
    np.testing.assert_allclose(curves.stroke_coverage[1], [0.5])
    np.testing.assert_allclose(curves.stroke_coverage[2], [1.0, 1.0])
    np.testing.assert_allclose(curves.stroke_coverage[4], [1.0], atol=0.05)
    assert [curves.stroke_junctions[i].tolist() for i in range(6)] == [[0], [0, 1], [0, 1], [], [], []]
    assert len(curves.paths[3]) == 0 and len(curves.paths[5]) == 0


def test_same_sketch_same_artifact(curves, tmp_path):
    from s2s_graph.store import Store

    store = Store(str(tmp_path / "s"))
    assert store.put(curves) == store.put(ground_truth_intended_curves(ground_truth_sketch()))
    back = store.load(store.put(curves))
    np.testing.assert_array_equal(back.paths.values, curves.paths.values)


@pytest.mark.parametrize("change, match", [
    ({"ground_truth": None}, "expected a simulated sketch with ground truth and labels"),
    ({"label": None}, "expected a simulated sketch with ground truth and labels"),
])
def test_sketches_without_ground_truth_or_labels_are_rejected(change, match):
    with pytest.raises(ValueError, match=match):
        ground_truth_intended_curves(dataclasses.replace(ground_truth_sketch(), **change))


def test_ground_truth_of_other_strokes_is_rejected():
    sketch = ground_truth_sketch()
    gt = dataclasses.replace(sketch.ground_truth, stroke_edges=Ragged.from_list([np.zeros(0, np.int64)],
                                                                                  dtype=np.int64))
    with pytest.raises(ValueError, match="expected stroke_edges for its 6 strokes, got 1"):
        ground_truth_intended_curves(dataclasses.replace(sketch, ground_truth=gt))
