"""Predicted stroke types of one sketch (output of the classifier)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class StrokeTypes:
    """Shape (1) or Scribble (0) for every stroke of a sketch, with the class probability.

    Attributes
    ----------
    stroke_id : (n,) int64
        Stroke ids, in the sketch's stroke order.
    predicted : (n,) int8
        1 Shape, 0 Scribble (the classifier is binary: Noise strokes get one of the two).
    p_shape : (n,) float64
        Probability of Shape; the predicted type's probability is ``max(p, 1 - p)``.
    fallback : (n,) bool
        True where the GEO-only fallback model classified the stroke.
    model : str
        Which model: cross-fitted fold (training sketch held out) or final.
    features, fallback_features : tuple of str
        Columns of the main and the fallback model.
    reason : str
        Why the fallback was used ("" when it was not).
    training_hash : str
        Content hash of the classifier's training data.
    """

    stroke_id: np.ndarray
    predicted: np.ndarray
    p_shape: np.ndarray
    fallback: np.ndarray
    model: str
    features: tuple[str, ...]
    fallback_features: tuple[str, ...]
    reason: str
    training_hash: str

    @property
    def probability(self) -> np.ndarray:
        """(n,) float64 probability of the predicted type."""
        return np.where(self.predicted == 1, self.p_shape, 1.0 - self.p_shape)
