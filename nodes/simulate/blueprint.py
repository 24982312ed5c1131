"""The intended object of a simulated sketch, before anyone draws it."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Canvas:
    """An MR.Sketch canvas: a unit primitive (see :mod:`nodes.canvas`) placed by ``transform``."""

    type: str  # plane | cube | sphere | cylinder
    transform: np.ndarray  # (4, 4) float64


@dataclass(frozen=True)
class FaceSpec:
    """One intended face.

    Attributes
    ----------
    outer : tuple of int
        Edge ids of the outer boundary, in cycle order.
    holes : tuple of tuple of int
        Edge-id cycles of the openings (windows, doors) inside the face.
    canvas : Canvas
        The canvas the face lies on (every point of the face is on it).
    """

    outer: tuple[int, ...]
    holes: tuple[tuple[int, ...], ...]
    canvas: Canvas


@dataclass(frozen=True)
class Blueprint:
    """Ground-truth geometry of one architectural object.

    Attributes
    ----------
    archetype : str
    vertices : (V, 3) float64, metres
    edge_vertices : (E, 2) int64
        Start and end vertex of each edge.
    edges : tuple of (k, 3) float64 arrays, metres
        Dense polyline of each edge (spacing <= 1 % of the bounding-box diameter), from
        its start vertex to its end vertex, endpoints exactly equal to those vertices.
    edge_curved : (E,) bool
    faces : tuple of FaceSpec
    """

    archetype: str
    vertices: np.ndarray
    edge_vertices: np.ndarray
    edges: tuple[np.ndarray, ...]
    edge_curved: np.ndarray
    faces: tuple[FaceSpec, ...]

    def scale(self) -> float:
        """Diameter of the axis-aligned bounding box of the edges (metres)."""
        pts = np.vstack(self.edges)
        return float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))
