"""The surfacing stages run on a few dataset sketches and are scored against the ground truth
(the dataset-wide figures go in the notes; targets are issue 6's, not asserted here)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from nodes.surface.evaluate_surface import evaluate_surface
from nodes.surface.surface_scores import MEAN_KEYS

from .conftest import RECONSTRUCTED, SIX, SIX_SETS, artifact

pytestmark = pytest.mark.slow


def _scores(store, record):
    from nodes.surface.surface_scores import surface_scores

    names = ("surface_evaluation", "global_surface_evaluation", "flat_surface_evaluation")
    return surface_scores(*({i: artifact(store, record, i, n) for i in RECONSTRUCTED} for n in names))


def test_the_reconstructed_sketches_get_scored_surfaces(built):
    store, record = built
    scores = _scores(store, record)
    assert scores["n_sketches"] == len(RECONSTRUCTED) and scores["n_empty"] == 0
    for k in MEAN_KEYS:
        values = [r[k] for r in scores["sketches"]]
        assert all(v is not None and 0 <= v <= 1 for v in values), k
        assert scores[k] == pytest.approx(np.mean(values)), k  # the mean of the per-sketch rows
    patches = artifact(store, record, "P09_04", "patches")
    assert patches.n_patches > 0 and patches.triangles.max() < len(patches.vertices)


def test_a_surface_score_recomputed_from_the_artifacts_matches(built):
    store, record = built
    row = next(r for r in _scores(store, record)["sketches"] if r["id"] == "P03_02")
    again = evaluate_surface(artifact(store, record, "P03_02", "patches"),
                             artifact(store, record, "P03_02", "scribble_clusters"),
                             artifact(store, record, "P03_02", "sketch"))
    assert again["face_f1"] == row["face_f1"] and again["chamfer"] == row["chamfer"]


def test_sketch_without_scribbles_uses_the_global_cycles(built):
    from nodes.surface.select_face_cycles import select_face_cycles

    store, record = built
    clusters = artifact(store, record, "P09_04", "scribble_clusters")
    guided, glob = (artifact(store, record, "P09_04", n) for n in ("scribble_cycles", "global_cycles"))
    assert artifact(store, record, "P09_04", "face_cycles").method == "scribble"
    empty = type(clusters)(stroke_id=clusters.stroke_id[:0], stroke_index=clusters.stroke_index[:0],
                           cluster=clusters.cluster[:0], n_clusters=0, eps=clusters.eps, eps_source="given",
                           pairs=clusters.pairs[:0], scores=clusters.scores[:0], n_candidates=0)
    assert select_face_cycles(guided, glob, empty).method == "global"


def test_surface_report_cli_prints_the_tables(evaluated, capsys):
    from s2s_graph.cli import main

    tmp, _ = evaluated
    base = ["surface", "report", "--store", str(tmp / "store"), "--scheduler", "sync", "--quiet", *SIX_SETS]
    assert main(base) == 0
    out = capsys.readouterr().out
    assert "| Scribble-guided |" in out and "| P02_03 |" in out and "Openings or non-manifold" in out
    assert main([*base, "--json"]) == 0
    scores = json.loads(capsys.readouterr().out)
    assert scores["n_sketches"] == len(SIX) and 0 <= scores["face_f1_global"] <= 1
