"""Which executions a run's targets need.

A target names an output or a node: every item's execution of that node, and everything
upstream of them. ``NAME@ITEM`` narrows it to one item's execution (a dataset-level node's
item is ``*``), so a run can train the dataset's classifier on every sketch but reconstruct
only a few of them:

>>> from s2s_graph.graph import Spec
>>> from s2s_graph.node import node
>>> from s2s_graph.pipeline import Pipeline
>>> def double(x): return 2 * x
>>> pipe = Pipeline([node(double, inputs="x", outputs="y")], sources=["x"])
>>> specs = [Spec(f"{i}/double", i, pipe.nodes["double"], {}, (), "", {}, "marker", "") for i in "ab"]
>>> [s.exec_id for s in select(specs, pipe, ["y@b"])]
['b/double']
"""
from __future__ import annotations

from collections.abc import Sequence

from .errors import PipelineError, close_matches
from .graph import Spec
from .pipeline import Pipeline

#: Separates a target's name from its item.
ITEM_SEPARATOR = "@"


def select(specs: Sequence[Spec], pipeline: Pipeline, targets: Sequence[str]) -> list[Spec]:
    """The executions of *specs* that *targets* need, in the order of *specs*.

    Parameters
    ----------
    specs : sequence of Spec
        Every execution of a job, in a topological order.
    pipeline : Pipeline
        The job's pipeline (resolves output names to the nodes that write them).
    targets : sequence of str
        ``NAME`` (an output or node: all its executions) or ``NAME@ITEM`` (that item's).

    Raises
    ------
    PipelineError
        An unknown name or item (with close matches), or a node with no execution for the item.
    """
    chosen: set[str] = set()
    items = sorted({s.item for s in specs})
    for target in targets:
        name, at, item = target.partition(ITEM_SEPARATOR)
        node = pipeline.node_name(name)
        if at and item not in items:
            raise PipelineError(f"unknown item '{item}' in target '{target}'{close_matches(item, items)}; "
                                "expected one of the job's items ('*' for a dataset-level node)")
        hits = {s.exec_id for s in specs if s.node.name == node and (not at or s.item == item)}
        if at and not hits:
            raise PipelineError(f"expected an execution of '{node}' for item '{item}' in target '{target}', "
                                "got none (a dataset-level node runs once, as item '*')")
        chosen |= hits
    by_id = {s.exec_id: s for s in specs}
    frontier = list(chosen)
    while frontier:
        for dep in by_id[frontier.pop()].dep_ids:
            if dep not in chosen:
                chosen.add(dep)
                frontier.append(dep)
    return [s for s in specs if s.exec_id in chosen]
