"""The command-line options shared by the engine's commands and the domain commands: the store,
the scheduler, parameter overrides. Both CLI layers import this module; it imports neither, so
the command modules never import the engine's ``cli`` (no import cycle)."""
from __future__ import annotations

import argparse
import json
import os
from typing import Any

from .errors import S2SError
from .executor import Scheduler
from .store import VERIFY_MODES, Store

DEFAULT_STORE = ".s2s"


def add_common_options(p: argparse.ArgumentParser, *, pipeline: bool = True) -> None:
    """The options every job command takes: the store, parameter overrides, the scheduler, output."""
    if pipeline:
        p.add_argument("pipeline", nargs="?", help="pipeline name (see `s2s pipelines`); default: the whole job")
    p.add_argument("--store", default=os.environ.get("S2S_STORE", DEFAULT_STORE),
                   help="artifact store: a directory or any fsspec URL (memory://, s3://bucket/prefix)")
    p.add_argument("--storage-option", action="append", default=[], metavar="KEY=VALUE",
                   help="fsspec storage option (repeatable), e.g. endpoint_url=http://127.0.0.1:5000; a value "
                        "that parses as JSON (true, false, numbers, {...}) is passed as such, else as a string")
    p.add_argument("--verify", choices=VERIFY_MODES, default="full", help="how cache hits are validated")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="NODE.PARAM=VALUE",
                   help="override a parameter (repeatable)")
    p.add_argument("--params", metavar="FILE.toml", help="parameter overrides as [node] tables")
    p.add_argument("--scheduler", choices=("sync", "threads", "processes"),
                   help="local Dask scheduler (default: a run of one item in this process, more items on processes)")
    p.add_argument("--workers", type=int, help="worker count for threads/processes (default: all cores)")
    p.add_argument("--cluster", metavar="local:N", help="start a dask.distributed LocalCluster of N workers")
    p.add_argument("--address", metavar="tcp://HOST:PORT", help="use an existing dask.distributed scheduler")
    p.add_argument("--json", action="store_true", help="print a JSON summary on standard output")
    p.add_argument("--quiet", action="store_true", help="plain log lines instead of a progress bar")


def storage_options(args: argparse.Namespace) -> dict[str, Any]:
    """``--storage-option K=V`` as fsspec keyword arguments: ``anon=false`` is False, not the string."""
    options: dict[str, Any] = {}
    for text in args.storage_option:
        key, sep, value = text.partition("=")
        if not sep or not key:
            raise S2SError(f"expected --storage-option KEY=VALUE, got {text!r}")
        try:
            options[key] = json.loads(value)
        except ValueError:
            options[key] = value
    return options


def store_from_args(args: argparse.Namespace) -> Store:
    """The artifact store of ``--store``, ``--storage-option`` and ``--verify``."""
    return Store(args.store, storage_options(args), verify=args.verify)


def scheduler_from_args(args: argparse.Namespace) -> Scheduler:
    """The scheduler of ``--scheduler``, ``--cluster``, ``--address`` and ``--workers``."""
    return Scheduler.from_options(args.scheduler, args.cluster, args.address, args.workers)


