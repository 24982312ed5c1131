"""Tests of the step-by-step viewer page: offline, every step's traces present, hover text, deterministic."""
from __future__ import annotations

import dataclasses
import json
import re

import numpy as np
import pytest

from nodes.export.viewer_html import (
    DIV_ID,
    INITIAL_STEP,
    NOISE_COLOUR,
    SCRIBBLE_COLOUR,
    SHAPE_COLOUR,
    STEPS,
    viewer_html,
)

from .helpers import (
    box_case,
    ground_truth_sketch,
    pieces,
    scribble_clusters,
    shape_clusters,
    stroke_types,
    wall_case,
)

SIX = [key for key in STEPS if key != "ground_truth"]


def _page(case, *, ground_truth: bool = False, **replace) -> str:
    a = {"sketch": case.sketch, "stroke_types": case.stroke_types, "shape_strokes": case.shape_strokes,
         "shape_clusters": case.shape_clusters, "network": case.network,
         "scribble_clusters": case.scribble_clusters, "patches": case.patches, **replace}
    return viewer_html(a["sketch"], a["stroke_types"], a["shape_strokes"], a["shape_clusters"], a["network"],
                       a["scribble_clusters"], a["patches"], ground_truth=ground_truth)


def _figure(html: str) -> tuple[list[dict], dict]:
    """The traces and layout passed to ``Plotly.newPlot`` in the page."""
    at = re.search(rf'Plotly\.newPlot\(\s*"{DIV_ID}",\s*', html).end()
    decoder = json.JSONDecoder()
    data, end = decoder.raw_decode(html, at)
    layout, _ = decoder.raw_decode(html, html.index("{", end))
    return data, layout


@pytest.fixture(scope="module")
def wall_page() -> str:
    return _page(wall_case())


def test_page_is_self_contained_and_offline(wall_page):
    assert wall_page.startswith("<!doctype html>") and wall_page.rstrip().endswith("</html>")
    assert f'id="{DIV_ID}"' in wall_page
    assert not re.search(r"<script[^>]+src=", wall_page)  # plotly.js is embedded, nothing is fetched
    assert "plotly.js v" in wall_page or "Plotly" in wall_page[:200_000]


def test_all_six_step_groups_are_present_with_their_names_and_meta(wall_page):
    data, layout = _figure(wall_page)
    assert [t["legendgroup"] for t in data] == [t["meta"] for t in data]
    assert list(dict.fromkeys(t["legendgroup"] for t in data)) == SIX
    titles = [t["legendgrouptitle"]["text"] for t in data if "legendgrouptitle" in t]
    assert titles == [STEPS[key] for key in SIX]
    assert layout["legend"]["groupclick"] == "togglegroup"
    visible = {t["legendgroup"]: t.get("visible", True) for t in data}
    assert visible == {key: True if key == INITIAL_STEP else "legendonly" for key in SIX}


def test_buttons_show_one_step_each(wall_page):
    data, layout = _figure(wall_page)
    buttons = layout["updatemenus"][0]["buttons"]
    assert [b["label"] for b in buttons] == [STEPS[key] for key in SIX] + ["all steps"]
    for key, button in zip(SIX, buttons):
        shown = button["args"][0]["visible"]
        assert len(shown) == len(data)
        assert [s is True for s in shown] == [t["legendgroup"] == key for t in data]


def _group(data, key):
    return [t for t in data if t["legendgroup"] == key]


def test_each_step_draws_what_it_should(wall_page):
    case = wall_case()
    data, _ = _figure(wall_page)
    # (a) ink colours: the sketch's three colours
    assert sorted(t["line"]["color"] for t in _group(data, "input")) == ["#1a1acc", "#33b233", "#e61a1a"]
    # (b) Shape blue, Scribble red, Noise grey from the sketch's label
    classes = {t["name"]: t for t in _group(data, "classification")}
    assert {n: t["line"]["color"] for n, t in classes.items()} == {
        "Shape": SHAPE_COLOUR, "Scribble": SCRIBBLE_COLOUR, "Noise": NOISE_COLOUR}
    assert any(text and text.startswith("stroke 112: Noise") for text in classes["Noise"]["text"])
    # (c) one trace per Shape cluster, distinct colours
    clusters = _group(data, "shape_clusters")
    assert len(clusters) == case.shape_clusters.n_clusters
    assert len({t["line"]["color"] for t in clusters}) == len(clusters)
    assert "stroke 100 piece 1: Shape cluster 1" in clusters[1]["text"]
    # (d) curves, junctions and (no) free ends
    curves = _group(data, "curves")
    assert [t["name"] for t in curves] == ["curves", "junctions"]
    assert sum(1 for x in curves[0]["x"] if x is None) == case.network.n_curves
    assert "curve 0: nodes 0–1, strokes [100]" in curves[0]["text"]
    # (e) one trace per Scribble cluster
    assert [t["name"] for t in _group(data, "scribble_clusters")] == ["Scribble cluster 0"]
    # (f) one Mesh3d per patch, then the network on top
    surface = _group(data, "surface")
    assert [t["type"] for t in surface] == ["mesh3d"] * case.patches.n_patches + ["scatter3d"]
    assert surface[0]["hovertemplate"].startswith("patch 0: Scribble cluster 0, flat")
    assert len(surface[0]["i"]) == len(case.patches.triangles)


def test_ground_truth_step_when_asked_and_available():
    case = wall_case()
    with_gt = dataclasses.replace(case, sketch=ground_truth_sketch(case.sketch))
    data, layout = _figure(_page(with_gt, ground_truth=True))
    assert list(dict.fromkeys(t["legendgroup"] for t in data)) == [*SIX, "ground_truth"]
    gt = _group(data, "ground_truth")
    assert [t["name"] for t in gt] == ["GT edges", "GT vertices"]
    assert len(layout["updatemenus"][0]["buttons"]) == 8
    for page in (_page(with_gt), _page(case, ground_truth=True)):  # not asked / no ground truth
        assert "ground_truth" not in {t["legendgroup"] for t in _figure(page)[0]}


def test_a_step_with_nothing_to_draw_keeps_an_empty_trace():
    data, _ = _figure(_page(box_case()))  # no Scribble strokes, no Noise label
    assert list(dict.fromkeys(t["legendgroup"] for t in data)) == SIX
    (empty,) = _group(data, "scribble_clusters")
    assert empty["x"] == [] and empty["name"] == f"{STEPS['scribble_clusters']}: none"
    assert [t["name"] for t in _group(data, "classification")] == ["Shape"]


def test_noise_falls_back_to_the_prediction_without_labels():
    case = wall_case()
    sketch = dataclasses.replace(case.sketch, label=None, present={**case.sketch.present, "label": False})
    data, _ = _figure(_page(case, sketch=sketch))
    assert [t["name"] for t in _group(data, "classification")] == ["Shape", "Scribble"]


def test_same_input_same_page(wall_page):
    assert _page(wall_case()) == wall_page


def _invalid():
    case = wall_case()
    ids = case.sketch.stroke_id
    return [
        ({"stroke_types": stroke_types(ids[::-1], [1] * 13, [0.5] * 13)}, r"expected stroke types for the sketch's 13"),
        ({"scribble_clusters": dataclasses.replace(scribble_clusters(case.sketch, [8], [0]), stroke_index=np.array([9]))},
         r"expected Scribble cluster stroke ids to match the sketch's strokes at their rows"),
        ({"scribble_clusters": dataclasses.replace(scribble_clusters(case.sketch, [8], [0]), stroke_index=np.array([40]))},
         r"expected Scribble cluster rows in 0..12, got 40..40"),
        ({"shape_clusters": shape_clusters(pieces(case.sketch, range(3)), range(3))},
         r"expected Shape clusters of the 9 preprocessed pieces in their order, got 3"),
    ]


@pytest.mark.parametrize("replace, match", _invalid())
def test_invalid_inputs_are_rejected(replace, match):
    with pytest.raises(ValueError, match=match):
        _page(wall_case(), **replace)
