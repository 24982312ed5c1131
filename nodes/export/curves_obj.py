"""The curve network as OBJ polylines sampled on its B-splines, as bytes."""
from __future__ import annotations

from nodes.network.curve_network import CurveNetwork

from ._common import curve_samples

# Written here, not by open3d: its LineSet has no OBJ writer (open3d 0.20: "unknown file
# extension"), and its ASCII writers round coordinates to 6 significant digits.


def curves_obj(network: CurveNetwork, *, samples: int = 64) -> bytes:
    """Every network curve as an OBJ polyline (``l`` element) through points on its B-spline.

    Parameters
    ----------
    network : CurveNetwork
        N nodes and C cubic B-spline curves (metres).
    samples : int
        Points per curve (>= 2), evenly spaced in the curve's parameter domain; the first and
        last are its start and end nodes.

    Returns
    -------
    bytes
        Text OBJ: the N node positions as vertices 1..N, then every curve's interior samples
        (``samples − 2`` per curve, curve by curve), then per curve ``g curve_<id>`` and one
        ``l`` line of ``samples`` vertex numbers from its start node to its end node, so curves
        meeting at a node share its vertex. Coordinates are exact decimal round-trips of the
        doubles. Same input, same bytes.

    Raises
    ------
    ValueError
        *samples* below 2, non-finite positions or control points, or a knot vector that is
        not a non-decreasing (n_c + 4,) vector.
    """
    polylines = curve_samples(network, samples)
    n = len(network.node_positions)
    lines = [f"# s2s curve network: {n} nodes, {network.n_curves} curves (network.json), {samples} samples per curve"]
    lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in network.node_positions.astype(float).tolist()]
    for points in polylines:
        lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in points[1:-1].tolist()]
    interior = samples - 2
    for c in range(network.n_curves):
        a, b = (int(x) + 1 for x in network.curve_nodes[c])
        first = n + 1 + c * interior
        ids = [a, *range(first, first + interior), b]
        lines += [f"g curve_{c}", "l " + " ".join(map(str, ids))]
    return ("\n".join(lines) + "\n").encode("ascii")
