"""One reconstruction scored against CASSIE's structure: its sketch graph's nodes and segments, and its patches."""
from __future__ import annotations

import itertools
import json
from typing import Any

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components, maximum_bipartite_matching
from scipy.spatial.distance import cdist

from nodes.network.curve_network import CurveNetwork
from nodes.network.matching import chains, f1, match_within
from nodes.surface.patches import Patches
from s2s_graph.constraints import Annotated, Interval, check_parameters

#: ``sketchSystem`` of a CASSIE ``raw_data`` file drawn in the Patch system (0 freehand, 1 armature).
PATCH_SYSTEM = 2
#: The graph figures (None without a graph) and the patch figures (None unless a Patch-system sketch).
GRAPH_KEYS = ("n_graph_nodes", "n_nodes", "n_matched_nodes", "node_precision", "node_recall", "node_f1",
              "n_graph_segments", "n_chains", "n_found_segments", "segment_precision", "segment_recall", "segment_f1")
PATCH_KEYS = ("n_graph_patches", "n_patches", "n_matched_patches", "patch_precision", "patch_recall", "patch_f1")
#: Readings of "a chain of curves through nodes matching no graph node" (see ``chain_nodes``).
CHAIN_NODES = ("degree2", "unmatched")


def evaluate_cassie_structure(
    network: CurveNetwork,
    patches: Patches,
    graph: bytes | None,
    raw_data: bytes | None,
    *,
    radius: Annotated[float, Interval(0, closed="neither")] = 0.02,
    min_jaccard: Annotated[float, Interval(0, 1, closed="right")] = 0.5,
    final_patches_only: bool = False,
    chain_nodes: str = "degree2",
) -> dict[str, Any]:
    """Node, segment and patch precision, recall and F1 of one reconstruction against CASSIE's.

    **Nodes.** Every node of *network* (junctions and free curve ends) against every node
    of the sketch graph that ends at least one segment (stroke ends of degree 1 included),
    matched one-to-one by the Hungarian method on their distances, pairs farther than
    *radius* excluded (the most pairs, then the least total distance). Precision = matched
    / our nodes, recall = matched / graph nodes.

    **Segments.** A graph segment is found when one of our curves, or a chain of our
    curves through nodes that match no graph node, joins the nodes matched to its two end
    nodes; *chain_nodes* says which chains:

    * ``"degree2"``: our curves are grouped into *chains*, maximal paths of curves through
      nodes of degree 2 that match no graph node (a chain stops at a matched node, a free
      end and a junction of three or more curves). A chain stands for a graph segment when
      its two end nodes are the nodes matched to the segment's two end nodes.
    * ``"unmatched"``: a chain may pass any node that matches no graph node, whatever its
      degree: two matched nodes are *linked* by each curve joining them and, once, by every
      region of unmatched nodes (connected through curves between unmatched nodes) that
      both reach by a curve; such a region holds a simple path of curves between them.
      The units on our side are the links and the regions that link no two matched nodes
      (free-end branches, pieces away from every matched node).

    Units and segments are paired one-to-one (maximum bipartite matching), so a unit counts
    for at most one of several parallel segments. Precision = paired units / units (chains
    or links and unlinked regions, ``n_chains``), recall = found segments / segments.

    **Patches** (only when *raw_data* is a Patch-system file, ``sketchSystem`` 2). Each
    of our patches is the set of source stroke ids of its boundary curves (outer boundary
    and holes; links carry no stroke); each CASSIE patch is ``allCreatedPatches[].strokesID``,
    deduplicated by stroke set (CASSIE re-creates patches after edits). A pair counts when
    its Jaccard index is ≥ *min_jaccard*; pairs are one-to-one (the most pairs, then the
    largest total Jaccard). Precision = matched / our patches, recall = matched / CASSIE's.
    ``allCreatedPatches`` lists every patch ever created, also those bordered by strokes
    deleted later (CASSIE removes such patches itself but records only manual deletions);
    *final_patches_only* keeps the patches whose strokes are all in the final sketch (the
    graph's ``strokes[].id``).

    A fraction whose denominator is empty is 0. Without a graph (a freehand sketch) the
    node and segment figures are None.

    Parameters
    ----------
    network : CurveNetwork
        Our curve network; ``strokes`` holds the sketch stroke ids (CASSIE's) of each curve.
    patches : Patches
        Our surface patches on *network* (``patch_curves`` and ``hole_curves`` index its curves).
    graph : bytes or None
        CASSIE's ``sketch_graph/<stem>.json``: ``nodes[].id``, ``nodes[].position`` (metres),
        ``segments[].nodes`` (two node ids each); None when the sketch has none.
    raw_data : bytes or None
        CASSIE's ``raw_data/<stem>.json`` (``sketchSystem``, ``allCreatedPatches``), or None.
    radius : float, default 0.02, metres
        Node matching distance; > 0.
    min_jaccard : float, default 0.5
        Smallest Jaccard index of a matched patch pair; in (0, 1].
    final_patches_only : bool, default False
        Score against the patches of the final sketch's strokes only (needs *graph*); by
        default every created patch counts.
    chain_nodes : {"degree2", "unmatched"}, default "degree2"
        Which unmatched nodes a chain of curves may pass: those of degree 2 only, or any.

    Returns
    -------
    dict
        ``n_graph_nodes``, ``n_nodes``, ``n_matched_nodes``, ``node_precision``,
        ``node_recall``, ``node_f1``; ``n_graph_segments``, ``n_chains`` (our units),
        ``n_found_segments``, ``segment_precision``, ``segment_recall``, ``segment_f1`` (None
        without a graph);
        ``patch_system`` (bool) and, for a Patch-system sketch, ``n_graph_patches``,
        ``n_patches``, ``n_matched_patches``, ``patch_precision``, ``patch_recall``,
        ``patch_f1`` (None otherwise). Fractions in [0, 1].

    Raises
    ------
    ValueError
        Parameters out of range, patches referring to curves *network* does not have, a
        graph / raw_data file that is not CASSIE's JSON, or *final_patches_only* without a
        graph.
    """
    check_parameters(evaluate_cassie_structure, locals())
    if chain_nodes not in CHAIN_NODES:
        raise ValueError(f"expected chain_nodes in {CHAIN_NODES}, got {chain_nodes!r}")
    system, cassie_patches = _read_patches(raw_data)
    if final_patches_only and system == PATCH_SYSTEM:
        if graph is None:
            raise ValueError("expected a sketch graph (its strokes are the final sketch's) with "
                             "final_patches_only, got None")
        final = _final_strokes(graph)
        cassie_patches = [p for p in cassie_patches if p <= final]
    result: dict[str, Any] = dict.fromkeys(GRAPH_KEYS)
    if graph is not None:
        graph_positions, graph_segments = _read_graph(graph)
        curve_nodes = np.asarray(network.curve_nodes, np.int64).reshape(-1, 2)
        our_positions = np.asarray(network.node_positions, np.float64).reshape(-1, 3)
        used = np.flatnonzero(np.bincount(curve_nodes.ravel(), minlength=len(our_positions)) > 0)
        node_of_graph_node = _match_nodes(graph_positions, our_positions, used, radius, result)
        _score_segments(graph_segments, node_of_graph_node, curve_nodes, len(our_positions), chain_nodes, result)
    result["patch_system"] = system == PATCH_SYSTEM
    result.update(dict.fromkeys(PATCH_KEYS))
    if system == PATCH_SYSTEM:
        _score_patches(_our_patch_strokes(network, patches), cassie_patches, min_jaccard, result)
    return result


def _read_graph(graph: bytes) -> tuple[np.ndarray, np.ndarray]:
    """Positions (n, 3) of the graph nodes that end a segment, and the segments (s, 2) as rows of them."""
    try:
        data = json.loads(graph)
        ids = [int(node["id"]) for node in data["nodes"]]
        positions = np.array([node["position"] for node in data["nodes"]], np.float64).reshape(len(ids), 3)
        row = {node_id: k for k, node_id in enumerate(ids)}
        pairs = [[row[int(v)] for v in seg["nodes"]] for seg in data["segments"]]
    except (ValueError, KeyError, TypeError) as exc:
        raise ValueError(f"expected a CASSIE sketch_graph JSON with nodes[].id, nodes[].position and "
                         f"segments[].nodes, got {type(exc).__name__}: {exc}") from exc
    if any(len(pair) != 2 for pair in pairs):
        raise ValueError(f"expected two node ids per sketch_graph segment, got {min(pairs, key=len)}")
    segments = np.array(pairs, np.int64).reshape(-1, 2)
    if len(set(ids)) != len(ids) or not np.all(np.isfinite(positions)):
        raise ValueError("expected distinct node ids and finite positions in the sketch_graph")
    ends = np.unique(segments)
    renumber = np.full(len(ids), -1, np.int64)
    renumber[ends] = np.arange(len(ends))
    return positions[ends], renumber[segments]


def _final_strokes(graph: bytes) -> frozenset[int]:
    """Ids of the strokes of the final sketch: the graph's ``strokes[].id``."""
    try:
        return frozenset(int(stroke["id"]) for stroke in json.loads(graph)["strokes"])
    except (ValueError, KeyError, TypeError) as exc:
        raise ValueError(f"expected a CASSIE sketch_graph JSON with strokes[].id, got {type(exc).__name__}: {exc}") \
            from exc


def _read_patches(raw_data: bytes | None) -> tuple[int | None, list[frozenset[int]]]:
    """The ``sketchSystem`` and the distinct stroke sets of ``allCreatedPatches`` (sorted)."""
    if raw_data is None:
        return None, []
    try:
        data = json.loads(raw_data)
        system = int(data["sketchSystem"])
        sets = {frozenset(int(s) for s in patch["strokesID"]) for patch in data.get("allCreatedPatches", [])}
    except (ValueError, KeyError, TypeError) as exc:
        raise ValueError(f"expected a CASSIE raw_data JSON with sketchSystem and allCreatedPatches[].strokesID, "
                         f"got {type(exc).__name__}: {exc}") from exc
    return system, sorted(sets, key=sorted)


def _match_nodes(graph_positions: np.ndarray, our_positions: np.ndarray, used: np.ndarray, radius: float,
                 result: dict[str, Any]) -> dict[int, int]:
    """Graph node row -> our matched node; fills the node scores into *result*."""
    pairs = match_within(cdist(graph_positions, our_positions[used]), radius)
    precision, recall = _fractions(len(pairs), len(used), len(graph_positions))
    result.update({"n_graph_nodes": len(graph_positions), "n_nodes": len(used), "n_matched_nodes": len(pairs),
                   "node_precision": precision, "node_recall": recall, "node_f1": f1(precision, recall)})
    return {int(g): int(used[o]) for g, o in pairs}


def _score_segments(graph_segments: np.ndarray, node_of_graph_node: dict[int, int], curve_nodes: np.ndarray,
                    n_nodes: int, chain_nodes: str, result: dict[str, Any]) -> None:
    """Pair our chains (or links) with the graph segments; fills the segment scores into *result*."""
    matched = np.zeros(n_nodes, bool)
    matched[list(node_of_graph_node.values())] = True
    if chain_nodes == "degree2":
        ends = [(start, end) for start, end, _ in chains(curve_nodes, n_nodes, matched)]
    else:
        ends = _links(curve_nodes, n_nodes, matched)
    by_ends: dict[tuple[int, int], list[int]] = {}
    for k, (a, b) in enumerate(ends):
        by_ends.setdefault((min(a, b), max(a, b)), []).append(k)
    rows, cols = [], []
    for s, (u, v) in enumerate(graph_segments):
        a, b = node_of_graph_node.get(int(u), -1), node_of_graph_node.get(int(v), -1)
        if a >= 0 and b >= 0:
            for k in by_ends.get((min(a, b), max(a, b)), []):
                rows.append(s)
                cols.append(k)
    found = 0
    if rows:
        candidates = csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(graph_segments), len(ends)))
        found = int(np.sum(maximum_bipartite_matching(candidates, perm_type="column") >= 0))
    precision, recall = _fractions(found, len(ends), len(graph_segments))
    result.update({"n_graph_segments": len(graph_segments), "n_chains": len(ends), "n_found_segments": found,
                   "segment_precision": precision, "segment_recall": recall, "segment_f1": f1(precision, recall)})


def _links(curve_nodes: np.ndarray, n_nodes: int, matched: np.ndarray) -> list[tuple[int, int]]:
    """End nodes of each link between matched nodes, and (-1, -1) for each region that links none.

    A curve between two matched nodes is a link of its own; a region (connected component
    of the unmatched nodes through the curves between them) links, once, each pair of the
    matched nodes its curves reach.
    """
    inner = ~matched[curve_nodes[:, 0]] & ~matched[curve_nodes[:, 1]]
    adjacency = csr_matrix((np.ones(int(inner.sum())), (curve_nodes[inner, 0], curve_nodes[inner, 1])),
                           shape=(n_nodes, n_nodes))
    _, region = connected_components(adjacency, directed=False)
    reached: dict[int, set[int]] = {}
    links: list[tuple[int, int]] = []
    for a, b in curve_nodes.tolist():
        if matched[a] and matched[b]:
            links.append((a, b))
        elif matched[a] or matched[b]:
            inside, outside = (b, a) if matched[a] else (a, b)
            reached.setdefault(int(region[inside]), set()).add(outside)
        else:
            reached.setdefault(int(region[a]), set())
    for r in sorted(reached):
        pairs = list(itertools.combinations(sorted(reached[r]), 2))
        links.extend(pairs or [(-1, -1)])
    return links


def _our_patch_strokes(network: CurveNetwork, patches: Patches) -> list[frozenset[int]]:
    """Source stroke ids of each patch's boundary curves (outer boundary and holes)."""
    curves: list[list[int]] = [[int(c) for c in patches.patch_curves[p]] for p in range(patches.n_patches)]
    for h in range(len(patches.hole_curves)):
        curves[int(patches.hole_patch[h])].extend(int(c) for c in patches.hole_curves[h])
    flat = [c for row in curves for c in row]
    if flat and max(flat) >= network.n_curves:
        raise ValueError(f"expected patch boundary curves in 0..{network.n_curves - 1}, got {max(flat)}")
    return [frozenset(int(s) for c in row if c >= 0 for s in network.strokes[c]) for row in curves]


def _score_patches(ours: list[frozenset[int]], theirs: list[frozenset[int]], min_jaccard: float,
                   result: dict[str, Any]) -> None:
    """Match our patches with CASSIE's by Jaccard index; fills the patch scores into *result*."""
    jaccard = np.zeros((len(ours), len(theirs)))
    for i, a in enumerate(ours):
        for j, b in enumerate(theirs):
            union = len(a | b)
            jaccard[i, j] = len(a & b) / union if union else 0.0
    pairs = match_within(1.0 - jaccard, 1.0 - min_jaccard)
    precision, recall = _fractions(len(pairs), len(ours), len(theirs))
    result.update({"n_graph_patches": len(theirs), "n_patches": len(ours), "n_matched_patches": len(pairs),
                   "patch_precision": precision, "patch_recall": recall, "patch_f1": f1(precision, recall)})


def _fractions(matched: int, ours: int, theirs: int) -> tuple[float, float]:
    return (matched / ours if ours else 0.0), (matched / theirs if theirs else 0.0)
