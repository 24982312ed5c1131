"""The step-by-step 3D viewer of one reconstruction: a self-contained offline plotly page."""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import plotly.graph_objects as go

from nodes.classify.stroke_types import StrokeTypes
from nodes.network.curve_network import JUNCTION, CurveNetwork
from nodes.network.preprocessed_strokes import PreprocessedStrokes
from nodes.network.shape_clusters import ShapeClusters
from nodes.sketch.model import CANVAS_TYPES, NOISE, Sketch
from nodes.surface.patches import Patches
from nodes.surface.scribble_clusters import ScribbleClusters

from ._common import (
    check_rows,
    check_stroke_ids,
    checked_patches,
    curve_samples,
    distinct_colours,
)

#: The steps (the ``legendgroup`` and ``meta`` of their traces) and their titles, in the paper's order.
STEPS = {
    "input": "(a) input strokes",
    "classification": "(b) classification",
    "shape_clusters": "(c) Shape clusters",
    "curves": "(d) curves and junctions",
    "scribble_clusters": "(e) Scribble clusters",
    "surface": "(f) surface patches",
    "ground_truth": "(g) ground truth",
}
#: Step shown when the page opens (the others are one click away).
INITIAL_STEP = "surface"
#: The page's plot ``div`` id (fixed, so the page is deterministic).
DIV_ID = "s2s-viewer"
#: Classification colours.
SHAPE_COLOUR, SCRIBBLE_COLOUR, NOISE_COLOUR = "#1f77b4", "#d62728", "#9a9a9a"
_CURVE_COLOUR, _INK_DEFAULT = "#202020", "#505050"
_SAMPLES = 64


def viewer_html(sketch: Sketch, stroke_types: StrokeTypes, shape_strokes: PreprocessedStrokes,
                shape_clusters: ShapeClusters, network: CurveNetwork, scribble_clusters: ScribbleClusters,
                patches: Patches, *, ground_truth: bool = False) -> str:
    """An HTML page showing every step of the reconstruction in 3D, one toggle per step.

    Parameters
    ----------
    sketch : Sketch
        n strokes (metres), with ink colours and labels where the source records them.
    stroke_types : StrokeTypes
        Predicted type of each stroke, in the sketch's order.
    shape_strokes : PreprocessedStrokes
        The Shape strokes' pieces (resampled points, metres).
    shape_clusters : ShapeClusters
        The Shape cluster of every piece (rows as in *shape_strokes*).
    network : CurveNetwork
        The consolidated curves (sampled at 64 points each) and their nodes.
    scribble_clusters : ScribbleClusters
        The Scribble cluster of every Scribble stroke.
    patches : Patches
        The surface, one colour per patch.
    ground_truth : bool
        Add step (g), the ground-truth edges and vertices, when the sketch has a ground truth
        (nothing is added for a sketch without one).

    Returns
    -------
    str
        A full HTML page with plotly.js embedded (works offline, no network access): a 3D
        scene (equal axes, metres) whose traces belong to the steps of :data:`STEPS` (each
        trace's ``legendgroup`` and ``meta`` are its step key; every step has at least one
        trace, an empty one when it has nothing to draw):

        (a) the input strokes in their ink colours (grey without); (b) Shape blue, Scribble
        red, Noise grey (Noise: the sketch's label where it records one, else the predicted
        type); (c) the Shape pieces, one colour per cluster; (d) the network curves, junctions
        and free ends; (e) the Scribble strokes, one colour per cluster; (f) the patches, one
        colour each, with the network on top; (g) when asked, the ground-truth edges.

        Clicking a step in the legend toggles all its traces; the buttons above the plot show
        one step alone (or all). The page opens on step (f). Hover shows the stroke id and
        cluster, the curve, node or patch. Deterministic: same input, same string.

    Raises
    ------
    ValueError
        Inputs that do not belong together (stroke types or Scribble clusters of other
        strokes, Shape clusters of other pieces), or non-finite geometry.
    """
    check_stroke_ids("stroke types", stroke_types.stroke_id, sketch.stroke_id)
    check_rows("Scribble cluster", scribble_clusters.stroke_index, scribble_clusters.stroke_id, sketch.stroke_id)
    if not np.array_equal(np.asarray(shape_clusters.stroke_id), np.asarray(shape_strokes.stroke_id)):
        raise ValueError(f"expected Shape clusters of the {shape_strokes.n_strokes} preprocessed pieces in their order, "
                         f"got {shape_clusters.n_strokes} pieces that differ")
    if not np.all(np.isfinite(np.asarray(sketch.positions, np.float64))):
        raise ValueError("expected finite stroke positions, got NaN or infinite values")
    checked_patches(patches)
    curves = curve_samples(network, _SAMPLES)

    traces: dict[str, list] = {key: [] for key in STEPS}
    strokes = [np.asarray(sketch.stroke(i), np.float64) for i in range(sketch.n_strokes)]
    ids = [int(s) for s in sketch.stroke_id]
    traces["input"] = _input(sketch, strokes, ids)
    traces["classification"] = _classification(sketch, stroke_types, strokes, ids)
    traces["shape_clusters"] = _shape_clusters(shape_strokes, shape_clusters)
    traces["curves"] = _network(network, curves, nodes=True)
    traces["scribble_clusters"] = _scribble_clusters(scribble_clusters, strokes)
    traces["surface"] = _patches(patches) + _network(network, curves, nodes=False)
    if ground_truth and sketch.ground_truth is not None:
        traces["ground_truth"] = _ground_truth(sketch)
    else:
        del traces["ground_truth"]

    figure = go.Figure()
    step_of: list[str] = []
    for key, items in traces.items():
        if not items:
            items = [go.Scatter3d(x=[], y=[], z=[], mode="markers", name=f"{STEPS[key]}: none")]
        for k, trace in enumerate(items):
            if k == 0:
                trace.update(legendgrouptitle_text=STEPS[key])
            trace.update(legendgroup=key, meta=key, visible=True if key == INITIAL_STEP else "legendonly")
            figure.add_trace(trace)
            step_of.append(key)
    buttons = [{"label": STEPS[key], "method": "restyle",
                "args": [{"visible": [True if s == key else "legendonly" for s in step_of]}]} for key in traces]
    buttons.append({"label": "all steps", "method": "restyle", "args": [{"visible": [True] * len(step_of)}]})
    figure.update_layout(
        template="plotly_white",
        title={"text": f"{sketch.sketch_id}: {len(ids)} strokes, {network.n_curves} curves, "
                       f"{patches.n_patches} patches"},
        scene={"aspectmode": "data", "xaxis_title": "x (m)", "yaxis_title": "y (m)", "zaxis_title": "z (m)"},
        legend={"groupclick": "togglegroup", "itemsizing": "constant"},
        updatemenus=[{"type": "buttons", "direction": "right", "buttons": buttons, "x": 0.0, "y": 1.06,
                      "xanchor": "left", "yanchor": "bottom", "showactive": True,
                      "active": list(traces).index(INITIAL_STEP)}],
        margin={"l": 0, "r": 0, "t": 90, "b": 0},
        hoverlabel={"namelength": -1},
    )
    return figure.to_html(include_plotlyjs=True, full_html=True, div_id=DIV_ID, default_width="100%",
                          default_height="95vh", config={"displaylogo": False, "responsive": True})


def _lines(polylines: Sequence[np.ndarray], texts: Sequence[str]) -> dict:
    """x, y, z and hover text of *polylines* joined into one trace (None between them)."""
    x: list = []
    y: list = []
    z: list = []
    text: list = []
    for points, label in zip(polylines, texts):
        points = np.asarray(points, np.float64).reshape(-1, 3)
        x += [*points[:, 0].tolist(), None]
        y += [*points[:, 1].tolist(), None]
        z += [*points[:, 2].tolist(), None]
        text += [label] * len(points) + [None]
    return {"x": x, "y": y, "z": z, "text": text, "hovertemplate": "%{text}<extra></extra>"}


def _polyline_trace(polylines: Sequence[np.ndarray], texts: Sequence[str], colour: str, name: str,
                    *, width: float = 3, legend: bool = True) -> go.Scatter3d:
    mode = "lines" if all(len(p) >= 2 for p in polylines) else "lines+markers"
    return go.Scatter3d(**_lines(polylines, texts), mode=mode, line={"color": colour, "width": width},
                        marker={"size": 2, "color": colour}, name=name, showlegend=legend)


def _hex(rgb: np.ndarray) -> str:
    r, g, b = (round(float(np.clip(c, 0.0, 1.0)) * 255) for c in rgb)
    return f"#{r:02x}{g:02x}{b:02x}"


def _input(sketch: Sketch, strokes: list[np.ndarray], ids: list[int]) -> list:
    if sketch.ink_colour is not None and sketch.has("inkColour"):
        colours = [_hex(c) for c in np.asarray(sketch.ink_colour, np.float64)]
    else:
        colours = [_INK_DEFAULT] * len(strokes)
    out = []
    for colour in sorted(set(colours)):
        rows = [i for i, c in enumerate(colours) if c == colour]
        out.append(_polyline_trace([strokes[i] for i in rows], [f"stroke {ids[i]}" for i in rows], colour,
                                   f"ink {colour}", legend=not out))
    return out


def _classification(sketch: Sketch, stroke_types: StrokeTypes, strokes: list[np.ndarray], ids: list[int]) -> list:
    predicted = np.asarray(stroke_types.predicted)
    kind = np.where(predicted == 1, "Shape", "Scribble").astype(object)
    if sketch.label is not None and sketch.has("label"):
        kind[np.asarray(sketch.label) == NOISE] = "Noise"
    p_shape = np.asarray(stroke_types.p_shape, np.float64)
    out = []
    for name, colour in (("Shape", SHAPE_COLOUR), ("Scribble", SCRIBBLE_COLOUR), ("Noise", NOISE_COLOUR)):
        rows = np.flatnonzero(kind == name)
        if len(rows):
            texts = [f"stroke {ids[i]}: {name} (p_shape {p_shape[i]:.2f})" for i in rows]
            out.append(_polyline_trace([strokes[i] for i in rows], texts, colour, name))
    return out


def _shape_clusters(shape_strokes: PreprocessedStrokes, shape_clusters: ShapeClusters) -> list:
    out = []
    for k, colour in enumerate(distinct_colours(int(shape_clusters.n_clusters))):
        rows = shape_clusters.members(k)
        texts = [f"stroke {int(shape_strokes.stroke_id[j])} piece {int(shape_strokes.piece[j])}: Shape cluster {k}"
                 for j in rows]
        out.append(_polyline_trace([shape_strokes.points[j] for j in rows], texts, colour, f"Shape cluster {k}",
                                   legend=not out))
    return out


def _network(network: CurveNetwork, curves: list[np.ndarray], *, nodes: bool) -> list:
    if not curves:
        return []
    texts = [f"curve {c}: nodes {int(network.curve_nodes[c][0])}–{int(network.curve_nodes[c][1])}, strokes "
             f"{[int(s) for s in network.strokes[c]]}" for c in range(network.n_curves)]
    out = [_polyline_trace(curves, texts, _CURVE_COLOUR, "curves" if nodes else "curve network", width=5)]
    if nodes:
        degree = np.bincount(np.asarray(network.curve_nodes).ravel(), minlength=len(network.node_positions))
        kind = np.asarray(network.node_kind)
        for name, mask, colour, size in (("junctions", kind == JUNCTION, "#ff7f0e", 5),
                                         ("free ends", kind != JUNCTION, "#2ca02c", 3)):
            rows = np.flatnonzero(mask)
            if len(rows):
                p = np.asarray(network.node_positions, np.float64)[rows]
                out.append(go.Scatter3d(
                    x=p[:, 0].tolist(), y=p[:, 1].tolist(), z=p[:, 2].tolist(), mode="markers",
                    marker={"size": size, "color": colour}, name=name,
                    text=[f"{name[:-1]} {n} (degree {int(degree[n])})" for n in rows],
                    hovertemplate="%{text}<extra></extra>"))
    return out


def _scribble_clusters(scribble_clusters: ScribbleClusters, strokes: list[np.ndarray]) -> list:
    out = []
    for k, colour in enumerate(distinct_colours(int(scribble_clusters.n_clusters))):
        rows = scribble_clusters.members(k)
        if not len(rows):
            continue
        texts = [f"stroke {int(scribble_clusters.stroke_id[j])}: Scribble cluster {k}" for j in rows]
        out.append(_polyline_trace([strokes[int(scribble_clusters.stroke_index[j])] for j in rows], texts, colour,
                                   f"Scribble cluster {k}", legend=not out))
    return out


def _patches(patches: Patches) -> list:
    vertices = np.asarray(patches.vertices, np.float64)
    triangles = np.asarray(patches.triangles, np.int64)
    out = []
    for p, colour in enumerate(distinct_colours(patches.n_patches)):
        mine = triangles[np.asarray(patches.triangle_patch) == p]
        if not len(mine):
            continue
        used, local = np.unique(mine, return_inverse=True)
        local = local.reshape(-1, 3)
        v = vertices[used]
        cluster, code = int(patches.patch_cluster[p]), int(patches.patch_canvas_type[p])
        label = (f"patch {p}: Scribble cluster {cluster if cluster >= 0 else 'none'}, "
                 f"{CANVAS_TYPES[code] + ' canvas' if code >= 0 else 'flat'}")
        out.append(go.Mesh3d(
            x=v[:, 0].tolist(), y=v[:, 1].tolist(), z=v[:, 2].tolist(), i=local[:, 0].tolist(),
            j=local[:, 1].tolist(), k=local[:, 2].tolist(), color=colour, opacity=0.85, flatshading=True,
            name=f"patch {p}", showlegend=not out, hovertemplate=f"{label}<extra></extra>"))
    return out


def _ground_truth(sketch: Sketch) -> list:
    gt = sketch.ground_truth
    edges = [np.asarray(gt.edges[e], np.float64) for e in range(gt.n_edges)]
    out = [_polyline_trace(edges, [f"GT edge {e}" + (" (curved)" if gt.edge_curved[e] else "")
                                   for e in range(gt.n_edges)], "#000000", "GT edges", width=4)]
    v = np.asarray(gt.vertices, np.float64).reshape(-1, 3)
    if len(v):
        out.append(go.Scatter3d(x=v[:, 0].tolist(), y=v[:, 1].tolist(), z=v[:, 2].tolist(), mode="markers",
                                marker={"size": 3, "color": "#000000"}, name="GT vertices",
                                text=[f"GT vertex {i}" for i in range(len(v))],
                                hovertemplate="%{text}<extra></extra>"))
    return out
