"""Chains of network curves through degree-2 nodes, and the simple cycles over them."""
from __future__ import annotations

from dataclasses import dataclass
from itertools import islice

import networkx as nx
import numpy as np


@dataclass(frozen=True)
class Chain:
    """Curves walked one after the other between two nodes of degree ≠ 2 (or round a loop)."""

    curves: tuple[int, ...]
    reversed: tuple[bool, ...]
    start: int
    end: int


def curve_chains(curve_nodes: np.ndarray, keep: np.ndarray, *, prune: bool = True) -> list[Chain]:
    """Contract the kept curves into chains; with *prune*, chains with a dangling end go first.

    Parameters
    ----------
    curve_nodes : (C, 2) int64
        Start and end node of every network curve.
    keep : (C,) bool
        Curves of the local network.
    prune : bool
        Repeatedly drop curves with an end of degree 1 (open ends, e.g. cut by a Scribble
        box, cannot bound a face; Zhuang et al.'s pitfall for local use), before chaining.

    Returns
    -------
    list of Chain
        Every kept curve in exactly one chain; a chain whose nodes all have degree 2 is a
        loop (``start == end``).
    """
    keep = np.asarray(keep, bool).copy()
    ends = np.asarray(curve_nodes, np.int64)
    n_nodes = int(ends.max()) + 1 if len(ends) else 0
    while prune:
        degree = np.bincount(ends[keep].ravel(), minlength=n_nodes)
        dangling = keep & ((degree[ends[:, 0]] == 1) | (degree[ends[:, 1]] == 1))
        if not dangling.any():
            break
        keep &= ~dangling
    degree = np.bincount(ends[keep].ravel(), minlength=n_nodes)
    incident: dict[int, list[int]] = {}
    for c in np.flatnonzero(keep):
        for node in ends[c]:
            incident.setdefault(int(node), []).append(int(c))
    used = np.zeros(len(ends), bool)
    chains: list[Chain] = []

    def walk(c: int, node: int) -> Chain:
        # Follow curves from `node` through degree-2 nodes until a branch node or back to `node`.
        curves, flags, start = [], [], node
        while True:
            used[c] = True
            a, b = int(ends[c, 0]), int(ends[c, 1])
            forward = a == node
            curves.append(c)
            flags.append(not forward)
            node = b if forward else a
            if degree[node] != 2 or node == start:
                return Chain(tuple(curves), tuple(flags), start, node)
            nxt = [d for d in incident[node] if not used[d]]
            if not nxt:
                return Chain(tuple(curves), tuple(flags), start, node)
            c = nxt[0]

    for node in sorted(incident):
        if degree[node] == 2:
            continue
        for c in incident[node]:
            if not used[c]:
                chains.append(walk(c, node))
    for c in np.flatnonzero(keep):  # what is left are loops of degree-2 nodes only
        if not used[c]:
            chains.append(walk(int(c), int(ends[c, 0])))
    return chains


def chain_cycles(chains: list[Chain], *, max_chains: int, max_cycles: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Simple cycles of the chain graph, as (curve ids, reversed flags) in walking order.

    Loops are cycles on their own. The other cycles come from ``networkx.simple_cycles`` on
    the bipartite graph of nodes and chains (each chain a vertex joined to its two ends), a
    simple graph even when chains are parallel, so every cycle names its chains.

    Parameters
    ----------
    chains : list of Chain
    max_chains : int
        Longest cycle, in chains.
    max_cycles : int
        At most this many cycles are enumerated (networkx's deterministic order).
    """
    cycles: list[tuple[np.ndarray, np.ndarray]] = []
    graph = nx.Graph()
    for k, chain in enumerate(chains):
        if chain.start == chain.end:
            cycles.append((np.array(chain.curves, np.int64), np.array(chain.reversed, bool)))
            continue
        graph.add_edge(("n", chain.start), ("c", k))
        graph.add_edge(("n", chain.end), ("c", k))
    for walk in islice(nx.simple_cycles(graph, length_bound=2 * max_chains), max(0, max_cycles - len(cycles))):
        first = next(i for i, v in enumerate(walk) if v[0] == "n")
        walk = walk[first:] + walk[:first]
        curves: list[int] = []
        flags: list[bool] = []
        for i in range(0, len(walk), 2):
            node, (_, k) = walk[i][1], walk[i + 1]
            chain = chains[k]
            if chain.start == node:
                curves.extend(chain.curves)
                flags.extend(chain.reversed)
            else:
                curves.extend(chain.curves[::-1])
                flags.extend(not f for f in chain.reversed[::-1])
        cycles.append((np.array(curves, np.int64), np.array(flags, bool)))
    return cycles
