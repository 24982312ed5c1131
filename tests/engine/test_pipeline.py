from __future__ import annotations

import numpy as np
import pytest

from nodes.toy.clip import clip
from nodes.toy.dataset_summary import dataset_summary
from nodes.toy.make_signal import make_signal
from nodes.toy.scale import scale
from nodes.toy.summarize import summarize
from s2s_graph.errors import PipelineError
from s2s_graph.node import node
from s2s_graph.pipeline import Pipeline


def test_declaring_does_not_change_the_function():
    declared = node(scale, inputs="signal", outputs="scaled")
    assert declared.func is scale
    assert np.array_equal(declared.func(np.ones(2), factor=2.0), np.full(2, 2.0))
    assert declared.params["factor"].default == 1.0 and declared.params["factor"].type is float
    assert declared.params["factor"].doc == "Gain."


@pytest.mark.parametrize(
    "nodes, sources, match",
    [
        ([node(scale, inputs="signl", outputs="scaled")], ["signal"], r"unknown input 'signl'.*did you mean 'signal'"),
        (
            [node(make_signal, inputs="spec", outputs="signal"), node(scale, inputs="signal", outputs="signal")],
            ["spec"],
            "duplicate output 'signal'",
        ),
        (
            [node(scale, inputs="b", outputs="a"), node(clip, inputs="a", outputs="b")],
            [],
            "cycle between nodes",
        ),
        (
            [node(scale, inputs="spec", outputs="x"), node(scale, inputs="x", outputs="y")],
            ["spec"],
            "duplicate node name 'scale'",
        ),
        ([node(scale, inputs="spec", outputs="spec")], ["spec"], "has the name of a source"),
    ],
)
def test_invalid_pipelines(nodes, sources, match):
    with pytest.raises(PipelineError, match=match):
        Pipeline(nodes, sources=sources)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"inputs": ["a", "b"], "outputs": "x"}, r"expected 1 inputs for scale\(signal\), got 2"),
        ({"inputs": "a", "outputs": ()}, "at least one output"),
        ({"inputs": "a-b", "outputs": "x"}, "identifiers"),
    ],
)
def test_invalid_declarations(kwargs, match):
    with pytest.raises(PipelineError, match=match):
        node(scale, **kwargs)


def test_scopes():
    pipe = Pipeline(
        [
            node(make_signal, inputs="spec", outputs="signal"),
            node(summarize, inputs="signal", outputs="summary"),
            node(dataset_summary, inputs="summary", outputs="totals", fan_in=True),
        ],
        sources=["spec"],
    )
    assert pipe.order == ("make_signal", "summarize", "dataset_summary")
    assert pipe.is_global == {"make_signal": False, "summarize": False, "dataset_summary": True}
    assert pipe.input_scope("dataset_summary", "summary") == "fan_in"
    assert pipe.input_scope("summarize", "signal") == "item"
    assert pipe.downstream("make_signal") == {"summarize", "dataset_summary"}
