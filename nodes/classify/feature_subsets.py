"""The ablation study's four feature subsets, from the relevance table."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

#: Subset names as in the report (the paper writes GEO∨STY and GEO∧STY).
SUBSETS: tuple[str, ...] = ("GEO|STY", "GEO", "STY", "GEO&STY")


def feature_subsets(relevance: Mapping[str, Any], *, order: tuple[str, ...] = ()) -> dict[str, tuple[str, ...]]:
    """GEO, STY, GEO∨STY and GEO∧STY over the features the significance test retained.

    The paper's definitions: GEO holds the features that involve geometry-related and no
    stylus-related properties (GEO and not STY); STY the reverse; GEO∨STY every retained
    feature; GEO∧STY those that need both.

    Parameters
    ----------
    relevance : dict
        Output of :func:`~nodes.classify.feature_significance.feature_significance`
        (``rows`` with ``feature``, ``geo``, ``sty``, ``significant``).
    order : tuple of str
        Column order for the subsets (e.g. the feature table's); default: the rows' order.

    Returns
    -------
    dict of str to tuple of str
        Keyed by :data:`SUBSETS`; a subset may be empty.
    """
    rows = relevance.get("rows") if isinstance(relevance, Mapping) else None
    if not isinstance(rows, list) or not rows:
        raise ValueError(f"expected a relevance table with rows, got {type(relevance).__name__}")
    kept = {r["feature"]: (bool(r["geo"]), bool(r["sty"])) for r in rows if r["significant"]}
    names = [f for f in order if f in kept] + [f for f in kept if f not in order]
    return {
        "GEO|STY": tuple(f for f in names if kept[f][0] or kept[f][1]),
        "GEO": tuple(f for f in names if kept[f][0] and not kept[f][1]),
        "STY": tuple(f for f in names if kept[f][1] and not kept[f][0]),
        "GEO&STY": tuple(f for f in names if kept[f][0] and kept[f][1]),
    }
