"""Item targets (``NAME@ITEM``) on the toy pipeline: only the executions they need run."""
from __future__ import annotations

import doctest

import pytest

import s2s_graph.targets
from s2s_graph.errors import PipelineError
from tests.conftest import run_quiet
from tests.engine.helpers import by_node


def test_the_module_example_holds():
    assert doctest.testmod(s2s_graph.targets).failed == 0


def test_an_item_target_runs_that_items_executions_only(job, store):
    record = run_quiet(job, store, targets=["spectrum@toy003", "clipped@toy007"])
    ran = {(e["node"], e["item"]) for e in record["executions"]}
    assert ran == {("make_signal", "toy003"), ("spectrum", "toy003"), ("make_signal", "toy007"),
                   ("scale", "toy007"), ("clip", "toy007")}
    # a fan-in target needs every item's upstream executions, however it is named
    record = run_quiet(job, store, targets=["dataset_summary@*"])
    assert by_node(record)["summarize"]["computed"] == 40 and "spectrum" not in by_node(record)


@pytest.mark.parametrize(
    "target, match",
    [
        ("spectrum@toy999", r"unknown item 'toy999' in target 'spectrum@toy999' \(did you mean"),
        ("dataset_summary@toy001", r"expected an execution of 'dataset_summary' for item 'toy001'.*got none"),
        ("spectrum@*", r"expected an execution of 'spectrum' for item '\*'"),
        ("spectrm@toy001", r"unknown target 'spectrm' \(did you mean 'spectrum'"),
    ],
)
def test_bad_item_targets_are_clear_errors(job, store, target, match):
    with pytest.raises(PipelineError, match=match):
        run_quiet(job, store, targets=[target])
