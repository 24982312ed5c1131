"""Run records (one JSON per run in the store) and the summary ``run --json`` prints."""
from __future__ import annotations

import datetime as _dt
import uuid
from collections import Counter
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import Any

from .errors import RunFailedError
from .graph import Ref, Spec, exec_id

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
        **({} if ref.element is None else {"element": ref.element}),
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
    lines = [f"FAILED item={r.item} node={_node_label(r)}: {r.error}" for r in refs if r.status == "failed"]
    skipped = sum(r.status == "skipped" for r in refs)
    if skipped:
        lines.append(f"SKIPPED {skipped} execution(s) downstream of failures")
    lines.extend(f"WARNING item={r.item} node={_node_label(r)}: {w}" for r in refs for w in r.warnings)
    return lines


def _node_label(ref: Ref) -> str:
    return ref.node if ref.element is None else f"{ref.node}[{ref.element}]"


@dataclass(frozen=True)
class Execution:
    """One execution of a run record: a node on an item (``"*"`` for a dataset-level node), and
    for a fanned-out node one of its elements."""

    item: str
    node: str
    status: str
    seconds: float
    outputs: Mapping[str, str]
    inputs: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))
    key: str | None = None
    error: str | None = None
    warnings: tuple[str, ...] = ()
    element: str | None = None


@dataclass(frozen=True)
class RunRecord:
    """A typed, read-only view of a run record (the JSON ``run`` returns and the store keeps).

    Examples
    --------
    >>> r = RunRecord.of({"run_id": "r1", "items": ["a"], "summary": {"failed": 1}, "executions": [
    ...     {"item": "a", "node": "load", "status": "computed", "seconds": 0.5, "outputs": {"x": "h1"}},
    ...     {"item": "a", "node": "fit", "status": "failed", "seconds": 0.1, "outputs": {}, "error": "boom"}]})
    >>> r.output("a", "x"), r.output("a", "y"), [e.node for e in r.failures()]
    ('h1', None, ['fit'])
    >>> r.artifact("a", "x")
    'h1'

    """

    run_id: str
    items: tuple[str, ...]
    summary: Mapping[str, Any]
    executions: tuple[Execution, ...]

    @classmethod
    def of(cls, record: Mapping[str, Any]) -> RunRecord:
        executions = tuple(Execution(item=e["item"], node=e["node"], status=e["status"],
                                     seconds=float(e.get("seconds") or 0.0),
                                     outputs=MappingProxyType(dict(e.get("outputs") or {})),
                                     inputs=MappingProxyType(dict(e.get("inputs") or {})), key=e.get("key"),
                                     error=e.get("error"), warnings=tuple(e.get("warnings") or ()),
                                     element=e.get("element"))
                           for e in record["executions"])
        return cls(run_id=str(record.get("run_id", "")), items=tuple(record.get("items", ())),
                   summary=MappingProxyType(dict(record.get("summary", {}))), executions=executions)

    def output(self, item: str, name: str) -> str | None:
        """Content hash of output *name* of *item* (None when the run did not make it)."""
        return next((e.outputs[name] for e in self.executions if e.item == item and name in e.outputs), None)

    def artifact(self, item: str, name: str) -> str | None:
        """Content hash of output or source input *name* of *item* (None when the run has none)."""
        return self._artifacts.get((item, name))

    @cached_property
    def _artifacts(self) -> dict[tuple[str, str], str]:
        index: dict[tuple[str, str], str] = {}
        for e in self.executions:  # sources (inputs) first, so an output of the same name wins
            for n, h in e.inputs.items():
                if isinstance(h, str):
                    index.setdefault((e.item, n), h)
        for e in self.executions:
            index.update({(e.item, n): h for n, h in e.outputs.items()})
        return index

    def outputs(self, name: str) -> dict[str, str]:
        """Item -> content hash of output *name*, for every item the run made it for."""
        return {e.item: e.outputs[name] for e in self.executions if name in e.outputs}

    def of_node(self, node: str) -> tuple[Execution, ...]:
        return tuple(e for e in self.executions if e.node == node)

    def of_item(self, item: str) -> tuple[Execution, ...]:
        return tuple(e for e in self.executions if e.item == item)

    def failures(self, item: str | None = None) -> tuple[Execution, ...]:
        """The failed executions (of *item* only, when given)."""
        return tuple(e for e in self.executions if e.status == "failed" and (item is None or e.item == item))

    def raise_for_failures(self, what: str = "") -> None:
        """Raise :class:`~s2s_graph.errors.RunFailedError` naming the first failure, if any failed;
        *what* (e.g. the job's name) starts the message."""
        failed = self.failures()
        if failed:
            first = failed[0]
            raise RunFailedError(f"{what + ': ' if what else ''}{len(failed)} executions failed, first "
                                 f"{exec_id(first.item, first.node, first.element)}: {first.error}")

    def failure_lines(self) -> list[str]:
        """:func:`failure_lines` of the record's executions."""
        return failure_lines(Ref(exec_id=exec_id(e.item, e.node, e.element), item=e.item, node=e.node,
                                 status=e.status, error=e.error, warnings=e.warnings, element=e.element)
                             for e in self.executions)


def record_failure_lines(record: Mapping[str, Any]) -> list[str]:
    """:func:`failure_lines` of a run record's execution entries (as ``run`` returns them)."""
    return RunRecord.of(record).failure_lines()


def previous_executions(records: Iterable[Mapping[str, Any]]) -> dict[tuple[str, str, str | None], dict[str, Any]]:
    """Latest recorded execution per (item, node, element), from records given newest first."""
    latest: dict[tuple[str, str, str | None], dict[str, Any]] = {}
    for record in records:
        for entry in record.get("executions", []):
            if entry.get("key") and entry["status"] in ("computed", "cached", "cutoff"):
                latest.setdefault((entry["item"], entry["node"], entry.get("element")), entry)
    return latest
