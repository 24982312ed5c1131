"""Write a :class:`Sketch` in the interchange format "s2s sketch v1" (inverse of ``read_s2s_json``)."""
from __future__ import annotations

import json
from typing import Any

import numpy as np

from s2s_graph.artifacts import Ragged
from s2s_graph.errors import InputError

from .importer_rules import OPTIONAL_FIELDS
from .model import BRUSHES, CANVAS_TYPES, STROKE_FIELDS, VERTEX_FIELDS, GroundTruth, Sketch
from .read_s2s_json import _FORMAT, _GT_SPECS, read_s2s_json

#: Per-stroke fields stored as integer codes and written as names.
_NAMED = {"brush": BRUSHES, "canvasType": CANVAS_TYPES}


def write_s2s_json(sketch: Sketch) -> bytes:
    """Encode *sketch* as an "s2s sketch v1" JSON document.

    The layout is fixed, so the bytes depend only on the sketch: one line per top-level key
    (``format``, ``id``, ``units``, ``meta`` with sorted keys, ``present`` listing every
    optional field), one line per stroke (``id``, ``vertices`` with ``position`` then the
    per-vertex fields, then the per-stroke fields, in the order of
    :data:`~nodes.sketch.model.VERTEX_FIELDS` / :data:`~nodes.sketch.model.STROKE_FIELDS`),
    and one line per ground-truth field. Numbers are written as Python ``repr`` (exact for
    float64), so reading the bytes back gives arrays equal to the bit, and re-writing what
    was read gives the same bytes. Fields absent from the sketch are left out; when
    ``present["inkWidth"]`` is False the strokes carry no ``inkWidth`` and the (single)
    default width is ``meta["ink_width_default"]``.

    Parameters
    ----------
    sketch : Sketch
        The sketch; arrays with the shapes of :class:`~nodes.sketch.model.Sketch`.

    Returns
    -------
    bytes
        ASCII JSON ending in a newline.

    Raises
    ------
    InputError
        Arrays of the wrong length, ``present`` disagreeing with the fields set, several
        widths where ``present["inkWidth"]`` is False, non-JSON ``meta``, or values the
        format rejects (the output is read back with ``read_s2s_json`` before returning).
    """
    _check_lengths(sketch)
    meta = _meta(sketch)
    present = {field: sketch.has(field) for field in OPTIONAL_FIELDS}
    header = {"format": _FORMAT, "id": sketch.sketch_id, "units": "m", "meta": meta, "present": present}
    try:
        data = _layout(sketch, header)
    except ValueError as exc:  # a non-finite ground-truth number
        raise InputError(f"expected finite numbers, got {exc}", sketch=sketch.sketch_id) from exc
    try:
        read_s2s_json(data)
    except InputError as exc:  # keep its stroke and field, which are the sketch's too
        where = ", ".join(f"{label} {value}" for label, value in (("stroke", exc.stroke), ("field", exc.field))
                          if value is not None)
        message = str(exc).removeprefix(f"{where}: " if where else "")
        raise InputError(f"{message} (the s2s format cannot hold this sketch)", sketch=sketch.sketch_id,
                         stroke=exc.stroke, field=exc.field) from exc
    return data


def _layout(sketch: Sketch, header: dict[str, Any]) -> bytes:
    present = header["present"]
    lines = ["{"]
    lines += [f"  {_dumps(key)}: {_dumps(value, sort_keys=key == 'meta')}," for key, value in header.items()]
    lines.append('  "strokes": [')
    lines.append(",\n".join(f"    {_dumps(stroke)}" for stroke in _strokes(sketch, present)))
    if sketch.ground_truth is None:
        lines.append("  ]")
    else:
        lines.append("  ],")
        lines.append('  "groundTruth": {')
        items = _ground_truth(sketch.ground_truth)
        lines.append(",\n".join(f"    {_dumps(key)}: {_dumps(value)}" for key, value in items.items()))
        lines.append("  }")
    lines.append("}")
    return ("\n".join(lines) + "\n").encode("ascii")


def _dumps(value: Any, *, sort_keys: bool = False) -> str:
    return json.dumps(value, separators=(",", ":"), ensure_ascii=True, allow_nan=False, sort_keys=sort_keys)


def _check_lengths(sketch: Sketch) -> None:
    """Offsets that cover the positions, and every field as long as the strokes or vertices."""
    offsets, m, n = np.asarray(sketch.offsets), len(sketch.positions), sketch.n_strokes
    if offsets.ndim != 1 or offsets.size < 2 or offsets[0] != 0 or offsets[-1] != m or np.any(np.diff(offsets) < 0):
        raise InputError(f"expected non-decreasing offsets from 0 to {m} (one more than the strokes), "
                         f"got {offsets.tolist()[:4]}…", sketch=sketch.sketch_id, field="offsets")
    for field, attr in [("position", "positions"), *VERTEX_FIELDS.items()]:
        _check_field(sketch, field, attr, m, "vertex")
    for field, attr in [("id", "stroke_id"), *STROKE_FIELDS.items()]:
        _check_field(sketch, field, attr, n, "stroke")


def _check_field(sketch: Sketch, field: str, attr: str, size: int, unit: str) -> None:
    value = getattr(sketch, attr)
    if value is not None and len(value) != size:
        raise InputError(f"expected {size} rows (one per {unit}), got {len(value)}", sketch=sketch.sketch_id,
                         field=field)
    if value is not None and value.dtype.kind == "f":
        bad = np.flatnonzero(~np.isfinite(value).all(axis=tuple(range(1, value.ndim))))
        if bad.size:
            row = int(bad[0])
            stroke = int(np.searchsorted(sketch.offsets, row, side="right") - 1) if unit == "vertex" else row
            raise InputError(f"expected finite values, got {value[row].tolist()!r} in row {row}",
                             sketch=sketch.sketch_id, stroke=stroke, field=field)
    if field in OPTIONAL_FIELDS and field != "inkWidth" and sketch.has(field) != (value is not None):
        raise InputError(f"expected present[{field!r}] = {value is not None} (Sketch.{attr} is "
                         f"{'set' if value is not None else 'None'}), got {sketch.has(field)}",
                         sketch=sketch.sketch_id, field=field)


def _meta(sketch: Sketch) -> dict[str, Any]:
    """The sketch's meta, with the default width recorded when the strokes carry none."""
    meta = dict(sketch.meta)
    if not sketch.has("inkWidth"):
        widths = np.unique(sketch.ink_width)
        if len(widths) != 1:
            raise InputError(f"expected one default width when present['inkWidth'] is False, got {len(widths)} "
                             f"widths from {widths[0]!r} to {widths[-1]!r}", sketch=sketch.sketch_id,
                             field="inkWidth")
        recorded = meta.setdefault("ink_width_default", float(widths[0]))
        if recorded != widths[0]:
            raise InputError(f"expected meta['ink_width_default'] = {float(widths[0])!r} (the width of every "
                             f"stroke), got {recorded!r}", sketch=sketch.sketch_id, field="meta.ink_width_default")
    try:
        _dumps(meta)
    except (TypeError, ValueError) as exc:
        raise InputError(f"expected JSON-serialisable meta, got {exc}", sketch=sketch.sketch_id, field="meta") from exc
    return meta


def _strokes(sketch: Sketch, present: dict[str, bool]) -> list[dict[str, Any]]:
    offsets = sketch.offsets.tolist()
    vertex = {"position": sketch.positions.tolist()}
    vertex |= {f: getattr(sketch, a).tolist() for f, a in VERTEX_FIELDS.items() if present[f]}
    stroke = {f: getattr(sketch, a).tolist() for f, a in STROKE_FIELDS.items() if present[f]}
    for field, names in _NAMED.items():
        if field in stroke:
            stroke[field] = [names[code] if 0 <= code < len(names) else code for code in stroke[field]]
    ids = sketch.stroke_id.tolist()
    out = []
    for i in range(sketch.n_strokes):
        lo, hi = offsets[i], offsets[i + 1]
        record: dict[str, Any] = {"id": ids[i], "vertices": {f: rows[lo:hi] for f, rows in vertex.items()}}
        record |= {f: values[i] for f, values in stroke.items()}
        out.append(record)
    return out


def _ground_truth(gt: GroundTruth) -> dict[str, Any]:
    items = {}
    for field, (key, kind, _dtype, _shape) in _GT_SPECS.items():
        value = getattr(gt, field)
        if kind == "ragged" or isinstance(value, Ragged):
            items[key] = [value[i].tolist() for i in range(len(value))]
        elif kind == "canvas":
            items[key] = [CANVAS_TYPES[c] if 0 <= c < len(CANVAS_TYPES) else c for c in value.tolist()]
        else:
            items[key] = np.asarray(value).tolist()
    return items
