from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .blueprint import Blueprint
from .style import Style


#: Most Shape strokes drawn over one edge (the issue's 1–4), unless the counts demand more.
MAX_PER_EDGE = 4


@dataclass(frozen=True)
class ShapeStroke:
    """What one Shape stroke draws: a chain of edges, a part of it, and on which face's canvas."""

    edges: tuple[int, ...]  # consecutive edges (one unless a long stroke)
    part: tuple[float, float]  # fraction of the chain's length covered
    face: int  # face whose canvas it is drawn on; -1 for a free edge


@dataclass(frozen=True)
class Allocation:
    shape: tuple[ShapeStroke, ...]
    scribble_faces: tuple[int, ...]  # one entry per Scribble stroke


def _faces_of_edges(blueprint: Blueprint) -> list[list[int]]:
    faces: list[list[int]] = [[] for _ in range(len(blueprint.edges))]
    for f, face in enumerate(blueprint.faces):
        for e in (*face.outer, *(e for hole in face.holes for e in hole)):
            if f not in faces[e]:
                faces[e].append(f)
    return faces


def allocate_strokes(blueprint: Blueprint, rng: np.random.Generator, *, n_shape: int, n_scribble: int, style: Style) -> Allocation:
    """Decide what every stroke of a sketch draws, with exactly the requested counts.

    Every edge is drawn at least once: by its own stroke, as two strokes continuing each
    other (``split_prob``), or inside a long stroke over 2–3 consecutive edges of a face
    (``long_stroke_prob``); over-sketching then adds strokes on randomly weighted edges
    until the total is exactly *n_shape*. A shared edge's strokes may be drawn on either
    face's canvas (``two_canvas_prob``). Scribbles go to a ``scribble_share`` of the faces,
    1–5 each where the count allows.

    Parameters
    ----------
    blueprint : Blueprint
    rng : numpy.random.Generator
    n_shape, n_scribble : int
        Exact numbers of Shape and Scribble strokes.
    style : Style

    Raises
    ------
    ValueError
        When *n_shape* cannot cover every edge even with long strokes, or Scribbles are
        requested for an object without faces.
    """
    n_edges = len(blueprint.edges)
    edge_faces = _faces_of_edges(blueprint)
    covered = np.zeros(n_edges, dtype=bool)
    passes: list[ShapeStroke] = []
    # long strokes along consecutive boundary edges of one face
    for f, face in enumerate(blueprint.faces):
        cycle = face.outer
        i = 0
        while i < len(cycle):
            if rng.uniform() < style.long_stroke_prob and len(cycle) >= 3:
                k = int(rng.integers(2, 4))
                chain = tuple(cycle[(i + j) % len(cycle)] for j in range(k))
                if not covered[list(chain)].any():
                    passes.append(ShapeStroke(chain, (0.0, 1.0), f))
                    covered[list(chain)] = True
                    i += k
                    continue
            i += 1
    def pick_face(e: int) -> int:
        faces = edge_faces[e] or [-1]
        if len(faces) > 1 and rng.uniform() < style.two_canvas_prob:
            return faces[int(rng.integers(len(faces)))]
        return faces[0]

    def one_pass(e: int) -> list[ShapeStroke]:
        face = pick_face(e)
        if rng.uniform() < style.split_prob:
            cut = rng.uniform(0.35, 0.65)
            overlap = rng.uniform(-0.02, 0.04)
            return [ShapeStroke((e,), (0.0, cut + overlap), face), ShapeStroke((e,), (cut - overlap, 1.0), face)]
        return [ShapeStroke((e,), (0.0, 1.0), face)]
    for e in np.flatnonzero(~covered):
        passes.extend(one_pass(int(e)))
    minimum = len(passes)
    if n_shape < minimum:
        # undo splits (two strokes -> one) until the count fits
        merged: list[ShapeStroke] = []
        excess = minimum - n_shape
        for p in passes:
            if excess and merged and merged[-1].edges == p.edges and p.part[0] > 0:
                merged[-1] = ShapeStroke(p.edges, (0.0, 1.0), p.face)
                excess -= 1
            else:
                merged.append(p)
        passes = merged
        if len(passes) > n_shape:
            raise ValueError(f"expected at least {len(passes)} Shape strokes to draw {n_edges} edges, got {n_shape}")
    extra = n_shape - len(passes)
    if extra > 0:  # over-sketching, unevenly spread: some edges get emphasised more
        weights = rng.gamma(2.0, 1.0, n_edges)
        per_edge = np.bincount([e for p in passes for e in p.edges], minlength=n_edges)
        for _ in range(extra):
            # up to 4 strokes per edge, as observed; beyond that only if every edge has 4
            open_edges = per_edge < MAX_PER_EDGE
            w = weights * open_edges if open_edges.any() else weights
            e = int(rng.choice(n_edges, p=w / w.sum()))
            per_edge[e] += 1
            passes.append(ShapeStroke((e,), (0.0, 1.0), pick_face(e)))
    # Scribbles
    n_faces = len(blueprint.faces)
    if n_scribble and not n_faces:
        raise ValueError(f"expected faces to scribble for {n_scribble} Scribble strokes, got none")
    scribble: list[int] = []
    if n_scribble:
        n_chosen = int(np.clip(round(style.scribble_share * n_faces), int(np.ceil(n_scribble / 5)), n_faces))
        n_chosen = min(n_chosen, n_scribble)
        chosen = rng.choice(n_faces, size=n_chosen, replace=False)
        counts = np.ones(n_chosen, dtype=int)
        for _ in range(n_scribble - n_chosen):
            open_faces = np.flatnonzero(counts < 5)
            pool = open_faces if len(open_faces) else np.arange(n_chosen)
            counts[rng.choice(pool)] += 1
        scribble = [int(f) for f, c in zip(chosen, counts) for _ in range(c)]
    # edges drawn in face order, over-sketches of an edge together (as people draw)
    passes.sort(key=lambda p: (p.edges[0], p.part[0]))
    return Allocation(tuple(passes), tuple(scribble))
