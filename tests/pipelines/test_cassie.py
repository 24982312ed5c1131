from __future__ import annotations

import json

import numpy as np

from nodes.classify.all_shape_types import all_shape_types
from nodes.network.cluster_shape_strokes import cluster_shape_strokes
from nodes.network.consolidate_clusters import consolidate_clusters
from nodes.network.curve_network import JUNCTION
from nodes.network.preprocess_shape_strokes import preprocess_shape_strokes
from nodes.network.recover_topology import recover_topology
from nodes.sketch.import_sketch import import_sketch
from pipelines.cassie import NEATENED_PARAMS, cassie_curve_overrides, cassie_job
from s2s_graph.params import resolve


def test_neatened_curves_set_the_exact_curve_parameters_unless_given():
    assert cassie_curve_overrides({}, "raw") == {"import_sketch": {"cassie_curves": "raw"}}
    neat = cassie_curve_overrides({"recover_topology": {"reach_scale": 3.0}, "smooth": {"x": 1}}, "neatened")
    assert neat["import_sketch"] == {"cassie_curves": "neatened"} and neat["smooth"] == {"x": 1}
    assert neat["recover_topology"] == {**NEATENED_PARAMS["recover_topology"], "reach_scale": 3.0}  # the user's wins


def _line(i: int, start: list[float], end: list[float]) -> dict:
    return {"id": i, "input_samples": [start, end], "curve_type": "line", "ctrl_pts": [[start, end]],
            "creation_time": float(i), "deletion_time": None}


#: A rail, a post ending 1 cm short of it (CASSIE did not join them) and a 14 mm tick apart from both.
HISTORY = json.dumps([_line(0, [0.0, 0.0, 0.0], [0.3, 0.0, 0.0]), _line(1, [0.15, 0.01, 0.0], [0.15, 0.2, 0.0]),
                      _line(2, [0.0, 0.3, 0.0], [0.014, 0.3, 0.0])]).encode()


def _network(overrides: dict, history: bytes = HISTORY) -> object:
    params = resolve(cassie_job(), overrides)
    sketch = import_sketch(history, "h.json", **params["import_sketch"])
    strokes = preprocess_shape_strokes(sketch, all_shape_types(sketch), **params["preprocess_shape_strokes"])
    clusters = cluster_shape_strokes(strokes, **params["cluster_shape_strokes"])
    return recover_topology(consolidate_clusters(strokes, clusters, **params["consolidate_clusters"]),
                            **params["recover_topology"])


def test_neatened_curves_keep_their_gaps_and_short_curves():
    neat = _network(cassie_curve_overrides({}, "neatened"))
    assert sorted(list(neat.strokes[c]) for c in range(neat.n_curves)) == [[0], [1], [2]]
    assert JUNCTION not in neat.node_kind.tolist()
    # the defaults, for hand-drawn strokes: the post reaches the rail (a T-junction) and the tick is a mark
    drawn = _network({"import_sketch": {"cassie_curves": "neatened"}})
    assert sorted(list(drawn.strokes[c]) for c in range(drawn.n_curves)) == [[0], [0], [1]]
    assert drawn.node_kind.tolist().count(JUNCTION) == 1


def test_neatened_curves_keep_the_node_where_one_stroke_continues_another():
    # a turn of 25°: too much for the clustering's continuation (20°), within the merge's 30°
    turn = np.radians(25.0)
    history = json.dumps([_line(0, [0.0, 0.0, 0.0], [0.15, 0.0, 0.0]),
                          _line(1, [0.15, 0.0, 0.0], [0.15 + 0.15 * np.cos(turn), 0.15 * np.sin(turn), 0.0])]).encode()
    neat = _network(cassie_curve_overrides({}, "neatened"), history)
    assert sorted(list(neat.strokes[c]) for c in range(neat.n_curves)) == [[0], [1]]
    assert neat.node_kind.tolist().count(JUNCTION) == 1
    # the defaults, for hand-drawn strokes: one edge drawn as two strokes is one curve
    drawn = _network({"import_sketch": {"cassie_curves": "neatened"}}, history)
    assert [sorted(drawn.strokes[c]) for c in range(drawn.n_curves)] == [[0, 1]]


def test_neatened_curves_are_each_their_own_cluster():
    # a stroke drawn 3 mm beside a rail for half its length, then leaving it: the clustering makes the
    # shared half one edge of both strokes
    fork = {**_line(1, [0.0, 0.003, 0.0], [0.3, 0.1, 0.0]),
            "ctrl_pts": [[[0.0, 0.003, 0.0], [0.15, 0.003, 0.0]], [[0.15, 0.003, 0.0], [0.3, 0.1, 0.0]]]}
    history = json.dumps([_line(0, [0.0, 0.0, 0.0], [0.3, 0.0, 0.0]), fork]).encode()
    neat = _network(cassie_curve_overrides({}, "neatened"), history)
    assert sorted(list(neat.strokes[c]) for c in range(neat.n_curves)) == [[0], [0], [1], [1]]
    grouped = _network(cassie_curve_overrides({"cluster_shape_strokes": {"eps": None}}, "neatened"), history)
    assert [0, 1] in [sorted(grouped.strokes[c]) for c in range(grouped.n_curves)]


def test_neatened_curves_meeting_twice_get_a_junction_at_each_crossing():
    # a rail and a shallow arc (a parabola as one cubic Bézier) crossing it at x = ±0.1 m at 17°, 15 mm below between
    p0, p1, p2 = np.array([-0.15, 0.01875, 0.0]), np.array([0.0, -0.04875, 0.0]), np.array([0.15, 0.01875, 0.0])
    arc = [p0, p0 + 2 / 3 * (p1 - p0), p2 + 2 / 3 * (p1 - p2), p2]
    history = json.dumps([_line(0, [-0.2, 0.0, 0.0], [0.2, 0.0, 0.0]),
                          {**_line(1, p0.tolist(), p2.tolist()), "curve_type": "polybezier",
                           "ctrl_pts": [[p.tolist() for p in arc]]}]).encode()
    neat = _network(cassie_curve_overrides({}, "neatened"), history)
    crossings = neat.node_positions[neat.node_kind == JUNCTION]
    np.testing.assert_allclose(np.sort(crossings[:, 0]), [-0.1, 0.1], atol=0.004)
    once = _network(cassie_curve_overrides({"recover_topology": {"max_pair_connections": 1}}, "neatened"), history)
    assert once.node_kind.tolist().count(JUNCTION) == 1


def test_neatened_curves_are_not_cut_at_their_corners():
    # one curve drawn round a right-angled corner: CASSIE's network has no node there
    corner = {**_line(0, [0.0, 0.0, 0.0], [0.2, 0.2, 0.0]),
              "ctrl_pts": [[[0.0, 0.0, 0.0], [0.2, 0.0, 0.0]], [[0.2, 0.0, 0.0], [0.2, 0.2, 0.0]]]}
    history = json.dumps([corner]).encode()
    neat = _network(cassie_curve_overrides({}, "neatened"), history)
    assert neat.n_curves == 1 and JUNCTION not in neat.node_kind.tolist()
    # the defaults, for hand-drawn strokes: the stroke is cut into its two edges, which meet at the corner
    drawn = _network({"import_sketch": {"cassie_curves": "neatened"}}, history)
    assert drawn.n_curves == 2 and drawn.node_kind.tolist().count(JUNCTION) == 1


def test_neatened_curves_meet_only_where_they_touch():
    # a post ending 4.5 mm short of a rail: within the 1.5 widths (6 mm) of hand-drawn strokes, not of exact curves
    history = json.dumps([_line(0, [0.0, 0.0, 0.0], [0.3, 0.0, 0.0]),
                          _line(1, [0.15, 0.0045, 0.0], [0.15, 0.2, 0.0])]).encode()
    neat = _network(cassie_curve_overrides({}, "neatened"), history)
    assert JUNCTION not in neat.node_kind.tolist()
    wide = _network(cassie_curve_overrides({"recover_topology": {"radius_scale": 1.5}}, "neatened"), history)
    assert wide.node_kind.tolist().count(JUNCTION) == 1


def test_neatened_curves_stopping_short_of_a_corner_stay_free():
    # two rails meeting at a corner and a third curve pointing at it, ending 1 cm short
    history = json.dumps([_line(0, [0.0, 0.0, 0.0], [0.3, 0.0, 0.0]), _line(1, [0.0, 0.0, 0.0], [0.0, 0.3, 0.0]),
                          _line(2, [-0.2, -0.2, 0.0], [-0.007, -0.007, 0.0])]).encode()
    neat = _network(cassie_curve_overrides({}, "neatened"), history)
    assert sorted(np.bincount(neat.curve_nodes.ravel()).tolist()) == [1, 1, 1, 1, 2]
    snapped = _network(cassie_curve_overrides({"recover_topology": {"snap_scale": 4.0}}, "neatened"), history)
    assert sorted(np.bincount(snapped.curve_nodes.ravel()).tolist()) == [1, 1, 1, 3]
