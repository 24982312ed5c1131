"""The two meta-estimators of the paper, each behind the robust standardisation, and their grids.

The paper names the models, the scaler and the 5-fold grid search but not the grid
("specified parameter values"); the grids are node parameters (see the nodes' docstrings).
"""
from __future__ import annotations

from typing import Any

from sklearn.ensemble import RandomForestClassifier
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import RobustScaler

MODELS: tuple[str, ...] = ("RF", "XGBRF")


def make_estimator(model: str, *, seed: int) -> Pipeline:
    """``RobustScaler(quantile_range=(5, 95))`` then the classifier, single-threaded.

    Parallelism comes from the grid search (threads), so every fit is deterministic in *seed*.
    """
    if model == "RF":
        clf: Any = RandomForestClassifier(random_state=seed, n_jobs=1)
    elif model == "XGBRF":
        from xgboost import XGBRFClassifier  # imported late: only the ablation study needs it

        clf = XGBRFClassifier(random_state=seed, n_jobs=1, tree_method="hist")
    else:
        raise ValueError(f"expected a model in {MODELS}, got {model!r}")
    return Pipeline([("scale", RobustScaler(quantile_range=(5.0, 95.0))), ("clf", clf)])


def param_grid(model: str, grids: dict[str, tuple[Any, ...]]) -> dict[str, list[Any]]:
    """The GridSearchCV grid of *model* from ``{"rf_n_estimators": (…), …}`` node parameters."""
    prefix = {"RF": "rf_", "XGBRF": "xgbrf_"}[model]
    grid = {}
    for key, values in grids.items():
        if key.startswith(prefix):
            if not values:
                raise ValueError(f"expected at least one value for {key}, got none")
            grid[f"clf__{key.removeprefix(prefix)}"] = list(values)
    return grid
