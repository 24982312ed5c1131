"""The sketch model: one 4D sketch as recorded by MR.Sketch, plus optional ground truth.

Field names follow the paper (section "The 4D Drawing Interface"). Per-vertex data is ragged
(strokes have different vertex counts) and stored flat with ``offsets``: stroke *i* owns rows
``offsets[i]:offsets[i + 1]``. A field a source does not record is ``None`` and marked
``False`` in :attr:`Sketch.present`; it is never filled with made-up values.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from s2s_graph.artifacts import Ragged

#: Canvas types of MR.Sketch, in the order of their integer codes.
CANVAS_TYPES: tuple[str, ...] = ("plane", "cube", "sphere", "cylinder")
#: Brush types: a ribbon (triangle strip) or a square sweep.
BRUSHES: tuple[str, ...] = ("ribbon", "sweep")
#: Stroke labels of the paper's dataset.
SHAPE, SCRIBBLE, NOISE = 1, 0, -1
LABELS = {SHAPE: "Shape", SCRIBBLE: "Scribble", NOISE: "Noise"}
#: Range of inkWidth in MR.Sketch (metres).
INK_WIDTH_RANGE = (0.01, 1.0)
#: Range of the width of strokes that are exact curves, not ink (CASSIE's neatened curves,
#: metres): every stage's radii are multiples of the width, and a clean curve needs no brush's
#: worth of tolerance, so it may be thinner than MR.Sketch's thinnest brush.
EXACT_CURVE_WIDTH_RANGE = (0.001, 1.0)

#: Per-stroke optional fields: name in the paper / interchange JSON -> attribute.
STROKE_FIELDS = {
    "inkColour": "ink_colour",
    "inkWidth": "ink_width",
    "brush": "brush",
    "cameraViewPosition": "camera_position",
    "cameraViewRotation": "camera_rotation",
    "canvasID": "canvas_id",
    "canvasType": "canvas_type",
    "canvasTransform": "canvas_transform",
    "creationTime": "creation_time",
    "label": "label",
}
#: Per-vertex optional fields.
VERTEX_FIELDS = {
    "timestamp": "timestamps",
    "normal": "normals",
    "tilt": "tilt",
    "twist": "twist",
    "pressure": "pressure",
}


@dataclass(frozen=True)
class GroundTruth:
    """The intended object behind a simulated sketch (what the paper never had).

    Attributes
    ----------
    vertices : (V, 3) float64, metres
        Junctions and corners.
    edge_vertices : (E, 2) int64
        End vertex ids of each edge (equal for a closed edge such as a circle).
    edges : Ragged of (k, 3) float64, metres
        Dense polyline of each edge, from its first to its second vertex.
    edge_curved : (E,) bool
        True for curved edges.
    face_cycles : Ragged of int64
        Outer boundary of each face as a cycle of edge ids.
    hole_cycles : Ragged of int64
        Inner cycles (openings), each a cycle of edge ids.
    hole_face : (H,) int64
        Face that each hole belongs to.
    face_canvas_type : (F,) int8
        Code in :data:`CANVAS_TYPES` of the canvas the face lies on.
    face_canvas_transform : (F, 4, 4) float64
        Transform of that canvas (unit primitive to world).
    mesh_vertices : (Mv, 3) float64, metres
        Triangle mesh of the intended surface.
    mesh_triangles : (T, 3) int64
    mesh_face : (T,) int64
        Face id of each triangle.
    stroke_edges : Ragged of int64
        Per stroke: the GT edges a Shape stroke draws (empty otherwise).
    stroke_face : (n,) int64
        Per stroke: the GT face a Scribble stroke fills, −1 otherwise.
    """

    vertices: np.ndarray
    edge_vertices: np.ndarray
    edges: Ragged
    edge_curved: np.ndarray
    face_cycles: Ragged
    hole_cycles: Ragged
    hole_face: np.ndarray
    face_canvas_type: np.ndarray
    face_canvas_transform: np.ndarray
    mesh_vertices: np.ndarray
    mesh_triangles: np.ndarray
    mesh_face: np.ndarray
    stroke_edges: Ragged
    stroke_face: np.ndarray

    @property
    def n_edges(self) -> int:
        return len(self.edge_vertices)

    @property
    def n_faces(self) -> int:
        return len(self.face_cycles)


@dataclass(frozen=True)
class Sketch:
    """One 4D sketch.

    Attributes
    ----------
    sketch_id : str
        Dataset id (``P01_01``) or the source file's stem.
    offsets : (n + 1,) int64
        Stroke *i* owns vertex rows ``offsets[i]:offsets[i + 1]``.
    positions : (m, 3) float64, metres
        Stroke polyline vertices.
    stroke_id : (n,) int64
        Stroke ids kept from the source file (0..n-1 when it has none).
    timestamps : (m,) float64, seconds, optional
        Per-vertex time.
    normals : (m, 3) float64, optional
        Unit canvas normal at each vertex.
    tilt : (m, 2) float64, radians, optional
        Stylus tilt in x and y.
    twist : (m,) float64, radians, optional
    pressure : (m,) float64 in [0, 1], optional
    ink_colour : (n, 3) float64 in [0, 1], optional
    ink_width : (n,) float64, metres
        Brush width; a documented default when the source has none (``present`` says so).
    brush : (n,) int8, optional
        Code in :data:`BRUSHES`.
    camera_position : (n, 3) float64, optional
    camera_rotation : (n, 4) float64, optional
        Unit quaternion (x, y, z, w).
    canvas_id : (n,) int64, optional
    canvas_type : (n,) int8, optional
        Code in :data:`CANVAS_TYPES`.
    canvas_transform : (n, 4, 4) float64, optional
    creation_time : (n,) float64, seconds, optional
        One time per stroke (sources without per-vertex timestamps).
    label : (n,) int8, optional
        1 Shape, 0 Scribble, −1 Noise.
    present : dict of str to bool
        For every optional field (paper name), whether the source recorded it.
    meta : dict
        Source format, file name, defaults applied (``ink_width_default``), simulator spec.
    ground_truth : GroundTruth, optional
    """

    sketch_id: str
    offsets: np.ndarray
    positions: np.ndarray
    stroke_id: np.ndarray
    ink_width: np.ndarray
    present: dict[str, bool]
    meta: dict[str, Any] = field(default_factory=dict)
    timestamps: np.ndarray | None = None
    normals: np.ndarray | None = None
    tilt: np.ndarray | None = None
    twist: np.ndarray | None = None
    pressure: np.ndarray | None = None
    ink_colour: np.ndarray | None = None
    brush: np.ndarray | None = None
    camera_position: np.ndarray | None = None
    camera_rotation: np.ndarray | None = None
    canvas_id: np.ndarray | None = None
    canvas_type: np.ndarray | None = None
    canvas_transform: np.ndarray | None = None
    creation_time: np.ndarray | None = None
    label: np.ndarray | None = None
    ground_truth: GroundTruth | None = None

    @property
    def n_strokes(self) -> int:
        return len(self.offsets) - 1

    def stroke(self, i: int) -> np.ndarray:
        """(k, 3) vertices of stroke *i*."""
        return self.positions[self.offsets[i] : self.offsets[i + 1]]

    def vertex_counts(self) -> np.ndarray:
        """(n,) int64 vertices per stroke."""
        return np.diff(self.offsets)

    def stroke_index(self) -> np.ndarray:
        """(m,) int64 stroke of each vertex."""
        return np.repeat(np.arange(self.n_strokes), self.vertex_counts())

    def has(self, paper_name: str) -> bool:
        """Whether the source recorded field *paper_name* (e.g. ``"pressure"``)."""
        return bool(self.present.get(paper_name, False))
