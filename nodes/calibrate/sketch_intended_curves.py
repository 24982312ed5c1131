"""The intended curves of any calibration sketch: from its CASSIE graph when given, else its ground truth."""
from __future__ import annotations

import numpy as np

from nodes.sketch.model import Sketch

from .cassie_intended_curves import cassie_intended_curves
from .ground_truth_intended_curves import ground_truth_intended_curves
from .intended_curves import IntendedCurves


def sketch_intended_curves(
    sketch: Sketch,
    graph: bytes | None,
    *,
    overlap_tolerance: float = 0.01,
    overlap_share: float = 0.5,
    continuation_angle: float = np.pi / 6,
    samples_per_piece: int = 16,
) -> IntendedCurves:
    """:func:`~nodes.calibrate.cassie_intended_curves.cassie_intended_curves` with a graph, else
    :func:`~nodes.calibrate.ground_truth_intended_curves.ground_truth_intended_curves`.

    Parameters
    ----------
    sketch : Sketch
    graph : bytes or None
        CASSIE ``sketch_graph`` JSON of a real sketch; None for a simulated one.
    overlap_tolerance, overlap_share, continuation_angle, samples_per_piece
        Passed to ``cassie_intended_curves`` (same defaults); unused without a graph.

    Returns
    -------
    IntendedCurves

    Raises
    ------
    ValueError
        No graph and no ground truth, or the called node's error.
    """
    if graph is not None:
        return cassie_intended_curves(sketch, graph, overlap_tolerance=overlap_tolerance, overlap_share=overlap_share,
                                      continuation_angle=continuation_angle, samples_per_piece=samples_per_piece)
    return ground_truth_intended_curves(sketch)
