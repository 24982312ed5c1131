"""Run records (one JSON per run in the store) and the summary ``run --json`` prints."""
from __future__ import annotations

import datetime as _dt
import uuid
from collections import Counter
from collections.abc import Iterable, Mapping
from typing import Any

from .graph import Ref, Spec

STATUSES = ("computed", "cached", "cutoff", "failed", "skipped")


def new_run_id() -> str:
    """Sortable run id: UTC time to the microsecond plus a random suffix."""
    return _dt.datetime.now(_dt.UTC).strftime("%Y%m%dT%H%M%S%fZ") + "-" + uuid.uuid4().hex[:6]


def summarize(refs: Iterable[Ref], wall_s: float) -> dict[str, Any]:
    """Counts over executions, overall and per node."""
    refs = list(refs)
    totals = Counter(r.status for r in refs)
    by_node: dict[str, Counter[str]] = {}
    for r in refs:
        by_node.setdefault(r.node, Counter())[r.status] += 1
    return {
        "nodes": len(refs),
        **{s: totals.get(s, 0) for s in STATUSES},
        "wall_s": round(wall_s, 4),
        "by_node": {n: {s: c.get(s, 0) for s in STATUSES} for n, c in by_node.items()},
    }


def execution_entry(spec: Spec, ref: Ref) -> dict[str, Any]:
    return {
        "item": ref.item,
        "node": ref.node,
        "key": ref.key,
        "status": ref.status,
        "seconds": round(ref.seconds, 6),
        "inputs": dict(ref.inputs),
        "outputs": dict(ref.outputs),
        "params": dict(spec.params),
        "version": spec.node.version,
        "code": spec.node.code,
        "error": ref.error,
        "traceback": ref.traceback,
        "warnings": list(ref.warnings),
    }


def failure_lines(refs: Iterable[Ref]) -> list[str]:
    """One line per failed execution (skipped descendants are counted, not listed)."""
    refs = list(refs)
    lines = [f"FAILED item={r.item} node={r.node}: {r.error}" for r in refs if r.status == "failed"]
    skipped = sum(r.status == "skipped" for r in refs)
    if skipped:
        lines.append(f"SKIPPED {skipped} execution(s) downstream of failures")
    lines.extend(f"WARNING item={r.item} node={r.node}: {w}" for r in refs for w in r.warnings)
    return lines


def record_failure_lines(record: Mapping[str, Any]) -> list[str]:
    """:func:`failure_lines` of a run record's execution entries (as ``run`` returns them)."""
    return failure_lines(Ref(exec_id=f"{e['item']}/{e['node']}", item=e["item"], node=e["node"], status=e["status"], error=e.get("error"),
                             warnings=tuple(e.get("warnings", ()))) for e in record["executions"])


def output_hash(record: Mapping[str, Any], item: str, name: str) -> str | None:
    """Content hash of output *name* of *item* in run *record* (None when the run did not make it)."""
    return next((e["outputs"][name] for e in record["executions"] if e["item"] == item and name in e["outputs"]),
                None)


def previous_executions(records: Iterable[Mapping[str, Any]]) -> dict[tuple[str, str], dict[str, Any]]:
    """Latest recorded execution per (item, node), from records given newest first."""
    latest: dict[tuple[str, str], dict[str, Any]] = {}
    for record in records:
        for entry in record.get("executions", []):
            if entry.get("key") and entry["status"] in ("computed", "cached", "cutoff"):
                latest.setdefault((entry["item"], entry["node"]), entry)
    return latest
