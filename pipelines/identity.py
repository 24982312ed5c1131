"""The identity suite's simulated part: every dataset sketch's ground-truth edges drawn as exact
strokes (``Stored`` dataset sketches -> ``exact_edge_sketch``), every stroke Shape, through the
method's curve-network stages, scored against the unchanged ground truth (``s2s evaluate --identity``).

The node names and parameters of the stages are the dataset job's, so ``--set`` reaches both alike;
their inputs differ (exact strokes), so no artifact is shared with the dataset job.
"""
from __future__ import annotations

from nodes.classify.all_shape_types import all_shape_types
from nodes.identity.exact_edge_sketch import exact_edge_sketch
from nodes.network.cluster_shape_strokes import cluster_shape_strokes
from nodes.network.consolidate_clusters import consolidate_clusters
from nodes.network.evaluate_network import evaluate_network
from nodes.network.network_scores import network_scores
from nodes.network.preprocess_shape_strokes import preprocess_shape_strokes
from nodes.network.recover_topology import recover_topology
from s2s_graph.errors import PipelineError
from s2s_graph.node import node
from s2s_graph.pipeline import Items, Job, Pipeline, Stored


def identity_items(*, sketches: dict | None = None) -> Items:
    """One item per dataset sketch.

    Parameters
    ----------
    sketches : dict
        Sketch id -> content hash of its ``Sketch`` artifact in the run's store (the dataset job's
        ``sketch`` outputs); ``s2s evaluate --identity`` sets it.
    """
    if not sketches:
        raise PipelineError("expected --set items.sketches={id: content hash of the dataset's sketch}, got none "
                            "(`s2s evaluate --identity` sets it)")
    return {str(item): {"dataset_sketch": Stored(str(content))} for item, content in sorted(sketches.items())}


def identity_pipeline() -> Pipeline:
    return Pipeline(
        [
            node(exact_edge_sketch, inputs="dataset_sketch", outputs="sketch"),
            node(all_shape_types, inputs="sketch", outputs="stroke_types"),
            node(preprocess_shape_strokes, inputs=["sketch", "stroke_types"], outputs="shape_strokes"),
            node(cluster_shape_strokes, inputs="shape_strokes", outputs="shape_clusters"),
            node(consolidate_clusters, inputs=["shape_strokes", "shape_clusters"], outputs="edge_curves"),
            node(recover_topology, inputs="edge_curves", outputs="curve_network"),
            node(evaluate_network, inputs=["curve_network", "shape_clusters", "shape_strokes", "sketch"],
                 outputs="network_evaluation"),
            node(network_scores, inputs="network_evaluation", outputs="identity_scores", fan_in=True),
        ],
        sources=["dataset_sketch"],
    )


def identity_job() -> Job:
    return Job("identity", identity_pipeline(), identity_items,
               "every dataset sketch's GT edges drawn as exact strokes, reconstructed and scored against its GT",
               metrics="identity_scores")
