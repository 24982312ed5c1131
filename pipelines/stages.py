"""The method's stages as one wiring, shared by the dataset and the reconstruct pipelines.

Same node names, inputs and parameters in both, so a dataset sketch reconstructed through the
reconstruct jobs hits the dataset job's cache (keys are content based).
"""
from __future__ import annotations

from nodes.classify.classify_strokes import classify_strokes
from nodes.features.stroke_features import stroke_features
from nodes.network.cluster_shape_strokes import cluster_shape_strokes
from nodes.network.consolidate_clusters import consolidate_clusters
from nodes.network.preprocess_shape_strokes import preprocess_shape_strokes
from nodes.network.recover_topology import recover_topology
from nodes.surface.cluster_scribble_strokes import cluster_scribble_strokes
from nodes.surface.discover_cycles import discover_cycles
from nodes.surface.discover_cycles_global import discover_cycles_global
from nodes.surface.select_face_cycles import select_face_cycles
from nodes.surface.triangulate_patches import triangulate_patches
from s2s_graph.node import Node, node


def method_nodes() -> list[Node]:
    """``sketch`` + ``classifier`` -> stroke types -> Shape clusters -> curve network -> Scribble clusters
    -> face cycles -> ``patches`` (the paper's stages (i)–(iv))."""
    return [
        node(stroke_features, inputs="sketch", outputs="features"),
        node(classify_strokes, inputs=["features", "classifier"], outputs="stroke_types"),
        node(preprocess_shape_strokes, inputs=["sketch", "stroke_types"], outputs="shape_strokes"),
        node(cluster_shape_strokes, inputs="shape_strokes", outputs="shape_clusters"),
        node(consolidate_clusters, inputs=["shape_strokes", "shape_clusters"], outputs="edge_curves"),
        node(recover_topology, inputs="edge_curves", outputs="curve_network"),
        node(cluster_scribble_strokes, inputs=["sketch", "stroke_types", "shape_strokes"], outputs="scribble_clusters"),
        node(discover_cycles, inputs=["curve_network", "scribble_clusters", "sketch"], outputs="scribble_cycles"),
        node(discover_cycles_global, inputs="curve_network", outputs="global_cycles"),
        node(select_face_cycles, inputs=["scribble_cycles", "global_cycles", "scribble_clusters"],
             outputs="face_cycles"),
        node(triangulate_patches, inputs=["curve_network", "face_cycles", "scribble_clusters", "sketch"],
             outputs="patches"),
    ]
