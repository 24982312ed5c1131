"""Synthetic sketches of about N strokes for scale tests (``s2s dataset synth``, ``s2s bench scaling``).

An archetype reaches its largest complexity at about :data:`TILE_STROKES` strokes; a single
simulated sketch with more strokes only over-sketches the same edges and faces (``dense``). The
default ``tiled`` layout puts tiles of at most that many strokes side by side instead, so the
geometry (edges, faces, junctions) grows with the strokes, as in a larger drawing.
"""
from __future__ import annotations

import json
from typing import Any

import numpy as np

from s2s_graph.errors import S2SError

#: Share of Shape / Scribble strokes in a synthetic sketch (the dataset's overall split).
SYNTH_SPLIT = (2428 / 4284, 1753 / 4284)
#: Strokes per tile of a ``tiled`` sketch: about the size at which the archetypes reach their
#: largest complexity (``synth_spec`` adds strokes to the same edges beyond it).
TILE_STROKES = 400
LAYOUTS = ("tiled", "dense")


def tile_counts(strokes: int) -> list[int]:
    """Stroke counts of the tiles of a *strokes*-stroke tiled sketch (as equal as possible)."""
    tiles = max(1, -(-strokes // TILE_STROKES))
    return [strokes // tiles + (t < strokes % tiles) for t in range(tiles)]


def synth_spec(archetype: str, strokes: int, *, seed: int, scale: float | None = None) -> dict[str, Any]:
    """A simulator spec of about *strokes* strokes, the complexity chosen to fit the Shape count."""
    from nodes.simulate.archetypes import ARCHETYPES, MAX_COMPLEXITY

    if archetype not in ARCHETYPES:
        raise S2SError(f"expected an archetype in {sorted(ARCHETYPES)}, got {archetype!r}")
    if not 3 <= strokes <= 10_000:
        raise S2SError(f"expected 3 <= strokes <= 10000, got {strokes}")
    shape = max(int(round(strokes * SYNTH_SPLIT[0])), 1)
    scribble = int(round(strokes * SYNTH_SPLIT[1]))
    noise = strokes - shape - scribble
    scale = scale or 6.0 * max(1.0, (strokes / 100) ** 0.5)
    complexity = 1
    for c in range(1, MAX_COMPLEXITY[archetype] + 1):
        bp = ARCHETYPES[archetype](np.random.default_rng(seed), scale=scale, complexity=c)
        if len(bp.edges) * 1.5 > shape:
            break
        complexity = c
    return {"id": f"synth_{archetype}_{strokes}", "participant": "S01", "mode": "synthetic", "archetype": archetype,
            "complexity": complexity, "scale": scale, "shape": shape, "scribble": scribble, "noise": noise}


def _one(archetype: str, strokes: int, seed: int, scale: float | None, noise_scale: float) -> dict[str, Any]:
    from nodes.simulate.simulate_sketch import simulate_sketch
    from nodes.sketch.write_s2s_json import write_s2s_json

    spec = synth_spec(archetype, strokes, seed=seed, scale=scale)
    try:
        sketch = simulate_sketch(spec, seed=seed, noise_scale=noise_scale)
    except ValueError as exc:  # the simulator gives up on a few (archetype, count, seed) draws
        raise S2SError(f"expected a drawable synthetic sketch, got {exc} ({archetype}, {strokes} strokes, "
                       f"seed {seed}); try another --seed") from exc
    document = json.loads(write_s2s_json(sketch))
    return {**document, "complexity": spec["complexity"]}


def _side_by_side(tiles: list[dict[str, Any]]) -> dict[str, Any]:
    """One s2s JSON document of *tiles* on a grid (a gap of a quarter tile between), drawn one after
    the other: stroke ids renumbered, canvases and cameras moved with their strokes, no ground truth."""
    extent = [np.ptp([v for st in t["strokes"] for v in st["vertices"]["position"]], axis=0) for t in tiles]
    step = 1.25 * float(np.max([e[:2] for e in extent]))
    columns = int(np.ceil(np.sqrt(len(tiles))))
    strokes, clock = [], 0.0
    for k, tile in enumerate(tiles):
        shift = np.array([step * (k % columns), step * (k // columns), 0.0])
        last = 0.0
        for st in tile["strokes"]:
            st = dict(st, id=len(strokes), vertices=dict(st["vertices"]))
            st["vertices"]["position"] = (np.asarray(st["vertices"]["position"]) + shift).tolist()
            if "timestamp" in st["vertices"]:
                last = max(last, max(st["vertices"]["timestamp"]))
                st["vertices"]["timestamp"] = [t + clock for t in st["vertices"]["timestamp"]]
            if "cameraViewPosition" in st:
                st["cameraViewPosition"] = (np.asarray(st["cameraViewPosition"]) + shift).tolist()
            if "canvasTransform" in st:
                transform = np.asarray(st["canvasTransform"], dtype=np.float64)
                transform[:3, 3] += shift
                st["canvasTransform"] = transform.tolist()
            if "canvasID" in st:
                st["canvasID"] = st["canvasID"] + 1000 * k
            strokes.append(st)
        clock += last + 1.0
    head = {key: value for key, value in tiles[0].items() if key not in ("strokes", "groundTruth", "complexity")}
    return {**head, "id": f"{head['id']}_x{len(tiles)}", "strokes": strokes}


def synth_document(archetype: str, strokes: int, *, seed: int = 0, layout: str = "tiled",
                   scale: float | None = None, noise_scale: float = 1.0) -> tuple[dict[str, Any], list[int]]:
    """An s2s JSON document of about *strokes* strokes and the complexity of each tile.

    Parameters
    ----------
    archetype : str
        A simulator archetype (``nodes.simulate.archetypes``).
    strokes : int
        Stroke count, 3..100,000 (``dense``: at most 10,000).
    seed : int
        The generator's seed (tile k of a tiled sketch uses ``seed + k``).
    layout : {"tiled", "dense"}
        See the module docstring. A sketch of at most :data:`TILE_STROKES` strokes is the same
        single simulated sketch in both, with its ground truth; a tiled one has none.
    scale : float, optional
        Bounding-box diameter of each simulated sketch (tile), metres.
    noise_scale : float
        The simulator's noise multiplier.
    """
    if layout not in LAYOUTS:
        raise S2SError(f"expected a layout in {LAYOUTS}, got {layout!r}")
    if layout == "dense" or strokes <= TILE_STROKES:
        document = _one(archetype, strokes, seed, scale, noise_scale)
        return {k: v for k, v in document.items() if k != "complexity"}, [document["complexity"]]
    if not strokes <= 100_000:
        raise S2SError(f"expected at most 100000 strokes, got {strokes}")
    tiles = [_one(archetype, count, seed + k, scale, noise_scale) for k, count in enumerate(tile_counts(strokes))]
    return _side_by_side(tiles), [t["complexity"] for t in tiles]
