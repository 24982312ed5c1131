"""The intended curves of a CASSIE sketch: its ``sketch_graph`` segments, coinciding ones grouped."""
from __future__ import annotations

import json
from typing import Any

import numpy as np
from scipy.interpolate import BPoly
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from nodes.sketch.model import Sketch
from s2s_graph.artifacts import Ragged
from s2s_graph.constraints import Annotated, Interval, check_parameters

from .intended_curves import CASSIE_GRAPH, IntendedCurves
from .polylines import arc_length, orient_like

#: A segment shorter than this many tolerances lies "along" anything near its nodes, so it never
#: joins another curve by coinciding (it would chain the curves meeting there into one).
_SHORTEST = 3.0


def cassie_intended_curves(
    sketch: Sketch,
    graph: bytes,
    *,
    overlap_tolerance: Annotated[float, Interval(0, closed="neither")] = 0.01,
    overlap_share: Annotated[float, Interval(0, 1, closed="right")] = 0.5,
    continuation_angle: Annotated[float, Interval(0, np.pi, closed="left")] = np.pi / 6,
    samples_per_piece: Annotated[int, Interval(2, integer=True)] = 16,
) -> IntendedCurves:
    """Each stroke's CASSIE graph segments as its intended curves, over-sketched segments as one curve.

    CASSIE fits every stroke with its own curve, split into segments at the graph's nodes
    (``ctrl_pts``: Bézier pieces per segment, sampled here to polylines). A stroke's path is its
    segments in order, oriented the way it was drawn. Segments play the part of the ground
    truth's edges, so strokes per curve mean the same on both sources: segments of different
    strokes are one intended curve when the shorter lies within ``overlap_tolerance`` of the
    other over at least ``overlap_share`` of its length (the person drew the same curve again:
    over-sketching), or when they continue each other smoothly through a node that only they
    meet at (one curve drawn in two strokes). The tolerance is relative to the sketch's diagonal,
    like every statistic, so the grouping does not depend on the units or the size of the
    sketch. A node is a junction when segments of at least two intended curves and two strokes
    meet there. A curve's length is the length of the union of its segments (each further
    segment adds its part farther than the tolerance from the longer ones), and a stroke's
    coverage of a curve is the length of its segments in it over that length. Junctions and
    coverages are those of CASSIE's fit, not the person's intent (its structuring snapped the
    ends), so they are a reference, not truth.

    Parameters
    ----------
    sketch : Sketch
        The imported ``sketch_history`` sketch; its stroke ids are the graph's stroke ids.
    graph : bytes
        ``sketch_graph/<stem>.json``: ``strokes[].id``, ``strokes[].segments``,
        ``segments[].id | stroke_id | ctrl_pts | nodes``, ``nodes[].id | position``.
    overlap_tolerance : float, default 0.01
        Distance under which two segments coincide, as a fraction of the diagonal of the graph's
        curves (0.01: the project's stand-in ink width when a source records none).
    overlap_share : float, default 0.5
        Share of the shorter segment's length that must lie within the tolerance, in (0, 1].
    continuation_angle : float, default π/6, radians
        Largest turn between two segments at a node only they meet at for one to continue the
        other, in [0, π).
    samples_per_piece : int, default 16
        Points sampled on each Bézier piece (>= 2).

    Returns
    -------
    IntendedCurves
        ``source`` :data:`~nodes.calibrate.intended_curves.CASSIE_GRAPH`; a curve's polyline is
        its longest segment. A stroke absent from the graph, or with no segments, has empty rows.

    Raises
    ------
    ValueError
        A graph that is not CASSIE's JSON, unknown node or segment ids, or invalid parameters.
    """
    check_parameters(cassie_intended_curves, locals())
    segments, segment_nodes, segment_stroke, positions, stroke_segments = _parse(sketch.sketch_id, graph,
                                                                                 int(samples_per_piece))
    if not segments:
        raise ValueError(f"sketch {sketch.sketch_id}: expected a sketch_graph with segments, got none")
    points = np.vstack(segments)
    diagonal = float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
    tolerance = overlap_tolerance * diagonal
    lengths = np.array([arc_length(s)[-1] for s in segments])
    dense = [_resample(s, tolerance / 2) for s in segments]
    group = _groups(dense, lengths, segment_nodes, segment_stroke, tolerance=tolerance, share=overlap_share,
                    angle=continuation_angle)
    n_groups = int(group.max()) + 1
    members = [np.flatnonzero(group == g) for g in range(n_groups)]
    members = [m[np.argsort(-lengths[m], kind="stable")] for m in members]
    union = np.array([_union_length(dense, lengths, m, tolerance) for m in members])
    junction_nodes = _junction_nodes(segment_nodes, segment_stroke, group, len(positions))
    junction_of = np.full(len(positions), -1, np.int64)
    junction_of[junction_nodes] = np.arange(len(junction_nodes))
    paths, curves, coverage, junctions = [], [], [], []
    for i, sid in enumerate(np.asarray(sketch.stroke_id).tolist()):
        own = stroke_segments.get(int(sid), [])
        if not own:
            paths.append(np.zeros((0, 3)))
            curves.append(np.zeros(0, np.int64))
            coverage.append(np.zeros(0))
            junctions.append(np.zeros(0, np.int64))
            continue
        paths.append(orient_like(_stroke_path(segments, segment_nodes, own), sketch.stroke(i)))
        ids = np.unique(group[own])
        curves.append(ids.astype(np.int64))
        coverage.append(np.array([min(lengths[[s for s in own if group[s] == g]].sum() / max(union[g], 1e-300), 1.0)
                                  for g in ids]))
        on = junction_of[np.unique(segment_nodes[own])]
        junctions.append(np.unique(on[on >= 0]))
    return IntendedCurves(
        sketch_id=sketch.sketch_id, source=CASSIE_GRAPH, stroke_id=np.asarray(sketch.stroke_id, np.int64),
        diagonal=diagonal, curves=Ragged.from_list([segments[m[0]] for m in members], dtype=np.float64, width=(3,)),
        curve_length=union, junctions=positions[junction_nodes].reshape(-1, 3),
        paths=Ragged.from_list(paths, dtype=np.float64, width=(3,)),
        stroke_curves=Ragged.from_list(curves, dtype=np.int64),
        stroke_coverage=Ragged.from_list(coverage, dtype=np.float64),
        stroke_junctions=Ragged.from_list(junctions, dtype=np.int64),
    )


def _fail(sketch_id: str, what: str) -> ValueError:
    return ValueError(f"sketch {sketch_id}: expected a CASSIE sketch_graph JSON with {what}")


def _parse(sketch_id: str, graph: bytes, samples: int) -> tuple[list[np.ndarray], np.ndarray, np.ndarray,
                                                                  np.ndarray, dict[int, list[int]]]:
    """Sampled segment polylines, their (start, end) node indices and stroke ids, node positions, and
    each stroke id's segment indices in its order."""
    try:
        document: Any = json.loads(graph)
        nodes = {int(n["id"]): k for k, n in enumerate(document["nodes"])}
        positions = np.array([n["position"] for n in document["nodes"]], np.float64).reshape(-1, 3)
        raw = document["segments"]
        index = {int(s["id"]): k for k, s in enumerate(raw)}
        segments = [_sample(s["ctrl_pts"], samples) for s in raw]
        segment_nodes = np.array([[nodes[int(s["nodes"][0])], nodes[int(s["nodes"][-1])]] for s in raw],
                                 np.int64).reshape(-1, 2)
        segment_stroke = np.array([int(s["stroke_id"]) for s in raw], np.int64)
        stroke_segments = {int(s["id"]): [index[int(k)] for k in s["segments"]] for s in document["strokes"]}
    except (ValueError, KeyError, TypeError, IndexError) as exc:
        raise _fail(sketch_id, "strokes[].segments, segments[].ctrl_pts / nodes / stroke_id and nodes[].position, "
                               f"got {type(exc).__name__}: {exc}") from exc
    if not np.all(np.isfinite(positions)) or not all(np.all(np.isfinite(s)) for s in segments):
        raise _fail(sketch_id, "finite coordinates, got NaN or infinite ones")
    return segments, segment_nodes, segment_stroke, positions, stroke_segments


def _sample(ctrl_pts: Any, samples: int) -> np.ndarray:
    """The Bézier pieces of one segment (each 2+ control points) as one polyline."""
    pieces = []
    for k, ctrl in enumerate(ctrl_pts):
        c = np.asarray(ctrl, np.float64)
        if c.ndim != 2 or c.shape[1] != 3 or len(c) < 2:
            raise ValueError(f"expected Bézier control points (>= 2, 3), got shape {c.shape}")
        p = BPoly(c[:, None, :], [0.0, 1.0])(np.linspace(0.0, 1.0, samples))
        pieces.append(p if k == 0 else p[1:])
    if not pieces:
        raise ValueError("expected at least one Bézier piece per segment, got none")
    return np.vstack(pieces)


def _resample(polyline: np.ndarray, step: float) -> np.ndarray:
    s = arc_length(polyline)
    grid = np.linspace(0.0, s[-1], max(int(np.ceil(s[-1] / step)) + 1, 2))
    return np.column_stack([np.interp(grid, s, polyline[:, d]) for d in range(3)])


def _groups(dense: list[np.ndarray], lengths: np.ndarray, segment_nodes: np.ndarray, segment_stroke: np.ndarray,
            *, tolerance: float, share: float, angle: float) -> np.ndarray:
    """Connected components of 'same intended curve' between segments (coinciding, or continuing)."""
    owner = np.concatenate([np.full(len(d), k) for k, d in enumerate(dense)])
    tree = cKDTree(np.vstack(dense))
    pairs: list[tuple[int, int]] = []
    for a, samples in enumerate(dense):
        near = np.zeros(len(dense))
        for hits in tree.query_ball_point(samples, tolerance):
            near[np.unique(owner[hits])] += 1
        for b in np.flatnonzero(near >= share * len(samples)):
            # a lies along b: the shorter of two coinciding segments (ties: both ways, same pair)
            if (b != a and segment_stroke[b] != segment_stroke[a] and lengths[a] <= lengths[b]
                    and lengths[a] >= _SHORTEST * tolerance):
                pairs.append((a, int(b)))
    pairs += _continuations(dense, segment_nodes, angle)
    n = len(dense)
    rows = np.array([p[0] for p in pairs], np.int64)
    cols = np.array([p[1] for p in pairs], np.int64)
    adjacency = coo_matrix((np.ones(len(pairs)), (rows, cols)), shape=(n, n))
    return connected_components(adjacency, directed=False)[1].astype(np.int64)


def _continuations(dense: list[np.ndarray], segment_nodes: np.ndarray, angle: float) -> list[tuple[int, int]]:
    """Pairs of segments that are the only two at a node and leave it in opposite directions (within *angle*)."""
    at: dict[int, list[tuple[int, np.ndarray]]] = {}
    for k, (start, end) in enumerate(segment_nodes.tolist()):
        d = dense[k]
        step = min(3, len(d) - 1)
        at.setdefault(start, []).append((k, d[step] - d[0]))
        at.setdefault(end, []).append((k, d[-1 - step] - d[-1]))
    pairs = []
    for ends in at.values():
        if len(ends) == 2 and ends[0][0] != ends[1][0]:
            (a, u), (b, v) = ends
            cos = float(u @ v) / max(float(np.linalg.norm(u) * np.linalg.norm(v)), 1e-300)
            if cos <= -np.cos(angle):
                pairs.append((a, b))
    return pairs


def _union_length(dense: list[np.ndarray], lengths: np.ndarray, members: np.ndarray, tolerance: float) -> float:
    """Length of the union of *members* (longest first): each adds its share farther than *tolerance*
    from those before it."""
    total = float(lengths[members[0]])
    for k in range(1, len(members)):
        before = cKDTree(np.vstack([dense[m] for m in members[:k]]))
        far = before.query(dense[members[k]])[0] > tolerance
        total += float(lengths[members[k]]) * float(np.mean(far))
    return total


def _junction_nodes(segment_nodes: np.ndarray, segment_stroke: np.ndarray, group: np.ndarray, n: int) -> np.ndarray:
    """Sorted node indices where segments of >= 2 intended curves and >= 2 strokes meet."""
    out = []
    for node in range(n):
        at = np.flatnonzero((segment_nodes == node).any(axis=1))
        if len(np.unique(group[at])) >= 2 and len(np.unique(segment_stroke[at])) >= 2:
            out.append(node)
    return np.array(out, np.int64)


def _stroke_path(segments: list[np.ndarray], segment_nodes: np.ndarray, own: list[int]) -> np.ndarray:
    """A stroke's segments in order as one polyline, each oriented to continue the last (by shared nodes)."""
    parts: list[np.ndarray] = []
    for k, s in enumerate(own):
        line, (start, end) = segments[s], segment_nodes[s]
        if k == 0 and len(own) > 1 and end not in segment_nodes[own[1]] and start in segment_nodes[own[1]]:
            line = line[::-1]
        elif k > 0 and np.linalg.norm(line[0] - parts[-1][-1]) > np.linalg.norm(line[-1] - parts[-1][-1]):
            line = line[::-1]
        parts.append(line if k == 0 else line[1:])
    return np.vstack(parts)
