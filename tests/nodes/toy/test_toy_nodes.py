"""Invariants of the toy stages, called as plain functions (declaring them changes nothing)."""
from __future__ import annotations

import numpy as np
import pytest

from nodes.toy.clip import clip
from nodes.toy.dataset_summary import dataset_summary
from nodes.toy.make_signal import make_signal
from nodes.toy.smooth import smooth
from nodes.toy.spectrum import spectrum
from nodes.toy.summarize import summarize


def test_make_signal_is_seeded():
    assert np.array_equal(make_signal({"seed": 1}), make_signal({"seed": 1}))
    assert not np.array_equal(make_signal({"seed": 1}), make_signal({"seed": 2}))
    assert make_signal({"seed": 1}, length=7).shape == (7,)


@pytest.mark.parametrize(
    "spec, match",
    [({"seed": 1, "length": 0}, "expected length >= 1, got 0"), ({"seed": "x"}, "expected an integer 'seed'")],
)
def test_make_signal_rejects(spec, match):
    with pytest.raises(ValueError, match=match):
        make_signal(spec)


def test_smooth_keeps_length_and_constants():
    x = np.full(10, 3.0)
    for window in (1, 2, 5):
        assert np.allclose(smooth(x, window=window), x)
    assert smooth(np.arange(10.0), window=4).shape == (10,)


def test_clip_without_effect_is_byte_identical():
    x = make_signal({"seed": 3})
    assert clip(x, max_abs=1e6).tobytes() == x.tobytes()
    assert np.abs(clip(x, max_abs=0.5)).max() <= 0.5


def test_inputs_are_not_mutated():
    x = make_signal({"seed": 4})
    before = x.copy()
    for f in (smooth, clip, spectrum, summarize):
        f(x)
    assert np.array_equal(x, before)


def test_summarize_runs_and_dataset_summary():
    s = summarize(np.array([1.0, -1.0, 2.0, 3.0, -2.0]))
    assert [s.runs[i].tolist() for i in range(len(s.runs))] == [[0], [2, 3]]
    totals = dataset_summary({"a": s, "b": s})
    assert totals["items"] == 2 and totals["runs"] == 4
