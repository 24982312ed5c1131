"""The same outputs (content hashes) and counts under every scheduler."""
from __future__ import annotations

import pytest

from s2s_graph.executor import Scheduler
from tests.conftest import run_quiet
from tests.engine.helpers import outputs


def _two_runs(job, store, scheduler):
    cold = run_quiet(job, store, scheduler=scheduler)
    changed = run_quiet(job, store, {"clip": {"max_abs": 1000.0}}, scheduler=scheduler)  # early cutoff
    return cold, changed


@pytest.mark.slow
def test_sync_processes_and_local_cluster_agree(job, tmp_path, cold_record):
    from s2s_graph.store import Store

    results = {}
    for name, scheduler in {
        "sync": Scheduler("sync"),
        "threads": Scheduler("threads", workers=2),
        "processes": Scheduler("processes", workers=2),
        "local-cluster": Scheduler.from_options(cluster="local:2"),
    }.items():
        results[name] = _two_runs(job, Store(str(tmp_path / name)), scheduler)
    reference = results["sync"]
    assert outputs(reference[0]) == outputs(cold_record)
    for name, (cold, changed) in results.items():
        assert outputs(cold) == outputs(reference[0]), name
        assert outputs(changed) == outputs(reference[1]), name
        for ours, theirs in ((cold, reference[0]), (changed, reference[1])):
            strip = lambda s: {k: v for k, v in s.items() if k != "wall_s"}  # noqa: E731
            assert strip(ours["summary"]) == strip(theirs["summary"]), name
    assert reference[1]["summary"]["cutoff"] == 81 and reference[1]["summary"]["computed"] == 40


@pytest.mark.parametrize(
    "options, match",
    [
        ({"scheduler": "threads", "cluster": "local:2"}, "expected one of --scheduler, --cluster, --address"),
        ({"cluster": "remote:2"}, "expected --cluster local:N"),
        ({"cluster": "local:0"}, "expected --cluster local:N"),
        ({"scheduler": "gpu"}, "expected --scheduler in"),
    ],
)
def test_bad_scheduler_options(options, match):
    from s2s_graph.errors import S2SError

    with pytest.raises(S2SError, match=match):
        Scheduler.from_options(**options)


@pytest.mark.slow
def test_existing_cluster_by_address(job, tmp_path, cold_record):
    from distributed import LocalCluster

    from s2s_graph.store import Store

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        scheduler = Scheduler.from_options(address=cluster.scheduler_address)
        record = run_quiet(job, Store(str(tmp_path / "s")), scheduler=scheduler)
    assert record["scheduler"].startswith("distributed tcp://")
    assert outputs(record) == outputs(cold_record)
    assert record["summary"]["computed"] == 241


def test_no_scheduler_given_is_auto():
    assert Scheduler.from_options() == Scheduler("auto")
    assert Scheduler.from_options(workers=3) == Scheduler("auto", workers=3)


@pytest.mark.parametrize("overrides, store_kind, expected", [
    ({"items": {"count": 1}}, "directory", "sync"),  # one item: in this process
    ({"items": {"count": 3}}, "directory", "processes (2 workers)"),
    ({"items": {"count": 3}}, "memory", "threads (2 workers)"),  # a memory store cannot cross processes
])
def test_auto_runs_one_item_in_process_and_more_on_a_pool(job, tmp_path, overrides, store_kind, expected):
    from s2s_graph.store import Store

    store = Store(str(tmp_path / "store") if store_kind == "directory" else f"memory://auto-{tmp_path.name}")
    record = run_quiet(job, store, overrides, scheduler=Scheduler("auto", workers=2))
    assert record["scheduler"] == expected and record["summary"]["failed"] == 0
    again = run_quiet(job, store, overrides, scheduler=Scheduler("auto", workers=2))
    assert again["summary"]["computed"] == 0 and again["scheduler"] == "auto (2 workers)"  # nothing left to run
