"""From a job and its items to executions, keys, and one Dask graph.

Every (item, node) pair — or (dataset, node) for dataset-level nodes — is one
*execution*. Its key hashes the node identity, its canonical parameters and the content
hashes of its inputs; cache hits whose inputs are already known are resolved here in the
client before anything is scheduled, and the rest become one Dask task each, which checks
the cache again as it runs (that is where early cutoff shows).
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from .hashing import hash_value
from .node import Node
from .pipeline import Job, SourceValue
from .store import Store

DATASET = "*"  #: item id of dataset-level executions
TASK_PREFIX = "s2s:"
OK_STATUSES = ("computed", "cached", "cutoff")
SOURCE_ERROR = "error:"  #: prefix of a source "hash" that is really the reason it could not be read


@dataclass(frozen=True)
class Binding:
    """Where one input of an execution comes from."""

    name: str
    scope: str  # source | item | global | fan_in
    sources: tuple[tuple[str, SourceValue, str], ...] = ()  # (item, value, content hash)
    deps: tuple[tuple[str, str], ...] = ()  # (item, upstream execution id)


@dataclass(frozen=True)
class Spec:
    """Everything a worker needs for one execution (small and picklable)."""

    exec_id: str
    item: str
    node: Node
    params: Mapping[str, Any]
    bindings: tuple[Binding, ...]
    store_url: str
    storage_options: Mapping[str, Any]
    verify: str
    run_id: str

    @property
    def dep_ids(self) -> tuple[str, ...]:
        seen: dict[str, None] = {}
        for b in self.bindings:
            for _, dep in b.deps:
                seen.setdefault(dep, None)
        return tuple(seen)


@dataclass(frozen=True)
class Ref:
    """The outcome of one execution: content hashes, never the data itself."""

    exec_id: str
    item: str
    node: str
    status: str  # computed | cached | cutoff | failed | skipped
    key: str | None = None
    outputs: Mapping[str, str] = field(default_factory=dict)
    inputs: Mapping[str, Any] = field(default_factory=dict)
    seconds: float = 0.0
    error: str | None = None
    traceback: str | None = None
    warnings: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        return self.status in OK_STATUSES


def exec_id(item: str, node: str) -> str:
    return f"{item}/{node}"


def execution_key(node: Node, params: Mapping[str, Any], inputs: Mapping[str, Any]) -> str:
    """The cache key of one execution (see the module docstring)."""
    return hash_value(
        {"node": node.name, "version": node.version, "code": node.code, "params": dict(params), "inputs": dict(inputs)}
    )


def expand(
    job: Job,
    items: Mapping[str, Mapping[str, SourceValue]],
    params: Mapping[str, Mapping[str, Any]],
    source_hashes: Mapping[tuple[str, str], str],
    *,
    store: Store,
    run_id: str,
) -> list[Spec]:
    """All executions of *job* over *items*, in a topological order."""
    pipe = job.pipeline
    specs: list[Spec] = []
    for name in pipe.order:
        node = pipe.nodes[name]
        targets = [DATASET] if pipe.is_global[name] else list(items)
        for item in targets:
            bindings = []
            for inp in node.inputs:
                scope = pipe.input_scope(name, inp)
                if scope == "source":
                    bindings.append(Binding(inp, scope, sources=((item, items[item][inp], source_hashes[item, inp]),)))
                elif scope == "item":
                    bindings.append(Binding(inp, scope, deps=((item, exec_id(item, pipe.producer[inp].name)),)))
                elif scope == "global":
                    bindings.append(Binding(inp, scope, deps=((DATASET, exec_id(DATASET, pipe.producer[inp].name)),)))
                elif inp in pipe.sources:  # fan-in over a source
                    bindings.append(
                        Binding(inp, scope, sources=tuple((i, items[i][inp], source_hashes[i, inp]) for i in items))
                    )
                else:  # fan-in over a per-item artifact
                    producer = pipe.producer[inp].name
                    bindings.append(Binding(inp, scope, deps=tuple((i, exec_id(i, producer)) for i in items)))
            specs.append(
                Spec(
                    exec_id=exec_id(item, name),
                    item=item,
                    node=node,
                    params=dict(params[name]),
                    bindings=tuple(bindings),
                    store_url=store.url,
                    storage_options=store.storage_options,
                    verify=store.verify,
                    run_id=run_id,
                )
            )
    return specs


def input_hashes(spec: Spec, refs: Mapping[str, Ref]) -> tuple[dict[str, Any] | None, str | None, tuple[str, ...]]:
    """Content hashes of *spec*'s inputs from upstream *refs*.

    Returns ``(hashes, skip_reason, warnings)``: ``hashes`` is None when an upstream
    execution failed (the reason names it). A fan-in leaves out failed items, with a
    warning, rather than losing the whole dataset to one bad sketch.
    """
    hashes: dict[str, Any] = {}
    warnings: list[str] = []
    for b in spec.bindings:
        for item, value, h in b.sources:
            if h.startswith(SOURCE_ERROR):
                return None, f"source '{b.name}' of item '{item}' ({value}): {h.removeprefix(SOURCE_ERROR)}", ()
        if b.scope == "source":
            hashes[b.name] = b.sources[0][2]
        elif b.scope == "fan_in" and b.sources:
            hashes[b.name] = {i: h for i, _, h in b.sources}
        elif b.scope == "fan_in":
            ok = {i: refs[d] for i, d in b.deps if refs[d].ok}
            missing = [i for i, d in b.deps if not refs[d].ok]
            if not ok:
                return None, f"input '{b.name}': every item failed upstream", ()
            if missing:
                warnings.append(f"input '{b.name}': {len(missing)} item(s) left out after failures: {', '.join(missing)}")
            hashes[b.name] = {i: r.outputs[b.name] for i, r in ok.items()}
        else:
            ref = refs[b.deps[0][1]]
            if not ref.ok:
                return None, f"input '{b.name}': upstream {ref.exec_id} {ref.status}", ()
            hashes[b.name] = ref.outputs[b.name]
    return hashes, None, tuple(warnings)


def lookup(spec: Spec, hashes: Mapping[str, Any], store: Store) -> tuple[str, dict[str, str] | None]:
    """``(key, outputs)`` where outputs is None unless a valid cached result exists."""
    key = execution_key(spec.node, spec.params, hashes)
    record = store.get_key(key)
    if record is None:
        return key, None
    outputs = record.get("outputs", {})
    if set(outputs) != set(spec.node.outputs) or not all(store.check(h) for h in outputs.values()):
        return key, None
    return key, dict(outputs)


def resolve_cached(specs: list[Spec], store: Store) -> tuple[dict[str, Ref], list[Spec]]:
    """Resolve, without running anything, every execution that is a cache hit.

    An execution is resolved here only if all its inputs are sources or resolved cache
    hits; everything downstream of a miss is left for the graph.
    """
    refs: dict[str, Ref] = {}
    pending: list[Spec] = []
    for spec in specs:
        if any(dep not in refs for dep in spec.dep_ids):
            pending.append(spec)
            continue
        hashes, skip, _ = input_hashes(spec, refs)
        if hashes is None:
            pending.append(spec)
            continue
        key, outputs = lookup(spec, hashes, store)
        if outputs is None:
            pending.append(spec)
        else:
            refs[spec.exec_id] = Ref(spec.exec_id, spec.item, spec.node.name, "cached", key, outputs, hashes)
    return refs, pending
