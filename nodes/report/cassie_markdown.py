"""The CASSIE structure scores (nodes, segments, patches) as a markdown table."""
from __future__ import annotations

from typing import Any

#: (group, row key of our count, row key of CASSIE's count).
GROUPS: tuple[tuple[str, str, str], ...] = (("node", "n_nodes", "n_graph_nodes"),
                                            ("segment", "n_chains", "n_graph_segments"),
                                            ("patch", "n_patches", "n_graph_patches"))
PLURAL = {"node": "nodes", "segment": "segments", "patch": "patches"}
MEASURES = ("precision", "recall", "f1")


def _cell(precision: float | None, recall: float | None, f1: float | None) -> str:
    if f1 is None or precision is None or recall is None:
        return "–"
    return f"{precision:.3f} / {recall:.3f} / **{f1:.3f}**"


def cassie_markdown(summary: dict[str, Any]) -> str:
    """One row per sketch with node, segment and patch precision / recall / F1, and their means.

    Parameters
    ----------
    summary : dict
        ``sketches``: rows with ``sketch``, ``strokes``, ``curves`` and, per group of
        :data:`GROUPS`, ``<group>_precision`` / ``_recall`` / ``_f1`` and the two counts
        (None where not scored); ``mean``: the ``<group>_<measure>`` means;
        ``n_with_graph`` and ``n_patch_system``.

    Returns
    -------
    str
        A markdown table (no trailing newline); "–" where a sketch has no such score.
    """
    header = ["sketch", "strokes", "curves", *(f"{PLURAL[g]} P / R / **F1** (ours, CASSIE's)" for g, _, _ in GROUPS)]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in summary["sketches"]:
        cells = []
        for g, ours, theirs in GROUPS:
            cell = _cell(*(r.get(f"{g}_{m}") for m in MEASURES))
            cells.append(cell if cell == "–" else f"{cell} ({r[ours]}, {r[theirs]})")
        lines.append(f"| {r['sketch']} | {r['strokes']} | {r['curves']} | " + " | ".join(cells) + " |")
    mean = summary["mean"]
    label = f"**mean** ({summary['n_with_graph']} with a graph; patches: {summary['n_patch_system']} Patch sketches)"
    lines.append(f"| {label} | | | " + " | ".join(_cell(*(mean.get(f"{g}_{m}") for m in MEASURES))
                                                 for g, _, _ in GROUPS) + " |")
    return "\n".join(lines)
