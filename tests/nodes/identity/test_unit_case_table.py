"""unit_case_table: the cases' checks in the order of UNIT_CASES, with the pass count."""
from __future__ import annotations

import doctest

import pytest

import nodes.identity.unit_case_table
from nodes.identity.unit_case_table import unit_case_table
from nodes.identity.unit_cases import UNIT_CASES


def test_cases_in_table_order_unknown_ones_last():
    checks = {name: {"case": name, "passed": name != "helix"} for name in reversed(list(UNIT_CASES))}
    checks["zz"] = {"case": "extra", "passed": True}
    table = unit_case_table(checks)
    assert [c["case"] for c in table["cases"]] == [*UNIT_CASES, "extra"]
    assert table["n_cases"] == len(UNIT_CASES) + 1 and table["n_passed"] == len(UNIT_CASES)


def test_no_checks():
    with pytest.raises(ValueError, match="expected at least one case check, got none"):
        unit_case_table({})


def test_examples():
    assert doctest.testmod(nodes.identity.unit_case_table).failed == 0
