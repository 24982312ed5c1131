"""The CASSIE sketches' rows and their mean node, segment and patch scores."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

#: Means over the sketches with a sketch graph.
GRAPH_MEANS = ("junction_recall", "junction_recall_any_node", "node_precision", "node_recall", "node_f1",
               "segment_precision", "segment_recall", "segment_f1")
#: Means over the Patch-system sketches.
PATCH_MEANS = ("patch_precision", "patch_recall", "patch_f1")


def cassie_scores(rows: Mapping[str, dict[str, Any]], structure: Mapping[str, dict[str, Any]]) -> dict[str, Any]:
    """Gather the per-sketch rows and their means.

    Parameters
    ----------
    rows : mapping of sketch id to its row
        :func:`~nodes.cassie.evaluate_cassie.evaluate_cassie` of each sketch.
    structure : mapping of sketch id to its scores
        :func:`~nodes.cassie.evaluate_cassie_structure.evaluate_cassie_structure` of each
        sketch (the same ids as *rows*).

    Returns
    -------
    dict
        ``sketches`` (each sketch's row merged with its structure scores, by id),
        ``n_sketches``, ``n_with_graph``, ``n_patch_system``, and the means of
        :data:`GRAPH_MEANS` over the sketches with a graph and of :data:`PATCH_MEANS` over the
        Patch-system sketches (None without any).

    Raises
    ------
    ValueError
        *rows* and *structure* of different sketches.
    """
    if set(rows) != set(structure):
        raise ValueError(f"expected structure scores of the same sketches as the rows, got "
                         f"{sorted(set(rows) ^ set(structure))} in only one of them")
    ordered = [{**rows[k], **structure[k]} for k in sorted(rows)]
    with_graph = [r for r in ordered if r.get("node_f1") is not None and "junction_recall" in r]
    patch_system = [r for r in ordered if r.get("patch_f1") is not None]

    def mean(group: list[dict[str, Any]], key: str) -> float | None:
        return float(np.mean([r[key] for r in group])) if group else None

    return {"sketches": ordered, "n_sketches": len(ordered), "n_with_graph": len(with_graph),
            "n_patch_system": len(patch_system), **{k: mean(with_graph, k) for k in GRAPH_MEANS},
            **{k: mean(patch_system, k) for k in PATCH_MEANS}}
