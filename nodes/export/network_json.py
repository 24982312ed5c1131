"""The curve network as ``network.json`` (schema: ``network.schema.json`` beside this module)."""
from __future__ import annotations

import numpy as np

from nodes.network.curve_network import CurveNetwork

from ._common import DEGREE, checked_curves, node_degree


def network_json(network: CurveNetwork) -> dict:
    """The network's nodes and degree-3 B-spline curves as a JSON-ready dict.

    Parameters
    ----------
    network : CurveNetwork
        N nodes (positions in metres) and C curves, each a cubic B-spline with n_c >= 4
        control points and its full (clamped) knot vector of n_c + 4 knots.

    Returns
    -------
    dict
        ``{"nodes": [{"id", "position", "degree"}], "curves": [{"id", "nodes", "degree",
        "control_points", "knots", "source_strokes"}]}``, valid against
        ``nodes/export/network.schema.json``:

        * node ``id`` is its index 0..N−1, ``position`` its [x, y, z] in metres, ``degree``
          the number of curve ends at it (a closed curve counts twice);
        * curve ``id`` is its index 0..C−1, ``nodes`` its [start, end] node ids (the curve
          passes through both), ``degree`` 3, ``control_points`` (n_c, 3) metres, ``knots``
          the full knot vector (n_c + 4 values, the first and last included, unlike
          openNURBS), ``source_strokes`` the ids (from the input file) of the strokes it came
          from.

        Floats are Python floats, so ``json.dumps`` writes them exactly (shortest round-trip).

    Raises
    ------
    ValueError
        Non-finite positions or control points, or a knot vector that is not a
        non-decreasing (n_c + 4,) vector.
    """
    knots, control = checked_curves(network)
    degree = node_degree(network)
    positions = np.asarray(network.node_positions, np.float64)
    nodes = [{"id": i, "position": [float(x) for x in positions[i]], "degree": int(degree[i])}
             for i in range(len(positions))]
    curves = [
        {
            "id": c,
            "nodes": [int(n) for n in network.curve_nodes[c]],
            "degree": DEGREE,
            "control_points": [[float(x) for x in point] for point in control[c]],
            "knots": [float(k) for k in knots[c]],
            "source_strokes": [int(s) for s in network.strokes[c]],
        }
        for c in range(network.n_curves)
    ]
    return {"nodes": nodes, "curves": curves}
