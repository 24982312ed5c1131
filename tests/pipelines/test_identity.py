"""``s2s evaluate --identity`` on the session's six-sketch dataset and the CASSIE sample."""
from __future__ import annotations

import json

import pytest

from nodes.identity.unit_cases import UNIT_CASES
from pipelines.dataset_variants import stored_artifact
from pipelines.identity import unit_job
from s2s_graph.cli import main
from s2s_graph.executor import Scheduler, run
from s2s_graph.store import Store

from .conftest import CASSIE, SIX


def test_identity_suite_reproduces_exact_edges_and_reads_neatened_cassie(evaluated, capsys):
    tmp, args = evaluated
    out = tmp / "identity"
    argv = [a for a in args if a not in ("--json",)]
    argv[argv.index("-o") + 1] = str(out)
    assert main([*argv, "--identity"]) == 0
    printed = capsys.readouterr().out
    report = json.loads((out / "identity.json").read_text())
    exact = report["exact_edges"]
    assert [r["id"] for r in exact["sketches"]] == sorted(SIX)
    for r in exact["sketches"]:  # a clean network comes back as itself
        assert r["cluster_ari"] == 1.0 and r["n_curves"] == r["n_gt_edges"] and r["n_nodes"] == r["n_gt_vertices"], r
        assert r["junction_f1"] >= 0.98 and r["edge_f1"] >= 0.98, r
    assert "GT edges drawn as exact strokes (6 sketches)" in printed
    unit = report["unit_cases"]  # the hand-made cases come back as themselves too
    assert unit["n_passed"] == unit["n_cases"] == len(UNIT_CASES), [c for c in unit["cases"] if not c["passed"]]
    assert f"hand-made clean networks ({len(UNIT_CASES)} of {len(UNIT_CASES)} pass)" in printed
    if not (CASSIE / "sketch_history").is_dir():
        assert report["cassie_neatened"] is None
        pytest.skip(f"CASSIE sample absent at {CASSIE}")
    cassie = report["cassie_neatened"]
    assert len(cassie["sketches"]) == 3 and "CASSIE's neatened curves" in printed
    for r in cassie["sketches"]:
        assert 0.0 <= r["coverage"]["share_within"] <= 1.0 and r["coverage"]["n_samples"] > 0
    assert (out / "identity.md").read_text() == printed.rstrip("\n") + "\n"


def test_the_unit_job_checks_every_hand_made_case_and_caches_them(tmp_path):
    store = Store(str(tmp_path / "store"))
    record = run(unit_job(), store, {}, scheduler=Scheduler("sync"), progress=False)
    table = stored_artifact(store, record, "*", "unit_cases")
    assert [c["case"] for c in table["cases"]] == list(UNIT_CASES)
    for case in table["cases"]:
        assert case["passed"], case
    closed = {c["case"]: c["found"]["closed"] for c in table["cases"]}
    assert closed["circle"] == closed["rounded_rectangle"] == 1 and closed["spiral"] == 0
    again = run(unit_job(), store, {"items": {"cases": ["circle"]}}, scheduler=Scheduler("sync"), progress=False)
    assert again["summary"]["computed"] == 1 and again["summary"]["by_node"]["unit_case_table"]["computed"] == 1
