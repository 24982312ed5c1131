from __future__ import annotations

import numpy as np
import pytest

from nodes.features.feature_table import FEATURES, GEO, STY, FeatureTable

#: Features that separate the types in the tiny fixture (the rest is noise).
SEPARATING = ("AvgSpeed", "Duration", "Length", "Straightness", "Density", "PrimSegCount", "Dist", "ColorShift", "Order")


def make_table(rng: np.random.Generator, n: int = 40, *, noise: int = 2, shift: float = 3.0) -> FeatureTable:
    """*n* strokes, half Shape, half Scribble, plus *noise* Noise strokes; separable by design."""
    label = np.array([1, 0] * (n // 2) + [-1] * noise, dtype=np.int8)
    values = rng.normal(0.0, 1.0, (len(label), len(FEATURES)))
    values[1:n:2] = values[0:n:2]  # each Scribble row copies a Shape row: only the shifts below differ
    for name in SEPARATING:
        values[label == 1, FEATURES.index(name)] += shift
    return FeatureTable(names=FEATURES, values=values, stroke_id=np.arange(len(label)) * 10, label=label,
                        geo=GEO, sty=STY, missing=())


@pytest.fixture
def tables():
    rng = np.random.default_rng(7)
    return {f"S{i:02d}": make_table(rng) for i in range(6)}


@pytest.fixture
def relevance(tables):
    from nodes.classify.feature_significance import feature_significance

    return feature_significance(tables)
