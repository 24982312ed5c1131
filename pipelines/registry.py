"""Runnable jobs by name. ``s2s run`` with no name runs :data:`DEFAULT`."""
from __future__ import annotations

import importlib
from collections.abc import Callable

from s2s_graph.errors import PipelineError, close_matches
from s2s_graph.pipeline import Job

#: Job factories as "module:function", imported only when that job is used (a cached run of
#: the toy job need not import the geometry stack).
JOBS: dict[str, str] = {
    "dataset": "pipelines.dataset:dataset_job",
    "cassie": "pipelines.cassie:cassie_job",
    "calibrate": "pipelines.calibrate:calibrate_job",
    "identity": "pipelines.identity:identity_job",
    "identity-unit": "pipelines.identity:unit_job",
    "reconstruct": "pipelines.reconstruct:reconstruct_job",
    "reconstruct-dataset": "pipelines.reconstruct:reconstruct_dataset_job",
    "toy": "pipelines.toy:toy_job",
    "engine-bench": "pipelines.engine_bench:engine_bench_job",
}
DEFAULT = "dataset"


def factory(name: str) -> Callable[[], Job]:
    module, _, func = JOBS[name].partition(":")
    return getattr(importlib.import_module(module), func)


def get_job(name: str | None = None) -> Job:
    name = name or DEFAULT
    if name not in JOBS:
        raise PipelineError(f"unknown pipeline '{name}'{close_matches(name, JOBS)}; known: {', '.join(JOBS)}")
    return factory(name)()
