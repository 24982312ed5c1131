"""Hand-made curve networks for the surfacing tests (square, cube, wall with a window, curved wall)."""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.interpolate import make_interp_spline

from nodes.network.curve_network import FREE_END, JUNCTION, CurveNetwork
from nodes.surface.face_cycles import FaceCycles
from s2s_graph.artifacts import Ragged

W = 0.005  # inkWidth, metres


def _spline(polyline: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Clamped cubic through the polyline's points (straight: 4 collinear control points)."""
    polyline = np.asarray(polyline, dtype=np.float64)
    if len(polyline) == 2:
        return np.array([0, 0, 0, 0, 1, 1, 1, 1], float), np.linspace(polyline[0], polyline[1], 4)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(polyline, axis=0), axis=1))])
    spline = make_interp_spline(s / s[-1], polyline, k=3)
    return np.asarray(spline.t, float), np.asarray(spline.c, float)


def make_network(nodes: np.ndarray, curves: Sequence[tuple[int, int] | tuple[int, int, np.ndarray]],
                 *, width: float = W) -> CurveNetwork:
    """A CurveNetwork with the given node positions and curves ``(a, b)`` (straight) or
    ``(a, b, polyline)`` (through the polyline, whose ends must be the two nodes)."""
    nodes = np.asarray(nodes, dtype=np.float64)
    knots, control = [], []
    for curve in curves:
        a, b = curve[0], curve[1]
        line = np.asarray(curve[2], float) if len(curve) > 2 else nodes[[a, b]]
        t, c = _spline(line)
        c[0], c[-1] = nodes[a], nodes[b]
        knots.append(t)
        control.append(c)
    ends = np.array([[c[0], c[1]] for c in curves], dtype=np.int64).reshape(-1, 2)
    degree = np.bincount(ends.ravel(), minlength=len(nodes))
    m = len(curves)
    return CurveNetwork(
        node_positions=nodes,
        node_kind=np.where(degree >= 2, JUNCTION, FREE_END).astype(np.int8),
        curve_nodes=ends,
        knots=Ragged.from_list(knots, dtype=np.float64),
        control_points=Ragged.from_list(control, dtype=np.float64, width=(3,)),
        width=np.full(m, width),
        strokes=Ragged.from_list([np.array([i], np.int64) for i in range(m)], dtype=np.int64),
    )


def square(side: float = 0.4, z: float = 0.0) -> CurveNetwork:
    """One square face in the plane z, nodes 0..3 counter-clockwise, curves 0..3 round it."""
    h = side / 2
    nodes = [[-h, -h, z], [h, -h, z], [h, h, z], [-h, h, z]]
    return make_network(nodes, [(0, 1), (1, 2), (2, 3), (3, 0)])


#: Corners of the unit-ish cube used by :func:`cube` (side 0.4 m, centred at the origin).
CUBE_NODES = 0.2 * np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                             [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=np.float64)
CUBE_EDGES = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4), (0, 4), (1, 5), (2, 6), (3, 7)]
#: The six faces as node loops: bottom, top, front (y−), right (x+), back (y+), left (x−).
CUBE_FACES = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]


def cube() -> CurveNetwork:
    return make_network(CUBE_NODES, CUBE_EDGES)


def wall_with_window(width: float = 1.0, height: float = 0.6, window: float = 0.2) -> CurveNetwork:
    """A rectangular wall in the plane y = 0 (curves 0..3) with a square window (curves 4..7)."""
    w, h, q = width / 2, height / 2, window / 2
    nodes = [[-w, 0, -h], [w, 0, -h], [w, 0, h], [-w, 0, h], [-q, 0, -q], [q, 0, -q], [q, 0, q], [-q, 0, q]]
    return make_network(nodes, [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4)])


def curved_wall(radius: float = 0.5, height: float = 0.4, angle: float = np.pi / 2, samples: int = 9) -> CurveNetwork:
    """A quarter-cylinder wall (axis z through the origin): two arcs and two vertical lines."""
    phi = np.linspace(0.0, angle, samples)
    bottom = np.stack([radius * np.cos(phi), radius * np.sin(phi), np.zeros_like(phi)], axis=1)
    top = bottom + [0.0, 0.0, height]
    nodes = [bottom[0], bottom[-1], top[-1], top[0]]
    return make_network(nodes, [(0, 1, bottom), (1, 2), (2, 3, top[::-1]), (3, 0)])


def zigzag(corner, du, dv, *, n: int = 12, per_leg: int = 8, margin: float = 0.1) -> np.ndarray:
    """A Scribble stroke filling the parallelogram corner + [0, 1]·du + [0, 1]·dv (inset by *margin*)."""
    corner, du, dv = (np.asarray(x, dtype=np.float64) for x in (corner, du, dv))
    turns = np.array([corner + a * du + ((1 - margin) if i % 2 == 0 else margin) * dv
                      for i, a in enumerate(np.linspace(margin, 1 - margin, n))])
    legs = [np.linspace(turns[i], turns[i + 1], per_leg, endpoint=False) for i in range(len(turns) - 1)]
    return np.concatenate([*legs, turns[-1:]])


def face_zigzag(corners: np.ndarray, loop: Sequence[int], **kw) -> np.ndarray:
    """A zigzag over the quad face whose corners are ``corners[loop]`` (first, second, …, fourth)."""
    a, b, _, d = (np.asarray(corners[i], dtype=np.float64) for i in loop)
    return zigzag(a, b - a, d - a, **kw)


def scribble_clusters(labels: Sequence[int], *, rows: Sequence[int] | None = None):
    """ScribbleClusters with the given labels over sketch rows 0..m−1 (or *rows*), no scored pairs."""
    from nodes.surface.scribble_clusters import ScribbleClusters

    labels = np.asarray(labels, dtype=np.int64)
    rows = np.arange(len(labels), dtype=np.int64) if rows is None else np.asarray(rows, dtype=np.int64)
    return ScribbleClusters(
        stroke_id=rows.copy(), stroke_index=rows, cluster=labels,
        n_clusters=int(labels.max()) + 1 if labels.size else 0, eps=0.1, eps_source="given",
        pairs=np.zeros((0, 2), np.int64), scores=np.zeros(0), n_candidates=0,
    )


def window_scribbles(width: float = 1.0, height: float = 0.6, window: float = 0.2) -> list[np.ndarray]:
    """Four zigzag bands filling :func:`wall_with_window` round its window (which stays empty)."""
    w, h, q = width / 2, height / 2, window / 2
    return [
        zigzag([-w, 0, -h], [2 * w, 0, 0], [0, 0, h - q], margin=0.05),
        zigzag([-w, 0, q], [2 * w, 0, 0], [0, 0, h - q], margin=0.05),
        zigzag([-w, 0, -q], [w - q, 0, 0], [0, 0, 2 * q], margin=0.05),
        zigzag([q, 0, -q], [w - q, 0, 0], [0, 0, 2 * q], margin=0.05),
    ]


def walk_flags(network: CurveNetwork, curves) -> np.ndarray:
    """Reversal flags that make *curves* a closed walk (the first curve forwards when it can)."""
    ends = network.curve_nodes
    first = ends[curves[0]]
    node = first[1] if len(curves) == 1 or first[1] in ends[curves[1]] else first[0]
    flags = [int(node == first[0])]
    for c in curves[1:]:
        flags.append(int(ends[c][1] == node))
        node = ends[c][0] if flags[-1] else ends[c][1]
    return np.array(flags, np.int8)


def face_cycles(network: CurveNetwork, outers, clusters, holes=None) -> FaceCycles:
    """Faces with the given outer curve loops, clusters and hole curve loops (one list per face)."""
    holes = holes or [[] for _ in outers]
    loops, face_holes = list(outers), []
    for face in holes:
        face_holes.append(np.arange(len(loops), len(loops) + len(face), dtype=np.int64))
        loops.extend(face)
    return FaceCycles(
        cycle_curves=Ragged.from_list([np.asarray(c, np.int64) for c in loops], dtype=np.int64),
        cycle_reversed=Ragged.from_list([walk_flags(network, c) for c in loops], dtype=np.int8),
        face_cycle=np.arange(len(outers), dtype=np.int64),
        face_holes=Ragged.from_list(face_holes, dtype=np.int64),
        face_cluster=np.asarray(clusters, np.int64),
        face_cost=np.zeros(len(outers)),
        method="scribble",
    )
