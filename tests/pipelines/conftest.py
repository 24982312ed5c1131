from __future__ import annotations

from pathlib import Path

import pytest

from pipelines.dataset import dataset_job
from s2s_graph.executor import Scheduler, run
from s2s_graph.store import Store

#: One-point grids keep the classifier's grid searches to seconds in tests; the dataset-wide
#: figures with the default grids come from `s2s classifier report` and `s2s bench classifier`.
SMALL_GRIDS = {
    "ablation_study": {"rf_n_estimators": [50], "rf_min_samples_leaf": [1], "xgbrf_n_estimators": [50],
                       "xgbrf_max_depth": [6]},
    "train_classifier": {"rf_n_estimators": [50], "rf_min_samples_leaf": [1]},
}
SMALL_GRID_SETS = [f"--set={n}.{p}={','.join(map(str, v))}" for n, ps in SMALL_GRIDS.items() for p, v in ps.items()]
CASSIE = Path(__file__).resolve().parents[2].parent / "shared" / "datasets" / "cassie-sample"


#: Outputs left out of the session build: the point-cloud baselines (minutes of open3d on 47
#: sketches) and the evaluation report that needs them; `test_baselines.py` runs the baselines on
#: two sketches, `test_evaluate.py` the report on six.
BASELINE_OUTPUTS = ("point_cloud", "poisson", "ball_pivoting", "alpha_shape", "poisson_evaluation",
                    "ball_pivoting_evaluation", "alpha_shape_evaluation", "baseline_scores", "evaluation")


@pytest.fixture(scope="session")
def built(tmp_path_factory):
    """All 47 sketches and every dataset-level artifact but the baselines and the evaluation report (small grids)."""
    store = Store(str(tmp_path_factory.mktemp("dataset") / "store"))
    job = dataset_job()
    targets = [o for n in job.pipeline.nodes.values() for o in n.outputs if o not in BASELINE_OUTPUTS]
    record = run(job, store, SMALL_GRIDS, scheduler=Scheduler("processes", workers=2), progress=False, targets=targets)
    return store, record


def artifact(store, record, item, name):
    return store.load(next(e["outputs"][name] for e in record["executions"] if e["item"] == item and name in e["outputs"]))
