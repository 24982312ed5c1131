"""Recall of a reference curve graph's junctions by a recovered curve network (e.g. CASSIE's)."""
from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial.distance import cdist

from s2s_graph.constraints import Annotated, Interval, check_parameters

from .curve_network import JUNCTION, CurveNetwork
from .matching import match_within


def graph_junction_recall(
    network: CurveNetwork,
    graph_nodes: np.ndarray,
    graph_degree: np.ndarray,
    *,
    radius: Annotated[float, Interval(0, closed="neither")] = 0.02,
    min_degree: Annotated[int, Interval(1, integer=True)] = 2,
) -> dict[str, Any]:
    """How many of a reference graph's junctions the network has a node at.

    The reference junctions are the graph nodes where at least ``min_degree`` segments meet.
    They are matched one-to-one (Hungarian, the most pairs within ``radius``, then the least
    total distance) against the network's junction nodes (``junction_recall``) and against
    all its nodes, free ends included (``node_recall``): a reference junction the network
    left open by a small gap is still near one of the free ends there.

    Parameters
    ----------
    network : CurveNetwork
        The recovered network.
    graph_nodes : (n, 3) float64, metres
        Node positions of the reference graph (CASSIE's ``sketch_graph`` nodes).
    graph_degree : (n,) int64
        Number of graph segments at each node.
    radius : float, metres
        Matching distance, > 0. The issue's 2 cm.
    min_degree : int
        Fewest segments at a reference junction, >= 1.

    Returns
    -------
    dict
        ``{"n_graph_junctions", "n_network_junctions", "n_network_nodes", "junction_recall",
        "node_recall", "radius"}``; recalls in [0, 1] (0 without reference junctions).

    Raises
    ------
    ValueError
        Positions not (n, 3) finite, degrees of another length, or parameters out of range.
    """
    nodes = np.asarray(graph_nodes, dtype=np.float64)
    degree = np.asarray(graph_degree)
    if nodes.ndim != 2 or nodes.shape[1] != 3 or not np.all(np.isfinite(nodes)):
        raise ValueError(f"expected finite graph_nodes of shape (n, 3), got {nodes.shape}")
    if degree.shape != (len(nodes),):
        raise ValueError(f"expected graph_degree of shape ({len(nodes)},), got {degree.shape}")
    check_parameters(graph_junction_recall, locals())
    reference = nodes[degree >= min_degree]
    positions = np.asarray(network.node_positions, dtype=np.float64).reshape(-1, 3)
    junctions = positions[np.asarray(network.node_kind) == JUNCTION]

    def recall(candidates: np.ndarray) -> float:
        if not len(reference) or not len(candidates):
            return 0.0
        return len(match_within(cdist(reference, candidates), radius)) / len(reference)

    return {"n_graph_junctions": int(len(reference)), "n_network_junctions": int(len(junctions)),
            "n_network_nodes": int(len(positions)), "junction_recall": recall(junctions),
            "node_recall": recall(positions), "radius": float(radius)}
