from __future__ import annotations

import copy
import json
import math
from importlib.resources import files

import numpy as np
import pytest
from jsonschema import Draft202012Validator

from nodes.sketch.importer_rules import diagonal_width
from nodes.sketch.model import BRUSHES, CANVAS_TYPES, INK_WIDTH_RANGE, LABELS, STROKE_FIELDS, VERTEX_FIELDS
from nodes.sketch.read_s2s_json import read_s2s_json
from nodes.sketch.write_s2s_json import write_s2s_json
from s2s_graph.errors import InputError
from tests.nodes.sketch.helpers import as_document, assert_same, full_sketch, to_bytes

NAME = "bad.s2s.json"


@pytest.fixture(scope="module")
def document() -> dict:
    return as_document(write_s2s_json(full_sketch()))


def test_schema_is_valid_and_agrees_with_the_model():
    schema = json.loads((files("nodes.sketch") / "sketch-v1.schema.json").read_text())
    Draft202012Validator.check_schema(schema)
    stroke = schema["$defs"]["stroke"]["properties"]
    assert set(schema["properties"]["present"]["properties"]) == {*VERTEX_FIELDS, *STROKE_FIELDS}
    assert set(stroke) - {"id", "vertices"} == set(STROKE_FIELDS)
    assert set(stroke["vertices"]["properties"]) - {"position"} == set(VERTEX_FIELDS)
    assert tuple(stroke["brush"]["enum"]) == BRUSHES
    assert tuple(schema["$defs"]["canvasType"]["enum"]) == CANVAS_TYPES
    assert set(stroke["label"]["enum"]) == set(LABELS)
    assert (stroke["inkWidth"]["minimum"], stroke["inkWidth"]["maximum"]) == INK_WIDTH_RANGE


def test_reads_every_field_with_the_documented_dtypes(document):
    sketch = read_s2s_json(to_bytes(document), name=NAME)
    assert sketch.n_strokes == 3 and sketch.vertex_counts().tolist() == [2, 3, 4]
    assert all(sketch.present.values()) and len(sketch.present) == 15
    dtypes = {"offsets": np.int64, "positions": np.float64, "stroke_id": np.int64, "brush": np.int8,
              "canvas_type": np.int8, "label": np.int8, "canvas_id": np.int64, "canvas_transform": np.float64}
    for attr, dtype in dtypes.items():
        assert getattr(sketch, attr).dtype == dtype, attr
    assert sketch.canvas_transform.shape == (3, 4, 4) and sketch.tilt.shape == (9, 2)
    assert sketch.ground_truth.stroke_edges.lengths().tolist() == [1, 0, 2]


def test_minimal_hand_written_file():
    data = b'{"format": "s2s sketch v1", "id": "tiny", "units": "m",' \
           b' "strokes": [{"id": 4, "vertices": {"position": [[0, 0, 0], [3, 4, 12]]}}]}'
    sketch = read_s2s_json(data, name="tiny.json")
    assert sketch.positions.dtype == np.float64 and sketch.positions[1].tolist() == [3.0, 4.0, 12.0]
    assert not any(sketch.present.values()) and sketch.pressure is None and sketch.ground_truth is None
    # No width anywhere: the shared rule, 1 % of the bounding-box diagonal (13 m).
    assert sketch.ink_width.tolist() == [0.13] and sketch.meta["ink_width_default"] == 0.13
    assert read_s2s_json(data, default_width=0.5).ink_width.tolist() == [0.5]


def test_recorded_default_width_is_kept():
    doc = {"format": "s2s sketch v1", "id": "w", "units": "m", "meta": {"ink_width_default": 0.02},
           "strokes": [{"id": 0, "vertices": {"position": [[0, 0, 0], [30, 40, 120]]}}]}
    sketch = read_s2s_json(to_bytes(doc))
    assert sketch.ink_width.tolist() == [0.02] and sketch.has("inkWidth") is False
    assert diagonal_width(sketch.positions) == 1.0  # the rule would have given another width


def test_present_key_is_optional(document):
    doc = copy.deepcopy(document)
    del doc["present"]
    assert_same(read_s2s_json(to_bytes(doc)), read_s2s_json(to_bytes(document)))


def _set(path, value):
    def mutate(doc):
        *parents, last = path
        target = doc
        for key in parents:
            target = target[key]
        target[last] = value
    return mutate


def _delete(*path):
    def mutate(doc):
        *parents, last = path
        target = doc
        for key in parents:
            target = target[key]
        del target[last]
    return mutate


def _one_vertex(doc):
    stroke = doc["strokes"][1]["vertices"]
    for key in stroke:
        stroke[key] = stroke[key][:1]


def _strokes_not_a_list(doc):
    doc["strokes"] = {"0": doc["strokes"][0]}


NAN, INF = math.nan, math.inf
P = ("strokes", 1, "vertices")

# (mutation of the valid document or raw bytes, stroke index, field, message pattern)
INVALID = [
    (b'{"format": "s2s sketch v1", "strokes": [', None, None, r"expected a JSON document, got invalid JSON"),
    (b"[1, 2]", None, None, r"expected a JSON object with \"format\""),
    (b'{"format": "s2s sketch v1", "format": "x"}', None, None, r"expected unique keys .* got 'format' twice"),
    (_delete("format"), None, "format", r"expected required field 'format'"),
    (_set(("units",), "cm"), None, "units", r"expected one of \['m'\], got 'cm'"),
    (_strokes_not_a_list, None, "strokes", r"expected array, got dict"),
    (_delete(*P, "position"), 1, "position", r"expected required field 'position'"),
    (_delete("strokes", 0, "id"), 0, "id", r"expected required field 'id'"),
    (_set((*P, "position", 1, 0), NAN), 1, "position", r"expected a finite number at \[1\]\[0\], got nan"),
    (_set(("strokes", 2, "vertices", "pressure", 3), INF), 2, "pressure",
     r"expected a finite number at \[3\], got inf"),
    (_set(("strokes", 0, "creationTime"), -INF), 0, "creationTime", r"expected a finite number, got -inf"),
    (_set(("strokes", 0, "twist"), 1), 0, "twist", r"expected only the fields .* got unknown \['twist'\]"),
    (_one_vertex, 1, "position", r"expected at least 2 items, got 1"),
    (_set((*P, "timestamp"), [0.0, 1.0]), 1, "timestamp", r"expected 3 values \(one per position\), got 2"),
    (_set((*P, "normal"), [[0.0, 0.0, 1.0]] * 4), 1, "normal", r"expected 3 values \(one per position\), got 4"),
    (_set((*P, "position", 2), [0.0, "1", 2.0]), 1, "position", r"expected number at \[2\]\[1\], got str '1'"),
    (_set((*P, "tilt", 0), [0.0]), 1, "tilt", r"expected at least 2 items at \[0\], got 1"),
    (_set(("strokes", 1, "inkWidth"), "wide"), 1, "inkWidth", r"expected number, got str 'wide'"),
    (_set(("strokes", 1, "inkWidth"), 2.0), 1, "inkWidth", r"expected a value <= 1.0, got 2.0"),
    (_set(("strokes", 2, "id"), 1.5), 2, "id", r"expected integer, got float 1.5"),
    (_set(("strokes", 2, "id"), True), 2, "id", r"expected integer, got a boolean True"),
    (_set(("strokes", 0, "brush"), "pen"), 0, "brush", r"expected one of \['ribbon', 'sweep'\], got 'pen'"),
    (_set(("strokes", 0, "label"), 2), 0, "label", r"expected one of \[1, 0, -1\], got 2"),
    (_set(("strokes", 1, "canvasTransform", 3), [1.0, 2.0]), 1, "canvasTransform",
     r"expected at least 4 items at \[3\]"),
    (_set(("strokes", 1, "cameraViewRotation"), [0.0, 0.0, 0.0, 2.0]), 1, "cameraViewRotation",
     r"expected a unit quaternion .* got norm 2.0"),
    (_delete("strokes", 2, "label"), 2, "label", r"expected field 'label' on all strokes or none, got it on 2 of 3"),
    (_delete("strokes", 0, "vertices", "twist"), 1, "twist", r"expected field 'twist' on all strokes or none"),
    (_set(("strokes", 2, "id"), 10), 2, "id", r"expected unique stroke ids, got id 10 also on stroke 0"),
    (_set(("present", "tilt"), False), None, "present.tilt", r"expected present.tilt = true .* got false"),
    (_set(("meta", "gain"), NAN), None, "meta.gain", r"expected a finite number, got nan"),
    (_set(("groundTruth", "edgeVertices", 0, 1), 9), None, "groundTruth.edgeVertices",
     r"expected vertex ids in 0..3, got 9"),
    (_set(("groundTruth", "strokeFace"), [-1, 1]), None, "groundTruth.strokeFace",
     r"expected 3 entries \(one per stroke\), got 2"),
    (_delete("groundTruth", "meshFace"), None, "groundTruth.meshFace", r"expected required field 'meshFace'"),
]


@pytest.mark.parametrize("change, stroke, field, match", INVALID)
def test_invalid_input_names_file_stroke_and_field(document, change, stroke, field, match):
    if isinstance(change, bytes):
        data = change
    else:
        doc = copy.deepcopy(document)
        change(doc)
        data = to_bytes(doc)
    with pytest.raises(InputError, match=match) as info:
        read_s2s_json(data, name=NAME)
    error = info.value
    assert (error.file, error.stroke, error.field) == (NAME, stroke, field)
    assert str(error).startswith(f"file {NAME}")
    if stroke is not None:
        assert f"stroke {stroke}, " in str(error)


def test_large_literal_is_infinite():
    data = b'{"format": "s2s sketch v1", "id": "x", "units": "m",' \
           b' "strokes": [{"id": 0, "vertices": {"position": [[0, 0, 1e999], [1, 1, 1]]}}]}'
    with pytest.raises(InputError, match=r"stroke 0, field position: expected a finite number at \[0\]\[2\]"):
        read_s2s_json(data, name=NAME)


def _bad_strokes(document) -> bytes:
    doc = copy.deepcopy(document)
    doc["strokes"][0]["vertices"]["position"][0][1] = NAN
    _one_vertex(doc)
    return to_bytes(doc)


def test_skip_invalid_strokes_drops_and_lists_them(document):
    data = _bad_strokes(document)
    with pytest.raises(InputError, match=r"stroke 0, field position"):
        read_s2s_json(data, name=NAME)  # the first bad stroke
    sketch = read_s2s_json(data, name=NAME, skip_invalid_strokes=True)
    reference = full_sketch()
    assert sketch.stroke_id.tolist() == [7]
    assert_same(sketch.positions, reference.stroke(2))
    assert_same(sketch.label, reference.label[2:])
    assert [(s["index"], s["id"]) for s in sketch.meta["skipped_strokes"]] == [(0, 10), (1, 3)]
    assert "finite" in sketch.meta["skipped_strokes"][0]["reason"]
    assert "at least 2 items" in sketch.meta["skipped_strokes"][1]["reason"]
    # The ground truth's per-stroke entries follow the kept strokes.
    assert sketch.ground_truth.stroke_face.tolist() == [-1]
    assert sketch.ground_truth.stroke_edges[0].tolist() == [1, 2]


def test_skip_keeps_whole_file_checks(document):
    doc = copy.deepcopy(document)
    del doc["strokes"][2]["label"]
    with pytest.raises(InputError, match="on all strokes or none"):
        read_s2s_json(to_bytes(doc), skip_invalid_strokes=True)
    doc = copy.deepcopy(document)
    for stroke in doc["strokes"]:
        stroke["vertices"]["position"][0][0] = NAN
    with pytest.raises(InputError, match=r"expected at least 1 valid stroke, got none \(3 skipped\)"):
        read_s2s_json(to_bytes(doc), name=NAME, skip_invalid_strokes=True)


def test_no_skipped_list_without_skipping(document):
    assert "skipped_strokes" not in read_s2s_json(to_bytes(document)).meta
    assert read_s2s_json(to_bytes(document), skip_invalid_strokes=True).meta["skipped_strokes"] == []


@pytest.mark.parametrize(
    "field, row",
    [("position", [0.0, 0.0]), ("position", [0.0, 0.0, 0.0, 0.0]), ("position", "x"), ("position", [0.0, 0.0, True]),
     ("normal", [0.0, 0.0, "1"]), ("tilt", [0.0]), ("tilt", 0.5), ("timestamp", "t"), ("twist", [1.0]),
     ("pressure", 1.5), ("pressure", -0.1), ("pressure", None)],
)
def test_per_vertex_rows_are_checked_as_the_schema_says(document, field, row):
    """The reader checks rows of per-vertex arrays itself (for speed): same verdict as the schema."""
    doc = copy.deepcopy(document)
    doc["strokes"][1]["vertices"][field][2] = row
    schema = json.loads((files("nodes.sketch") / "sketch-v1.schema.json").read_text())
    assert not Draft202012Validator(schema).is_valid(doc)
    with pytest.raises(InputError, match=r" at \[2\]") as info:
        read_s2s_json(to_bytes(doc), name=NAME)
    assert (info.value.stroke, info.value.field) == (1, field)
