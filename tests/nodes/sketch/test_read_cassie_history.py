from __future__ import annotations

import json

import numpy as np
import pytest

from nodes.sketch.importer_rules import rule_width
from nodes.sketch.model import STROKE_FIELDS, VERTEX_FIELDS
from nodes.sketch.read_cassie_history import read_cassie_history
from nodes.sketch.read_s2s_json import read_s2s_json
from nodes.sketch.write_s2s_json import write_s2s_json
from s2s_graph.errors import InputError
from s2s_graph.store import Store
from tests.nodes.sketch.helpers import STEMS, assert_same, cassie_file

NAME = "history.json"


@pytest.mark.parametrize("stem", STEMS)
def test_imports_the_cassie_samples(stem):
    path = cassie_file(f"sketch_history/{stem}.json")
    data = path.read_bytes()
    strokes = [s for s in json.loads(data) if s["deletion_time"] is None]
    sketch = read_cassie_history(data, name=path.name)
    assert sketch.sketch_id == stem and sketch.n_strokes == len(strokes)
    assert sketch.stroke_id.tolist() == [s["id"] for s in strokes]
    assert sketch.vertex_counts().tolist() == [len(s["input_samples"]) for s in strokes]
    assert np.array_equal(sketch.stroke(3), np.array(strokes[3]["input_samples"]))
    assert sketch.creation_time.tolist() == [s["creation_time"] for s in strokes]
    assert sketch.present["creationTime"] is True
    for paper, attr in {**VERTEX_FIELDS, **STROKE_FIELDS}.items():
        if paper not in ("creationTime", "inkWidth"):
            assert sketch.present[paper] is False and getattr(sketch, attr) is None, paper
    assert sketch.present["inkWidth"] is False
    width, rule, extra = rule_width(sketch.offsets, sketch.positions, "spacing")
    assert sketch.meta == {"source_format": "cassie-history", "file": path.name, "units": "m",
                           "ink_width_default": width, "ink_width_rule": rule, **extra}
    assert set(extra) == {"ink_width_spacing"}  # CASSIE strokes are drawn beside each other
    assert sketch.ink_width.dtype == np.float64 and np.all(sketch.ink_width == width)


def test_cassie_import_survives_json_and_the_store(tmp_path):
    sketch = read_cassie_history(cassie_file("sketch_history/02-1-2.json").read_bytes(), name="02-1-2.json")
    data = write_s2s_json(sketch)
    assert_same(read_s2s_json(data), sketch)
    assert write_s2s_json(read_s2s_json(data)) == data
    content_hash = Store(str(tmp_path)).put(sketch)
    assert_same(Store(str(tmp_path)).load(content_hash), sketch)


def _stroke(i, samples=None, deleted=None, **changes):
    stroke = {"id": i, "input_samples": samples or [[0.0, 0.0, 0.0], [1.0, 2.0, 2.0], [0.0, 1.0, i]],
              "curve_type": "line", "ctrl_pts": [], "creation_time": float(i), "deletion_time": deleted}
    stroke.update(changes)
    return stroke


def _history(*strokes) -> bytes:
    return json.dumps(list(strokes)).encode()


def test_deleted_strokes_are_left_out_and_width_can_be_given():
    data = _history(_stroke(5), _stroke(6, deleted=9.5), _stroke(2))
    sketch = read_cassie_history(data, name=NAME, default_width=0.05)
    assert sketch.stroke_id.tolist() == [5, 2] and sketch.creation_time.tolist() == [5.0, 2.0]
    assert sketch.ink_width.tolist() == [0.05, 0.05] and sketch.meta["ink_width_default"] == 0.05
    assert sketch.meta["ink_width_rule"] == "default_width parameter" and not sketch.has("inkWidth")


def _missing(key):
    stroke = _stroke(1)
    del stroke[key]
    return stroke


# (file content, stroke index, field, message pattern)
INVALID = [
    (b"[{", None, None, r"expected a CASSIE sketch history \(JSON\), got invalid JSON"),
    (b'{"strokes": []}', None, None, r"expected a JSON list of CASSIE strokes, got dict"),
    (b"[]", None, None, r"expected at least 1 valid stroke, got none"),
    (_history(_stroke(0), 7), 1, None, r"expected a stroke object, got 7"),
    (_history(_stroke(0), _missing("input_samples")), 1, "input_samples", r"expected key 'input_samples'"),
    (_history(_stroke(0), _missing("deletion_time")), 1, "deletion_time", r"expected key 'deletion_time'"),
    (_history(_stroke(0), _stroke(1, id="a")), 1, "id", r"expected an integer id, got 'a'"),
    (_history(_stroke(0), _stroke(1, creation_time="t")), 1, "creation_time", r"expected a number, got 't'"),
    (_history(_stroke(0), _stroke(1, creation_time=float("nan"))), 1, "creation_time", r"expected a finite creation"),
    (_history(_stroke(0, samples=[[0, 0, 0], [1, 1]])), 0, "input_samples",
     r"expected \[x, y, z\] numbers at sample 1"),
    (_history(_stroke(0, samples=[[0, 0, 0], [1, "1", 1]])), 0, "input_samples", r"at sample 1, got \[1, '1', 1\]"),
    (_history(_stroke(0), _stroke(1, samples=[[0, 0, 0]])), 1, "input_samples", r"expected at least 2 vertices, got 1"),
    (_history(_stroke(0), _stroke(1, samples=[[0, 0, 0], [float("inf"), 0, 0]])), 1, "input_samples",
     r"expected finite coordinates, got \[inf, 0.0, 0.0\] at vertex 1"),
    (_history(_stroke(0), _stroke(1, samples=[[0, float("nan"), 0], [0, 0, 0]])), 1, "input_samples",
     r"expected finite coordinates"),
    (_history(_stroke(4), _stroke(4)), 1, "id", r"expected unique stroke ids, got id 4 also on stroke 0"),
]


@pytest.mark.parametrize("data, stroke, field, match", INVALID)
def test_invalid_input_names_file_stroke_and_field(data, stroke, field, match):
    with pytest.raises(InputError, match=match) as info:
        read_cassie_history(data, name=NAME)
    assert (info.value.file, info.value.stroke, info.value.field) == (NAME, stroke, field)
    assert str(info.value).startswith(f"file {NAME}")


def test_skip_invalid_strokes_drops_and_lists_them():
    data = _history(_stroke(0, samples=[[0, 0, 0]]), _stroke(1), _stroke(2, deleted=1.0, samples=[[0, 0, 0]]),
                    _stroke(3, samples=[[0, 0, 0], [float("nan"), 0, 0]]), _stroke(4))
    sketch = read_cassie_history(data, name=NAME, skip_invalid_strokes=True)
    assert sketch.stroke_id.tolist() == [1, 4]  # the deleted stroke is not checked, just left out
    skipped = sketch.meta["skipped_strokes"]
    assert [(s["index"], s["id"]) for s in skipped] == [(0, 0), (3, 3)]
    assert skipped[0]["reason"] == "field input_samples: expected at least 2 vertices, got 1"


@pytest.mark.parametrize("width", [0.001, 2.0, float("nan")])
def test_default_width_out_of_range(width):
    with pytest.raises(InputError, match=r"field inkWidth: expected default_width in \[0.01, 1.0\] m"):
        read_cassie_history(_history(_stroke(0)), name=NAME, default_width=width)
