"""The paper's ablation study: 2 meta-estimators × 4 feature subsets, under two protocols."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from joblib import parallel_config
from sklearn.metrics import accuracy_score, precision_score, recall_score
from sklearn.model_selection import GridSearchCV, GroupKFold, GroupShuffleSplit, StratifiedKFold, train_test_split

from nodes.sketch.model import SHAPE

from ._estimators import MODELS, make_estimator, param_grid
from .feature_subsets import SUBSETS, feature_subsets
from .training_set import TrainingSet

#: ``stroke_split``: the paper's stratified random split of strokes; ``sketch_split``: whole
#: sketches held out (stricter, not in the paper): no sketch has strokes in both sets.
PROTOCOLS: tuple[str, ...] = ("stroke_split", "sketch_split")


def ablation_study(
    data: TrainingSet,
    relevance: Mapping[str, Any],
    *,
    protocols: tuple[str, ...] = PROTOCOLS,
    models: tuple[str, ...] = MODELS,
    test_size: float = 0.2,
    cv_folds: int = 5,
    seed: int = 0,
    n_jobs: int = 2,
    rf_n_estimators: tuple[int, ...] = (100, 300),
    rf_min_samples_leaf: tuple[int, ...] = (1, 3),
    xgbrf_n_estimators: tuple[int, ...] = (100, 300),
    xgbrf_max_depth: tuple[int, ...] = (6, 12),
) -> dict[str, Any]:
    """Train and test every (protocol, model, subset) configuration; the paper's Table 3.

    Each configuration: robust standardisation on the 5th–95th percentiles, a grid search
    with *cv_folds*-fold cross-validation on the training split (stratified folds of strokes,
    or grouped folds of sketches under ``sketch_split``), a refit with the best parameters
    on the whole training split, then accuracy, precision and recall (Shape positive) on the
    training and the test split. All subsets of a protocol share one split; rows with a
    missing value in a subset's features are left out of that subset.

    Parameters
    ----------
    data : TrainingSet
        The dataset's labelled strokes.
    relevance : dict
        The relevance table (its ``significant`` flags choose the retained features).
    protocols, models : tuple of str
        Which of :data:`PROTOCOLS` and ``("RF", "XGBRF")`` to run.
    test_size : float
        Test share: of strokes (``stroke_split``) or of sketches (``sketch_split``).
    cv_folds : int
        Folds of the grid search (paper: 5).
    seed : int
        Seed of the splits, the folds and the estimators.
    n_jobs : int
        Threads of the grid search (results do not depend on it).
    rf_n_estimators, rf_min_samples_leaf : tuple of int
        Random Forest grid (the paper does not publish its grid).
    xgbrf_n_estimators, xgbrf_max_depth : tuple of int
        XGBRFClassifier grid (``n_estimators`` is its number of parallel trees).

    Returns
    -------
    dict
        ``{"rows": [{"protocol", "model", "subset", "split", "accuracy", "precision",
        "recall", "n"}, …], "configs": [{"protocol", "model", "subset", "features",
        "best_params", "cv_accuracy", "n_train", "n_test"}, …], "subsets": {...},
        "splits": {protocol: {"train_sketches", "test_sketches", "n_train", "n_test"}}}``;
        fractions in [0, 1].
    """
    unknown = [p for p in protocols if p not in PROTOCOLS] + [m for m in models if m not in MODELS]
    if unknown or not protocols or not models:
        raise ValueError(f"expected protocols from {PROTOCOLS} and models from {MODELS}, got {protocols}, {models}")
    if not 0 < test_size < 1:
        raise ValueError(f"expected 0 < test_size < 1, got {test_size}")
    if cv_folds < 2 or n_jobs < 1:
        raise ValueError(f"expected cv_folds >= 2 and n_jobs >= 1, got {cv_folds} and {n_jobs}")
    grids = {"rf_n_estimators": rf_n_estimators, "rf_min_samples_leaf": rf_min_samples_leaf,
             "xgbrf_n_estimators": xgbrf_n_estimators, "xgbrf_max_depth": xgbrf_max_depth}
    subsets = feature_subsets(relevance, order=data.names)
    rows: list[dict[str, Any]] = []
    configs: list[dict[str, Any]] = []
    splits: dict[str, Any] = {}
    for protocol in protocols:
        train, test = _split(data, protocol, test_size, seed)
        splits[protocol] = {
            "n_train": int(len(train)), "n_test": int(len(test)),
            "test_sketches": sorted({data.sketches[i] for i in data.sketch[test]}),
        }
        for model in models:
            for subset in SUBSETS:
                features = subsets[subset]
                if not features:
                    continue
                X = data.columns(features)
                complete = np.isfinite(X).all(axis=1)
                tr, te = train[complete[train]], test[complete[test]]
                search = GridSearchCV(make_estimator(model, seed=seed), param_grid(model, grids),
                                      cv=_folds(protocol, cv_folds, seed), scoring="accuracy", refit=True)
                with parallel_config(backend="threading", n_jobs=n_jobs):
                    if protocol == "sketch_split":
                        search.fit(X[tr], data.label[tr], groups=data.sketch[tr])
                    else:
                        search.fit(X[tr], data.label[tr])
                for split, idx in (("train", tr), ("test", te)):
                    rows.append({"protocol": protocol, "model": model, "subset": subset, "split": split,
                                 **_scores(data.label[idx], search.predict(X[idx])), "n": int(len(idx))})
                configs.append({
                    "protocol": protocol, "model": model, "subset": subset, "features": list(features),
                    "best_params": {k.removeprefix("clf__"): v for k, v in search.best_params_.items()},
                    "cv_accuracy": float(search.best_score_), "n_train": int(len(tr)), "n_test": int(len(te)),
                })
    return {"rows": rows, "configs": configs, "subsets": {k: list(v) for k, v in subsets.items()},
            "splits": splits, "seed": seed, "training_hash": data.content_hash}


def _split(data: TrainingSet, protocol: str, test_size: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    index = np.arange(data.n_strokes)
    if protocol == "stroke_split":
        train, test = train_test_split(index, test_size=test_size, stratify=data.label, random_state=seed)
        return np.sort(train), np.sort(test)
    splitter = GroupShuffleSplit(n_splits=1, test_size=test_size, random_state=seed)
    train, test = next(splitter.split(index, data.label, groups=data.sketch))
    return train, test


def _folds(protocol: str, k: int, seed: int) -> Any:
    if protocol == "stroke_split":
        return StratifiedKFold(n_splits=k, shuffle=True, random_state=seed)
    return GroupKFold(n_splits=k, shuffle=True, random_state=seed)


def _scores(truth: np.ndarray, predicted: np.ndarray) -> dict[str, float]:
    return {
        "accuracy": float(accuracy_score(truth, predicted)),
        "precision": float(precision_score(truth, predicted, pos_label=SHAPE, zero_division=0)),
        "recall": float(recall_score(truth, predicted, pos_label=SHAPE, zero_division=0)),
    }
