"""One fitted model of the stroke type classifier: a fold's or a final one, with its grid choice."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True, eq=False)
class FittedModel:
    """A model of :func:`~nodes.classify.fit_stroke_model.fit_stroke_model`, as skops bytes.

    Attributes
    ----------
    estimator : str
        The meta-estimator (``"RF"``).
    role : str
        ``"main"`` or ``"fallback"`` (the GEO model for sketches without stylus or time data).
    subset : str
        Its feature subset.
    features : tuple of str
        Its columns, in the order the model expects.
    fold : int
        The sketch fold it never saw, or -1 for a final model (trained on every sketch).
    model : (b,) uint8
        The model's skops bytes.
    best_params, cv_accuracy, n_train
        The grid search's choice, its cross-validated accuracy in [0, 1], training strokes.
    fold_of : dict of str to int
        Feature table digest of each training sketch -> its fold (the same for every fit).
    sketch_fold : dict of str to int
        Training sketch id -> its fold.
    training_hash : str
        :attr:`TrainingSet.content_hash` of the data it was fitted on.
    """

    estimator: str
    role: str
    subset: str
    features: tuple[str, ...]
    fold: int
    model: np.ndarray
    best_params: dict[str, Any]
    cv_accuracy: float
    n_train: int
    fold_of: dict[str, int]
    sketch_fold: dict[str, int]
    training_hash: str
