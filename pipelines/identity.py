"""The identity suite's simulated parts (``s2s evaluate --identity``): every dataset sketch's
ground-truth edges drawn as exact strokes (``Stored`` dataset sketches -> ``exact_edge_sketch``),
every stroke Shape, through the method's curve-network stages, scored against the unchanged ground
truth (the ``identity`` job); and the hand-made cases of ``nodes.identity.unit_cases`` through the
same stages, each checked against the curves, junctions and free ends it is and the half-width
deviation target (the ``identity-unit`` job).

The node names and parameters of the stages are the dataset job's, so ``--set`` reaches all alike;
their inputs differ (exact strokes), so no artifact is shared with the dataset job.
"""
from __future__ import annotations

from nodes.classify.all_shape_types import all_shape_types
from nodes.identity.exact_edge_sketch import exact_edge_sketch
from nodes.identity.unit_case_check import unit_case_check
from nodes.identity.unit_case_table import unit_case_table
from nodes.identity.unit_cases import UNIT_CASES, unit_case_sketch
from nodes.network.cluster_shape_strokes import cluster_shape_strokes
from nodes.network.consolidate_clusters import consolidate_clusters
from nodes.network.evaluate_network import evaluate_network
from nodes.network.network_scores import network_scores
from nodes.network.preprocess_shape_strokes import preprocess_shape_strokes
from nodes.network.recover_topology import recover_topology
from s2s_graph.errors import PipelineError
from s2s_graph.node import node
from s2s_graph.pipeline import Items, Job, Pipeline, Stored, Value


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


def _network_nodes() -> list:
    """The method's curve-network stages from an all-Shape ``sketch`` to its ``curve_network``."""
    return [
        node(all_shape_types, inputs="sketch", outputs="stroke_types"),
        node(preprocess_shape_strokes, inputs=["sketch", "stroke_types"], outputs="shape_strokes"),
        node(cluster_shape_strokes, inputs="shape_strokes", outputs="shape_clusters"),
        node(consolidate_clusters, inputs=["shape_strokes", "shape_clusters"], outputs="edge_curves"),
        node(recover_topology, inputs="edge_curves", outputs="curve_network"),
    ]


def identity_pipeline() -> Pipeline:
    return Pipeline(
        [
            node(exact_edge_sketch, inputs="dataset_sketch", outputs="sketch"),
            *_network_nodes(),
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


def unit_items(*, cases: tuple[str, ...] = ()) -> Items:
    """One item per hand-made case of ``UNIT_CASES`` (all when *cases* is empty).

    Parameters
    ----------
    cases : tuple of str
        Case names to keep.
    """
    unknown = [c for c in cases if c not in UNIT_CASES]
    if unknown:
        raise PipelineError(f"expected cases from {sorted(UNIT_CASES)}, got unknown {unknown}")
    return {name: {"case": Value(name)} for name in UNIT_CASES if not cases or name in cases}


def unit_pipeline() -> Pipeline:
    return Pipeline(
        [
            node(unit_case_sketch, inputs="case", outputs="sketch"),
            *_network_nodes(),
            node(unit_case_check, inputs=["sketch", "curve_network"], outputs="unit_check"),
            node(unit_case_table, inputs="unit_check", outputs="unit_cases", fan_in=True),
        ],
        sources=["case"],
    )


def unit_job() -> Job:
    return Job("identity-unit", unit_pipeline(), unit_items,
               "the hand-made clean curve networks (rounded, long and closed curves) reconstructed and checked",
               metrics="unit_cases")
