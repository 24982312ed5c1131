"""Gather the fitted models into the stroke type classifier."""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from s2s_graph.artifacts import Ragged

from .fitted_model import FittedModel
from .stroke_classifier import StrokeClassifier
from .training_set import TrainingSet


def assemble_classifier(data: TrainingSet, fits: Mapping[str, FittedModel]) -> StrokeClassifier:
    """The cross-fitted classifier from its fitted models: per role, the fold models and the final one.

    Parameters
    ----------
    data : TrainingSet
        The labelled strokes the models were fitted on.
    fits : dict of str to FittedModel
        Every element of :func:`~nodes.classify.classifier_fits.classifier_fits`, fitted, in
        the listing's order (``"GEO|STY fold 0"`` … ``"GEO final"``).

    Returns
    -------
    StrokeClassifier

    Raises
    ------
    ValueError
        A role without a final model, folds that are not 0 … k-1, or fits of other data or of
        different fold splits.
    """
    by_role = {role: [f for f in fits.values() if f.role == role] for role in ("main", "fallback")}
    for role, models in by_role.items():
        folds = sorted(f.fold for f in models if f.fold >= 0)
        if folds != list(range(len(models) - 1)) or sum(f.fold < 0 for f in models) != 1:
            raise ValueError(f"expected {role} fits for folds 0..k-1 and one final, got folds "
                             f"{[f.fold for f in models]}")
    first = next(iter(fits.values()))
    others = [name for name, f in fits.items() if f.training_hash != data.content_hash or f.fold_of != first.fold_of]
    if others:
        raise ValueError(f"expected fits of this training set with one fold split, got {others} of another")
    main, fallback = (sorted(by_role[r], key=lambda f: (f.fold < 0, f.fold)) for r in ("main", "fallback"))
    return StrokeClassifier(
        model=first.estimator, subset=main[0].subset, features=main[0].features, fallback_subset=fallback[0].subset,
        fallback_features=fallback[0].features, final=main[-1].model, final_fallback=fallback[-1].model,
        folds=Ragged.from_list([f.model for f in main[:-1]], dtype=np.uint8),
        folds_fallback=Ragged.from_list([f.model for f in fallback[:-1]], dtype=np.uint8),
        fold_of=dict(first.fold_of), sketch_fold=dict(first.sketch_fold),
        best_params={name: {"params": f.best_params, "cv_accuracy": f.cv_accuracy, "n_train": f.n_train}
                     for name, f in fits.items()},
        training_hash=data.content_hash, n_train=data.n_strokes,
    )
