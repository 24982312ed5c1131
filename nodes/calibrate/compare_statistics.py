"""Real strokes against simulated strokes: median and 90th percentile of every statistic, and their ratios."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from .intended_curves import GROUND_TRUTH
from .stroke_statistics import STATISTICS, StrokeStatistics


def compare_statistics(statistics: Mapping[str, StrokeStatistics]) -> dict[str, Any]:
    """Pool each statistic over the real and over the simulated sketches and compare them.

    A sketch is simulated when its intended curves come from the ground truth, real otherwise
    (a CASSIE sketch graph). Samples are pooled over the sketches of each side (per stroke, per
    stroke end or per curve, as :data:`~nodes.calibrate.stroke_statistics.STATISTICS` says;
    the two shares one per sketch).

    Parameters
    ----------
    statistics : mapping of str to StrokeStatistics
        Item id -> one sketch's statistics (a fan-in of ``stroke_statistics``).

    Returns
    -------
    dict
        Per statistic, in :data:`STATISTICS` order: ``{"real": {"median", "p90", "n"},
        "simulated": {"median", "p90", "n"}, "ratio": {"median", "p90"}}``. ``ratio.median`` is
        the simulated median over the real median, ``ratio.p90`` the same for the 90th
        percentiles (1 = calibrated); a side without samples has ``None`` figures, and a ratio
        is ``None`` when either figure is missing or the real one is 0.
    """
    pooled: dict[str, dict[str, list[np.ndarray]]] = {"real": {}, "simulated": {}}
    for key in sorted(statistics):
        stats = statistics[key]
        side = "simulated" if stats.source == GROUND_TRUTH else "real"
        for name, values in stats.samples().items():
            pooled[side].setdefault(name, []).append(values)
    table: dict[str, Any] = {}
    for name in STATISTICS:
        row = {side: _summary(np.concatenate(pooled[side].get(name, [np.zeros(0)]))) for side in ("real", "simulated")}
        row["ratio"] = {q: _ratio(row["simulated"][q], row["real"][q]) for q in ("median", "p90")}
        table[name] = row
    return table


def _summary(values: np.ndarray) -> dict[str, float | int | None]:
    if len(values) == 0:
        return {"median": None, "p90": None, "n": 0}
    return {"median": float(np.median(values)), "p90": float(np.percentile(values, 90)), "n": int(len(values))}


def _ratio(simulated: float | None, real: float | None) -> float | None:
    if simulated is None or real is None or real == 0:
        return None
    return float(simulated / real)
