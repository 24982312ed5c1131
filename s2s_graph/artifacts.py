"""Typed artifacts and how they map onto a zarr (format 3) group.

A node's return value is stored by its *codec*, chosen from the declared return type:

======================  ================================================================
value                   zarr layout
======================  ================================================================
``numpy.ndarray``       array ``data`` (chunked, zstd-compressed)
``bytes``               uint8 array ``data`` (opaque blobs such as a trained model, in a
                        documented non-executable format chosen by the node, never pickle)
:class:`Ragged`         arrays ``values`` and ``offsets`` (item *i* is
                        ``values[offsets[i]:offsets[i+1]]``)
frozen dataclass        one member per field: arrays for ndarray fields, sub-groups for
                        Ragged / nested dataclass fields, the rest as JSON attributes
JSON-like value         attribute ``value`` (dict, list, str, int, float, bool, None)
======================  ================================================================

A class may instead define ``save_zarr(self, group)`` and ``load_zarr(cls, group)``.
Every group records its codec in the ``s2s_type`` attribute, so loading needs no
declaration. No pickles anywhere.
"""
from __future__ import annotations

import dataclasses
import importlib
from dataclasses import dataclass
from typing import Any

import numpy as np
import zarr

from .errors import ArtifactTypeError, StoreError
from .hashing import PROJECT_PACKAGES

_JSON_SCALARS = (str, int, float, bool, type(None))


@dataclass(frozen=True)
class Ragged:
    """Ragged per-item data as one flat ``values`` array plus ``offsets``.

    Parameters
    ----------
    values : (m, ...) array
        All items' rows, concatenated.
    offsets : (n + 1,) int64
        Item *i* is ``values[offsets[i]:offsets[i + 1]]``; ``offsets[0] == 0`` and
        ``offsets[-1] == m``.
    """

    values: np.ndarray
    offsets: np.ndarray

    def __post_init__(self) -> None:
        offsets = np.asarray(self.offsets)
        if offsets.ndim != 1 or offsets.size == 0:
            raise ArtifactTypeError(f"expected offsets of shape (n + 1,), got shape {offsets.shape}")
        if offsets[0] != 0 or offsets[-1] != len(self.values) or np.any(np.diff(offsets) < 0):
            raise ArtifactTypeError(
                f"expected non-decreasing offsets from 0 to {len(self.values)}, "
                f"got {offsets[:3].tolist()}…{offsets[-1:].tolist()}"
            )

    @classmethod
    def from_list(cls, rows: list[np.ndarray], *, dtype: Any = None, width: tuple[int, ...] = ()) -> Ragged:
        """Pack a list of arrays (same trailing shape) into values + offsets."""
        lengths = np.array([len(r) for r in rows], dtype=np.int64)
        offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
        if rows:
            values = np.concatenate([np.asarray(r, dtype=dtype) for r in rows])
        else:
            values = np.zeros((0, *width), dtype=dtype or np.float64)
        return cls(values, offsets)

    def __len__(self) -> int:
        return len(self.offsets) - 1

    def __getitem__(self, i: int) -> np.ndarray:
        return self.values[self.offsets[i] : self.offsets[i + 1]]

    def lengths(self) -> np.ndarray:
        """(n,) int64 number of rows of each item."""
        return np.diff(self.offsets)


def _save_array(group: zarr.Group, name: str, array: np.ndarray) -> None:
    array = np.ascontiguousarray(array)
    if array.dtype.kind not in "biuf":
        raise ArtifactTypeError(f"expected a numeric or bool array for '{name}', got dtype {array.dtype}")
    group.create_array(name, data=array, chunks="auto")


def _qualified(cls: type) -> str:
    return f"{cls.__module__}:{cls.__qualname__}"


def _import_class(path: str) -> type:
    module_name, _, qualname = path.partition(":")
    if module_name.split(".")[0] not in PROJECT_PACKAGES:
        raise StoreError(f"expected an artifact class from a project package, got {path!r}")
    obj: Any = importlib.import_module(module_name)
    for part in qualname.split("."):
        obj = getattr(obj, part)
    return obj


def _is_json(value: Any) -> bool:
    if isinstance(value, _JSON_SCALARS):
        return True
    if isinstance(value, (list, tuple)):
        return all(_is_json(v) for v in value)
    if isinstance(value, dict):
        return all(isinstance(k, str) and _is_json(v) for k, v in value.items())
    return False


def _jsonify(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_jsonify(v) for v in value]
    if isinstance(value, list):
        return [_jsonify(v) for v in value]
    if isinstance(value, dict):
        return {k: _jsonify(v) for k, v in value.items()}
    return value


def save_value(group: zarr.Group, value: Any) -> None:
    """Write *value* into the (empty, writable) *group* with the codec its type selects."""
    if hasattr(value, "save_zarr"):
        group.attrs["s2s_type"] = f"custom:{_qualified(type(value))}"
        value.save_zarr(group)
    elif isinstance(value, np.ndarray):
        group.attrs["s2s_type"] = "ndarray"
        _save_array(group, "data", value)
    elif isinstance(value, (bytes, bytearray)):
        group.attrs["s2s_type"] = "bytes"
        _save_array(group, "data", np.frombuffer(bytes(value), dtype=np.uint8))
    elif isinstance(value, Ragged):
        group.attrs["s2s_type"] = "ragged"
        _save_array(group, "values", value.values)
        _save_array(group, "offsets", np.asarray(value.offsets, dtype=np.int64))
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        _save_dataclass(group, value)
    elif _is_json(value):
        group.attrs.update({"s2s_type": "json", "value": _jsonify(value)})
    else:
        raise ArtifactTypeError(
            "expected an ndarray, bytes, Ragged, frozen dataclass or JSON-like value, "
            f"got {type(value).__name__}"
        )


def _save_dataclass(group: zarr.Group, value: Any) -> None:
    fields: dict[str, Any] = {}
    kinds: dict[str, str] = {}
    for f in dataclasses.fields(value):
        v = getattr(value, f.name)
        if isinstance(v, np.ndarray):
            kinds[f.name] = "array"
            _save_array(group, f.name, v)
        elif isinstance(v, Ragged) or (dataclasses.is_dataclass(v) and not isinstance(v, type)) or hasattr(
            v, "save_zarr"
        ):
            kinds[f.name] = "group"
            save_value(group.create_group(f.name), v)
        elif _is_json(v):
            kinds[f.name] = "json"
            fields[f.name] = _jsonify(v)
        else:
            raise ArtifactTypeError(
                f"expected field '{f.name}' of {type(value).__name__} to be an ndarray, Ragged, "
                f"dataclass or JSON-like value, got {type(v).__name__}"
            )
    group.attrs.update(
        {"s2s_type": f"dataclass:{_qualified(type(value))}", "field_kinds": kinds, "fields": fields}
    )


def load_value(group: zarr.Group) -> Any:
    """Read back what :func:`save_value` wrote."""
    attrs = dict(group.attrs)
    kind = attrs.get("s2s_type")
    if kind == "ndarray":
        return group["data"][...]
    if kind == "bytes":
        return group["data"][...].tobytes()
    if kind == "ragged":
        return Ragged(group["values"][...], group["offsets"][...])
    if kind == "json":
        return attrs["value"]
    if isinstance(kind, str) and kind.startswith("custom:"):
        return _import_class(kind.removeprefix("custom:")).load_zarr(group)
    if isinstance(kind, str) and kind.startswith("dataclass:"):
        cls = _import_class(kind.removeprefix("dataclass:"))
        values: dict[str, Any] = {}
        for name, field_kind in attrs["field_kinds"].items():
            if field_kind == "array":
                values[name] = group[name][...]
            elif field_kind == "group":
                values[name] = load_value(group[name])
            else:
                values[name] = attrs["fields"][name]
        return _rebuild(cls, values)
    raise StoreError(f"expected an s2s artifact group with a known 's2s_type', got {kind!r}")


def _rebuild(cls: type, values: dict[str, Any]) -> Any:
    # JSON turned tuples into lists; restore tuples where the field default/type says so.
    for f in dataclasses.fields(cls):
        if f.name in values and isinstance(values[f.name], list) and "tuple" in str(f.type):
            values[f.name] = _tuplify(values[f.name])
    return cls(**values)


def _tuplify(value: Any) -> Any:
    return tuple(_tuplify(v) for v in value) if isinstance(value, list) else value
