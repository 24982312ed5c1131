from __future__ import annotations

from typing import Any

import numpy as np

from nodes.sketch.model import NOISE, SCRIBBLE, SHAPE, Sketch


def sketch_counts(sketch: Sketch) -> dict[str, Any]:
    """Stroke counts by label and the scale of one sketch, computed from its strokes.

    Parameters
    ----------
    sketch : Sketch

    Returns
    -------
    dict
        ``id``, ``mode``, ``archetype``, ``strokes``, ``shape``, ``scribble``, ``noise``
        (None when unlabelled) and ``scale`` (diameter of the axis-aligned bounding box of
        all vertices, metres).
    """
    spec = sketch.meta.get("spec", {})
    labels = sketch.label
    count = (lambda v: int(np.sum(labels == v))) if labels is not None else (lambda v: None)
    extent = sketch.positions.max(axis=0) - sketch.positions.min(axis=0) if len(sketch.positions) else np.zeros(3)
    return {
        "id": sketch.sketch_id,
        "mode": spec.get("mode"),
        "archetype": spec.get("archetype", sketch.meta.get("archetype")),
        "strokes": sketch.n_strokes,
        "shape": count(SHAPE),
        "scribble": count(SCRIBBLE),
        "noise": count(NOISE),
        "scale": round(float(np.linalg.norm(extent)), 3),
    }
