"""``s2s evaluate --identity`` on the session's six-sketch dataset and the CASSIE sample."""
from __future__ import annotations

import json

import pytest

from s2s_graph.cli import main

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
    if not (CASSIE / "sketch_history").is_dir():
        assert report["cassie_neatened"] is None
        pytest.skip(f"CASSIE sample absent at {CASSIE}")
    cassie = report["cassie_neatened"]
    assert len(cassie["sketches"]) == 3 and "CASSIE's neatened curves" in printed
    for r in cassie["sketches"]:
        assert 0.0 <= r["coverage"]["share_within"] <= 1.0 and r["coverage"]["n_samples"] > 0
    assert (out / "identity.md").read_text() == printed.rstrip("\n") + "\n"
