"""The domain subcommands of ``s2s`` (sketch import, the dataset, the classifier, the network, the surface, the evaluation report, reconstruct / view / report / demo), registered into the CLI."""
from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any


def register(sub: Any, benches: dict[str, Callable[[argparse.Namespace], dict[str, Any]]],
             common: Callable[..., None]) -> None:
    """Add the domain commands to the ``s2s`` subparsers and their benchmarks to *benches*."""
    from .cli_classifier import add_classifier_command, bench_classifier
    from .cli_dataset import add_dataset_command, bench_dataset
    from .cli_import import add_import_command

    add_import_command(sub)
    add_dataset_command(sub, common)
    benches["dataset"] = bench_dataset
    add_classifier_command(sub, common)
    benches["classifier"] = bench_classifier
    from .cli_network import add_network_command, bench_network

    add_network_command(sub, common)
    benches["network"] = bench_network
    from .cli_surface import add_surface_command, bench_surface

    add_surface_command(sub, common)
    benches["surface"] = bench_surface
    from .cli_evaluate import add_evaluate_command, bench_evaluate

    add_evaluate_command(sub, common)
    benches["evaluate"] = bench_evaluate
    from .cli_reconstruct import add_reconstruct_commands

    add_reconstruct_commands(sub, common)  # reconstruct, view, report and demo
    from .demo_bench import bench_demo

    benches["demo"] = bench_demo
    from .cli_bench import BENCHES as SCALING_BENCHES
    from .cli_bench import add_bench_arguments

    for name, bench in SCALING_BENCHES.items():  # scaling, dataset-parallel, paper-runtimes
        bench.add_arguments = add_bench_arguments  # their options on the `s2s bench` parser
        benches[name] = bench
