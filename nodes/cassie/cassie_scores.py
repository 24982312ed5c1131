"""The CASSIE sample's rows and its mean junction recall."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np


def cassie_scores(rows: Mapping[str, dict[str, Any]]) -> dict[str, Any]:
    """Gather the per-sketch rows of :func:`~nodes.cassie.evaluate_cassie.evaluate_cassie`.

    Parameters
    ----------
    rows : mapping of sketch id to its row

    Returns
    -------
    dict
        ``sketches`` (the rows, by id), ``n_sketches``, ``junction_recall`` and
        ``node_recall`` (means over the sketches with a graph; None without any).
    """
    ordered = [rows[k] for k in sorted(rows)]
    with_graph = [r for r in ordered if "junction_recall" in r]

    def mean(key: str) -> float | None:
        return float(np.mean([r[key] for r in with_graph])) if with_graph else None

    return {"sketches": ordered, "n_sketches": len(ordered), "n_with_graph": len(with_graph),
            "junction_recall": mean("junction_recall"), "node_recall": mean("node_recall")}
