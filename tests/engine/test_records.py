from __future__ import annotations

import doctest

import pytest

import s2s_graph.records
from s2s_graph.errors import RunFailedError
from s2s_graph.records import RunRecord

from ..conftest import run_quiet


def test_doctests():
    assert doctest.testmod(s2s_graph.records).failed == 0


def test_a_toy_run_read_as_a_typed_record(job, store):
    record = run_quiet(job, store)
    typed = RunRecord.of(record)
    assert typed.run_id == record["run_id"] and list(typed.items) == record["items"]
    assert len(typed.executions) == len(record["executions"]) == typed.summary["nodes"]
    first = record["executions"][0]
    name, content_hash = next(iter(first["outputs"].items()))
    assert typed.output(first["item"], name) == content_hash
    assert typed.outputs(name)[first["item"]] == content_hash
    assert typed.output(first["item"], "no such output") is None
    assert {e.node for e in typed.of_node(first["node"])} == {first["node"]}
    assert {e.item for e in typed.of_item(first["item"])} == {first["item"]}
    assert typed.failures() == () and typed.failure_lines() == []
    typed.raise_for_failures()  # nothing failed: no error


def test_failures_are_named_and_raised():
    typed = RunRecord.of({"run_id": "r", "items": ["a", "b"], "summary": {}, "executions": [
        {"item": "a", "node": "fit", "status": "failed", "seconds": None, "outputs": {}, "error": "bad stroke 3"},
        {"item": "b", "node": "fit", "status": "computed", "seconds": 1.0, "outputs": {"m": "h"}},
        {"item": "a", "node": "score", "status": "skipped", "seconds": 0.0, "outputs": {}}]})
    assert [e.item for e in typed.failures()] == ["a"] and typed.failures("b") == ()
    assert typed.executions[0].seconds == 0.0  # a failed execution may record no time
    assert typed.failure_lines() == ["FAILED item=a node=fit: bad stroke 3",
                                     "SKIPPED 1 execution(s) downstream of failures"]
    with pytest.raises(RunFailedError, match="1 executions failed, first a/fit: bad stroke 3"):
        typed.raise_for_failures()


def test_the_typed_record_cannot_be_changed():
    typed = RunRecord.of({"executions": [{"item": "a", "node": "n", "status": "computed", "outputs": {"x": "h"}}]})
    with pytest.raises(AttributeError):
        typed.run_id = "other"  # type: ignore[misc]
    with pytest.raises(TypeError):
        typed.executions[0].outputs["x"] = "changed"  # type: ignore[index]
