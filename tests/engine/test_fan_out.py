"""Fan-out over a listing's elements and the gather that reads them: one cached execution per
element, recomputed per element, visible to ``plan``, and validated when a pipeline is built."""
from __future__ import annotations

import pytest

from s2s_graph.errors import PipelineError
from s2s_graph.node import node
from s2s_graph.pipeline import Job, Pipeline, Value
from s2s_graph.plan import plan
from s2s_graph.records import RunRecord
from s2s_graph.store import Store
from tests.conftest import run_quiet


def folds(*, k: int = 3, weights: tuple[float, ...] = (1.0, 2.0, 3.0)) -> dict[str, dict]:
    return {f"fold {i}": {"fold": i, "weight": weights[i]} for i in range(k)}


def fit(data: list, fold: dict, *, offset: float = 0.0) -> float:
    if fold["weight"] < 0:
        raise ValueError(f"expected a weight >= 0, got {fold['weight']}")
    return fold["weight"] * sum(data) + fold["fold"] + offset


def gather(fits: dict) -> list:
    return [[name, value] for name, value in fits.items()]


def total(data: list) -> list:
    return list(data)


def pooled(data: dict) -> list:
    return sorted(v for values in data.values() for v in values)


def _job(per_item: bool = False) -> Job:
    if per_item:  # fan-out per item, gathered per item
        nodes = [node(total, inputs="data", outputs="values"),
                 node(fit, inputs="values", outputs="model", fan_out=folds),
                 node(gather, inputs="model", outputs="models")]
    else:  # dataset-level fan-out, read by a dataset-level gather and by every item
        nodes = [node(pooled, inputs="data", outputs="values", fan_in=True),
                 node(fit, inputs="values", outputs="model", fan_out=folds),
                 node(gather, inputs="model", outputs="models")]
    pipe = Pipeline(nodes, sources=["data"])
    return Job("fan-out-toy", pipe, lambda: {"a": {"data": Value([1, 2])}, "b": {"data": Value([3])}})


def _store(tmp_path) -> Store:
    return Store(str(tmp_path / "store"))


def test_one_execution_per_element_and_the_gather_in_listing_order(tmp_path):
    store = _store(tmp_path)
    record = RunRecord.of(run_quiet(_job(), store))
    fits = record.of_node("fit")
    assert [e.element for e in fits] == ["fold 0", "fold 1", "fold 2"]
    assert {e.item for e in fits} == {"*"}
    models = store.load(record.output("*", "models"))
    assert models == [["fold 0", 6.0], ["fold 1", 13.0], ["fold 2", 20.0]]


def test_per_item_fan_out_gathers_each_items_elements(tmp_path):
    store = _store(tmp_path)
    record = RunRecord.of(run_quiet(_job(per_item=True), store))
    assert len(record.of_node("fit")) == 6
    assert store.load(record.output("b", "models")) == [["fold 0", 3.0], ["fold 1", 7.0], ["fold 2", 11.0]]


def test_changing_one_element_recomputes_only_it(tmp_path):
    store = _store(tmp_path)
    run_quiet(_job(), store)
    record = RunRecord.of(run_quiet(_job(), store, {"fit": {"weights": (1.0, 2.0, 5.0)}}))
    assert {e.element: e.status for e in record.of_node("fit")} == {"fold 0": "cached", "fold 1": "cached",
                                                                      "fold 2": "computed"}
    assert record.of_node("gather")[0].status == "computed"


def test_a_function_parameter_recomputes_every_element(tmp_path):
    store = _store(tmp_path)
    run_quiet(_job(), store)
    record = RunRecord.of(run_quiet(_job(), store, {"fit": {"offset": 1.0}}))
    assert {e.status for e in record.of_node("fit")} == {"computed"}


def test_plan_lists_the_elements_that_would_run(tmp_path):
    store = _store(tmp_path)
    run_quiet(_job(), store)
    planned = plan(_job(), store, {"fit": {"weights": (1.0, 2.0, 5.0)}})
    fits = [e for e in planned["would_run"] if e["node"] == "fit"]
    assert [(e["element"], e["reason"]) for e in fits] == [("fold 2", "input 'fold' changed")]
    assert planned["by_node"]["fit"] == {"computed": 1, "cached": 2, "cutoff": 0, "failed": 0, "skipped": 0}


def test_a_failed_element_skips_the_gather_and_names_the_element(tmp_path):
    store = _store(tmp_path)
    record = RunRecord.of(run_quiet(_job(), store, {"fit": {"weights": (1.0, -1.0, 3.0)}}))
    failed = record.failures()
    assert [(e.node, e.element) for e in failed] == [("fit", "fold 1")]
    gathered = record.of_node("gather")[0]
    assert gathered.status == "skipped" and "fold 1" in gathered.error
    assert any("node=fit[fold 1]" in line for line in record.failure_lines())


def test_an_element_keyed_by_its_value_is_shared_across_listings(tmp_path):
    store = _store(tmp_path)
    run_quiet(_job(), store)
    record = RunRecord.of(run_quiet(_job(), store, {"fit": {"k": 2}}))
    assert {e.status for e in record.of_node("fit")} == {"cached"}
    assert store.load(record.output("*", "models")) == [["fold 0", 6.0], ["fold 1", 13.0]]


def fit_again(model: dict, fold: dict) -> float:
    return 0.0


def listing_with_positional(k: int = 2) -> dict:
    return {"x": k}


def offset_listing(*, offset: float = 0.0) -> dict:
    return {"x": offset}


@pytest.mark.parametrize("build, match", [
    (lambda: [node(pooled, inputs="data", outputs="values", fan_in=True),
              node(fit, inputs="values", outputs="model", fan_out=folds),
              node(fit_again, inputs="model", outputs="again", fan_out=folds)],
     "expected a node that gathers its elements in between"),
    (lambda: [node(total, inputs="data", outputs="values"),
              node(fit, inputs="values", outputs="model", fan_out=folds),
              node(gather, inputs="model", outputs="models", fan_in=True)],
     "expected a per-item node that gathers its elements first"),
    (lambda: [node(fit, inputs=["data", "extra"], outputs="model", fan_out=folds)],
     "and its element last"),
    (lambda: [node(fit, inputs="data", outputs="model", fan_out=listing_with_positional)],
     "keyword-only parameters only"),
    (lambda: [node(fit, inputs="data", outputs="model", fan_out=offset_listing)],
     r"got both declaring \['offset'\]"),
])
def test_invalid_fan_out_wiring(build, match):
    with pytest.raises(PipelineError, match=match):
        Pipeline(build(), sources=["data", "extra"])


@pytest.mark.parametrize("listing, match", [
    (lambda: {}, "to list at least one element"),
    (lambda: {"a/b": 1}, r"without '/', '\[' or '\]'"),
    (lambda: [1, 2], "to list at least one element"),
])
def test_invalid_listings(listing, match):
    n = node(fit, inputs="data", outputs="model", fan_out=listing)
    with pytest.raises(PipelineError, match=match):
        n.elements({})


def test_doctests():
    import doctest

    import s2s_graph.node

    result = doctest.testmod(s2s_graph.node)
    assert result.attempted > 0 and result.failed == 0
