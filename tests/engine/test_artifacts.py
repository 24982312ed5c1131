from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from nodes.toy.summarize import SignalSummary, summarize
from s2s_graph.artifacts import Ragged
from s2s_graph.errors import ArtifactTypeError


@dataclass(frozen=True)
class _NotProjectLocal:
    x: np.ndarray


@pytest.mark.parametrize(
    "value",
    [
        np.arange(12, dtype=np.float64).reshape(4, 3),
        np.zeros((0, 3), dtype=np.int32),
        np.array([True, False, True]),
        b"\x00\x01binary model bytes",
        {"a": 1, "b": [1.5, "x", None], "c": {"d": True}},
        [1, 2, 3],
        "text",
        3.25,
    ],
)
def test_roundtrip(store, value):
    loaded = store.load(store.put(value))
    if isinstance(value, np.ndarray):
        assert loaded.dtype == value.dtype and loaded.shape == value.shape
        assert np.array_equal(loaded, value)
    else:
        assert loaded == value


def test_ragged_roundtrip(store):
    rows = [np.ones((2, 3)), np.zeros((0, 3)), np.arange(9.0).reshape(3, 3)]
    ragged = Ragged.from_list(rows)
    loaded = store.load(store.put(ragged))
    assert len(loaded) == 3
    for i, row in enumerate(rows):
        assert np.array_equal(loaded[i], row)
    assert loaded.lengths().tolist() == [2, 0, 3]


def test_dataclass_roundtrip(store):
    summary = summarize(np.array([-1.0, 2.0, 3.0, -1.0, 4.0]))
    loaded = store.load(store.put(summary))
    assert isinstance(loaded, SignalSummary)
    assert loaded.mean == summary.mean
    assert np.array_equal(loaded.above, summary.above)
    assert [loaded.runs[i].tolist() for i in range(len(loaded.runs))] == [[1, 2], [4]]


def test_identical_values_share_one_object(store):
    assert store.put(np.arange(5.0)) == store.put(np.arange(5.0))
    assert store.put(np.arange(5.0)) != store.put(np.arange(5.0) + 1e-12)
    assert store.put(np.arange(5, dtype=np.int64)) != store.put(np.arange(5, dtype=np.int32))


@pytest.mark.parametrize(
    "value, match",
    [
        (np.array(["a", "b"]), "numeric or bool array"),
        (object(), "expected an ndarray, bytes, Ragged"),
        ({1: "non-string key"}, "expected an ndarray, bytes, Ragged"),
    ],
)
def test_unstorable_values_are_rejected(store, value, match):
    with pytest.raises(ArtifactTypeError, match=match):
        store.put(value)


@pytest.mark.parametrize(
    "values, offsets, match",
    [
        (np.zeros(3), np.array([0, 2]), "offsets from 0 to 3"),
        (np.zeros(3), np.array([1, 3]), "offsets from 0 to 3"),
        (np.zeros(3), np.array([0, 2, 1, 3]), "non-decreasing"),
        (np.zeros(3), np.zeros((2, 2), dtype=int), "shape"),
    ],
)
def test_ragged_validation(values, offsets, match):
    with pytest.raises(ArtifactTypeError, match=match):
        Ragged(values, offsets)


def test_artifact_classes_must_be_project_local(store):
    from s2s_graph.errors import StoreError

    h = store.put(_NotProjectLocal(np.zeros(2)))  # saving works; loading refuses to import tests.*
    with pytest.raises(StoreError, match="project package"):
        store.load(h)
