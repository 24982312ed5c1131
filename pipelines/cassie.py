"""The CASSIE sample (real sketches, MIT data, beside the repository): each ``sketch_history`` file
-> the sketch -> our classifier's stroke types (the dataset's final model, read from the store) and,
with every stroke Shape, the curve network -> counts and junction recall against its sketch graph."""
from __future__ import annotations

from pathlib import Path

from nodes.cassie.all_shape_types import all_shape_types
from nodes.cassie.cassie_scores import cassie_scores
from nodes.cassie.evaluate_cassie import evaluate_cassie
from nodes.classify.classify_strokes import classify_strokes
from nodes.features.stroke_features import stroke_features
from nodes.network.cluster_shape_strokes import cluster_shape_strokes
from nodes.network.consolidate_clusters import consolidate_clusters
from nodes.network.preprocess_shape_strokes import preprocess_shape_strokes
from nodes.network.recover_topology import recover_topology
from nodes.sketch.import_sketch import import_sketch
from s2s_graph.errors import InputError, PipelineError
from s2s_graph.node import node
from s2s_graph.pipeline import File, Items, Job, Pipeline, Stored, Value

#: The CASSIE sample beside the repository (``../shared/datasets/cassie-sample``); never copied into it.
CASSIE_DEFAULT = Path(__file__).resolve().parents[2] / "shared" / "datasets" / "cassie-sample"


def cassie_items(*, directory: str = str(CASSIE_DEFAULT), classifier: str = "") -> Items:
    """One item per ``sketch_history/*.json`` of *directory*.

    Parameters
    ----------
    directory : str
        The cassie-sample folder (``sketch_history/`` and optionally ``sketch_graph/``).
    classifier : str
        Content hash of a trained classifier artifact in the run's store (the dataset job's
        ``classifier``); ``s2s evaluate`` and ``s2s network cassie`` set it.
    """
    if not classifier:
        raise PipelineError("expected --set items.classifier=<content hash of the dataset's classifier>, got none "
                            "(`s2s network cassie` and `s2s evaluate` set it)")
    files = sorted((Path(directory) / "sketch_history").glob("*.json"))
    if not files:
        raise InputError("expected CASSIE sketches (sketch_history/*.json), got none", file=str(Path(directory)))
    items = {}
    for path in files:
        graph = Path(directory) / "sketch_graph" / path.name
        items[path.stem] = {"sketch_file": File(str(path)), "sketch_name": Value(path.name),
                            "graph_file": File(str(graph)) if graph.exists() else Value(None),
                            "classifier": Stored(classifier)}
    return items


def cassie_pipeline() -> Pipeline:
    return Pipeline(
        [
            node(import_sketch, inputs=["sketch_file", "sketch_name"], outputs="sketch"),
            node(stroke_features, inputs="sketch", outputs="features"),
            node(classify_strokes, inputs=["features", "classifier"], outputs="stroke_types"),
            node(all_shape_types, inputs="sketch", outputs="shape_types"),
            node(preprocess_shape_strokes, inputs=["sketch", "shape_types"], outputs="shape_strokes"),
            node(cluster_shape_strokes, inputs="shape_strokes", outputs="shape_clusters"),
            node(consolidate_clusters, inputs=["shape_strokes", "shape_clusters"], outputs="edge_curves"),
            node(recover_topology, inputs="edge_curves", outputs="curve_network"),
            node(evaluate_cassie, inputs=["sketch", "stroke_types", "shape_strokes", "shape_clusters", "curve_network",
                                          "graph_file"], outputs="cassie_evaluation"),
            node(cassie_scores, inputs="cassie_evaluation", outputs="cassie_scores", fan_in=True),
        ],
        sources=["sketch_file", "sketch_name", "graph_file", "classifier"],
    )


def cassie_job() -> Job:
    return Job("cassie", cassie_pipeline(), cassie_items,
               "the CASSIE sample: our classifier's Shape strokes and the all-Shape network against its sketch graph",
               metrics="cassie_scores")
