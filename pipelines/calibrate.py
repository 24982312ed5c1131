"""Calibration: simulated dataset sketches (``Stored``) and real CASSIE sketch files (``File``) ->
their intended curves -> per-stroke statistics -> the comparison table and its plot (``s2s dataset calibrate``)."""
from __future__ import annotations

from pathlib import Path

from nodes.calibrate.calibration_plot import calibration_plot
from nodes.calibrate.calibration_sketch import calibration_sketch
from nodes.calibrate.cassie_intended_curves import cassie_intended_curves
from nodes.calibrate.compare_statistics import compare_statistics
from nodes.calibrate.sketch_intended_curves import sketch_intended_curves
from nodes.calibrate.stroke_statistics import StrokeStatistics, stroke_statistics
from nodes.sketch.import_sketch import import_sketch
from s2s_graph.errors import InputError
from s2s_graph.node import node
from s2s_graph.pipeline import File, Items, Job, Pipeline, Stored, Value

#: The CASSIE tuning set beside the repository (``../shared/datasets/cassie-tuning``); never copied into it.
TUNING_DEFAULT = Path(__file__).resolve().parents[2] / "shared" / "datasets" / "cassie-tuning"


def real_files(directory: str | Path) -> list[tuple[Path, Path]]:
    """``(sketch_history file, sketch_graph file)`` of every sketch of *directory* that has a graph.

    Raises
    ------
    InputError
        No sketch with a graph in *directory*.
    """
    pairs = [(p, Path(directory) / "sketch_graph" / p.name)
             for p in sorted((Path(directory) / "sketch_history").glob("*.json"))]
    pairs = [(h, g) for h, g in pairs if g.exists()]
    if not pairs:
        raise InputError("expected CASSIE sketches with graphs (sketch_history/*.json and sketch_graph/*.json), "
                         "got none", file=str(Path(directory)))
    return pairs


def calibrate_items(*, sketches: dict | None = None, directory: str = str(TUNING_DEFAULT),
                    only_real: tuple[str, ...] = ()) -> Items:
    """One item per simulated sketch artifact and one per real sketch file with a graph.

    Parameters
    ----------
    sketches : dict
        Sketch id -> content hash of its ``Sketch`` artifact in the run's store (the dataset job's
        ``sketch`` outputs); ``s2s dataset calibrate`` sets it.
    directory : str
        A CASSIE folder with ``sketch_history/`` and ``sketch_graph/``; empty for none.
    only_real : tuple of str
        File stems of the real sketches to keep (all when empty).
    """
    items: dict[str, dict] = {}
    for item, content in sorted((sketches or {}).items()):
        items[str(item)] = {"stored_sketch": Stored(str(content)), "sketch_file": Value(None),
                            "sketch_name": Value(str(item)), "graph_file": Value(None)}
    for history, graph in real_files(directory) if directory else []:
        if only_real and history.stem not in only_real:
            continue
        items[history.stem] = {"stored_sketch": Value(None), "sketch_file": File(str(history)),
                               "sketch_name": Value(history.name), "graph_file": File(str(graph))}
    return items


def calibrate_pipeline() -> Pipeline:
    return Pipeline(
        [
            node(calibration_sketch, inputs=["stored_sketch", "sketch_file", "sketch_name"], outputs="sketch"),
            node(sketch_intended_curves, inputs=["sketch", "graph_file"], outputs="intended_curves"),
            node(stroke_statistics, inputs=["sketch", "intended_curves"], outputs="stroke_statistics"),
            node(compare_statistics, inputs="stroke_statistics", outputs="calibration", fan_in=True),
            node(calibration_plot, inputs="stroke_statistics", outputs="calibration_plot", fan_in=True),
        ],
        sources=["stored_sketch", "sketch_file", "sketch_name", "graph_file"],
    )


def calibrate_job() -> Job:
    return Job("calibrate", calibrate_pipeline(), calibrate_items,
               "simulated and real (CASSIE) strokes measured the same way against their intended curves",
               metrics="calibration")


def real_statistics(directory: str | Path = TUNING_DEFAULT) -> list[StrokeStatistics]:
    """In-process (no store): the statistics of every CASSIE sketch of *directory* with a graph, default parameters."""
    out = []
    for history, graph in real_files(directory):
        sketch = import_sketch(history.read_bytes(), history.name)
        out.append(stroke_statistics(sketch, cassie_intended_curves(sketch, graph.read_bytes())))
    return out
