from __future__ import annotations

import numpy as np
import pytest

from nodes.classify.classification_scores import classification_scores
from nodes.classify.stroke_types import StrokeTypes
from nodes.features.feature_table import FeatureTable


def _types(table: FeatureTable, predicted) -> StrokeTypes:
    predicted = np.asarray(predicted, np.int8)
    return StrokeTypes(stroke_id=table.stroke_id, predicted=predicted, p_shape=predicted.astype(float),
                       fallback=np.zeros(len(predicted), bool), model="m", features=(), fallback_features=(),
                       reason="", training_hash="h")


def test_counts_errors_against_ground_truth_without_noise(tables):
    t = tables["S00"]
    predicted = np.where(t.label == -1, 1, t.label)
    predicted[:3] = 1 - predicted[:3]  # three wrong (strokes 0..2 are Shape/Scribble)
    scores = classification_scores({"S00": _types(t, predicted)}, {"S00": t})
    assert scores["n"] == 40 and scores["errors"] == 3
    assert scores["accuracy"] == pytest.approx(37 / 40)
    # strokes 0, 2 are Shape predicted Scribble; 1 is Scribble predicted Shape
    assert scores["recall"] == pytest.approx(18 / 20) and scores["precision"] == pytest.approx(18 / 19)
    assert scores["sketches"][0]["errors"] == 3


@pytest.mark.parametrize("case, match", [("ids", "same sketches"), ("strokes", "same stroke ids")])
def test_rejects_mismatches(tables, case, match):
    t = tables["S00"]
    if case == "ids":
        args = ({"S00": _types(t, t.label.clip(0))}, {"S01": tables["S01"]})
    else:
        other = StrokeTypes(stroke_id=t.stroke_id + 1, predicted=t.label.clip(0), p_shape=t.label.clip(0) * 1.0,
                            fallback=np.zeros(t.n_strokes, bool), model="m", features=(), fallback_features=(),
                            reason="", training_hash="h")
        args = ({"S00": other}, {"S00": t})
    with pytest.raises(ValueError, match=match):
        classification_scores(*args)
