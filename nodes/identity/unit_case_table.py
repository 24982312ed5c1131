"""The hand-made cases' checks in one table (the identity suite's unit section)."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from nodes.identity.unit_cases import UNIT_CASES


def unit_case_table(checks: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    """Every case's :func:`~nodes.identity.unit_case_check.unit_case_check`, in :data:`UNIT_CASES` order.

    Parameters
    ----------
    checks : mapping of item id to dict
        Each case's check (fan-in).

    Returns
    -------
    dict
        ``{"n_cases", "n_passed", "cases": [check, …]}``; cases not in :data:`UNIT_CASES` last, by name.

    Raises
    ------
    ValueError
        No checks.

    Examples
    --------
    >>> unit_case_table({"b": {"case": "circle", "passed": False}, "a": {"case": "helix", "passed": True}})
    {'n_cases': 2, 'n_passed': 1, 'cases': [{'case': 'circle', 'passed': False}, {'case': 'helix', 'passed': True}]}
    """
    if not checks:
        raise ValueError("expected at least one case check, got none")
    order = {name: k for k, name in enumerate(UNIT_CASES)}
    rows = sorted((dict(c) for c in checks.values()), key=lambda c: (order.get(c["case"], len(order)), c["case"]))
    return {"n_cases": len(rows), "n_passed": sum(bool(r["passed"]) for r in rows), "cases": rows}
