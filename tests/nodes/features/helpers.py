"""Hand-built sketches for the feature tests: every field present, one canvas per stroke."""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from nodes.canvas.canvas_transform import canvas_transform
from nodes.sketch.model import CANVAS_TYPES, STROKE_FIELDS, VERTEX_FIELDS, Sketch

#: Every optional field (paper name) a hand-built sketch records, and its Sketch attribute.
_ATTRIBUTE = {**VERTEX_FIELDS, **STROKE_FIELDS}
ALL_FIELDS: tuple[str, ...] = tuple(_ATTRIBUTE)
PLANE = ("plane", np.eye(4))


def line(a: Sequence[float], b: Sequence[float], k: int) -> np.ndarray:
    """(k, 3) evenly spaced points from *a* to *b*."""
    return np.linspace(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64), k)


def make_sketch(
    strokes: Sequence[np.ndarray],
    *,
    times: Sequence[np.ndarray] | None = None,
    widths: Sequence[float] | None = None,
    colours: Sequence[Sequence[float]] | None = None,
    pressure: Sequence[np.ndarray] | None = None,
    tilt: Sequence[np.ndarray] | None = None,
    canvases: Sequence[tuple[str, np.ndarray]] | None = None,
    creation_time: Sequence[float] | None = None,
    drop: Sequence[str] = (),
) -> Sketch:
    """A sketch of the given strokes with every optional field, unless listed in *drop*.

    Defaults: timestamps every 0.01 s, strokes drawn one after the other; inkWidth 0.02 m;
    grey ink; pressure 0.5; tilt (0.3, 0.4) rad; a plane canvas (identity transform) per
    stroke; creation_time the first timestamp; every stroke labelled Shape.
    """
    strokes = [np.asarray(s, dtype=np.float64).reshape(-1, 3) for s in strokes]
    counts = np.array([len(s) for s in strokes], dtype=np.int64)
    n, m = len(strokes), int(counts.sum())
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    if times is None:
        stamp = np.arange(m, dtype=np.float64) * 0.01 + np.repeat(np.arange(n), counts) * 0.5
    else:
        stamp = np.concatenate([np.asarray(t, dtype=np.float64) for t in times])
    canvases = list(canvases) if canvases is not None else [PLANE] * n
    fields = {
        "timestamps": stamp,
        "normals": np.tile([0.0, 0.0, 1.0], (m, 1)),
        "tilt": np.concatenate([np.asarray(t, dtype=np.float64) for t in tilt]) if tilt is not None
        else np.tile([0.3, 0.4], (m, 1)),
        "twist": np.zeros(m),
        "pressure": np.concatenate([np.asarray(p, dtype=np.float64) for p in pressure]) if pressure is not None
        else np.full(m, 0.5),
        "ink_colour": np.asarray(colours, dtype=np.float64) if colours is not None else np.full((n, 3), 0.5),
        "brush": np.zeros(n, dtype=np.int8),
        "camera_position": np.zeros((n, 3)),
        "camera_rotation": np.tile([0.0, 0.0, 0.0, 1.0], (n, 1)),
        "canvas_id": np.arange(n, dtype=np.int64),
        "canvas_type": np.array([CANVAS_TYPES.index(c[0]) for c in canvases], dtype=np.int8),
        "canvas_transform": np.array([c[1] for c in canvases], dtype=np.float64).reshape(n, 4, 4),
        "creation_time": np.asarray(creation_time, dtype=np.float64) if creation_time is not None
        else stamp[offsets[:-1]],
        "label": np.ones(n, dtype=np.int8),
    }
    if "inkWidth" in drop:
        raise ValueError("expected optional fields to drop, got inkWidth (always present)")
    present = {name: name not in drop for name in ALL_FIELDS}
    for name in drop:
        fields[_ATTRIBUTE[name]] = None
    return Sketch(
        sketch_id="features-test",
        offsets=offsets,
        positions=np.concatenate(strokes) if strokes else np.zeros((0, 3)),
        stroke_id=np.arange(n, dtype=np.int64),
        ink_width=np.asarray(widths, dtype=np.float64) if widths is not None else np.full(n, 0.02),
        present=present,
        meta={"source_format": "test"},
        **fields,
    )


def synthetic_sketch(*, faces: int = 40, spacing: float = 0.005, seed: int = 0) -> Sketch:
    """A 400-stroke sketch of ~250k vertices: 40 planar square faces in a 10 m scene.

    Per face: 4 Shape strokes along its edges (inkWidth 0.02 m) and 6 overlapping zig-zag
    Scribbles (inkWidth 0.03 m, six 0.7 m legs), sampled every *spacing* metres at 120 Hz
    (0.6 m/s for 5 mm) with 1 mm jitter, drawn one after the other. ``spacing=0.003`` gives
    ~410k vertices.
    """
    rng = np.random.default_rng(seed)
    strokes, widths, labels, transforms, colours = [], [], [], [], []
    for _ in range(faces):
        x, y = rng.normal(size=3), rng.normal(size=3)
        transform = canvas_transform(rng.uniform(-5, 5, 3), x, y, size=(2.0, 2.0, 1.0))
        frame = transform[:3, :3] / np.linalg.norm(transform[:3, :3], axis=0)
        corners = np.array([[-0.7, -0.7], [0.7, -0.7], [0.7, 0.7], [-0.7, 0.7], [-0.7, -0.7]])
        shape_colour, scribble_colour = rng.uniform(0, 1, 3), rng.uniform(0, 1, 3)
        paths = [corners[e : e + 2] for e in range(4)]
        for _ in range(6):
            start = rng.uniform(-0.5, 0.0, 2)
            turns = start + np.array([[0.08 * j, 0.7 * (j % 2)] for j in range(7)])
            paths.append(turns)
        for k, path in enumerate(paths):
            legs = np.linalg.norm(np.diff(path, axis=0), axis=1)
            dense = np.concatenate([np.linspace(path[j], path[j + 1], max(int(legs[j] / spacing), 2), endpoint=False)
                                    for j in range(len(legs))] + [path[-1:]])
            dense = dense + rng.normal(scale=0.001, size=dense.shape)
            local = np.column_stack([dense, np.zeros(len(dense))])
            strokes.append(local @ frame.T + transform[:3, 3])
            shape = k < 4
            widths.append(0.02 if shape else 0.03)
            labels.append(1 if shape else 0)
            colours.append(shape_colour if shape else scribble_colour)
            transforms.append(("plane", transform))
    counts = [len(s) for s in strokes]
    times = []
    t0 = 0.0
    for c in counts:
        times.append(t0 + np.arange(c) / 120.0)
        t0 = times[-1][-1] + 0.5
    sketch = make_sketch(strokes, times=times, widths=widths, colours=colours, canvases=transforms,
                         pressure=[rng.uniform(0.3, 0.9, c) for c in counts],
                         tilt=[rng.normal(0.3, 0.05, (c, 2)) for c in counts])
    return dataclasses.replace(sketch, label=np.array(labels, dtype=np.int8), sketch_id="synthetic")
