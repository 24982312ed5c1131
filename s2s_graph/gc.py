"""``s2s gc``: remove what the last K runs cannot reach."""
from __future__ import annotations

import time
from typing import Any

from .store import Store

#: Temporary write directories younger than this may belong to a running writer.
TMP_GRACE_S = 3600.0


def collect(store: Store, *, keep_runs: int = 5, dry_run: bool = False) -> dict[str, Any]:
    """Delete artifacts, execution keys and run records not reachable from the last *keep_runs* runs.

    Returns what was (or, with *dry_run*, would be) freed: counts and bytes.
    """
    if keep_runs < 0:
        raise ValueError(f"expected keep_runs >= 0, got {keep_runs}")
    run_ids = store.run_ids()
    kept = run_ids[len(run_ids) - keep_runs:] if keep_runs else []
    keep_hashes: set[str] = set()
    keep_keys: set[str] = set()
    for run_id in kept:
        record = store.read_run(run_id) or {}
        for entry in record.get("executions", []):
            keep_hashes.update(entry.get("outputs", {}).values())
            if entry.get("key"):
                keep_keys.add(entry["key"])
    freed = {"objects": 0, "bytes": 0, "keys": 0, "runs": 0, "tmp": 0, "dry_run": dry_run, "kept_runs": len(kept)}
    for h in list(store.iter_objects()):
        if h not in keep_hashes:
            freed["objects"] += 1
            freed["bytes"] += store.size(h)
            if not dry_run:
                store.remove(store.object_path(h))
    for k in list(store.iter_keys()):
        if k not in keep_keys:
            freed["keys"] += 1
            if not dry_run:
                store.remove(store.key_path(k))
    for run_id in run_ids:
        if run_id not in kept:
            freed["runs"] += 1
            if not dry_run:
                store.remove(store.path("runs", f"{run_id}.json"))
    for path, age in tmp_entries(store):
        if age > TMP_GRACE_S:
            freed["tmp"] += 1
            if not dry_run:
                store.remove(path)
    return freed


def entry_mtime(entry: dict[str, Any]) -> float:
    """Modification time (POSIX seconds) of an fsspec ``ls``/``info`` entry; 0 when unknown."""
    mtime = entry.get("mtime") or entry.get("LastModified") or entry.get("created") or 0
    return mtime.timestamp() if hasattr(mtime, "timestamp") else float(mtime)


def tmp_entries(store: Store) -> list[tuple[str, float]]:
    """``(path, age in seconds)`` of every temporary write directory under ``tmp/``."""
    try:
        entries = store.fs.ls(store.path("tmp"), detail=True)
    except FileNotFoundError:
        return []
    now = time.time()
    return [(entry["name"], now - entry_mtime(entry)) for entry in entries]
