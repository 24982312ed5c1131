"""Cycles of the curve network that bound faces (output of cycle discovery)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from s2s_graph.artifacts import Ragged

#: ``method`` values.
METHODS = ("scribble", "global")


@dataclass(frozen=True, eq=False)
class FaceCycles:
    """The faces found in a curve network: an outer cycle each, and holes.

    A cycle is a closed walk over network curves: curve ``cycle_curves[i][k]`` is traversed
    from its start node to its end node (``curve_nodes[c]``) unless ``cycle_reversed[i][k]``,
    and each curve ends where the next one starts. A negative id −1 − l stands for *link* l,
    a straight segment between the nodes ``link_nodes[l]`` that bridges a gap the network
    leaves open (see :func:`~nodes.surface.discover_cycles.discover_cycles`).

    Attributes
    ----------
    cycle_curves : Ragged of (l_i,) int64
        Curve ids of every cycle (outer boundaries and holes alike), in walking order.
    cycle_reversed : Ragged of (l_i,) int8
        1 where the curve is walked from its end node to its start node.
    face_cycle : (F,) int64
        The outer cycle of each face.
    face_holes : Ragged of (h_f,) int64
        The cycles that are holes (openings) of each face.
    face_cluster : (F,) int64
        The Scribble cluster that marks each face (−1 for cycles found without Scribbles).
    face_cost : (F,) float64
        The selection cost of each face's cycle (lower is better; see the producing node).
    method : str
        ``"scribble"`` (guided by Scribble clusters) or ``"global"``.
    dropped : tuple of str
        One line per Scribble cluster for which no face was kept, with the reason.
    link_nodes : (L, 2) int64
        End nodes of every link (first → second is its forward direction).
    """

    cycle_curves: Ragged
    cycle_reversed: Ragged
    face_cycle: np.ndarray
    face_holes: Ragged
    face_cluster: np.ndarray
    face_cost: np.ndarray
    method: str
    dropped: tuple[str, ...] = ()
    link_nodes: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.int64))

    def __post_init__(self) -> None:
        if np.ndim(self.link_nodes) != 2 or np.shape(self.link_nodes)[1] != 2:
            raise ValueError(f"expected link_nodes of shape (L, 2), got {np.shape(self.link_nodes)}")
        values = np.asarray(self.cycle_curves.values)
        if len(values) and values.min() < -len(self.link_nodes):
            raise ValueError(f"expected link ids -1..-{len(self.link_nodes)}, got {values.min()}")
        if len(self.cycle_reversed) != len(self.cycle_curves) or not np.array_equal(
            self.cycle_reversed.offsets, self.cycle_curves.offsets
        ):
            raise ValueError("expected cycle_reversed with the same offsets as cycle_curves")
        f = len(self.face_cycle)
        for name in ("face_cluster", "face_cost"):
            if np.shape(getattr(self, name)) != (f,):
                raise ValueError(f"expected {name} of shape ({f},), got {np.shape(getattr(self, name))}")
        if len(self.face_holes) != f:
            raise ValueError(f"expected {f} items in face_holes, got {len(self.face_holes)}")
        if self.method not in METHODS:
            raise ValueError(f"expected method in {METHODS}, got {self.method!r}")

    @property
    def n_faces(self) -> int:
        return len(self.face_cycle)
