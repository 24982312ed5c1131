"""Seconds each execution of a run took when it was computed (read from the key records).

A cached execution costs nothing in the run that reuses it; the seconds reported for it are
those its key record kept from the run that computed it (on whatever workers ran it then).
"""
from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from s2s_graph.records import RunRecord
from s2s_graph.store import Store

#: The paper's runtime table's four stages (Table "RUNTIMES") as our nodes: (i) stroke type
#: prediction, (ii) clustering Shape strokes (with their preprocessing), (iii) topology recovery
#: (with the consolidation into curves it refits), (iv) Scribble clustering with cycle discovery
#: and triangulation (the text's "cycle discovery and geometry generation").
PAPER_STAGES: dict[str, tuple[str, ...]] = {
    "i": ("stroke_features", "classify_strokes"),
    "ii": ("preprocess_shape_strokes", "cluster_shape_strokes"),
    "iii": ("consolidate_clusters", "recover_topology"),
    "iv": ("cluster_scribble_strokes", "discover_cycles", "discover_cycles_global", "select_face_cycles",
           "triangulate_patches"),
}


def compute_seconds(store: Store, record: RunRecord,
                    nodes: Iterable[str] | None = None) -> dict[tuple[str, str], float]:
    """``{(item, node): seconds}`` of the successful executions (of *nodes*, default all), as computed
    (a fanned-out node's elements summed)."""
    wanted = set(nodes) if nodes is not None else None
    seconds: dict[tuple[str, str], float] = {}
    for e in record.executions:
        if wanted is not None and e.node not in wanted:
            continue
        if e.status == "computed":
            spent = e.seconds
        elif e.status in ("cached", "cutoff") and e.key:
            spent = float((store.get_key(e.key) or {}).get("seconds") or 0.0)
        else:
            continue
        seconds[e.item, e.node] = seconds.get((e.item, e.node), 0.0) + spent
    return seconds


def stage_seconds(seconds: Mapping[tuple[str, str], float], item: str,
                  stages: Mapping[str, Iterable[str]] = PAPER_STAGES) -> dict[str, float]:
    """Per stage, the summed seconds of its nodes for *item*."""
    return {stage: round(sum(seconds.get((item, n), 0.0) for n in nodes), 3) for stage, nodes in stages.items()}


def timed(seconds: dict[str, float], name: str, func: Callable[[], Any]) -> Any:
    """Call *func*, record its wall seconds as ``seconds[name]`` and return its result (the benchmarks)."""
    t = time.perf_counter()
    result = func()
    seconds[name] = time.perf_counter() - t
    return result


def paper_runtime_table(ours: Mapping[str, Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The paper's runtime table beside ours: one row per sketch of ``PAPER_RUNTIMES`` found in *ours*.

    *ours* maps a sketch id to ``{"scale", "strokes", "seconds": {stage: s}}`` (stages of
    :data:`PAPER_STAGES`); each row is ``{"id", "paper", "ours": {scale, strokes, <stage>…},
    "ratio": {stage: paper / ours}}`` (None where ours is 0).
    """
    from nodes.evaluation.paper_tables import PAPER_RUNTIMES

    table = []
    for sketch_id, paper in PAPER_RUNTIMES.items():
        if sketch_id not in ours:
            continue
        row, seconds = ours[sketch_id], ours[sketch_id]["seconds"]
        table.append({
            "id": sketch_id, "paper": paper, "ours": {"scale": row["scale"], "strokes": row["strokes"], **seconds},
            "ratio": {s: (round(paper[s] / seconds[s], 1) if seconds[s] > 0 else None) for s in PAPER_STAGES},
        })
    return table
