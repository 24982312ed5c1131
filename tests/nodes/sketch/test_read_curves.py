from __future__ import annotations

import numpy as np
import pytest

from nodes.sketch.importer_rules import diagonal_width
from nodes.sketch.read_cassie_history import read_cassie_history
from nodes.sketch.read_curves import read_curves
from s2s_graph.errors import InputError
from tests.nodes.sketch.helpers import STEMS, cassie_file

NAME = "lamp.curves"


@pytest.mark.parametrize("stem", STEMS)
def test_imports_the_cassie_samples(stem):
    path = cassie_file(f"curves/{stem}.curves")
    text = path.read_text()
    headers = [int(line.split()[1]) for line in text.splitlines() if line.startswith("v ")]
    sketch = read_curves(path.read_bytes(), name=path.name)
    assert sketch.sketch_id == stem and sketch.n_strokes == len(headers)
    assert sketch.vertex_counts().tolist() == headers
    assert sketch.stroke_id.tolist() == list(range(len(headers)))
    assert sketch.meta["source_format"] == "cassie-curves" and sketch.meta["file"] == path.name
    assert not any(sketch.present.values()) and sketch.creation_time is None and sketch.normals is None
    assert sketch.meta["ink_width_default"] == diagonal_width(sketch.positions)
    # The .curves file is the final state of the sketch history: the same polylines.
    history = read_cassie_history(cassie_file(f"sketch_history/{stem}.json").read_bytes())
    assert np.array_equal(sketch.offsets, history.offsets) and np.array_equal(sketch.positions, history.positions)


def test_parses_blocks_comments_and_blank_lines():
    data = b"# two strokes\nv 2\n0 0 0\n3 4 12  # metres\n\nv 3\n0.5 2 1e-3\n1 1 1\n2 2 2\n"
    sketch = read_curves(data, name=NAME)
    assert sketch.vertex_counts().tolist() == [2, 3]
    assert sketch.positions.tolist() == [[0, 0, 0], [3, 4, 12], [0.5, 2, 0.001], [1, 1, 1], [2, 2, 2]]
    assert sketch.ink_width.tolist() == [0.13, 0.13]  # 1 % of the 13 m bounding-box diagonal


GOOD = "v 2\n0 0 0\n1 1 1\n"
# (file content, stroke index, field, message pattern)
INVALID = [
    ("0 0 0\n" + GOOD, None, None, r"expected a 'v N' header on line 1, got '0 0 0'"),
    ("", None, None, r"expected at least 1 valid stroke, got none"),
    (GOOD + "v two\n0 0 0\n", 1, "v", r"expected 'v N' with N a vertex count on line 4, got 'v two'"),
    (GOOD + "v 3\n0 0 0\n1 1 1\n" + GOOD, 1, "v", r"expected 3 vertex lines after 'v 3' on line 4, got 2"),
    (GOOD + "v 1\n0 0 0\n1 1 1\n", 1, "v", r"expected 1 vertex lines after 'v 1' on line 4, got 2"),
    (GOOD + "v 2\n0 0 0\n1 1\n", 1, "position", r"expected 'x y z' \(three numbers\) on line 6, got '1 1'"),
    (GOOD + "v 2\n0 0 0\n1 a 1\n", 1, "position", r"on line 6, got '1 a 1'"),
    ("v 1\n0 0 0\n" + GOOD, 0, "position", r"expected at least 2 vertices, got 1"),
    (GOOD + "v 2\n0 nan 0\n1 1 1\n", 1, "position", r"expected finite coordinates, got \[0.0, nan, 0.0\] at vertex 0"),
    (GOOD + "v 2\n0 0 0\n1 1 inf\n", 1, "position", r"expected finite coordinates"),
]


@pytest.mark.parametrize("text, stroke, field, match", INVALID)
def test_invalid_input_names_file_stroke_and_field(text, stroke, field, match):
    with pytest.raises(InputError, match=match) as info:
        read_curves(text.encode(), name=NAME)
    assert (info.value.file, info.value.stroke, info.value.field) == (NAME, stroke, field)


def test_skip_invalid_strokes_drops_and_lists_them():
    data = ("v 1\n0 0 0\n" + GOOD + "v 2\n0 0 0\n1 1\n" + GOOD).encode()
    sketch = read_curves(data, name=NAME, skip_invalid_strokes=True)
    assert sketch.stroke_id.tolist() == [1, 3]  # ids are the blocks' indices in the file
    assert [(s["index"], s["id"]) for s in sketch.meta["skipped_strokes"]] == [(0, 0), (2, 2)]
    assert "line 8" in sketch.meta["skipped_strokes"][1]["reason"]
