"""Every stroke typed Shape, for sources of curves only (a clean curve network, CASSIE's curves): no classifier."""
from __future__ import annotations

import numpy as np

from nodes.classify.stroke_types import StrokeTypes
from nodes.sketch.model import Sketch


def all_shape_types(sketch: Sketch) -> StrokeTypes:
    """Stroke types that call every stroke of *sketch* Shape (probability 1, no fallback).

    Parameters
    ----------
    sketch : Sketch
        Any sketch; its labels, if any, are ignored.

    Returns
    -------
    StrokeTypes
        ``predicted`` all 1 for the ``sketch.n_strokes`` strokes, ``model`` "all strokes Shape".
    """
    n = sketch.n_strokes
    return StrokeTypes(stroke_id=np.asarray(sketch.stroke_id, np.int64).copy(), predicted=np.ones(n, np.int8),
                       p_shape=np.ones(n), fallback=np.zeros(n, bool), model="all strokes Shape", features=(),
                       fallback_features=(), reason="every stroke is a curve", training_hash="")
