"""The comparison table for simulated sketches in memory (the simulator's calibration loop calls this)."""
from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from nodes.sketch.model import Sketch

from .compare_statistics import compare_statistics
from .ground_truth_intended_curves import ground_truth_intended_curves
from .intended_curves import GROUND_TRUTH
from .stroke_statistics import StrokeStatistics, stroke_statistics


def calibration_table(sketches: Sequence[Sketch], real: Iterable[StrokeStatistics]) -> dict[str, Any]:
    """Measure simulated *sketches* against their ground truth and compare them with *real* statistics.

    Parameters
    ----------
    sketches : sequence of Sketch
        Simulated sketches (with ground truth); their ids must be unique.
    real : iterable of StrokeStatistics
        Statistics of real sketches (``stroke_statistics`` of CASSIE sketches and their graphs).

    Returns
    -------
    dict
        What :func:`~nodes.calibrate.compare_statistics.compare_statistics` returns.

    Raises
    ------
    ValueError
        Repeated sketch ids, real statistics of a simulated source, or a sketch without ground truth.
    """
    ids = [s.sketch_id for s in sketches]
    if len(set(ids)) != len(ids):
        raise ValueError(f"expected unique simulated sketch ids, got {len(ids) - len(set(ids))} repeated")
    items: dict[str, StrokeStatistics] = {}
    for stats in real:
        if stats.source == GROUND_TRUTH:
            raise ValueError(f"expected real statistics, got simulated ones of sketch {stats.sketch_id}")
        items[f"real/{stats.sketch_id}/{len(items)}"] = stats
    for sketch in sketches:
        items[f"simulated/{sketch.sketch_id}"] = stroke_statistics(sketch, ground_truth_intended_curves(sketch))
    return compare_statistics(items)
