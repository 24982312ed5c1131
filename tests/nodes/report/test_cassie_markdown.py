"""The CASSIE structure table: one row per sketch, "–" where a score is undefined, the means."""
from __future__ import annotations

from nodes.report.cassie_markdown import cassie_markdown

NONE = {f"{g}_{m}": None for g in ("node", "segment", "patch") for m in ("precision", "recall", "f1")}


def test_rows_means_and_missing_scores():
    scored = {**NONE, "node_precision": 0.5, "node_recall": 1.0, "node_f1": 2 / 3, "n_nodes": 6, "n_graph_nodes": 3,
              "segment_precision": 0.25, "segment_recall": 0.5, "segment_f1": 1 / 3, "n_chains": 8,
              "n_graph_segments": 4}
    summary = {"sketches": [{"sketch": "a", "strokes": 5, "curves": 7, **scored},
                            {"sketch": "b", "strokes": 2, "curves": 1, **NONE}],
               "mean": {**NONE, "node_precision": 0.5, "node_recall": 1.0, "node_f1": 2 / 3},
               "n_with_graph": 1, "n_patch_system": 0}
    lines = cassie_markdown(summary).splitlines()
    assert lines[0].startswith("| sketch | strokes | curves | nodes P / R / **F1** (ours, CASSIE's) |")
    assert lines[2] == "| a | 5 | 7 | 0.500 / 1.000 / **0.667** (6, 3) | 0.250 / 0.500 / **0.333** (8, 4) | – |"
    assert lines[3] == "| b | 2 | 1 | – | – | – |"
    assert lines[4] == ("| **mean** (1 with a graph; patches: 0 Patch sketches) | | | 0.500 / 1.000 / **0.667** "
                        "| – | – |")
