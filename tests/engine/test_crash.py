"""A run killed with SIGKILL resumes; lost markers and corrupted chunks are recomputed."""
from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from s2s_graph.store import MARKER, Store
from tests.conftest import S2S, cli_env, run_quiet
from tests.engine.helpers import by_node, outputs, statuses

SLOW = {"smooth": {"delay_s": 0.05}}


def _key_count(store: Store) -> int:
    return sum(1 for _ in store.iter_keys())


@pytest.mark.slow
def test_sigkill_midway_then_rerun_computes_only_what_is_missing(job, tmp_path):
    store = Store(str(tmp_path / "store"))
    proc = subprocess.Popen(
        [*S2S, "run", "toy", "--store", store.url, "--scheduler", "sync", "--set", "smooth.delay_s=0.05", "--quiet"],
        env=cli_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 60
    while _key_count(store) < 100 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    done = _key_count(store)
    assert 0 < done < 241, "the kill must land midway"
    assert store.run_ids() == []  # the killed run never finished its record

    record = run_quiet(job, store, SLOW)
    assert record["summary"]["cached"] == done
    assert record["summary"]["computed"] == 241 - done
    assert record["summary"]["failed"] == 0
    # nothing corrupted: the same bytes as an uninterrupted run
    clean = run_quiet(job, Store(str(tmp_path / "clean")), SLOW)
    assert outputs(record) == outputs(clean)


def _object_of(record, item, node, name):
    return next(e["outputs"][name] for e in record["executions"] if e["item"] == item and e["node"] == node)


def test_deleted_commit_marker_is_detected_and_recomputed(job, warm_store, cold_record):
    h = _object_of(cold_record, "toy007", "smooth", "smoothed")
    os.remove(Path(warm_store.object_path(h)) / MARKER)
    record = run_quiet(job, warm_store)
    assert statuses(record)["toy007", "smooth"] == "computed"
    assert record["summary"]["computed"] == 1
    assert statuses(record)["toy007", "summarize"] == "cutoff"  # the same bytes came out again
    assert warm_store.check(h)


def test_corrupted_chunk_is_detected_and_recomputed(job, warm_store, cold_record):
    h = _object_of(cold_record, "toy011", "spectrum", "spectrum")
    chunk = next(p for p in Path(warm_store.object_path(h)).rglob("c/*") if p.is_file())
    data = bytearray(chunk.read_bytes())
    data[-1] ^= 0x55
    chunk.write_bytes(bytes(data))
    record = run_quiet(job, warm_store)
    assert statuses(record)["toy011", "spectrum"] == "computed"
    assert by_node(record)["spectrum"]["computed"] == 1
    assert record["summary"]["computed"] == 1
    assert warm_store.check(h)
    assert outputs(record) == outputs(cold_record)
