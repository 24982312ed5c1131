"""``s2s evaluate`` on six sketches, two of its figures recomputed independently; ``s2s sweep`` reuses
every artifact upstream of the swept node (checked through the run records)."""
from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import maximum_bipartite_matching
from scipy.spatial.distance import cdist

from pipelines.dataset import dataset_job
from s2s_graph.store import Store

from .conftest import CASSIE, SIX, SIX_SETS, artifact

pytestmark = pytest.mark.slow

SUMMARY_KEYS = ("shape_ari", "junction_f1", "edge_f1", "curve_deviation", "scribble_ari", "face_f1", "face_f1_global",
                "chamfer", "fscore_1pct", "runtime_s")


def test_report_files_and_summary_keys(evaluated, capsys):
    from s2s_graph.cli import main

    tmp, args = evaluated
    report = json.loads((tmp / "reports" / "report.json").read_text())
    summary = report["summary"]
    assert all(k in summary for k in SUMMARY_KEYS) and "accuracy" in summary["classification"]
    for method in ("poisson", "ball_pivoting", "alpha_shape", "global_cycles"):
        assert set(summary["baselines"][method]) >= {"chamfer", "fscore_1pct"}
    assert [r["id"] for r in report["sketches"]] == sorted(SIX)
    assert {r["id"] for r in report["runtime"]["sketches"]} == {"P02_03", "P04_02", "P10_02"}  # the paper's, here
    assert all(r["seconds"]["i"] > 0 for r in report["sketches"])
    text = (tmp / "reports" / "report.md").read_text()
    assert "## 5. The CASSIE sample" in text and "| P04_02 |" in text
    assert all((tmp / "reports" / name).read_bytes().startswith(b"\x89PNG") for name in
               ("scores_by_mode.png", "surfaces_vs_baselines.png", "chamfer_per_sketch.png", "runtimes_vs_paper.png"))
    if (CASSIE / "sketch_history").is_dir():
        assert len(report["cassie"]["sketches"]) == 3
        tuning = report["cassie_tuning"]
        assert tuning["n_sketches"] == 3 and (tuning["n_with_graph"], tuning["n_patch_system"]) == (2, 1)
        assert "## 6. The CASSIE tuning set" in text and "| 03-2-1 |" in text.split("## 6.")[1]
    else:
        assert report["cassie_tuning"] is None and "The CASSIE tuning set was not found" in text
    # the calibrated variant is not built in this store: its section says how to build it
    assert report["real_variant"]["built"] is False
    assert "Build it with `s2s dataset build --name mrsketch47-real --noise real`." in text
    # a second evaluate is served from the cache: its dataset run computed nothing, same report
    capsys.readouterr()
    assert main(args) == 0
    assert json.loads(capsys.readouterr().out)["junction_f1"] == summary["junction_f1"]
    store = Store(str(tmp / "store"))
    again = json.loads((tmp / "reports" / "report.json").read_text())
    assert store.read_run(again["dataset"]["run_id"])["summary"]["computed"] == 0
    assert again["sketches"] == report["sketches"]


def test_two_figures_recomputed_independently(evaluated):
    """Classification accuracy from the labels, junction F1 by a maximum bipartite matching."""
    tmp, _ = evaluated
    report = json.loads((tmp / "reports" / "report.json").read_text())
    store = Store(str(tmp / "store"))
    record = store.read_run(report["dataset"]["run_id"])
    right = total = 0
    for sketch_id in SIX:
        sketch = artifact(store, record, sketch_id, "sketch")
        types = artifact(store, record, sketch_id, "stroke_types")
        binary = np.isin(sketch.label, (0, 1))  # Noise strokes are not classified
        right += int(np.sum(types.predicted[binary] == sketch.label[binary]))
        total += int(binary.sum())
    assert report["summary"]["classification"]["accuracy"] == pytest.approx(right / total, abs=1e-12)

    f1s = []
    for sketch_id in SIX:
        sketch = artifact(store, record, sketch_id, "sketch")
        network = artifact(store, record, sketch_id, "curve_network")
        gt = sketch.ground_truth
        used = np.unique(np.asarray(gt.edge_vertices).ravel())
        tau = 2.0 * np.median(sketch.ink_width)
        near = csr_matrix(cdist(np.asarray(gt.vertices)[used], network.node_positions) <= tau)
        matched = int(np.sum(maximum_bipartite_matching(near, perm_type="column") >= 0))
        precision, recall = matched / len(network.node_positions), matched / len(used)
        f1 = 2 * precision * recall / (precision + recall) if matched else 0.0
        row = next(r for r in report["sketches"] if r["id"] == sketch_id)
        assert row["junction_f1"] == pytest.approx(f1, abs=1e-12), sketch_id
        f1s.append(f1)
    assert report["summary"]["junction_f1"] == pytest.approx(np.mean(f1s), abs=1e-12)


def test_sweeping_discover_cycles_reuses_everything_upstream(evaluated):
    from s2s_graph.params import overrides_from
    from s2s_graph.sweep import sweep

    tmp, _ = evaluated
    store = Store(str(tmp / "store"))
    base = overrides_from([s.removeprefix("--set=") for s in SIX_SETS], None)  # the evaluated run's settings
    job = dataset_job()
    allowed = {"discover_cycles"} | job.pipeline.downstream("discover_cycles")
    swept = ["discover_cycles.bbox_scale=1.5,2.0"]  # 1.5 is the default the evaluate run used
    rows = sweep(job, store, swept, base, progress=False, targets=("surface_scores",))
    assert rows[0]["computed"] == 0 and rows[1]["failed"] == 0
    record = store.read_run(rows[1]["run_id"])
    ran = {e["node"] for e in record["executions"] if e["status"] in ("computed", "cutoff")}
    assert "discover_cycles" in ran and ran <= allowed, ran - allowed
    assert not any(e["status"] == "computed" for e in record["executions"] if e["node"] == "discover_cycles_global")
    again = sweep(job, store, swept, base, progress=False, targets=("surface_scores",))
    assert [r["computed"] for r in again] == [0, 0]
    assert [r["metrics"]["face_f1"] for r in again] == [r["metrics"]["face_f1"] for r in rows]


def test_a_built_real_variant_gets_its_section(evaluated, capsys):
    """A variant record named mrsketch47-real with the default settings stands in for the calibrated
    one: its section is the main run's scores (every artifact cached), not the build hint."""
    from s2s_graph.cli import main

    tmp, args = evaluated
    store = Store(str(tmp / "store"))
    store.write_bytes(store.path("datasets", "mrsketch47-real.json"),
                      json.dumps({"name": "mrsketch47-real", "seed": 0, "noise_scale": 1.0}).encode())
    try:
        assert main(args) == 0
        report = json.loads((tmp / "reports" / "report.json").read_text())
        section = report["real_variant"]
        assert section["built"] is True and section["n_sketches"] == len(SIX)
        assert section["summary"]["junction_f1"] == report["summary"]["junction_f1"]
        assert section["summary"]["baselines"]["poisson"] == report["summary"]["baselines"]["poisson"]
        assert store.read_run(section["run_id"])["summary"]["computed"] == 0
        # strokes as precise as the ink: the drawing's imprecision is below the inkWidth, so the
        # tolerance and the scores are the default ones
        loose = section["at_imprecision"]
        assert loose["junction_f1"] == section["summary"]["junction_f1"] and 0 <= loose["edge_f1"] <= 1
        assert 0 < loose["imprecision_median_m"] < 0.01
        text = (tmp / "reports" / "report.md").read_text()
        assert "## 7. Dataset variant mrsketch47-real" in text and "Not built in this store" not in text
        assert "tolerance of the drawing's imprecision" in text.split("## 7.")[1]
    finally:
        store.remove(store.path("datasets", "mrsketch47-real.json"))
