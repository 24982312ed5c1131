"""Dataset means of the point-cloud baselines' surface scores."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

#: Scores averaged per method.
KEYS: tuple[str, ...] = ("chamfer", "fscore_1pct", "surface_precision", "surface_recall")


def baseline_scores(
    poisson: Mapping[str, Mapping[str, Any]],
    ball_pivoting: Mapping[str, Mapping[str, Any]],
    alpha_shape: Mapping[str, Mapping[str, Any]],
) -> dict[str, Any]:
    """Per method, the means over the sketches of :func:`~nodes.baselines.evaluate_baseline.evaluate_baseline`.

    Chamfer is averaged over the sketches where the method gave a surface; the others are
    counted in ``n_empty`` (their F-score, precision and recall count as 0).

    Parameters
    ----------
    poisson, ball_pivoting, alpha_shape : mapping of sketch id to dict
        Each method's evaluations (fan-in).

    Returns
    -------
    dict
        ``{"poisson": {"chamfer", "fscore_1pct", "surface_precision", "surface_recall",
        "n_empty", "n_sketches"}, "ball_pivoting": {…}, "alpha_shape": {…}, "sketches": [{"id",
        "poisson": {…}, …}…]}``.
    """
    tables = {"poisson": poisson, "ball_pivoting": ball_pivoting, "alpha_shape": alpha_shape}
    ids = sorted(poisson)
    if not ids:
        raise ValueError("expected at least one sketch evaluation, got none")
    for name, table in tables.items():
        if sorted(table) != ids:
            raise ValueError(f"expected {name} evaluations for the same sketches, got "
                             f"{sorted(set(table) ^ set(ids))} in only one of them")
    out: dict[str, Any] = {}
    for name, table in tables.items():
        rows = [table[i] for i in ids]
        summary: dict[str, Any] = {}
        for k in KEYS:
            values = [r[k] for r in rows if r[k] is not None]
            summary[k] = float(np.mean(values)) if values else None
        summary["n_empty"] = sum(r["chamfer"] is None for r in rows)
        summary["n_sketches"] = len(rows)
        out[name] = summary
    out["sketches"] = [{"id": i, **{name: dict(table[i]) for name, table in tables.items()}} for i in ids]
    return out
