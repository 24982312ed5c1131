"""Validation of a Sketch and its StrokeTypes shared by the nodes that read raw strokes."""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from nodes.sketch.model import Sketch


def checked_strokes(sketch: Sketch, types, *, fields: Sequence[tuple[str, str]] = ()
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(offsets int64, positions (V, 3) float64, ink_width (n,) float64) of a valid *sketch*.

    *types* (``StrokeTypes``) must list the sketch's stroke ids in order, with one predicted
    type each. *fields* names further optional fields and their shape, as ``(field, "n")``
    (per stroke), ``"v"`` (per vertex) or ``"n44"`` (a 4 × 4 matrix per stroke), checked when
    present. Errors are ``ValueError`` naming the sketch and the field.
    """
    name = f"sketch {sketch.sketch_id!r}"
    offsets = np.asarray(sketch.offsets)
    positions = np.asarray(sketch.positions, dtype=np.float64)
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(f"{name}: expected positions of shape (V, 3), got {positions.shape}")
    v = len(positions)
    if offsets.ndim != 1 or offsets.size == 0 or offsets.dtype.kind not in "iu":
        raise ValueError(f"{name}: expected integer offsets of shape (n + 1,), got {offsets.dtype}{offsets.shape}")
    offsets = offsets.astype(np.int64)
    if offsets[0] != 0 or offsets[-1] != v or np.any(np.diff(offsets) < 0):
        raise ValueError(f"{name}: expected non-decreasing offsets from 0 to {v}, "
                         f"got {offsets[:3].tolist()}…{offsets[-1:].tolist()}")
    if not np.all(np.isfinite(positions)):
        raise ValueError(f"{name}: expected finite positions, got {int(np.sum(~np.isfinite(positions)))} "
                         "non-finite values")
    n = len(offsets) - 1
    shapes = {"n": (n,), "v": (v,), "n44": (n, 4, 4)}
    for field, kind in (("stroke_id", "n"), ("ink_width", "n"), *fields):
        value = getattr(sketch, field)
        if (value is not None or field in ("stroke_id", "ink_width")) and np.shape(value) != shapes[kind]:
            raise ValueError(f"{name}: expected {field} of shape {shapes[kind]}, got {np.shape(value)}")
    width = np.asarray(sketch.ink_width, dtype=np.float64)
    if n and not np.all(np.isfinite(width) & (width > 0)):
        raise ValueError(f"{name}: expected positive finite ink_width, got min {width.min()}")
    ids = np.asarray(sketch.stroke_id)
    type_ids = np.asarray(types.stroke_id)
    if type_ids.shape != ids.shape or not np.array_equal(type_ids, ids):
        raise ValueError(f"{name}: expected stroke types (stroke_id) for its {n} stroke ids {ids[:5].tolist()}…, "
                         f"got {type_ids.size} ids {type_ids[:5].tolist()}…")
    if np.shape(types.predicted) != (n,):
        raise ValueError(f"{name}: expected predicted types of shape ({n},), got {np.shape(types.predicted)}")
    return offsets, positions, width
