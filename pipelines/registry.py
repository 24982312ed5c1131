"""Runnable jobs by name. ``s2s run`` with no name runs :data:`DEFAULT`."""
from __future__ import annotations

from collections.abc import Callable

from s2s_graph.errors import PipelineError, close_matches
from s2s_graph.pipeline import Job

from .dataset import dataset_job
from .engine_bench import engine_bench_job
from .toy import toy_job

JOBS: dict[str, Callable[[], Job]] = {"dataset": dataset_job, "toy": toy_job, "engine-bench": engine_bench_job}
DEFAULT = "dataset"


def get_job(name: str | None = None) -> Job:
    name = name or DEFAULT
    if name not in JOBS:
        raise PipelineError(f"unknown pipeline '{name}'{close_matches(name, JOBS)}; known: {', '.join(JOBS)}")
    return JOBS[name]()
