"""The distributions plot is a deterministic PNG, with or without samples on a side."""
from __future__ import annotations

from nodes.calibrate.calibration_plot import calibration_plot

from .test_compare_statistics import stats


def test_plot_is_a_png_and_the_same_bytes_twice():
    items = {"a": stats("ground_truth", [0.01, 0.02], speed=[1.0, 2.0]), "b": stats("cassie_graph", [0.03, 0.05])}
    png = calibration_plot(items, dpi=30)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert calibration_plot(items, dpi=30) == png


def test_plot_of_one_side_only():
    assert calibration_plot({"a": stats("ground_truth", [0.01])}, dpi=30)[:4] == b"\x89PNG"
