"""Why CASSIE graph nodes are missed, and why our nodes match none: a diagnosis over a CASSIE folder.

Reconstructs every sketch of the folder in-process (every stroke Shape, as the GEO fallback
types CASSIE's curves; the method's stages with their defaults or ``--set NODE.PARAM=VALUE``),
matches our nodes with the graph's as ``evaluate_cassie_structure`` does (one-to-one within
2 cm), and puts each missed graph node and each unmatched node of ours in one category:

* missed graph nodes, first category that applies:
  A. only near-coincident strokes meet there (their tangents within 20°): an intersection the
     graph found between strokes drawn over each other;
  B. every stroke meeting there is left out of our network (a short mark or spur);
  C. one of our nodes lies within 2 cm but is matched to another graph node (a dense zone);
  D. one of our curves passes within 2 cm, with no node of ours there;
  E. the strokes' network curves lie farther than 2 cm (consolidated or trimmed elsewhere);
  F. anything else;
  with the junction type the graph's strokes make there (free end, T, X, L / end to end), the
  graph degree and the number of distinct raw strokes within 2 / 4 / 8 cm;
* our unmatched nodes: free end, degree-2 node between two pieces of one stroke (a corner
  cut) or of different strokes, junction of degree 3 or more; with the distance to the
  nearest graph node.

CASSIE's nodes come from its own neatened strokes, so a raw intersection can be a few cm off.

Usage::

    PYTHONPATH=. python scripts/cassie_node_diagnosis.py [--directory DIR] [--only STEM,...]
        [--set recover_topology.corner_hook_length=0 ...] [--json OUT.json]
"""
from __future__ import annotations

import argparse
import collections
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from scipy.interpolate import BSpline
from scipy.spatial.distance import cdist

from nodes.cassie.all_shape_types import all_shape_types
from nodes.network.cluster_shape_strokes import cluster_shape_strokes
from nodes.network.consolidate_clusters import consolidate_clusters
from nodes.network.matching import distance_to_polyline, match_within
from nodes.network.preprocess_shape_strokes import preprocess_shape_strokes
from nodes.network.recover_topology import recover_topology
from nodes.sketch.import_sketch import import_sketch
from pipelines.cassie import CASSIE_TUNING

RADIUS = 0.02  # metres, the scorer's node matching distance
COINCIDENT_DEGREES = 20.0
STAGES = ("preprocess_shape_strokes", "cluster_shape_strokes", "consolidate_clusters", "recover_topology")


def reconstruct(directory: Path, stem: str, params: dict[str, dict[str, Any]]):
    """(sketch, preprocessed strokes, curve network) of one CASSIE sketch."""
    sketch = import_sketch((directory / "sketch_history" / f"{stem}.json").read_bytes(), f"{stem}.json")
    strokes = preprocess_shape_strokes(sketch, all_shape_types(sketch), **params["preprocess_shape_strokes"])
    clusters = cluster_shape_strokes(strokes, **params["cluster_shape_strokes"])
    edges = consolidate_clusters(strokes, clusters, **params["consolidate_clusters"])
    return sketch, strokes, recover_topology(edges, **params["recover_topology"])


def tangent(polyline: np.ndarray, point: np.ndarray, half: float = 0.02) -> np.ndarray | None:
    """Unit chord direction of *polyline* over ±*half* metres of arc around its point nearest *point*."""
    k = int(np.argmin(np.linalg.norm(polyline - point, axis=1)))
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(polyline, axis=0), axis=1))])
    a = max(min(int(np.searchsorted(arc, arc[k] - half)), k), 0)
    b = min(int(np.searchsorted(arc, arc[k] + half)), len(polyline) - 1)
    chord = polyline[b] - polyline[a]
    norm = float(np.linalg.norm(chord))
    return chord / norm if b > a and norm > 0 else None


def bucket(d: float) -> str:
    for top, name in ((0.02, "<=2cm"), (0.03, "2-3cm"), (0.04, "3-4cm"), (0.06, "4-6cm"), (0.10, "6-10cm")):
        if d <= top:
            return name
    return ">10cm"


def count_bucket(n: int) -> str:
    return str(n) if n <= 2 else "3-4" if n <= 4 else "5-8" if n <= 8 else "9+"


def read_graph(path: Path):
    """Node positions, segments (a, b, stroke id), degree and strokes per node, stroke end nodes."""
    graph = json.loads(path.read_bytes())
    row = {node["id"]: k for k, node in enumerate(graph["nodes"])}
    positions = np.array([node["position"] for node in graph["nodes"]], np.float64).reshape(-1, 3)
    segments = [(row[s["nodes"][0]], row[s["nodes"][1]], s["stroke_id"]) for s in graph["segments"]]
    degree: collections.Counter = collections.Counter()
    strokes_at: dict[int, set[int]] = collections.defaultdict(set)
    for a, b, stroke in segments:
        degree[a] += 1
        degree[b] += 1
        strokes_at[a].add(stroke)
        strokes_at[b].add(stroke)
    by_id = {s["id"]: s for s in graph["segments"]}
    stroke_ends: dict[int, set[int]] = collections.defaultdict(set)
    for stroke in graph["strokes"]:
        own = [by_id[k] for k in stroke["segments"] if k in by_id]
        if own:
            stroke_ends[stroke["id"]].update({row[own[0]["nodes"][0]], row[own[-1]["nodes"][1]]})
    return positions, segments, degree, strokes_at, stroke_ends


def junction_type(node: int, strokes_at, stroke_ends) -> str:
    kinds = ["end" if node in stroke_ends[s] else "interior" for s in sorted(strokes_at[node])]
    if len(kinds) == 1:
        return "free end" if kinds[0] == "end" else "one stroke passing"
    interior = kinds.count("interior")
    return "X" if interior >= 2 else "T" if interior == 1 else "L/end-end"


def diagnose(directory: Path, stem: str, params, missed: list, extra: list) -> dict[str, float]:
    sketch, strokes, net = reconstruct(directory, stem, params)
    positions, segments, degree, strokes_at, stroke_ends = read_graph(directory / "sketch_graph" / f"{stem}.json")
    graph_nodes = sorted(degree)
    offsets, xyz = np.asarray(sketch.offsets), np.asarray(sketch.positions)
    raw = {int(s): xyz[offsets[i]:offsets[i + 1]] for i, s in enumerate(np.asarray(sketch.stroke_id))}
    pieces = collections.defaultdict(list)
    for k, s in enumerate(np.asarray(strokes.stroke_id)):
        pieces[int(s)].append(np.asarray(strokes.points[k]))
    curves = [BSpline(np.asarray(net.knots[c]), np.asarray(net.control_points[c]), 3)(np.linspace(0, 1, 300))
              for c in range(net.n_curves)]
    curve_strokes = [set(np.asarray(net.strokes[c]).tolist()) for c in range(net.n_curves)]
    in_network = set().union(*curve_strokes) if curve_strokes else set()
    ends = np.asarray(net.curve_nodes).reshape(-1, 2)
    ours = np.asarray(net.node_positions)
    our_degree = np.bincount(ends.ravel(), minlength=len(ours))
    used = np.flatnonzero(our_degree > 0)
    distance = cdist(positions[graph_nodes], ours[used])
    pairs = match_within(distance, RADIUS)
    ours_of = {int(g): int(used[o]) for g, o in pairs}
    graph_of = {o: g for g, o in ours_of.items()}
    for g, node in enumerate(graph_nodes):
        if g in ours_of:
            continue
        p = positions[node]
        near_raw = {s: float(distance_to_polyline(p[None], line)[0]) for s, line in raw.items()}
        directions = [t for t in (tangent(raw[s], p) for s in sorted(strokes_at[node]) if s in raw) if t is not None]
        spread = max((np.degrees(np.arccos(min(abs(float(a @ b)), 1.0)))
                      for i, a in enumerate(directions) for b in directions[i + 1:]), default=0.0)
        taken = [int(used[o]) for o in np.argsort(distance[g]) if distance[g, o] <= RADIUS]
        d_curve = min((float(distance_to_polyline(p[None], line)[0]) for line in curves), default=np.inf)
        d_piece = min((float(distance_to_polyline(p[None], q)[0]) for s in strokes_at[node] for q in pieces.get(s, [])),
                      default=np.inf)
        d_node = float(distance[g].min()) if len(used) else np.inf
        if len(strokes_at[node]) >= 2 and spread < COINCIDENT_DEGREES:
            category = "A. only near-coincident strokes meet (graph artefact)"
        elif not strokes_at[node] & in_network:
            category = "B. its strokes are left out of our network (mark / spur)"
        elif taken:
            category = "C. our node <=2cm is matched to another graph node (dense)"
        elif d_curve <= RADIUS:
            category = f"D. our curve passes <=2cm, no node (nearest node {bucket(d_node)})"
        elif d_piece <= RADIUS:
            category = "E. its strokes' network curves are >2cm away"
        else:
            category = "F. other"
        pair = ""
        if taken:
            other = graph_nodes[graph_of[taken[0]]]
            joined = any({a, b} == {node, other} for a, b, _ in segments)
            name = lambda n: "end" if degree[n] == 1 else "deg2" if degree[n] == 2 else "junction"  # noqa: E731
            pair = f"{name(node)} next to {name(other)}, {'joined by a segment' if joined else 'not joined'}"
        missed.append({"sketch": stem, "node": node, "degree": degree[node], "category": category, "pair": pair,
                       "junction": junction_type(node, strokes_at, stroke_ends), "d_node": d_node,
                       **{f"raw_{r}cm": count_bucket(sum(d <= r / 100 for d in near_raw.values())) for r in (2, 4, 8)}})
    for o in used:
        o = int(o)
        if o in graph_of:
            continue
        incident = [c for c in range(len(ends)) if o in ends[c]]
        d = int(our_degree[o])
        if d == 1:
            kind = "free end"
        elif d == 2:
            same = len(incident) == 2 and curve_strokes[incident[0]] & curve_strokes[incident[1]]
            kind = "degree 2, pieces of one stroke (corner cut)" if same else "degree 2, different strokes"
        else:
            kind = "junction of degree 3" if d == 3 else "junction of degree 4+"
        nearest = float(cdist(ours[o][None], positions[graph_nodes]).min())
        extra.append({"sketch": stem, "kind": kind,
                      "nearest graph node": "<=2cm, matched to another of ours" if nearest <= RADIUS
                      else bucket(nearest)})
    n, m, matched = len(graph_nodes), len(used), len(pairs)
    precision, recall = matched / m if m else 0.0, matched / n if n else 0.0
    return {"graph": n, "ours": m, "matched": matched, "precision": precision, "recall": recall,
            "f1": 2 * precision * recall / (precision + recall) if precision + recall else 0.0}


def print_counts(title: str, rows: list[dict], *keys: str) -> None:
    print(f"\n{title}")
    for key, count in collections.Counter(tuple(r[k] for k in keys) for r in rows).most_common():
        print(f"{count:5d}  " + " | ".join(str(k) for k in key))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--directory", type=Path, default=CASSIE_TUNING)
    parser.add_argument("--only", default="")
    parser.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    params: dict[str, dict[str, Any]] = {stage: {} for stage in STAGES}
    for item in args.set:
        key, value = item.split("=", 1)
        stage, name = key.split(".", 1)
        params[stage][name] = json.loads(value)
    graphs = sorted(p.stem for p in (args.directory / "sketch_graph").glob("*.json"))
    stems = args.only.split(",") if args.only else graphs
    missed: list[dict] = []
    extra: list[dict] = []
    scores = {}
    for stem in stems:
        scores[stem] = s = diagnose(args.directory, stem, params, missed, extra)
        print(f"{stem}: {s['ours']} ours, {s['graph']} graph, {s['matched']} matched, node F1 {s['f1']:.3f}")
    print("mean node P / R / F1: " + " / ".join(f"{np.mean([s[k] for s in scores.values()]):.3f}"
                                                for k in ("precision", "recall", "f1")))
    print(f"\n{len(missed)} graph nodes missed, {len(extra)} of our nodes unmatched")
    print_counts("missed, by category", missed, "category")
    print_counts("missed, by category and the graph's junction type", missed, "category", "junction")
    print_counts("missed, by graph degree", missed, "degree")
    print_counts("missed in dense zones (C): the graph node and the one our node matched",
                 [r for r in missed if r["pair"]], "pair")
    for r in (2, 4, 8):
        print_counts(f"missed, distinct raw strokes within {r} cm", missed, f"raw_{r}cm")
    print_counts("our unmatched nodes, by kind", extra, "kind")
    print_counts("our unmatched nodes, by kind and nearest graph node", extra, "kind", "nearest graph node")
    if args.json:
        args.json.write_text(json.dumps({"scores": scores, "missed": missed, "unmatched": extra}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
