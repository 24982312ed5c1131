"""``s2s bench engine``: cold, warm no-op and plan timings on 1,000 trivial executions."""
from __future__ import annotations

import os
import platform
import subprocess
import sys
import tempfile
import time
from typing import Any

from .executor import Scheduler, run
from .pipeline import Job
from .plan import plan
from .store import Store


def bench_engine(job: Job, *, scheduler: Scheduler | None = None, store_url: str | None = None) -> dict[str, Any]:
    """Measure *job* (the 50 x 20 chain) cold, warm, planned, and through the CLI."""
    scheduler = scheduler or Scheduler()
    with tempfile.TemporaryDirectory(prefix="s2s-bench-") as tmp:
        url = store_url or os.path.join(tmp, "store")
        store = Store(url)
        t = time.perf_counter()
        cold = run(job, store, scheduler=scheduler, progress=False)["summary"]
        cold_s = time.perf_counter() - t
        t = time.perf_counter()
        warm = run(job, store, scheduler=scheduler, progress=False)["summary"]
        warm_s = time.perf_counter() - t
        t = time.perf_counter()
        planned = plan(job, store)
        plan_s = time.perf_counter() - t
        cli = [sys.executable, "-m", "s2s_graph.cli"]
        t = time.perf_counter()
        subprocess.run([*cli, "run", job.name, "--store", url, "--quiet", "--json"], check=True, capture_output=True)
        cli_warm_s = time.perf_counter() - t
        t = time.perf_counter()
        subprocess.run([*cli, "plan", job.name, "--store", url, "--json"], check=True, capture_output=True)
        cli_plan_s = time.perf_counter() - t
    n = cold["nodes"]
    return {
        "executions": n,
        "scheduler": scheduler.describe(),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}",
        "cold_s": round(cold_s, 3),
        "cold_computed": cold["computed"],
        "warm_noop_s": round(warm_s, 3),
        "warm_cached": warm["cached"],
        "cache_hit_overhead_ms": round(1000 * warm_s / n, 4),
        "plan_s": round(plan_s, 3),
        "plan_cached": planned["cached"],
        "cli_warm_noop_s": round(cli_warm_s, 3),
        "cli_plan_s": round(cli_plan_s, 3),
        "targets": {"warm_noop_s": 2.0, "plan_s": 1.0},
    }
