"""The curve network stages run on every dataset sketch and are scored against the ground truth
(the dataset-wide figures go in the notes; targets are issue 5's, not asserted here)."""
from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.interpolate import BSpline

from nodes.network.network_scores import MEAN_KEYS

from .conftest import SMALL_GRID_SETS, artifact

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


def test_cassie_sketches_give_networks_compared_with_their_sketch_graph(built):
    from pipelines.cli_network import cassie_networks

    from .conftest import CASSIE

    if not (CASSIE / "sketch_history").is_dir():
        pytest.skip(f"CASSIE sample not found at {CASSIE}")
    store, record = built
    classifier = next(e["outputs"]["classifier"] for e in record["executions"] if "classifier" in e["outputs"])
    scores, first = cassie_networks(store, classifier, directory=CASSIE)
    rows = {r["sketch"]: r for r in scores["sketches"]}
    assert set(rows) == {"01-0-1", "02-1-2", "03-2-1"}
    for r in rows.values():
        assert r["curves"] > 0 and r["junctions"] > 0
        assert 0 <= r["classified_shape"] <= r["strokes"] and r["model"].startswith("final")
    # cached: a second run computes nothing; the dataset's classifier is part of the keys
    _, again = cassie_networks(store, classifier, directory=CASSIE)
    assert again["summary"]["computed"] == 0 and first["summary"]["computed"] > 0
    # the two structured sketches have a graph; recall is a fraction of its junctions
    for stem in ("02-1-2", "03-2-1"):
        assert rows[stem]["n_graph_junctions"] > 0
        assert 0 < rows[stem]["junction_recall"] <= rows[stem]["node_recall"] <= 1
    assert "junction_recall" not in rows["01-0-1"]


def test_network_report_cli_prints_the_table(built, capsys):
    from s2s_graph.cli import main

    store, _ = built
    assert main(["network", "report", "--store", store.url, "--scheduler", "sync", "--quiet", *SMALL_GRID_SETS]) == 0
    out = capsys.readouterr().out
    assert "| P09_04 |" in out and "| **mean** |" in out
    assert main(["network", "report", "--store", store.url, "--scheduler", "sync", "--quiet", "--json", *SMALL_GRID_SETS]) == 0
    scores = json.loads(capsys.readouterr().out)
    assert scores["n_sketches"] == 47 and 0 <= scores["edge_f1"] <= 1
