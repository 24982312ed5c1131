"""Claims, a SIGKILL at a random moment, and two runs on one store at once."""
from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import threading
import time
from typing import Any

import pytest

from s2s_graph.claims import HOST, Claim, claim_or_wait, claim_path, holder
from s2s_graph.cli import main
from s2s_graph.errors import S2SError
from s2s_graph.params import overrides_from
from s2s_graph.store import Store
from s2s_graph.verify import verify
from tests.conftest import S2S, cli_env, run_quiet
from tests.engine.helpers import outputs

KEY = "ab" + "0" * 62
DONE = {"out": "cd" + "1" * 62}


def _write_claim(store: Store, key: str, **info: Any) -> None:
    store.write_bytes(claim_path(store, key), json.dumps({"token": "theirs", **info}).encode())


def test_claim_is_exclusive_until_released(store, memory_store):
    for s in (store, memory_store):
        first = Claim(s, claim_path(s, KEY), "one", 60.0)
        assert first.create()
        assert not Claim(s, claim_path(s, KEY), "two", 60.0).create()
        assert holder(s, claim_path(s, KEY))["pid"] == os.getpid()
        first.release()
        assert holder(s, claim_path(s, KEY)) is None


def test_waiter_serves_the_holders_result_instead_of_computing(store):
    claim, hit = claim_or_wait(store, KEY, lambda: None)
    assert claim is not None and hit is None
    published: dict[str, str] = {}

    def finish() -> None:
        time.sleep(0.3)
        published.update(DONE)  # the key record appears, then the claim goes
        claim.release()

    threading.Thread(target=finish).start()
    started = time.monotonic()
    waited, outputs_seen = claim_or_wait(store, KEY, lambda: dict(published) or None)
    assert waited is None and outputs_seen == DONE
    assert time.monotonic() - started >= 0.25


@pytest.mark.parametrize("info, lease_s", [
    ({"host": "elsewhere", "pid": 1, "time": time.time() - 120}, 60.0),  # heartbeat older than the lease
    ({"host": HOST, "pid": None, "time": time.time()}, 60.0),  # dead holder on this host (pid filled below)
    ({"host": "elsewhere", "pid": 1, "time": time.time()}, 0.3),  # fresh, but never refreshed
], ids=["expired", "dead-holder", "no-heartbeat"])
def test_stale_claims_are_taken_over(store, info, lease_s):
    if info["pid"] is None:
        info = {**info, "pid": _dead_pid()}
    _write_claim(store, KEY, **info)
    claim, hit = claim_or_wait(store, KEY, lambda: None, lease_s=lease_s)
    assert hit is None and claim is not None
    assert holder(store, claim_path(store, KEY))["token"] == claim.token
    claim.release()


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_heartbeat_keeps_a_long_computation_claimed(store):
    claim, _ = claim_or_wait(store, KEY, lambda: None, lease_s=0.3)
    first = holder(store, claim_path(store, KEY))["time"]
    time.sleep(0.5)
    assert holder(store, claim_path(store, KEY))["time"] > first
    claim.release()


def test_negative_lease_is_rejected(job, store):
    with pytest.raises(S2SError, match=r"expected lease_s >= 0 \(0 disables claims\), got -1"):
        run_quiet(job, store, lease_s=-1)


# ---------------------------------------------------------------------------- processes
def _verify(store: Store, *args: str) -> tuple[int, dict[str, Any]]:
    proc = subprocess.run([*S2S, "verify", "--store", store.url, "--json", *args], check=False, env=cli_env(),
                          capture_output=True, text=True, timeout=120)
    return proc.returncode, json.loads(proc.stdout)


def _sigkill_at_random(store: Store, argv: list[str], seed: int, total: int, latest: int) -> int:
    """Start ``s2s run``, SIGKILL it once a seeded number (up to *latest*) of key records exist, plus a
    seeded jitter; return how many keys were done."""
    rng = random.Random(seed)
    target, jitter = rng.randint(1, latest), rng.uniform(0.0, 0.05)
    proc = subprocess.Popen([*S2S, "run", *argv, "--store", store.url, "--quiet"], env=cli_env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 90
    while sum(1 for _ in store.iter_keys()) < target and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    time.sleep(jitter)
    os.kill(proc.pid, signal.SIGKILL)
    assert proc.wait() == -signal.SIGKILL
    done = sum(1 for _ in store.iter_keys())
    assert 0 < done < total, f"the kill must land midway (target {target}, {done} of {total} done)"
    return done


def _check_after_kill(store: Store, record: dict[str, Any], done: int, total: int) -> None:
    assert record["summary"]["cached"] == done
    assert record["summary"]["computed"] == total - done
    assert record["summary"]["failed"] == 0
    code, report = _verify(store)  # debris of the killed writer is at most in flight: nothing invalid
    assert code == 0 and report["consistent"] and report["valid_objects"] == report["objects"]
    assert {f["kind"] for f in report["in_flight"]} <= {"tmp-dir", "tmp-file", "claim"}
    repaired = verify(store, grace_s=0, repair=True)  # without the grace period the debris goes
    assert sorted(repaired["removed"]) == sorted(f["path"] for f in report["in_flight"])
    clean = verify(store, grace_s=0)
    assert clean["consistent"] and clean["in_flight"] == []


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_sigkill_at_a_random_moment_leaves_a_valid_store(job, tmp_path, cold_record, seed):
    store = Store(str(tmp_path / "store"))
    argv = ["toy", "--scheduler", "threads", "--workers", "2", "--set", "smooth.delay_s=0.05"]
    done = _sigkill_at_random(store, argv, seed, 241, 200)
    record = run_quiet(job, store, {"smooth": {"delay_s": 0.05}})  # takes over the dead run's claims at once
    _check_after_kill(store, record, done, 241)
    assert outputs(record) == outputs(cold_record)  # the delay changes keys, not bytes


@pytest.mark.slow
def test_sigkill_of_a_dataset_run_on_two_sketches(tmp_path):
    from pipelines.registry import get_job

    sets, targets = ["items.only=P02_03,P04_02"], ["relevance", "dataset_stats"]
    store = Store(str(tmp_path / "store"))
    argv = ["dataset", "--scheduler", "threads", "--workers", "2", *(f"--set={s}" for s in sets),
            *(f"--target={t}" for t in targets)]
    done = _sigkill_at_random(store, argv, 7, 8, 2)  # after one or both simulations: >= 0.5 s left
    job = get_job("dataset")
    record = run_quiet(job, store, overrides_from(sets), targets=targets)
    _check_after_kill(store, record, done, 8)
    clean = run_quiet(job, Store(str(tmp_path / "clean")), overrides_from(sets), targets=targets)
    assert outputs(record) == outputs(clean)


@pytest.mark.slow
def test_two_concurrent_runs_share_the_work(job, tmp_path, capsys):
    store = Store(str(tmp_path / "store"))
    sets = ["smooth.delay_s=0.5", "items.count=4"]
    argv = [*S2S, "run", "toy", "--store", store.url, "--scheduler", "threads", "--workers", "2", "--json",
            *(f"--set={s}" for s in sets)]
    procs = [subprocess.Popen(argv, env=cli_env(), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
             for _ in range(2)]
    checks = 0
    while any(p.poll() is None for p in procs):  # verify alongside two live writers: in flight, never a problem
        report = verify(store)
        assert report["consistent"], report["problems"]
        checks += 1
    results = [p.communicate(timeout=120)[0] for p in procs]
    assert checks > 0
    assert [p.returncode for p in procs] == [0, 0]
    summaries = [json.loads(out) for out in results]
    solo = run_quiet(job, Store(str(tmp_path / "solo")), overrides_from(sets))
    assert solo["summary"]["computed"] == solo["summary"]["nodes"] == 25
    for s in summaries:
        assert s["failed"] == 0 and s["computed"] + s["cached"] + s["cutoff"] == 25
        assert outputs(store.read_run(s["run_id"])) == outputs(solo)
    duplicates = sum(s["computed"] for s in summaries) - solo["summary"]["computed"]
    # local claims are exclusive (O_EXCL): every key is computed once; the other run waits and reuses it
    assert duplicates == 0, f"{duplicates} executions computed twice"
    assert main(["verify", "--store", store.url, "--grace-s", "0"]) == 0
    assert capsys.readouterr().out.strip().endswith("consistent")
