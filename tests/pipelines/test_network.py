"""The curve network stages run on every dataset sketch and are scored against the ground truth
(the dataset-wide figures go in the notes; targets are issue 5's, not asserted here)."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import BSpline

from nodes.network.network_scores import MEAN_KEYS

from .conftest import artifact

pytestmark = pytest.mark.slow


def test_every_sketch_gets_a_scored_curve_network(built):
    store, record = built
    assert record["summary"]["failed"] == 0
    scores = artifact(store, record, "*", "network_scores")
    assert scores["n_sketches"] == 47
    for k in MEAN_KEYS:
        values = [r[k] for r in scores["sketches"]]
        assert all(np.isfinite(values)) and min(values) >= 0, k
        if k != "curve_deviation":
            assert max(values) <= 1, k
    sketch = artifact(store, record, "P02_03", "sketch")
    row = next(r for r in scores["sketches"] if r["id"] == "P02_03")
    assert row["n_gt_edges"] == len(sketch.ground_truth.edge_vertices)


def test_network_curves_pass_through_their_nodes(built):
    store, record = built
    network = artifact(store, record, "P09_04", "curve_network")
    assert network.n_curves > 0
    for c in range(network.n_curves):
        curve = BSpline(network.knots[c], network.control_points[c], 3)
        ends = curve(np.array([0.0, 1.0]))
        np.testing.assert_allclose(ends, network.node_positions[network.curve_nodes[c]], atol=1e-9)
    strokes = artifact(store, record, "P09_04", "shape_strokes")
    types = artifact(store, record, "P09_04", "stroke_types")
    # every Shape stroke is there (as one or more pieces) or listed as dropped
    shape_ids = set(np.asarray(types.stroke_id)[np.asarray(types.predicted) == 1].tolist())
    dropped_ids = {int(line.split()[1].rstrip(":")) for line in strokes.dropped}
    assert set(np.asarray(strokes.stroke_id).tolist()) | dropped_ids == shape_ids
    assert strokes.n_strokes > len(shape_ids) - len(dropped_ids)  # some strokes were cut at corners
