"""CASSIE sketches (real sketches, MIT data, beside the repository): each ``sketch_history`` file is
reconstructed like ``s2s reconstruct`` reconstructs it (the method's stages with the dataset's final
classifier, whose GEO fallback types CASSIE's curves Shape; no Scribbles, so the surface comes from
the global cycles), then scored against CASSIE's own structure: its sketch graph's nodes and
segments and, for the Patch system, the patches it created."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from nodes.cassie.cassie_scores import cassie_scores
from nodes.cassie.evaluate_cassie import evaluate_cassie
from nodes.cassie.evaluate_cassie_structure import evaluate_cassie_structure
from nodes.identity.sample_coverage import sample_coverage
from nodes.sketch.import_sketch import import_sketch
from s2s_graph.errors import InputError, PipelineError
from s2s_graph.node import node
from s2s_graph.pipeline import File, Items, Job, Pipeline, Stored, Value

from .stages import method_nodes

#: The CASSIE sample beside the repository (``../shared/datasets/cassie-sample``); never copied into it.
CASSIE_DEFAULT = Path(__file__).resolve().parents[2] / "shared" / "datasets" / "cassie-sample"
#: The CASSIE tuning set beside the repository: every structured sketch of participants 01–04.
CASSIE_TUNING = CASSIE_DEFAULT.parent / "cassie-tuning"
#: The method's parameters for CASSIE's neatened curves (``import_sketch.cassie_curves=neatened``).
#: They are the curves of CASSIE's own network, already structured: each is its own cluster
#: (``eps`` 1e-6: only strokes matching each other completely are one), where the method would
#: group strokes drawn over or on from each other into one edge. They are exact, each stroke once,
#: and CASSIE joined them where the person meant a junction, so some of our additions for
#: hand-drawn strokes do not apply either: a free end stopping a few widths short of a curve is no
#: junction CASSIE missed (``reach_scale``), nor is one stopping short of a junction
#: (``snap_scale``), no curve is a Scribble's zig-zag or a tick the
#: classifier called Shape (``min_isolated_length``, ``min_spur_length``), and where one stroke
#: ends and the next continues it is a node of CASSIE's network, not one edge drawn as two strokes
#: (``continuation_angle`` 0: no merges at junctions of degree 2, and no continuations of facing
#: free ends either), and where it joined two curves they touch, so an end 3 mm or more from a curve
#: is no junction either (``radius_scale`` 0.7 of the 4 mm width, for 1.5 widths of hand-drawn
#: strokes' imprecision; the curves must then follow the strokes to a fraction of a millimetre:
#: ``smoothing`` 0.02, ``max_fit_error`` 0.05 in both fits, and a lone stroke's curve fitted to it as
#: drawn, ``lone_strokes_as_drawn``), and a curve that crosses another a centimetre or two from its
#: end overhangs it there, a piece of CASSIE's network, rather than ends on it (``endpoint_fraction``
#: 0.03 of its length). CASSIE's curves drawn over or along each other cross at several places,
#: each a node of its network (``max_pair_connections`` 4; split points within one width are one,
#: ``split_merge_scale`` 1, as they were tuned), and a corner inside one of its curves
#: is no node of it (``corner_angle`` π: strokes are not cut at corners; the cut is for a hand-drawn
#: stroke drawing two edges round their corner, which would otherwise cluster as one), nor is a
#: sharp turn at its end a hook the controller drew (``hook_length`` 0: no end is trimmed), and a
#: closed curve's seam is a node of it, where its stroke starts and ends (``seam_at_stroke_start``,
#: ``seam_ends_only``).
#: Measured on the CASSIE tuning sketches' neatened curves against their sketch graph.
NEATENED_PARAMS: dict[str, dict[str, Any]] = {
    "preprocess_shape_strokes": {"corner_angle": float(np.pi), "smoothing": 0.02, "hook_length": 0.0},
    "cluster_shape_strokes": {"eps": 1e-6},
    "consolidate_clusters": {"seam_at_stroke_start": True, "lone_strokes_as_drawn": True, "max_fit_error": 0.05},
    "recover_topology": {"reach_scale": 0.0, "min_isolated_length": 0.0, "min_spur_length": 0.0,
                         "continuation_angle": 0.0, "max_pair_connections": 4, "endpoint_fraction": 0.03,
                         "seam_ends_only": True, "radius_scale": 0.7, "snap_scale": 0.0, "max_fit_error": 0.05,
                         "split_merge_scale": 1.0},
}


def cassie_curve_overrides(overrides: dict[str, dict[str, Any]], curves: str) -> dict[str, dict[str, Any]]:
    """*overrides* for reading CASSIE histories as *curves* (``raw`` or ``neatened``): ``import_sketch.
    cassie_curves`` and, for neatened curves, :data:`NEATENED_PARAMS` where *overrides* set none."""
    merged = {name: dict(params) for name, params in overrides.items()}
    merged.setdefault("import_sketch", {})["cassie_curves"] = curves
    if curves == "neatened":
        for name, params in NEATENED_PARAMS.items():
            merged[name] = {**params, **merged.get(name, {})}
    return merged


def cassie_items(*, directory: str = str(CASSIE_DEFAULT), classifier: str = "", only: tuple[str, ...] = ()) -> Items:
    """One item per ``sketch_history/*.json`` of *directory*, with its graph and raw data when present.

    Parameters
    ----------
    directory : str
        A CASSIE folder: ``sketch_history/`` and optionally ``sketch_graph/`` and ``raw_data/``
        (files named by the same stem).
    classifier : str
        Content hash of a trained classifier artifact in the run's store (the dataset job's
        ``classifier``); ``s2s evaluate`` and ``s2s network cassie`` set it.
    only : tuple of str
        File stems to keep (all when empty).
    """
    if not classifier:
        raise PipelineError("expected --set items.classifier=<content hash of the dataset's classifier>, got none "
                            "(`s2s network cassie` and `s2s evaluate` set it)")
    files = sorted((Path(directory) / "sketch_history").glob("*.json"))
    if not files:
        raise InputError("expected CASSIE sketches (sketch_history/*.json), got none", file=str(Path(directory)))
    unknown = sorted(set(only) - {path.stem for path in files})
    if unknown:
        raise PipelineError(f"expected sketch stems of {directory}/sketch_history, got unknown {unknown}")
    files = [path for path in files if not only or path.stem in only]
    items = {}
    for path in files:
        graph, raw = (Path(directory) / sub / path.name for sub in ("sketch_graph", "raw_data"))
        items[path.stem] = {"sketch_file": File(str(path)), "sketch_name": Value(path.name),
                            "graph_file": File(str(graph)) if graph.exists() else Value(None),
                            "raw_file": File(str(raw)) if raw.exists() else Value(None),
                            "classifier": Stored(classifier)}
    return items


def cassie_pipeline() -> Pipeline:
    return Pipeline(
        [
            node(import_sketch, inputs=["sketch_file", "sketch_name"], outputs="sketch"),
            *method_nodes(),  # `s2s reconstruct`'s stages, same names and parameters (shared cache keys)
            node(evaluate_cassie, inputs=["sketch", "stroke_types", "shape_strokes", "shape_clusters", "curve_network",
                                          "graph_file"], outputs="cassie_evaluation"),
            node(evaluate_cassie_structure, inputs=["curve_network", "patches", "graph_file", "raw_file"],
                 outputs="cassie_structure"),
            node(cassie_scores, inputs=["cassie_evaluation", "cassie_structure"], outputs="cassie_scores", fan_in=True),
            # how much of the input the network keeps: on CASSIE's neatened curves, every sample should be on a curve
            node(sample_coverage, inputs=["sketch", "curve_network"], outputs="sample_coverage"),
        ],
        sources=["sketch_file", "sketch_name", "graph_file", "raw_file", "classifier"],
    )


def cassie_job() -> Job:
    return Job("cassie", cassie_pipeline(), cassie_items,
               "CASSIE sketches reconstructed like `s2s reconstruct` does, against CASSIE's sketch graph and patches",
               metrics="cassie_scores")
