from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .summarize import SignalSummary


def dataset_summary(summaries: Mapping[str, SignalSummary]) -> dict[str, Any]:
    """Dataset-level figures over every item's summary (a fan-in node).

    Parameters
    ----------
    summaries : mapping of item id to SignalSummary
        One summary per item.
    """
    means = [s.mean for s in summaries.values()]
    return {
        "items": len(summaries),
        "mean_of_means": sum(means) / len(means),
        "runs": sum(len(s.runs) for s in summaries.values()),
    }
