"""Gather the ablation study's configurations into the paper's Table 3."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .feature_subsets import feature_subsets
from .training_set import TrainingSet


def ablation_table(data: TrainingSet, relevance: Mapping[str, Any],
                   results: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    """Rows, configurations and splits of every configuration, in the listing's order.

    Parameters
    ----------
    data : TrainingSet
        The dataset's labelled strokes.
    relevance : dict
        The relevance table (for the subsets' features).
    results : dict of str to dict
        :func:`~nodes.classify.ablation_configuration.ablation_configuration` of every element
        of :func:`~nodes.classify.ablation_configurations.ablation_configurations`.

    Returns
    -------
    dict
        ``{"rows": [{"protocol", "model", "subset", "split", "accuracy", "precision",
        "recall", "n"}, …], "configs": [{"protocol", "model", "subset", "features",
        "best_params", "cv_accuracy", "n_train", "n_test"}, …], "subsets": {...},
        "splits": {protocol: {"n_train", "n_test", "test_sketches"}},
        "seed", "training_hash"}``; fractions in [0, 1].

    Raises
    ------
    ValueError
        No results, or results of different seeds.
    """
    seeds = sorted({r["seed"] for r in results.values()})
    if len(seeds) != 1:
        raise ValueError(f"expected results of one seed, got seeds {seeds}")
    splits: dict[str, Any] = {}
    for r in results.values():
        splits.setdefault(r["protocol"], r["split"])
    subsets = feature_subsets(relevance, order=data.names)
    return {"rows": [row for r in results.values() for row in r["rows"]],
            "configs": [r["config"] for r in results.values() if r["config"] is not None],
            "subsets": {k: list(v) for k, v in subsets.items()}, "splits": splits, "seed": seeds[0],
            "training_hash": data.content_hash}
