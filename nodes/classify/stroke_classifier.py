"""The trained Shape/Scribble classifier artifact: cross-fitted fold models plus final models."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from s2s_graph.artifacts import Ragged


@dataclass(frozen=True, eq=False)
class StrokeClassifier:
    """Models of one classifier choice, as skops bytes (see :mod:`nodes.classify._skops`).

    Two feature sets: ``features`` (the chosen subset, e.g. GEO∨STY) and
    ``fallback_features`` (GEO, for sketches without stylus or time data). For each, one
    model per sketch fold (trained on the other folds' sketches) and one final model trained
    on every sketch.

    Attributes
    ----------
    model : str
        ``"RF"`` or ``"XGBRF"``.
    subset, fallback_subset : str
        Names of the two feature subsets (``"GEO|STY"``, ``"GEO"``, …).
    features, fallback_features : tuple of str
        Their columns, in the order the models expect.
    final, final_fallback : (b,) uint8
        The models trained on all training sketches.
    folds, folds_fallback : Ragged of uint8, one item per fold
        Model *k* never saw the sketches of fold *k*.
    fold_of : dict of str to int
        :meth:`FeatureTable.digest` of each training sketch's table -> its fold.
    sketch_fold : dict of str to int
        Training sketch id -> its fold (for reports).
    best_params : dict
        Chosen hyper-parameters per model (``"final"``, ``"fold 0"``, …, per feature set).
    training_hash : str
        :attr:`TrainingSet.content_hash` of the training data.
    n_train : int
        Training strokes (Shape and Scribble).
    """

    model: str
    subset: str
    features: tuple[str, ...]
    fallback_subset: str
    fallback_features: tuple[str, ...]
    final: np.ndarray
    final_fallback: np.ndarray
    folds: Ragged
    folds_fallback: Ragged
    fold_of: dict[str, int]
    sketch_fold: dict[str, int]
    best_params: dict[str, Any]
    training_hash: str
    n_train: int

    def model_bytes(self, digest: str, *, fallback: bool) -> tuple[bytes, str]:
        """The model for a sketch whose feature table has *digest*, and how it was chosen.

        A training sketch gets the model of its own fold, which never saw it (cross-fitting);
        any other sketch gets the final model.
        """
        fold = self.fold_of.get(digest)
        if fold is None:
            data = self.final_fallback if fallback else self.final
            return bytes(np.asarray(data, np.uint8)), f"final model ({len(self.sketch_fold)} training sketches)"
        data = (self.folds_fallback if fallback else self.folds)[fold]
        return bytes(np.asarray(data, np.uint8)), f"cross-fitted: fold {fold} of {len(self.folds)} (sketch held out)"
