"""Dataset variants as the domain commands use them: the variant's record, its simulator
overrides, a run of the dataset job up to some targets, and one stored output of that run.

A *variant* is a named build of the simulated dataset (``s2s dataset build --name NAME``): its
seed, noise scale and noise model, recorded in the store under ``datasets/NAME.json``. Every
command that reads a variant (``s2s classifier``, ``network``, ``surface``, ``evaluate``,
``calibrate``, ``bench``, ``reconstruct``) goes through these functions.

>>> variant_overrides({"name": "mrsketch47", "seed": 0, "noise_scale": 1.0, "noise": "paper"})
{'simulate_sketch': {'seed': 0, 'noise_scale': 1.0, 'noise_model': 'paper'}}
"""
from __future__ import annotations

import argparse
import sys
from typing import Any

from s2s_graph.cli_options import scheduler_from_args, store_from_args
from s2s_graph.errors import S2SError
from s2s_graph.executor import run
from s2s_graph.records import RunRecord
from s2s_graph.store import Store

DEFAULT_NAME = "mrsketch47"
#: The simulator's noise models (``simulate_sketch(noise_model=…)``); variants recorded before
#: the models existed were all drawn with the first.
NOISE_MODELS = ("paper", "real")


def dataset_job():  # imported late: the simulator's imports are slow and most commands need none
    """The ``dataset`` job (``pipelines/dataset.py``)."""
    from .dataset import dataset_job as job

    return job()


def read_variant(store: Store, name: str) -> dict[str, Any]:
    """The record of variant *name* (``name``, ``seed``, ``noise_scale``, ``noise``).

    Raises
    ------
    S2SError
        The variant is not built in *store* (the default one needs no build record).
    """
    record = store.read_json(store.path("datasets", f"{name}.json"))
    if record is None:
        if name == DEFAULT_NAME:
            return {"name": name, "seed": 0, "noise_scale": 1.0, "noise": NOISE_MODELS[0]}
        raise S2SError(f"dataset '{name}' is not built in {store.url}: run `s2s dataset build --name {name}`")
    return {"noise": NOISE_MODELS[0], **record}


def variant_overrides(variant: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """The ``simulate_sketch`` parameters that make the dataset job draw *variant*."""
    return {"simulate_sketch": {"seed": variant["seed"], "noise_scale": variant["noise_scale"],
                                "noise_model": variant.get("noise", NOISE_MODELS[0])}}


def stored_artifact(store: Store, record: dict, item: str, name: str) -> Any:
    """Output *name* of *item* in run *record*, loaded from *store*.

    Raises
    ------
    S2SError
        The run did not make it (with the failed execution's error when there is one).
    """
    typed = RunRecord.of(record)
    content_hash = typed.output(item, name)
    if content_hash is not None:
        return store.load(content_hash)
    failed = typed.failures(item)
    raise S2SError(f"no '{name}' for {item}: {failed[0].error if failed else 'unknown sketch id'}")


def run_variant_targets(args: argparse.Namespace, targets: tuple[str, ...], *, progress: bool,
                        overrides: dict[str, dict[str, Any]] | None = None, strict: bool = True,
                        echo: bool = False) -> tuple[Store, dict]:
    """Run the dataset variant ``args.dataset`` up to *targets* (everything when empty) with the
    ``--set`` / ``--params`` overrides (or *overrides*, already parsed, instead).

    ``echo`` prints the run's failures and warnings to standard error.

    Raises
    ------
    S2SError
        With ``strict``, any execution failed (the first one is named).
    """
    from s2s_graph.params import overrides_from

    store = store_from_args(args)
    user = overrides_from(args.sets, args.params) if overrides is None else overrides
    merged = variant_overrides(read_variant(store, args.dataset))
    for node_name, params in user.items():
        merged.setdefault(node_name, {}).update(params)
    record = run(dataset_job(), store, merged, scheduler=scheduler_from_args(args), progress=progress,
                 bar=False if args.quiet else None, targets=targets)
    typed = RunRecord.of(record)
    if strict:
        typed.raise_for_failures()
    if echo:
        for line in typed.failure_lines():
            print(line, file=sys.stderr)
    return store, record
