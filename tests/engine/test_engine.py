"""Acceptance of the engine semantics on the toy pipeline (40 items, 5 chained nodes, a side
branch and a fan-in), checked through the run records."""
from __future__ import annotations

import dataclasses

from s2s_graph.executor import Scheduler
from s2s_graph.pipeline import Job, Pipeline
from s2s_graph.records import record_failure_lines
from tests.conftest import run_quiet
from tests.engine.helpers import by_node, nodes_with, outputs, statuses

TOTAL = 40 * 6 + 1  # six per-item nodes over 40 items, one fan-in


def test_toy_pipeline_is_large_enough(job):
    assert len(job.pipeline.order) >= 5
    assert sum(job.pipeline.is_global.values()) == 1
    assert len(job.make_items({"count": 40, "bad": ()})) == 40


def test_second_identical_run_computes_nothing(job, warm_store, cold_record):
    first, store = cold_record, warm_store
    assert first["summary"]["computed"] == TOTAL
    second = run_quiet(job, store)
    assert second["summary"]["computed"] == 0
    assert second["summary"]["cached"] == TOTAL
    assert outputs(first) == outputs(second)


def test_middle_parameter_recomputes_node_and_descendants_only(job, warm_store):
    store = warm_store
    record = run_quiet(job, store, {"smooth": {"window": 7}})
    counts = by_node(record)
    for name in ("smooth", "summarize"):
        assert counts[name]["computed"] == 40, name
    assert counts["dataset_summary"]["computed"] == 1
    for name in ("make_signal", "scale", "clip", "spectrum"):  # ancestors and the unrelated branch
        assert counts[name]["cached"] == 40, name
    assert record["summary"]["computed"] == 81


def test_byte_identical_output_cuts_off_descendants(job, warm_store):
    store = warm_store
    record = run_quiet(job, store, {"clip": {"max_abs": 1000.0}})  # no sample reaches the bound
    counts = by_node(record)
    assert counts["clip"]["computed"] == 40
    assert counts["smooth"]["cutoff"] == counts["summarize"]["cutoff"] == 40
    assert counts["dataset_summary"]["cutoff"] == 1
    assert nodes_with(record, "computed") == {"clip"}


def test_a_b_a_serves_a_from_the_store(job, store):
    a = run_quiet(job, store, {"scale": {"factor": 2.0}})
    b = run_quiet(job, store, {"scale": {"factor": 3.0}})
    again = run_quiet(job, store, {"scale": {"factor": 2.0}})
    assert b["summary"]["computed"] > 0
    assert again["summary"]["computed"] == 0
    assert outputs(again) == outputs(a)


def test_version_bump_invalidates_node_and_descendants_only(job, warm_store):
    store = warm_store
    nodes = [dataclasses.replace(n, version="2") if n.name == "clip" else n for n in job.pipeline.nodes.values()]
    bumped = Job(job.name, Pipeline(nodes, sources=job.pipeline.sources), job.items)
    record = run_quiet(bumped, store)
    assert by_node(record)["clip"]["computed"] == 40
    assert nodes_with(record, "computed") == {"clip"}  # same bytes out: the rest is cut off
    assert nodes_with(record, "cutoff") == {"smooth", "summarize", "dataset_summary"}
    assert by_node(record)["scale"]["cached"] == by_node(record)["spectrum"]["cached"] == 40


def test_one_failing_item_leaves_the_others_complete(job, store):
    record = run_quiet(job, store, {"items": {"bad": (3,)}})
    status = statuses(record)
    assert status["toy003", "make_signal"] == "failed"
    assert all(status["toy003", n] == "skipped" for n in ("scale", "clip", "smooth", "summarize", "spectrum"))
    assert all(s in ("computed", "cached") for (item, _), s in status.items() if item not in ("toy003",))
    assert status["*", "dataset_summary"] == "computed"  # over the 39 good items, with a warning
    failed = [e for e in record["executions"] if e["status"] == "failed"]
    assert "Traceback" in failed[0]["traceback"]
    lines = record_failure_lines(record)
    assert lines[0] == "FAILED item=toy003 node=make_signal: ValueError: expected length >= 1, got 0"
    assert any("left out" in line and "toy003" in line for line in lines)


def test_rerun_after_failure_resumes(job, store):
    run_quiet(job, store, {"items": {"bad": (3,)}})
    record = run_quiet(job, store)  # item 3 fixed
    counts = record["summary"]
    assert counts["computed"] == 6 + 1  # the fixed item's six nodes and the fan-in
    assert counts["failed"] == 0


def test_memory_store(job, memory_store, cold_record):
    first = run_quiet(job, memory_store, scheduler=Scheduler("threads", workers=2))
    second = run_quiet(job, memory_store, scheduler=Scheduler("threads", workers=2))
    assert first["summary"]["computed"] == TOTAL
    assert second["summary"]["cached"] == TOTAL
    assert outputs(first) == outputs(cold_record)  # same content hashes as a local directory


def test_memory_store_refuses_process_schedulers(job, memory_store):
    import pytest

    from s2s_graph.errors import S2SError

    with pytest.raises(S2SError, match="lives in this process only"):
        run_quiet(job, memory_store, scheduler=Scheduler("processes"))



def test_targets_run_only_what_they_need(job, store):
    import pytest

    from s2s_graph.errors import PipelineError

    record = run_quiet(job, store, targets=["spectrum"])
    assert set(by_node(record)) == {"make_signal", "spectrum"}
    assert record["summary"]["computed"] == 80
    record = run_quiet(job, store, targets=["clip", "dataset_summary"])
    assert by_node(record)["make_signal"]["cached"] == 40 and "spectrum" not in by_node(record)
    assert by_node(record)["dataset_summary"]["computed"] == 1
    with pytest.raises(PipelineError, match=r"unknown target 'spectrm' \(did you mean 'spectrum'"):
        run_quiet(job, store, targets=["spectrm"])


def test_metrics_from_several_artifacts_prefix_shared_keys(warm_store, cold_record):
    from s2s_graph.sweep import metrics_of

    one = metrics_of(warm_store, cold_record, "dataset_summary")
    assert one and all("." not in k for k in one)

    class FakeStore:
        def load(self, h):
            return {"a": {"accuracy": 0.9, "n": 3}, "b": {"edge_f1": 0.5, "n": 7, "rows": [1]}}[h]

    record = {"executions": [{"item": "*", "node": "score", "status": "computed", "outputs": {"scores": "a"}},
                             {"item": "*", "node": "net", "status": "cached", "outputs": {"network": "b"}}]}
    assert metrics_of(FakeStore(), record, ("scores", "network")) == {
        "accuracy": 0.9, "scores.n": 3, "edge_f1": 0.5, "network.n": 7}
    assert metrics_of(FakeStore(), record, ("missing",)) == {}
