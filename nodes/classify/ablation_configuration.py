"""Train and test one configuration of the ablation study."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from joblib import parallel_config
from sklearn.metrics import accuracy_score, precision_score, recall_score
from sklearn.model_selection import GridSearchCV, GroupKFold, GroupShuffleSplit, StratifiedKFold, train_test_split

from nodes.sketch.model import SHAPE
from s2s_graph.constraints import Annotated, Interval, check_parameters

from ._estimators import make_estimator
from .feature_subsets import feature_subsets
from .training_set import TrainingSet


def ablation_configuration(
    data: TrainingSet,
    relevance: Mapping[str, Any],
    configuration: Mapping[str, Any],
    *,
    test_size: Annotated[float, Interval(0, 1, closed="neither")] = 0.2,
    cv_folds: Annotated[int, Interval(2)] = 5,
    seed: int = 0,
    n_jobs: Annotated[int, Interval(1)] = 1,
) -> dict[str, Any]:
    """One (protocol, model, subset) configuration of the paper's Table 3, trained and tested.

    Robust standardisation on the 5th–95th percentiles, a grid search with *cv_folds*-fold
    cross-validation on the training split (stratified folds of strokes, or grouped folds of
    sketches under ``sketch_split``), a refit with the best parameters on the whole training
    split, then accuracy, precision and recall (Shape positive) on the training and the test
    split. All configurations of a protocol share one split (it depends on *seed* only); rows
    with a missing value in the subset's features are left out.

    Parameters
    ----------
    data : TrainingSet
        The dataset's labelled strokes.
    relevance : dict
        The relevance table (its ``significant`` flags choose the retained features).
    configuration : dict
        One element of :func:`~nodes.classify.ablation_configurations.ablation_configurations`.
    test_size : float
        Test share: of strokes (``stroke_split``) or of sketches (``sketch_split``).
    cv_folds : int
        Folds of the grid search (paper: 5).
    seed : int
        Seed of the splits, the folds and the estimators.
    n_jobs : int
        Threads of the grid search (results do not depend on it; the engine already runs the
        configurations in parallel).

    Returns
    -------
    dict
        ``{"protocol", "seed", "split": {"n_train", "n_test", "test_sketches"}, "rows": [two
        rows: train, test], "config": {"protocol", "model", "subset", "features",
        "best_params", "cv_accuracy", "n_train", "n_test"}}``; ``rows`` empty and ``config``
        None when the subset retains no feature. Fractions in [0, 1].
    """
    check_parameters(ablation_configuration, locals())
    protocol, model, subset = (configuration[k] for k in ("protocol", "model", "subset"))
    train, test = _split(data, protocol, test_size, seed)
    result: dict[str, Any] = {"protocol": protocol, "seed": seed, "rows": [], "config": None, "split": {
        "n_train": int(len(train)), "n_test": int(len(test)),
        "test_sketches": sorted({data.sketches[i] for i in data.sketch[test]})}}
    features = feature_subsets(relevance, order=data.names)[subset]
    if not features:
        return result
    X = data.columns(features)
    complete = np.isfinite(X).all(axis=1)
    tr, te = train[complete[train]], test[complete[test]]
    search = GridSearchCV(make_estimator(model, seed=seed), dict(configuration["grid"]),
                          cv=_folds(protocol, cv_folds, seed), scoring="accuracy", refit=True)
    with parallel_config(backend="threading", n_jobs=n_jobs):
        search.fit(X[tr], data.label[tr], **({"groups": data.sketch[tr]} if protocol == "sketch_split" else {}))
    result["rows"] = [{"protocol": protocol, "model": model, "subset": subset, "split": split,
                       **_scores(data.label[idx], search.predict(X[idx])), "n": int(len(idx))}
                      for split, idx in (("train", tr), ("test", te))]
    result["config"] = {
        "protocol": protocol, "model": model, "subset": subset, "features": list(features),
        "best_params": {k.removeprefix("clf__"): v for k, v in search.best_params_.items()},
        "cv_accuracy": float(search.best_score_), "n_train": int(len(tr)), "n_test": int(len(te)),
    }
    return result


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
