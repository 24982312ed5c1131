"""Reading run records in tests."""
from __future__ import annotations

from typing import Any


def _execution(e: dict[str, Any]) -> tuple[str, str]:
    """(item, node), the node as ``node[element]`` for one element of a fanned-out node."""
    return e["item"], e["node"] if e.get("element") is None else f"{e['node']}[{e['element']}]"


def statuses(record: dict[str, Any]) -> dict[tuple[str, str], str]:
    return {_execution(e): e["status"] for e in record["executions"]}


def outputs(record: dict[str, Any]) -> dict[tuple[str, str], dict[str, str]]:
    return {_execution(e): e["outputs"] for e in record["executions"]}


def by_node(record: dict[str, Any]) -> dict[str, dict[str, int]]:
    return record["summary"]["by_node"]


def nodes_with(record: dict[str, Any], status: str) -> set[str]:
    return {n for n, c in by_node(record).items() if c[status]}
