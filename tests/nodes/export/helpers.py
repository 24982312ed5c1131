"""Tiny reconstructions for the export tests: a hand-made 3-node network, a wall with a window, a box corner."""
from __future__ import annotations

import dataclasses
import functools
import itertools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from nodes.classify.stroke_types import StrokeTypes
from nodes.network.curve_network import FREE_END, JUNCTION, CurveNetwork
from nodes.network.preprocessed_strokes import PreprocessedStrokes
from nodes.network.shape_clusters import ShapeClusters
from nodes.sketch.model import NOISE, SCRIBBLE, SHAPE, GroundTruth, Sketch
from nodes.surface.face_cycles import FaceCycles
from nodes.surface.patches import Patches
from nodes.surface.scribble_clusters import ScribbleClusters
from nodes.surface.triangulate_patches import triangulate_patches
from s2s_graph.artifacts import Ragged
from tests.nodes.features.helpers import make_sketch
from tests.nodes.surface.helpers import (
    W,
    cube,
    face_cycles,
    wall_with_window,
    window_scribbles,
)

SCHEMAS = Path(__file__).resolve().parents[3] / "nodes" / "export"
FIRST_ID = 100  # stroke ids of the hand-made sketches start here (ids are not rows)


def schema(name: str) -> dict:
    return json.loads((SCHEMAS / f"{name}.schema.json").read_text())


def three_node_network() -> CurveNetwork:
    """Nodes 0 (free end), 1 (junction), 2 (free end); curve 0: 0 → 1 straight, 4 control points;
    curve 1: 1 → 2, 5 control points and an interior knot 0.5; source strokes [10, 11] and [12]."""
    nodes = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.5]])
    knots = [np.array([0, 0, 0, 0, 1, 1, 1, 1], float), np.array([0, 0, 0, 0, 0.5, 1, 1, 1, 1], float)]
    control = [np.linspace(nodes[0], nodes[1], 4),
               np.array([nodes[1], [1.2, 0.3, 0.1], [0.9, 0.5, 0.2], [1.1, 0.8, 0.4], nodes[2]])]
    return CurveNetwork(
        node_positions=nodes,
        node_kind=np.array([FREE_END, JUNCTION, FREE_END], np.int8),
        curve_nodes=np.array([[0, 1], [1, 2]], np.int64),
        knots=Ragged.from_list(knots, dtype=np.float64),
        control_points=Ragged.from_list(control, dtype=np.float64, width=(3,)),
        width=np.full(2, W),
        strokes=Ragged.from_list([np.array([10, 11]), np.array([12])], dtype=np.int64),
    )




@dataclass(frozen=True)
class Case:
    """Every artifact one reconstruction exports (cached: do not modify its arrays)."""

    sketch: Sketch
    stroke_types: StrokeTypes
    shape_strokes: PreprocessedStrokes
    shape_clusters: ShapeClusters
    network: CurveNetwork
    scribble_clusters: ScribbleClusters
    face_cycles: FaceCycles
    patches: Patches


def stroke_types(ids, predicted, p_shape) -> StrokeTypes:
    n = len(ids)
    return StrokeTypes(stroke_id=np.asarray(ids, np.int64), predicted=np.asarray(predicted, np.int8),
                       p_shape=np.asarray(p_shape, np.float64), fallback=np.zeros(n, bool), model="final",
                       features=("length",), fallback_features=("length",), reason="", training_hash="h")


def pieces(sketch: Sketch, rows, cuts: dict[int, int] | None = None) -> PreprocessedStrokes:
    """The strokes at *rows* as pieces (resampled polylines), stroke ``r`` cut in ``cuts[r]`` pieces."""
    cuts = cuts or {}
    ids, index, piece, points = [], [], [], []
    for r in rows:
        stroke = sketch.stroke(r)
        dense = np.linspace(stroke[0], stroke[-1], 21) if len(stroke) == 2 else stroke
        n = cuts.get(r, 1)
        bounds = np.linspace(0, len(dense) - 1, n + 1).round().astype(int)
        bounds[1:-1] = bounds[1:-1] + 3  # unequal pieces: the last is the shortest
        for k in range(n):
            ids.append(int(sketch.stroke_id[r]))
            index.append(r)
            piece.append(k)
            points.append(dense[bounds[k] : bounds[k + 1] + 1])
    m = len(ids)
    tangents = [np.gradient(p, axis=0) / np.linalg.norm(np.gradient(p, axis=0), axis=1, keepdims=True) for p in points]
    return PreprocessedStrokes(
        stroke_id=np.array(ids, np.int64), stroke_index=np.array(index, np.int64), piece=np.array(piece, np.int64),
        width=np.full(m, W), length=np.array([np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in points]),
        points=Ragged.from_list(points, dtype=np.float64, width=(3,)),
        tangents=Ragged.from_list(tangents, dtype=np.float64, width=(3,)),
        knots=Ragged.from_list([np.array([0, 0, 0, 0, 1, 1, 1, 1], float)] * m, dtype=np.float64),
        coefficients=Ragged.from_list([p[np.linspace(0, len(p) - 1, 4).round().astype(int)] for p in points],
                                      dtype=np.float64, width=(3,)),
        canvas_id=np.full(m, -1, np.int64),
    )


def shape_clusters(strokes: PreprocessedStrokes, labels) -> ShapeClusters:
    labels = np.asarray(labels, np.int64)
    return ShapeClusters(stroke_id=strokes.stroke_id.copy(), cluster=labels,
                         n_clusters=int(labels.max()) + 1 if labels.size else 0, eps=0.1, eps_source="given",
                         pairs=np.zeros((0, 2), np.int64), scores=np.zeros(0), n_candidates=0)


def scribble_clusters(sketch: Sketch, rows, labels) -> ScribbleClusters:
    rows, labels = np.asarray(rows, np.int64), np.asarray(labels, np.int64)
    return ScribbleClusters(stroke_id=sketch.stroke_id[rows], stroke_index=rows, cluster=labels,
                            n_clusters=int(labels.max()) + 1 if labels.size else 0, eps=0.1, eps_source="given",
                            pairs=np.zeros((0, 2), np.int64), scores=np.zeros(0), n_candidates=0)


def _with_ids(sketch: Sketch, labels) -> Sketch:
    n = sketch.n_strokes
    return dataclasses.replace(sketch, stroke_id=np.arange(FIRST_ID, FIRST_ID + n, dtype=np.int64),
                               label=np.asarray(labels, np.int8))


def _network_strokes(network: CurveNetwork, ids) -> CurveNetwork:
    return dataclasses.replace(network, strokes=Ragged.from_list([np.array(i, np.int64) for i in ids], dtype=np.int64))


@functools.cache
def wall_case() -> Case:
    """A wall with a window: 8 Shape strokes along its curves (the first cut in two pieces), 4
    Scribble strokes around the window (one cluster), a Noise stroke; one patch with a hole."""
    network = wall_with_window()
    edges = [network.node_positions[[a, b]] for a, b in network.curve_nodes]
    scribbles = window_scribbles()
    noise = np.array([[0.0, 0.3, 0.0], [0.01, 0.31, 0.0], [0.02, 0.3, 0.01]])
    colours = [[0.1, 0.1, 0.8]] * 8 + [[0.9, 0.1, 0.1]] * 4 + [[0.2, 0.7, 0.2]]
    sketch = make_sketch([*edges, *scribbles, noise], widths=[W] * 13, colours=colours)
    sketch = _with_ids(sketch, [SHAPE] * 8 + [SCRIBBLE] * 4 + [NOISE])
    types = stroke_types(sketch.stroke_id, [1] * 8 + [0] * 5, [0.9] * 8 + [0.2] * 4 + [0.4])
    strokes = pieces(sketch, range(8), cuts={0: 2})
    clusters = shape_clusters(strokes, [0, 1, 1, 2, 3, 4, 5, 6, 7])  # stroke 100's pieces in clusters 0 and 1
    network = _network_strokes(network, [[FIRST_ID + c] for c in range(8)])
    scribbles_ = scribble_clusters(sketch, range(8, 12), [0, 0, 0, 0])
    cycles = face_cycles(network, [[0, 1, 2, 3]], [0], holes=[[[4, 5, 6, 7]]])
    patches = triangulate_patches(network, cycles, scribbles_, sketch)
    assert patches.n_patches == 1 and len(patches.hole_curves) == 1, patches.dropped
    return Case(sketch, types, strokes, clusters, network, scribbles_, cycles, patches)


#: Three faces of the cube meeting at its corner 1: bottom, front (y−) and right (x+), as node loops.
BOX_FACES = [(0, 1, 2, 3), (0, 1, 5, 4), (1, 2, 6, 5)]


@functools.cache
def box_case() -> Case:
    """Three faces of a cube without Scribbles (three patches, welded), one Shape stroke per curve."""
    network = cube()
    loops = []
    for face in BOX_FACES:
        ring = [*face, face[0]]
        loops.append([next(c for c, (a, b) in enumerate(network.curve_nodes.tolist()) if {a, b} == {u, v})
                      for u, v in itertools.pairwise(ring)])
    edges = [network.node_positions[[a, b]] for a, b in network.curve_nodes]
    sketch = _with_ids(make_sketch(edges, widths=[W] * len(edges)), [SHAPE] * len(edges))
    types = stroke_types(sketch.stroke_id, [1] * len(edges), [0.8] * len(edges))
    strokes = pieces(sketch, range(len(edges)))
    clusters = shape_clusters(strokes, range(len(edges)))
    network = _network_strokes(network, [[FIRST_ID + c] for c in range(network.n_curves)])
    scribbles = scribble_clusters(sketch, [], [])
    cycles = dataclasses.replace(face_cycles(network, loops, [-1] * len(loops)), method="global")
    patches = triangulate_patches(network, cycles, scribbles, sketch)
    assert patches.n_patches == 3, patches.dropped
    return Case(sketch, types, strokes, clusters, network, scribbles, cycles, patches)


def ground_truth_sketch(sketch: Sketch) -> Sketch:
    """*sketch* with a ground truth of two edges (no faces)."""
    v = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    empty = Ragged.from_list([], dtype=np.int64)
    gt = GroundTruth(
        vertices=v, edge_vertices=np.array([[0, 1], [1, 2]], np.int64),
        edges=Ragged.from_list([np.linspace(v[0], v[1], 5), np.linspace(v[1], v[2], 5)], dtype=np.float64, width=(3,)),
        edge_curved=np.array([False, False]), face_cycles=empty, hole_cycles=empty, hole_face=np.zeros(0, np.int64),
        face_canvas_type=np.zeros(0, np.int8), face_canvas_transform=np.zeros((0, 4, 4)),
        mesh_vertices=np.zeros((0, 3)), mesh_triangles=np.zeros((0, 3), np.int64), mesh_face=np.zeros(0, np.int64),
        stroke_edges=Ragged.from_list([np.zeros(0, np.int64)] * sketch.n_strokes, dtype=np.int64),
        stroke_face=np.full(sketch.n_strokes, -1, np.int64),
    )
    return dataclasses.replace(sketch, ground_truth=gt)

