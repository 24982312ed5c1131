"""Dataset means of the curve network's ground-truth scores."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

#: The scores averaged over sketches (see :func:`~nodes.network.evaluate_network.evaluate_network`).
MEAN_KEYS: tuple[str, ...] = ("cluster_ari", "cluster_purity", "piece_ari", "piece_purity", "junction_precision",
                              "junction_recall", "junction_f1",
                              "edge_precision", "edge_recall", "edge_f1", "curve_deviation",
                              "curve_deviation_ink")


def network_scores(evaluations: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    """Mean of every score over the sketches, plus the per-sketch rows.

    Parameters
    ----------
    evaluations : mapping of sketch id to dict
        Each sketch's :func:`~nodes.network.evaluate_network.evaluate_network` output (fan-in).

    Returns
    -------
    dict
        ``{<score>: mean over sketches, …, "sketches": [{"id", <scores>…}…], "n_sketches"}``;
        fractions in [0, 1], ``curve_deviation`` in curve widths (inkWidths unless the strokes
        carried a larger working width), ``curve_deviation_ink`` in median inkWidths.
    """
    if not evaluations:
        raise ValueError("expected at least one sketch evaluation, got none")
    rows = [{"id": k, **dict(evaluations[k])} for k in sorted(evaluations)]
    missing = [k for k in MEAN_KEYS if any(k not in r for r in rows)]
    if missing:
        raise ValueError(f"expected scores {list(MEAN_KEYS)} in every evaluation, got none for {missing}")
    means = {k: float(np.mean([r[k] for r in rows])) for k in MEAN_KEYS}
    return {**means, "n_sketches": len(rows), "sketches": rows}
