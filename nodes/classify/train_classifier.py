"""Train the stroke type classifier: cross-fitted over sketch folds, plus final models."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from joblib import parallel_config
from sklearn.model_selection import GridSearchCV, GroupKFold

from s2s_graph.artifacts import Ragged

from ._estimators import MODELS, make_estimator, param_grid
from ._skops import dump_model
from .feature_subsets import SUBSETS, feature_subsets
from .stroke_classifier import StrokeClassifier
from .training_set import TrainingSet


def train_classifier(
    data: TrainingSet,
    relevance: Mapping[str, Any],
    *,
    model: str = "RF",
    subset: str = "GEO|STY",
    fallback_subset: str = "GEO",
    n_folds: int = 5,
    cv_folds: int = 5,
    seed: int = 0,
    n_jobs: int = 2,
    rf_n_estimators: tuple[int, ...] = (100, 300),
    rf_min_samples_leaf: tuple[int, ...] = (1, 3),
) -> StrokeClassifier:
    """Fit the paper's chosen classifier (RF on GEO∨STY) and its GEO-only fallback.

    Sketches are split into *n_folds* folds (grouped, balanced by strokes); the model of
    fold *k* is trained on the other folds only, so each dataset sketch is later classified
    by a model that never saw it. Every model runs its own grid search (*cv_folds*-fold,
    grouped by sketch) on its own training sketches, so hyper-parameters do not leak
    either. Final models are trained the same way on all sketches and serve new sketches.
    Noise strokes are not in *data*; rows with a missing value in a model's features are
    left out of that model's training.

    Parameters
    ----------
    data : TrainingSet
        The labelled strokes of the training sketches.
    relevance : dict
        The relevance table (retained features define the subsets).
    model : {"RF"}
        Meta-estimator (the paper's choice; XGBRF is only in the ablation study, as skops
        stores a forest in its audited format but an XGBoost booster only as opaque state).
    subset, fallback_subset : str
        Feature subsets of :data:`~nodes.classify.feature_subsets.SUBSETS` for the main
        model (paper: GEO∨STY) and for sketches lacking stylus or time data (GEO: the
        features computed from geometry alone).
    n_folds : int
        Sketch folds of the cross-fitting.
    cv_folds : int
        Folds of each grid search (paper: 5).
    seed : int
        Seed of the folds and estimators.
    n_jobs : int
        Threads of the grid search (results do not depend on it).
    rf_n_estimators, rf_min_samples_leaf : tuple of int
        The Random Forest grid (as in :func:`~nodes.classify.ablation_study.ablation_study`).

    Returns
    -------
    StrokeClassifier
    """
    if model != "RF":  # skops can store a forest safely; an XGBoost booster only as an opaque state
        raise ValueError(f"expected model 'RF' (the ablation study also runs {MODELS[1:]}), got {model!r}")
    for name, value in (("subset", subset), ("fallback_subset", fallback_subset)):
        if value not in SUBSETS:
            raise ValueError(f"expected {name} in {SUBSETS}, got {value!r}")
    n_sketches = len(data.sketches)
    if n_folds < 2 or n_folds > n_sketches or cv_folds < 2:
        raise ValueError(f"expected 2 <= n_folds <= {n_sketches} sketches and cv_folds >= 2, got {n_folds}, {cv_folds}")
    subsets = feature_subsets(relevance, order=data.names)
    for name in (subset, fallback_subset):
        if not subsets[name]:
            raise ValueError(f"expected retained features in subset {name}, got none")
    grids = {"rf_n_estimators": rf_n_estimators, "rf_min_samples_leaf": rf_min_samples_leaf}
    index = np.arange(data.n_strokes)
    fold_of_row = np.empty(data.n_strokes, np.int64)
    for k, (_, held_out) in enumerate(GroupKFold(n_splits=n_folds, shuffle=True, random_state=seed).split(
            index, data.label, groups=data.sketch)):
        fold_of_row[held_out] = k
    sketch_fold = {data.sketches[s]: int(fold_of_row[data.sketch == s][0]) for s in np.unique(data.sketch)}
    fitted: dict[str, list[np.ndarray]] = {}
    best: dict[str, Any] = {}
    for name in (subset, fallback_subset):
        X = data.columns(subsets[name])
        complete = np.isfinite(X).all(axis=1)
        models = []
        for k in [*range(n_folds), None]:
            rows = index[complete & (fold_of_row != k)] if k is not None else index[complete]
            search = GridSearchCV(make_estimator(model, seed=seed), param_grid(model, grids),
                                  cv=GroupKFold(n_splits=cv_folds, shuffle=True, random_state=seed),
                                  scoring="accuracy", refit=True)
            with parallel_config(backend="threading", n_jobs=n_jobs):
                search.fit(X[rows], data.label[rows], groups=data.sketch[rows])
            models.append(np.frombuffer(dump_model(search.best_estimator_), np.uint8))
            best[f"{name} {'final' if k is None else f'fold {k}'}"] = {
                "params": {p.removeprefix("clf__"): v for p, v in search.best_params_.items()},
                "cv_accuracy": float(search.best_score_), "n_train": int(len(rows))}
        fitted[name] = models
    return StrokeClassifier(
        model=model, subset=subset, features=subsets[subset], fallback_subset=fallback_subset,
        fallback_features=subsets[fallback_subset],
        final=fitted[subset][-1], final_fallback=fitted[fallback_subset][-1],
        folds=Ragged.from_list(fitted[subset][:-1], dtype=np.uint8),
        folds_fallback=Ragged.from_list(fitted[fallback_subset][:-1], dtype=np.uint8),
        fold_of={data.digests[data.sketches.index(s)]: k for s, k in sketch_fold.items()},
        sketch_fold=sketch_fold, best_params=best, training_hash=data.content_hash, n_train=data.n_strokes,
    )
