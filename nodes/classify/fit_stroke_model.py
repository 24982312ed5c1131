"""Fit one model of the stroke type classifier: a sketch fold's, or a final one."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from joblib import parallel_config
from sklearn.model_selection import GridSearchCV, GroupKFold

from s2s_graph.constraints import Annotated, Interval, NonEmpty, Options, check_parameters

from ._estimators import make_estimator, param_grid
from ._skops import dump_model
from .feature_subsets import feature_subsets
from .fitted_model import FittedModel
from .training_set import TrainingSet


def fit_stroke_model(
    data: TrainingSet,
    relevance: Mapping[str, Any],
    fit: Mapping[str, Any],
    *,
    model: Annotated[str, Options(("RF",))] = "RF",
    cv_folds: Annotated[int, Interval(2)] = 5,
    seed: int = 0,
    n_jobs: Annotated[int, Interval(1)] = 1,
    rf_n_estimators: Annotated[tuple[int, ...], NonEmpty(), Interval(1)] = (100, 300),
    rf_min_samples_leaf: Annotated[tuple[int, ...], NonEmpty(), Interval(1)] = (1, 3),
) -> FittedModel:
    """Fit the paper's chosen classifier (RF) on one element of the cross-fitting.

    Sketches are split into ``fit["n_folds"]`` folds (grouped, balanced by strokes); the model
    of fold *k* is trained on the other folds only, so each dataset sketch is later classified
    by a model that never saw it, and a final model (``fit["fold"]`` None) on every sketch.
    Every model runs its own grid search (*cv_folds*-fold, grouped by sketch) on its own
    training sketches, so hyper-parameters do not leak either. Noise strokes are not in
    *data*; rows with a missing value in the subset's features are left out.

    Parameters
    ----------
    data : TrainingSet
        The labelled strokes of the training sketches.
    relevance : dict
        The relevance table (retained features define the subsets).
    fit : dict
        One element of :func:`~nodes.classify.classifier_fits.classifier_fits`: ``role``,
        ``subset``, ``fold`` (int or None) and ``n_folds``.
    model : {"RF"}
        Meta-estimator (the paper's choice; XGBRF is only in the ablation study, as skops
        stores a forest in its audited format but an XGBoost booster only as opaque state).
    cv_folds : int
        Folds of the grid search (paper: 5).
    seed : int
        Seed of the folds and estimators.
    n_jobs : int
        Threads of the grid search (results do not depend on it; the engine already runs the
        fits in parallel).
    rf_n_estimators, rf_min_samples_leaf : tuple of int
        The Random Forest grid (as in the ablation study).

    Returns
    -------
    FittedModel
    """
    check_parameters(fit_stroke_model, locals())
    n_sketches, n_folds = len(data.sketches), int(fit["n_folds"])
    if n_folds > n_sketches:
        raise ValueError(f"expected n_folds <= {n_sketches} sketches, got {n_folds}")
    features = feature_subsets(relevance, order=data.names)[fit["subset"]]
    if not features:
        raise ValueError(f"expected retained features in subset {fit['subset']}, got none")
    fold_of_row = _sketch_folds(data, n_folds, seed)
    X = data.columns(features)
    index = np.arange(data.n_strokes)
    held_out = -1 if fit["fold"] is None else int(fit["fold"])
    rows = index[np.isfinite(X).all(axis=1) & (fold_of_row != held_out)]
    grids = {"rf_n_estimators": rf_n_estimators, "rf_min_samples_leaf": rf_min_samples_leaf}
    search = GridSearchCV(make_estimator(model, seed=seed), param_grid(model, grids),
                          cv=GroupKFold(n_splits=cv_folds, shuffle=True, random_state=seed),
                          scoring="accuracy", refit=True)
    with parallel_config(backend="threading", n_jobs=n_jobs):
        search.fit(X[rows], data.label[rows], groups=data.sketch[rows])
    sketch_fold = {data.sketches[s]: int(fold_of_row[data.sketch == s][0]) for s in np.unique(data.sketch)}
    return FittedModel(
        estimator=model, role=str(fit["role"]), subset=str(fit["subset"]), features=tuple(features), fold=held_out,
        model=np.frombuffer(dump_model(search.best_estimator_), np.uint8),
        best_params={p.removeprefix("clf__"): v for p, v in search.best_params_.items()},
        cv_accuracy=float(search.best_score_), n_train=int(len(rows)),
        fold_of={data.digests[data.sketches.index(s)]: k for s, k in sketch_fold.items()}, sketch_fold=sketch_fold,
        training_hash=data.content_hash,
    )


def _sketch_folds(data: TrainingSet, n_folds: int, seed: int) -> np.ndarray:
    """The fold of every row: whole sketches per fold, balanced by strokes."""
    fold_of_row = np.empty(data.n_strokes, np.int64)
    splits = GroupKFold(n_splits=n_folds, shuffle=True, random_state=seed).split(
        np.arange(data.n_strokes), data.label, groups=data.sketch)
    for k, (_, held_out) in enumerate(splits):
        fold_of_row[held_out] = k
    return fold_of_row
