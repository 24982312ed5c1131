"""Pooling real and simulated statistics: medians, 90th percentiles, ratios."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from nodes.calibrate.compare_statistics import compare_statistics
from nodes.calibrate.stroke_statistics import STATISTICS, StrokeStatistics


def stats(source: str, deviation, *, speed=None, sketch_id="s") -> StrokeStatistics:
    n = len(deviation)
    nan, ends = np.full(n, np.nan), np.full((n, 2), np.nan)
    return StrokeStatistics(
        sketch_id=sketch_id, source=source, stroke_id=np.arange(n), length=np.ones(n),
        deviation_mean=np.asarray(deviation, np.float64), deviation_max=np.asarray(deviation, np.float64) * 2,
        fit_deviation=np.asarray(deviation, np.float64) / 2,
        spacing=np.full(n, 0.1), speed=nan if speed is None else np.asarray(speed, np.float64), end_gap=ends,
        overshoot=ends, undershoot=ends, end_hook=np.zeros((n, 2)), curve_strokes=np.ones(n),
        curve_passes=np.ones(n), curve_strokes_per_pass=np.ones(n),
    )


def test_sides_are_pooled_by_source_and_compared():
    table = compare_statistics({
        "P01_01": stats("ground_truth", [0.01, 0.02], speed=[1.0, 3.0]),
        "P01_02": stats("ground_truth", [0.03], speed=[2.0]),
        "01-1-1": stats("cassie_graph", np.arange(1, 11) * 0.01),
    })
    assert list(table) == list(STATISTICS)
    row = table["deviation_mean"]
    assert row["simulated"] == {"median": pytest.approx(0.02), "p90": pytest.approx(0.028), "n": 3}
    assert row["real"] == {"median": pytest.approx(0.055), "p90": pytest.approx(0.091), "n": 10}
    assert row["ratio"] == {"median": pytest.approx(0.02 / 0.055), "p90": pytest.approx(0.028 / 0.091)}
    assert table["deviation_max"]["ratio"]["median"] == pytest.approx(0.02 / 0.055)


def test_missing_samples_give_none_not_zero():
    table = compare_statistics({"a": stats("ground_truth", [0.01], speed=[1.0]), "b": stats("cassie_graph", [0.02])})
    assert table["speed"]["real"] == {"median": None, "p90": None, "n": 0}
    assert table["speed"]["ratio"] == {"median": None, "p90": None}
    assert table["overshoot"]["simulated"]["n"] == 0


def test_a_real_zero_gives_no_ratio():
    table = compare_statistics({"a": stats("ground_truth", [0.01]), "b": stats("cassie_graph", [0.0, 0.0])})
    assert table["deviation_mean"]["ratio"] == {"median": None, "p90": None}


def test_item_order_does_not_matter():
    items = {"b": stats("ground_truth", [0.01, 0.5]), "a": stats("ground_truth", [0.2]), "c": stats("x", [0.1])}
    assert compare_statistics(items) == compare_statistics(dict(reversed(items.items())))


def test_no_items_gives_empty_sides():
    table = compare_statistics({})
    assert all(row["real"]["n"] == 0 and row["simulated"]["n"] == 0 for row in table.values())


def test_non_finite_values_never_reach_the_table():
    broken = dataclasses.replace(stats("cassie_graph", [0.01, 0.02]), deviation_mean=np.array([np.nan, np.inf]))
    assert compare_statistics({"a": broken})["deviation_mean"]["real"]["n"] == 0
