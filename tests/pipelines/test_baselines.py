"""The point-cloud baselines run through the engine on two sketches and are scored like our surfaces."""
from __future__ import annotations

import pytest

from pipelines.dataset import dataset_job
from s2s_graph.executor import Scheduler, run
from s2s_graph.store import Store

from .conftest import artifact

pytestmark = pytest.mark.slow


def test_baselines_on_two_sketches(tmp_path):
    store = Store(str(tmp_path / "store"))
    record = run(dataset_job(), store, {"items": {"only": ("P03_03", "E02_01")}}, scheduler=Scheduler("sync"),
                 progress=False, targets=["baseline_scores"])
    assert record["summary"]["failed"] == 0
    assert not any(e["node"] in ("train_classifier", "recover_topology") for e in record["executions"])
    scores = artifact(store, record, "*", "baseline_scores")
    for method in ("poisson", "ball_pivoting", "alpha_shape"):
        assert scores[method]["n_sketches"] == 2
        assert 0 <= scores[method]["fscore_1pct"] <= 1
    surface = artifact(store, record, "P03_03", "poisson")
    assert surface.method == "poisson" and len(surface.triangles) > 0
    again = run(dataset_job(), store, {"items": {"only": ("P03_03", "E02_01")}}, scheduler=Scheduler("sync"),
                progress=False, targets=["baseline_scores"])
    assert again["summary"]["computed"] == 0  # cached
