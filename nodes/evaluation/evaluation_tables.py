"""One table of every stage's scores per sketch, with dataset means and means by mode and archetype."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

#: Per-sketch columns: report name -> (source, key in that source's per-sketch row).
COLUMNS: dict[str, tuple[str, str]] = {
    "accuracy": ("classification", "accuracy"),
    "precision": ("classification", "precision"),
    "recall": ("classification", "recall"),
    "shape_ari": ("network", "cluster_ari"),
    "junction_f1": ("network", "junction_f1"),
    "edge_f1": ("network", "edge_f1"),
    "curve_deviation": ("network", "curve_deviation"),
    "scribble_ari": ("surface", "scribble_ari"),
    "face_f1": ("surface", "face_f1"),
    "face_f1_global": ("global_surface", "face_f1"),
    "chamfer": ("surface", "chamfer"),
    "fscore_1pct": ("surface", "fscore_1pct"),
    "chamfer_global": ("global_surface", "chamfer"),
    "fscore_1pct_global": ("global_surface", "fscore_1pct"),
    "poisson_chamfer": ("poisson", "chamfer"),
    "poisson_fscore_1pct": ("poisson", "fscore_1pct"),
    "ball_pivoting_chamfer": ("ball_pivoting", "chamfer"),
    "ball_pivoting_fscore_1pct": ("ball_pivoting", "fscore_1pct"),
    "alpha_shape_chamfer": ("alpha_shape", "chamfer"),
    "alpha_shape_fscore_1pct": ("alpha_shape", "fscore_1pct"),
}
#: The surfaces compared on Chamfer and F-score: ours and the baselines (column prefix).
SURFACES: dict[str, str] = {"ours": "", "global_cycles": "", "poisson": "poisson_", "ball_pivoting": "ball_pivoting_",
                            "alpha_shape": "alpha_shape_"}


def evaluation_tables(
    counts: Mapping[str, Mapping[str, Any]],
    classification: Mapping[str, Any],
    network: Mapping[str, Mapping[str, Any]],
    surface: Mapping[str, Mapping[str, Any]],
    global_surface: Mapping[str, Mapping[str, Any]],
    poisson: Mapping[str, Mapping[str, Any]],
    ball_pivoting: Mapping[str, Mapping[str, Any]],
    alpha_shape: Mapping[str, Mapping[str, Any]],
) -> dict[str, Any]:
    """Per-sketch scores of every stage, their means overall, by mode and by archetype.

    A mean is over the sketches where the score is defined (finite, not None): Chamfer is
    undefined for a sketch without any surface (its F-score is 0), as in
    :func:`~nodes.surface.surface_scores.surface_scores`. ``paired`` compares our surface with
    each other one on the sketches where both have a surface.

    Parameters
    ----------
    counts : mapping of sketch id to dict
        :func:`~nodes.dataset.sketch_counts.sketch_counts` (id, mode, archetype, strokes, scale).
    classification : dict
        :func:`~nodes.classify.classification_scores.classification_scores` (dataset level,
        with per-sketch rows).
    network, surface, global_surface : mapping of sketch id to dict
        ``evaluate_network``, ``evaluate_surface`` of our patches and of the global-cycle patches.
    poisson, ball_pivoting, alpha_shape : mapping of sketch id to dict
        ``evaluate_baseline`` of each point-cloud surface.

    Returns
    -------
    dict
        ``{"columns", "sketches": [{"id", "mode", "archetype", "strokes", "scale", <column>…}…],
        "means": {<column>: float | None}, "by_mode": {mode: {"n", "sketches", "means"}},
        "by_archetype": {…}, "classification": {"accuracy", "precision", "recall", "n"} (pooled
        over strokes), "paired": {surface: {"n", "chamfer", "chamfer_ours", "fscore_1pct",
        "fscore_1pct_ours"}}, "n_sketches"}``; fractions in [0, 1], Chamfer as a fraction of
        the GT diagonal, curve deviation in inkWidths.

    Raises
    ------
    ValueError
        Inputs over different sketches, or a row without one of the scores it should carry.
    """
    ids = sorted(counts)
    if not ids:
        raise ValueError("expected at least one sketch, got none")
    per_source: dict[str, Mapping[str, Mapping[str, Any]]] = {
        "classification": {r["id"]: r for r in classification["sketches"]}, "network": network, "surface": surface,
        "global_surface": global_surface, "poisson": poisson, "ball_pivoting": ball_pivoting,
        "alpha_shape": alpha_shape,
    }
    for name, table in per_source.items():
        if set(table) != set(ids):
            raise ValueError(f"expected {name} scores for the {len(ids)} sketches of the counts, got "
                             f"{sorted(set(table) ^ set(ids))[:5]} in only one of them")
    rows = []
    for i in ids:
        row: dict[str, Any] = {k: counts[i].get(k) for k in ("id", "mode", "archetype", "strokes", "scale")}
        for column, (source, key) in COLUMNS.items():
            if key not in per_source[source][i]:
                raise ValueError(f"sketch {i}: expected '{key}' in its {source} scores, got keys "
                                 f"{sorted(per_source[source][i])[:8]}")
            value = per_source[source][i][key]
            row[column] = None if value is None or not np.isfinite(value) else float(value)
        rows.append(row)
    return {
        "columns": list(COLUMNS), "sketches": rows, "means": _means(rows), "n_sketches": len(rows),
        "by_mode": _groups(rows, "mode"), "by_archetype": _groups(rows, "archetype"),
        "classification": {k: classification[k] for k in ("accuracy", "precision", "recall", "n")},
        "paired": _paired(rows),
    }


def _mean(values: list[float | None]) -> float | None:
    defined = [v for v in values if v is not None]
    return float(np.mean(defined)) if defined else None


def _means(rows: list[dict[str, Any]]) -> dict[str, float | None]:
    return {c: _mean([r[c] for r in rows]) for c in COLUMNS}


def _groups(rows: list[dict[str, Any]], key: str) -> dict[str, dict[str, Any]]:
    groups: dict[str, list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault(str(r[key]), []).append(r)
    return {g: {"n": len(members), "sketches": [r["id"] for r in members], "means": _means(members)}
            for g, members in sorted(groups.items())}


def _paired(rows: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Ours against each other surface on the sketches where both have one (Chamfer defined)."""
    out = {}
    for name, prefix in SURFACES.items():
        if name == "ours":
            continue
        suffix = "_global" if name == "global_cycles" else ""
        chamfer, fscore = f"{prefix}chamfer{suffix}", f"{prefix}fscore_1pct{suffix}"
        both = [r for r in rows if r["chamfer"] is not None and r[chamfer] is not None]
        out[name] = {"n": len(both), "chamfer": _mean([r[chamfer] for r in both]),
                     "chamfer_ours": _mean([r["chamfer"] for r in both]),
                     "fscore_1pct": _mean([r[fscore] for r in both]),
                     "fscore_1pct_ours": _mean([r["fscore_1pct"] for r in both]),
                     "ours_lower_chamfer": int(sum(r["chamfer"] < r[chamfer] for r in both))}
    return out
