"""The toy pipeline: five chained stages, a side branch and a fan-in, over N items."""
from __future__ import annotations

from nodes.toy.clip import clip
from nodes.toy.dataset_summary import dataset_summary
from nodes.toy.make_signal import make_signal
from nodes.toy.scale import scale
from nodes.toy.smooth import smooth
from nodes.toy.spectrum import spectrum
from nodes.toy.summarize import summarize
from s2s_graph.node import node
from s2s_graph.pipeline import Items, Job, Pipeline, Value


def toy_pipeline() -> Pipeline:
    return Pipeline(
        [
            node(make_signal, inputs="spec", outputs="signal"),
            node(scale, inputs="signal", outputs="scaled"),
            node(clip, inputs="scaled", outputs="clipped"),
            node(smooth, inputs="clipped", outputs="smoothed"),
            node(summarize, inputs="smoothed", outputs="summary"),
            node(spectrum, inputs="signal", outputs="spectrum"),
            node(dataset_summary, inputs="summary", outputs="dataset_summary", fan_in=True),
        ],
        sources=["spec"],
    )


def toy_items(*, count: int = 40, bad: tuple[int, ...] = ()) -> Items:
    """Items ``toy000`` … with seed *i*; items listed in *bad* get an invalid length."""
    return {f"toy{i:03d}": {"spec": Value({"seed": i, **({"length": 0} if i in bad else {})})} for i in range(count)}


def toy_job() -> Job:
    return Job("toy", toy_pipeline(), toy_items, "toy signal pipeline (engine exercise)", metrics="dataset_summary")
