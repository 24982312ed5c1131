"""``s2s bench network``: seconds of the curve network stages on P09_04 and on the whole dataset."""
from __future__ import annotations

import argparse
import os
import tempfile
import time
from collections.abc import Callable
from typing import Any

from s2s_graph.executor import run
from s2s_graph.store import Store

from .cli_dataset import _artifact, _overrides, _scheduler, dataset_job

STAGES = ("preprocess_shape_strokes", "cluster_shape_strokes", "consolidate_clusters", "recover_topology")


def bench_network(args: argparse.Namespace) -> dict[str, Any]:
    """Build the dataset cold (into a fresh store) up to the network scores, then time P09_04 in-process."""
    from nodes.network.cluster_shape_strokes import cluster_shape_strokes
    from nodes.network.consolidate_clusters import consolidate_clusters
    from nodes.network.preprocess_shape_strokes import preprocess_shape_strokes
    from nodes.network.recover_topology import recover_topology

    with tempfile.TemporaryDirectory(prefix="s2s-bench-network-") as tmp:
        store = Store(os.path.join(tmp, "store"))
        scheduler = _scheduler(args)
        # small grids: the classifier is not what this benchmark measures
        overrides = {**_overrides({"seed": 0, "noise_scale": 1.0}),
                     "train_classifier": {"rf_n_estimators": (100,), "rf_min_samples_leaf": (1,)}}
        record = run(dataset_job(), store, overrides, scheduler=scheduler, progress=False, targets=("network_scores",))
        per_stage = {s: sum(e["seconds"] or 0.0 for e in record["executions"] if e["node"] == s) for s in STAGES}
        slowest = {s: max(((e["seconds"] or 0.0, e["item"]) for e in record["executions"] if e["node"] == s))
                   for s in STAGES}
        sketch = _artifact(store, record, "P09_04", "sketch")
        types = _artifact(store, record, "P09_04", "stroke_types")
        scores = _artifact(store, record, "*", "network_scores")
    seconds: dict[str, float] = {}
    strokes = _timed(seconds, "preprocess_shape_strokes", lambda: preprocess_shape_strokes(sketch, types))
    clusters = _timed(seconds, "cluster_shape_strokes", lambda: cluster_shape_strokes(strokes))
    curves = _timed(seconds, "consolidate_clusters", lambda: consolidate_clusters(strokes, clusters))
    _timed(seconds, "recover_topology", lambda: recover_topology(curves))
    return {
        "scheduler": scheduler.describe(),
        "P09_04_shape_strokes": int(strokes.n_strokes),
        "P09_04_s": {k: round(v, 3) for k, v in seconds.items()},
        "P09_04_clustering_plus_topology_s": round(seconds["cluster_shape_strokes"] + seconds["recover_topology"], 3),
        "target_clustering_plus_topology_s": 5.0,
        "paper_M1_clustering_plus_topology_s": 37.8 + 159.9,
        "dataset_node_seconds": {k: round(v, 2) for k, v in per_stage.items()},
        "dataset_slowest_sketch": {k: {"item": v[1], "s": round(v[0], 2)} for k, v in slowest.items()},
        "network_scores": {k: round(v, 4) for k, v in scores.items() if isinstance(v, float)},
        "failed": record["summary"]["failed"],
    }


def _timed(seconds: dict[str, float], name: str, func: Callable[[], Any]) -> Any:
    t = time.perf_counter()
    result = func()
    seconds[name] = time.perf_counter() - t
    return result
