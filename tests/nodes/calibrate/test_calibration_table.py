"""The in-process comparison: simulated sketches in memory against loaded real statistics."""
from __future__ import annotations

import pytest

from nodes.calibrate.calibration_table import calibration_table
from nodes.calibrate.ground_truth_intended_curves import ground_truth_intended_curves
from nodes.calibrate.stroke_statistics import stroke_statistics

from .test_compare_statistics import stats
from .test_ground_truth_intended_curves import ground_truth_sketch


def test_table_measures_the_sketches_against_their_ground_truth():
    sketch = ground_truth_sketch()
    real = [stats("cassie_graph", [0.01, 0.02, 0.03], sketch_id="r1"), stats("cassie_graph", [0.04], sketch_id="r1")]
    table = calibration_table([sketch], real)
    expected = stroke_statistics(sketch, ground_truth_intended_curves(sketch)).samples()["deviation_mean"]
    assert table["deviation_mean"]["simulated"]["n"] == len(expected) == 4  # the Shape strokes
    assert table["deviation_mean"]["real"]["n"] == 4  # two real sketches of one name are both kept


@pytest.mark.parametrize("sketches, real, match", [
    (lambda: [ground_truth_sketch(), ground_truth_sketch()], lambda: [], "expected unique simulated sketch ids"),
    (lambda: [ground_truth_sketch()], lambda: [stats("ground_truth", [0.1])], "expected real statistics"),
])
def test_invalid_inputs(sketches, real, match):
    with pytest.raises(ValueError, match=match):
        calibration_table(sketches(), real())
