"""Classify every stroke of a sketch as Shape or Scribble."""
from __future__ import annotations

import numpy as np

from nodes.features.feature_table import FeatureTable
from nodes.sketch.model import SHAPE

from ._skops import load_model
from .stroke_classifier import StrokeClassifier
from .stroke_types import StrokeTypes

#: Feature values beyond this magnitude count as missing: they only come from degenerate input
#: (timestamps 1e300 s apart, a time step of 1e-300 s), and the trees compare float32 values
#: (range ±3.4e38) after the RobustScaler divides by a quantile range, so such a value would make
#: scikit-learn refuse the whole sketch. Real features are below 1e6.
_FEATURE_LIMIT = 1e20


def _usable(values: np.ndarray) -> np.ndarray:
    """Finite and within :data:`_FEATURE_LIMIT`."""
    return np.isfinite(values) & (np.abs(values) <= _FEATURE_LIMIT)


def classify_strokes(features: FeatureTable, classifier: StrokeClassifier) -> StrokeTypes:
    """Predicted type and Shape probability of every stroke.

    A sketch the classifier was trained on is classified by its fold's model, which never
    saw it (so dataset-wide metrics downstream are honest); any other sketch by the final
    model. When the sketch lacks a main feature altogether (no stylus or time data: the
    column is all NaN), every stroke goes to the GEO-only fallback model; a single stroke
    with a missing value does too (a value beyond ±1e20, from degenerate input such as timestamps
    1e300 s apart, counts as missing). Missing inputs are never filled in.

    Parameters
    ----------
    features : FeatureTable
        The sketch's stroke features.
    classifier : StrokeClassifier
        From :func:`~nodes.classify.train_classifier.train_classifier`.

    Returns
    -------
    StrokeTypes

    Raises
    ------
    ValueError
        A stroke lacks a feature of the fallback model too (named with its stroke id).
    """
    main = _columns(features, classifier.features)
    geo = _columns(features, classifier.fallback_features)
    absent = [f for f, col in zip(classifier.features, main.T) if not _usable(col).any()]
    use_fallback = ~_usable(main).all(axis=1) if not absent else np.ones(features.n_strokes, bool)
    bad = np.flatnonzero(use_fallback & ~_usable(geo).all(axis=1))
    if bad.size:
        row = int(bad[0])
        lacking = [f for f, v in zip(classifier.fallback_features, geo[row]) if not _usable(v)]
        raise ValueError(
            f"stroke {int(features.stroke_id[row])}: expected values for the fallback model's features "
            f"{list(classifier.fallback_features)}, got none for {lacking} ({bad.size} strokes in all)"
        )
    digest = features.digest()
    p_shape = np.zeros(features.n_strokes)
    description = ""
    for fallback, X, rows in ((False, main, ~use_fallback), (True, geo, use_fallback)):
        if rows.any():
            data, description_k = classifier.model_bytes(digest, fallback=fallback)
            estimator = load_model(data)
            column = list(estimator.classes_).index(SHAPE)
            p_shape[rows] = estimator.predict_proba(X[rows])[:, column]
            description = description or description_k
    if absent:
        reason = f"the sketch lacks {absent}: every stroke classified with the {classifier.fallback_subset} model"
    elif use_fallback.any():
        reason = f"{int(use_fallback.sum())} strokes lack a value of {list(classifier.features)}"
    else:
        reason = ""
    return StrokeTypes(
        stroke_id=np.asarray(features.stroke_id, np.int64).copy(),
        predicted=(p_shape > 0.5).astype(np.int8),
        p_shape=p_shape, fallback=use_fallback, model=description, features=classifier.features,
        fallback_features=classifier.fallback_features, reason=reason, training_hash=classifier.training_hash,
    )


def _columns(table: FeatureTable, names: tuple[str, ...]) -> np.ndarray:
    missing = [n for n in names if n not in table.names]
    if missing:
        raise ValueError(f"expected the classifier's features {list(names)} in the table, got none for {missing}")
    return table.values[:, [table.names.index(n) for n in names]]
