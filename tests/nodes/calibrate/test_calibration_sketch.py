"""A calibration item's sketch: the stored one, or the file imported; and its intended curves by source."""
from __future__ import annotations

import json

import pytest

from nodes.calibrate.calibration_sketch import calibration_sketch
from nodes.calibrate.intended_curves import CASSIE_GRAPH, GROUND_TRUTH
from nodes.calibrate.sketch_intended_curves import sketch_intended_curves

from .test_cassie_intended_curves import graph
from .test_ground_truth_intended_curves import ground_truth_sketch

CASSIE_FILE = json.dumps([
    {"id": 10, "input_samples": [[1, 0, 0], [0.5, 0, 0], [0, 0, 0]], "creation_time": 1.0, "deletion_time": None},
    {"id": 11, "input_samples": [[0.5, 0, 0], [0.5, 1, 0]], "creation_time": 2.0, "deletion_time": None},
]).encode()


def test_a_stored_sketch_is_used_as_it_is():
    sketch = ground_truth_sketch()
    assert calibration_sketch(sketch, None, "P01_01") is sketch


def test_a_file_is_imported():
    sketch = calibration_sketch(None, CASSIE_FILE, "01-1-1.json")
    assert sketch.sketch_id == "01-1-1" and sketch.stroke_id.tolist() == [10, 11]


@pytest.mark.parametrize("stored, data, match", [
    (None, None, "got neither"),
    (ground_truth_sketch(), CASSIE_FILE, "got both"),
])
def test_exactly_one_source(stored, data, match):
    with pytest.raises(ValueError, match=match):
        calibration_sketch(stored, data, "x.json")


def test_intended_curves_come_from_the_graph_when_there_is_one():
    assert sketch_intended_curves(ground_truth_sketch(), None).source == GROUND_TRUTH
    real = calibration_sketch(None, CASSIE_FILE, "01-1-1.json")
    assert sketch_intended_curves(real, json.dumps(graph()).encode()).source == CASSIE_GRAPH
    with pytest.raises(ValueError, match="expected a simulated sketch with ground truth"):
        sketch_intended_curves(real, None)
