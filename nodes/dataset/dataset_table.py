from __future__ import annotations

from collections.abc import Mapping
from typing import Any

MODES = ("cube", "observation", "imagination")
KEYS = ("strokes", "shape", "scribble", "noise")


def dataset_table(counts: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    """The paper's dataset table (per drawing mode and in sum) from per-sketch counts.

    Parameters
    ----------
    counts : mapping of sketch id to the output of ``sketch_counts``

    Returns
    -------
    dict
        ``{"modes": [{"mode", "sketches", "strokes", "shape", "scribble", "noise"}, …],
        "sum": {…same keys}, "sketches": [per-sketch rows]}``.
    """
    rows = [dict(counts[k]) for k in sorted(counts)]
    modes = []
    for mode in [*MODES, *sorted({r["mode"] for r in rows if r["mode"] not in MODES and r["mode"]})]:
        members = [r for r in rows if r["mode"] == mode]
        if members:
            modes.append({"mode": mode, "sketches": len(members), **{k: sum(r[k] or 0 for r in members) for k in KEYS}})
    total = {"sketches": len(rows), **{k: sum(r[k] or 0 for r in rows) for k in KEYS}}
    return {"modes": modes, "sum": total, "sketches": rows}
