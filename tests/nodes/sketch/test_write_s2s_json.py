from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from nodes.sketch.read_s2s_json import read_s2s_json
from nodes.sketch.write_s2s_json import write_s2s_json
from s2s_graph.errors import InputError
from s2s_graph.store import Store
from tests.nodes.sketch.helpers import assert_same, full_sketch


def test_sketch_json_sketch_is_bit_exact():
    sketch = full_sketch()
    back = read_s2s_json(write_s2s_json(sketch))
    assert_same(back, sketch)  # every array: same dtype, same bytes; meta, present, ground truth equal
    assert np.signbit(back.positions[0, 0]) and back.positions[1, 2] == 5e-324


def test_json_sketch_json_is_byte_exact():
    data = write_s2s_json(full_sketch())
    assert write_s2s_json(read_s2s_json(data)) == data


def test_layout_is_fixed_and_readable():
    data = write_s2s_json(full_sketch())
    text = data.decode("ascii")  # non-ASCII text is escaped
    lines = text.splitlines()
    assert lines[:4] == ["{", '  "format": "s2s sketch v1",', '  "id": "P01_01-\\u00e9",', '  "units": "m",']
    assert text.endswith("}\n") and sum(line.startswith('    {"id":') for line in lines) == 3
    doc = json.loads(data)
    assert list(doc["meta"]) == sorted(doc["meta"]) and doc["strokes"][1]["brush"] == "sweep"
    assert doc["strokes"][2]["canvasType"] == "cylinder" and doc["groundTruth"]["faceCanvasType"] == ["plane", "sphere"]
    assert list(doc["strokes"][0]["vertices"]) == ["position", "timestamp", "normal", "tilt", "twist", "pressure"]


def test_absent_fields_and_default_width_are_not_written():
    sketch = dataclasses.replace(
        full_sketch(), pressure=None, label=None, ink_width=np.full(3, 0.02),
        present={**full_sketch().present, "pressure": False, "label": False, "inkWidth": False},
    )
    data = write_s2s_json(sketch)
    doc = json.loads(data)
    assert all(k not in s for s in doc["strokes"] for k in ("label", "inkWidth"))
    assert all("pressure" not in s["vertices"] for s in doc["strokes"])
    assert doc["present"]["pressure"] is False and doc["meta"]["ink_width_default"] == 0.02
    back = read_s2s_json(data)
    assert back.pressure is None and back.label is None and back.ink_width.tolist() == [0.02] * 3
    assert write_s2s_json(back) == data


def _replace(**changes):
    def make():
        sketch = full_sketch()
        present = {**sketch.present, **changes.pop("present", {})}
        return dataclasses.replace(sketch, present=present, **changes)
    return make


def _nan_position():
    sketch = full_sketch()
    positions = sketch.positions.copy()
    positions[6, 1] = np.nan
    return dataclasses.replace(sketch, positions=positions)


@pytest.mark.parametrize(
    "make, match",
    [
        (_replace(pressure=None), r"sketch P01_01-é, field pressure: expected present\['pressure'\] = False"),
        (_replace(present={"tilt": False}), r"field tilt: expected present\['tilt'\] = True"),
        (_replace(present={"inkWidth": False}), r"field inkWidth: expected one default width .* got 3 widths"),
        (_replace(twist=np.zeros(4)), r"field twist: expected 9 rows \(one per vertex\), got 4"),
        (_replace(offsets=np.array([0, 2, 5, 8])), r"field offsets: expected non-decreasing offsets from 0 to 9"),
        (_nan_position, r"stroke 2, field position: expected finite values"),
        (_replace(meta={"array": np.zeros(2)}), r"field meta: expected JSON-serialisable meta"),
        (_replace(pressure=np.full(9, 2.0)), r"stroke 0, field pressure: expected a value <= 1"),
    ],
)
def test_writer_rejects_sketches_the_format_cannot_hold(make, match):
    with pytest.raises(InputError, match=match):
        write_s2s_json(make())


def test_store_round_trip_of_the_full_sketch(tmp_path):
    sketch = full_sketch()
    content_hash = Store(str(tmp_path)).put(sketch)
    loaded = Store(str(tmp_path)).load(content_hash)
    assert_same(loaded, sketch)
    assert write_s2s_json(loaded) == write_s2s_json(sketch)
