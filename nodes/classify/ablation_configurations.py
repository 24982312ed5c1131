"""The ablation study's configurations, one element each, for the engine to fan out."""
from __future__ import annotations

from typing import Any

from s2s_graph.constraints import Annotated, Interval, NonEmpty, Options, check_parameters

from ._estimators import MODELS, param_grid
from .feature_subsets import SUBSETS

#: ``stroke_split``: the paper's stratified random split of strokes; ``sketch_split``: whole
#: sketches held out (stricter, not in the paper): no sketch has strokes in both sets.
PROTOCOLS: tuple[str, ...] = ("stroke_split", "sketch_split")


def ablation_configurations(
    *,
    protocols: Annotated[tuple[str, ...], NonEmpty(), Options(PROTOCOLS)] = PROTOCOLS,
    models: Annotated[tuple[str, ...], NonEmpty(), Options(MODELS)] = MODELS,
    rf_n_estimators: Annotated[tuple[int, ...], NonEmpty(), Interval(1)] = (100, 300),
    rf_min_samples_leaf: Annotated[tuple[int, ...], NonEmpty(), Interval(1)] = (1, 3),
    xgbrf_n_estimators: Annotated[tuple[int, ...], NonEmpty(), Interval(1)] = (100, 300),
    xgbrf_max_depth: Annotated[tuple[int, ...], NonEmpty(), Interval(1)] = (6, 12),
) -> dict[str, dict[str, Any]]:
    """Every (protocol, model, subset) configuration of the paper's Table 3, with its model's grid.

    Each element carries only its own model's grid, so changing one model's grid changes
    only that model's configurations.

    Parameters
    ----------
    protocols, models : tuple of str
        Which of :data:`PROTOCOLS` and ``("RF", "XGBRF")`` to run.
    rf_n_estimators, rf_min_samples_leaf : tuple of int
        Random Forest grid (the paper does not publish its grid).
    xgbrf_n_estimators, xgbrf_max_depth : tuple of int
        XGBRFClassifier grid (``n_estimators`` is its number of parallel trees).

    Returns
    -------
    dict
        ``{"stroke_split RF GEO": {"protocol", "model", "subset", "grid"}, …}`` in the order
        protocol, model, subset (:data:`~nodes.classify.feature_subsets.SUBSETS`).

    Examples
    --------
    >>> configs = ablation_configurations(protocols=("sketch_split",), models=("RF",), rf_n_estimators=(10,))
    >>> list(configs)[:2], configs["sketch_split RF GEO"]["grid"]
    (['sketch_split RF GEO|STY', 'sketch_split RF GEO'], {'clf__n_estimators': [10], 'clf__min_samples_leaf': [1, 3]})
    """
    check_parameters(ablation_configurations, locals())
    grids = {"rf_n_estimators": rf_n_estimators, "rf_min_samples_leaf": rf_min_samples_leaf,
             "xgbrf_n_estimators": xgbrf_n_estimators, "xgbrf_max_depth": xgbrf_max_depth}
    return {
        f"{protocol} {model} {subset}": {"protocol": protocol, "model": model, "subset": subset,
                                         "grid": param_grid(model, grids)}
        for protocol in protocols for model in models for subset in SUBSETS
    }
