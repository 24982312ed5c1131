"""Source kinds: a ``Stored`` source reads another job's artifact from the store by content hash."""
from __future__ import annotations

from s2s_graph.node import node
from s2s_graph.pipeline import Job, Pipeline, Stored, Value
from tests.conftest import run_quiet
from tests.engine.helpers import statuses


def scale(x: float, model: dict) -> float:
    return x * model["factor"]


def _job(model_hash: str) -> Job:
    pipe = Pipeline([node(scale, inputs=["x", "model"], outputs="y")], sources=["x", "model"])
    return Job("stored", pipe, lambda: {f"i{k}": {"x": Value(float(k)), "model": Stored(model_hash)} for k in range(3)})


def test_stored_source_is_loaded_from_the_store_and_keyed_by_its_hash(store):
    two, three = store.put({"factor": 2.0}), store.put({"factor": 3.0})
    first = run_quiet(_job(two), store)
    assert first["summary"]["computed"] == 3 and first["summary"]["failed"] == 0
    y = {e["item"]: store.load(e["outputs"]["y"]) for e in first["executions"]}
    assert y == {"i0": 0.0, "i1": 2.0, "i2": 4.0}
    assert run_quiet(_job(two), store)["summary"]["computed"] == 0  # same artifact: cached
    other = run_quiet(_job(three), store)  # another artifact: every item recomputed
    assert set(statuses(other).values()) == {"computed"}
    assert store.load(next(e["outputs"]["y"] for e in other["executions"] if e["item"] == "i2")) == 6.0


def test_a_missing_stored_artifact_fails_its_items_not_the_run(store):
    record = run_quiet(_job("0" * 64), store)
    assert record["summary"]["failed"] == 3
    assert all(e["error"] for e in record["executions"])
