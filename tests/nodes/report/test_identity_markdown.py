from __future__ import annotations

from nodes.report.identity_markdown import identity_markdown

ROW = {"id": "P01_01", "cluster_ari": 1.0, "junction_f1": 1.0, "edge_f1": 0.5, "curve_deviation": 0.25,
       "curve_deviation_max": 1.5, "n_gt_edges": 4, "n_curves": 5, "n_gt_vertices": 4, "n_nodes": 4}
EXACT = {"dataset": "mrsketch47", "n_sketches": 1, "sketches": [ROW],
         "mean": {"cluster_ari": 1.0, "junction_f1": 1.0, "edge_f1": 0.5, "curve_deviation": 0.25,
                  "curve_deviation_max": 1.5}}
SCORES = {f"{g}_{m}": 0.5 for g in ("node", "segment") for m in ("precision", "recall", "f1")}
CASSIE = {"directory": "cassie-tuning", "mean": {**SCORES, "patch_precision": None, "patch_recall": None,
                                                 "patch_f1": None, "share_within": 0.9, "max_distance": 0.03},
          "sketches": [{"sketch": "01-1-1", **SCORES, "patch_f1": None,
                        "coverage": {"share_within": 0.9, "max_distance": 0.03}}]}


def test_both_sets_as_tables():
    text = identity_markdown({"exact_edges": EXACT, "cassie_neatened": CASSIE})
    assert "| P01_01 | 4 / 5 | 4 / 4 | 1.000 | 1.000 | 0.500 | 0.250 / 1.50 |" in text
    assert "| 01-1-1 | 0.500 / 0.500 / 0.500 | 0.500 / 0.500 / 0.500 | – | 0.900 | 3.0 |" in text
    assert text.endswith("| 0.900 | 3.0 (max) |\n")


def test_without_cassie_says_so():
    text = identity_markdown({"exact_edges": EXACT, "cassie_neatened": None})
    assert text.endswith("CASSIE tuning set absent: no neatened-curves identity set.\n")


def _case(name: str, passed: bool, deviation: float) -> dict:
    found = {"curves": 1, "junctions": 0, "free_ends": 0 if passed else 2, "closed": 1 if passed else 0}
    return {"case": name, "width": 0.01, "expected": {"curves": 1, "junctions": 0, "free_ends": 0}, "found": found,
            "control_points": [9], "deviation": deviation, "deviation_of_input": deviation,
            "deviation_of_curves": 0.1, "max_deviation": 0.5,
            "checks": {"curves": True, "junctions": True, "free_ends": passed, "deviation": deviation <= 0.5},
            "passed": passed and deviation <= 0.5}


def test_the_hand_made_cases_come_first_one_section_each():
    unit = {"n_cases": 2, "n_passed": 1, "cases": [_case("circle", True, 0.3), _case("spiral", False, 8.04)]}
    text = identity_markdown({"unit_cases": unit, "exact_edges": EXACT, "cassie_neatened": None})
    assert text.startswith("## Identity: hand-made clean networks (1 of 2 pass)\n\n### circle: pass\n")
    assert "| free ends | 0 | 0 | pass |" in text and "| free ends | 0 | 2 | **fail** |" in text
    assert "### spiral: **fail**" in text and "| largest deviation, widths | ≤ 0.50 | 8.04 | **fail** |" in text
    assert "Closed curves: 1; control points per curve: 9;" in text
    assert text.index("### spiral") < text.index("## Identity: mrsketch47's GT edges")
