"""The evaluation report's markdown and plots from a small report (two sketches)."""
from __future__ import annotations

import pytest

from nodes.evaluation.evaluation_tables import evaluation_tables
from nodes.report.evaluation_markdown import evaluation_markdown
from nodes.report.evaluation_plots import evaluation_plots
from tests.nodes.evaluation.test_evaluation_tables import _inputs


@pytest.fixture
def report():
    tables = evaluation_tables(*_inputs(chamfers=(0.01, 0.02)))
    seconds = {"i": 0.5, "ii": 0.25, "iii": 1.0, "iv": 2.0}
    rows = [{**r, "seconds": seconds} for r in tables["sketches"]]
    summary = {"classification": tables["classification"], **{k: tables["means"][k] for k in (
        "shape_ari", "junction_f1", "edge_f1", "curve_deviation", "scribble_ari", "face_f1", "face_f1_global",
        "chamfer", "fscore_1pct")}}
    paper = {"scale": 3.2, "strokes": 28, "i": 4.4, "ii": 1.5, "iii": 1.5, "iv": 1.4}
    return {
        "dataset": {"name": "tiny", "seed": 0, "noise_scale": 1.0, "run_id": "R1", "store": "mem"},
        "summary": summary,
        "dataset_table": {"modes": [{"mode": "cube", "sketches": 1, "strokes": 10, "shape": 6, "scribble": 4,
                                     "noise": 0}], "sum": {"sketches": 1, "strokes": 10, "shape": 6, "scribble": 4,
                                                           "noise": 0}},
        "sketches": rows, "means": tables["means"], "by_mode": tables["by_mode"],
        "by_archetype": tables["by_archetype"], "paired": tables["paired"],
        "runtime": {"stages": {"i": ["stroke_features"], "ii": ["x"], "iii": ["y"], "iv": ["z"]},
                    "machine": {"cores": 2, "memory_gib": 24.0, "cpu": "x86_64", "system": "Linux", "python": "3.11"},
                    "paper_machine": "Apple M1", "note": "seconds as computed",
                    "sketches": [{"id": "S0", "paper": paper, "ours": {"scale": 2.0, "strokes": 10, **seconds},
                                  "ratio": {s: round(paper[s] / seconds[s], 1) for s in seconds}}]},
        "cassie": {"sketches": [{"sketch": "c1", "strokes": 4, "classified_shape": 3, "shape_share": 0.75,
                                 "curves": 2, "junctions": 1, "n_graph_junctions": 2, "junction_recall": 0.5,
                                 "node_recall": 1.0}]},
    }


def test_markdown_has_every_section_with_the_reports_figures(report):
    text = evaluation_markdown(report, classifier_tables="RELEVANCE-AND-ABLATION", plots=["a.png"])
    for heading in ("## 1. Dataset and classifier", "## 2. Per sketch and by group", "## 3. Baselines",
                    "## 4. Runtimes", "## 5. The CASSIE sample", "![a.png](a.png)"):
        assert heading in text
    assert "RELEVANCE-AND-ABLATION" in text
    assert "| chamfer | 0.0150 | <= 0.005 |" in text  # the mean of 0.01 and 0.02
    assert "| S0 | 3.2 / 2.0 | 28 / 10 | 4.4 / 0.50 (8.8×)" in text
    assert "| c1 | 4 | 3 (75 %) |" in text
    assert "Means by mode:" in text and "| cube | 1 |" in text


def test_summary_only_is_the_summary_table(report):
    text = evaluation_markdown(report, classifier_tables=None, plots=[], summary_only=True)
    assert "| shape_ari |" in text and "## 1." not in text


def test_missing_cassie_sample_is_said(report):
    report["cassie"] = None
    assert "The CASSIE sample was not found" in evaluation_markdown(report, classifier_tables=None, plots=[])


def test_plots_are_pngs_and_repeat_byte_for_byte(report):
    plots = evaluation_plots(report)
    assert set(plots) == {"scores_by_mode.png", "surfaces_vs_baselines.png", "chamfer_per_sketch.png",
                          "runtimes_vs_paper.png"}
    assert all(png.startswith(b"\x89PNG") for png in plots.values())
    assert evaluation_plots(report) == plots
    report["runtime"]["sketches"] = []
    assert "runtimes_vs_paper.png" not in evaluation_plots(report)
