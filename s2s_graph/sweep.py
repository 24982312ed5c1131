"""``s2s sweep``: run a job for every value (or grid point) of swept parameters.

Runs share the store, so every execution the grid points have in common is computed once;
each point's row shows the run counts and, when the job names a metrics artifact, its
scalar entries.
"""
from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping
from typing import Any

from .errors import ParameterError
from .executor import Scheduler, run
from .params import parse_set
from .pipeline import Job
from .store import Store


def split_values(raw: str) -> list[str]:
    """Split ``v1,v2,[a,b]`` on the commas outside brackets."""
    values, depth, current = [], 0, ""
    for ch in raw:
        depth += ch in "[{("
        depth -= ch in "]})"
        if ch == "," and depth == 0:
            values.append(current)
            current = ""
        else:
            current += ch
    values.append(current)
    return [v.strip() for v in values if v.strip()]


def grid(assignments: Iterable[str]) -> list[dict[str, dict[str, str]]]:
    """All combinations of the swept values, as override tables."""
    axes = [(n, p, split_values(raw)) for n, p, raw in parse_set(assignments)]
    if not axes:
        raise ParameterError("expected at least one --set NODE.PARAM=v1,v2,…, got none")
    points = []
    for combo in itertools.product(*(values for _, _, values in axes)):
        table: dict[str, dict[str, str]] = {}
        for (n, p, _), value in zip(axes, combo):
            table.setdefault(n, {})[p] = value
        points.append(table)
    return points


def metrics_of(store: Store, record: Mapping[str, Any], artifact: str | tuple[str, ...] | None) -> dict[str, Any]:
    """Scalar entries of the dataset-level *artifact* (or artifacts) produced by *record*'s run.

    With several artifacts, a key that two of them share is prefixed ``artifact.key``.
    """
    names = (artifact,) if isinstance(artifact, str) else tuple(artifact or ())
    found: dict[str, dict[str, Any]] = {}
    for name in names:
        for entry in record["executions"]:
            if name in entry.get("outputs", {}):
                value = store.load(entry["outputs"][name])
                if isinstance(value, Mapping):
                    found[name] = {k: v for k, v in value.items() if isinstance(v, (int, float, str, bool))}
                break
    counts: dict[str, int] = {}
    for table in found.values():
        for k in table:
            counts[k] = counts.get(k, 0) + 1
    return {(k if counts[k] == 1 else f"{name}.{k}"): v for name, table in found.items() for k, v in table.items()}


def sweep(
    job: Job,
    store: Store,
    swept: Iterable[str],
    base: Mapping[str, Mapping[str, Any]] | None = None,
    *,
    scheduler: Scheduler | None = None,
    progress: bool = True,
) -> list[dict[str, Any]]:
    """Run every grid point; return one row per point (values, counts, metrics, run id)."""
    rows = []
    for point in grid(swept):
        overrides = {n: dict(v) for n, v in (base or {}).items()}
        for n, values in point.items():
            overrides.setdefault(n, {}).update(values)
        record = run(job, store, overrides, scheduler=scheduler, progress=progress, extra={"sweep_point": point})
        summary = record["summary"]
        rows.append(
            {
                "point": {f"{n}.{p}": v for n, vs in point.items() for p, v in vs.items()},
                "run_id": record["run_id"],
                **{k: summary[k] for k in ("computed", "cached", "cutoff", "failed", "wall_s")},
                "metrics": metrics_of(store, record, job.metrics),
            }
        )
    return rows
