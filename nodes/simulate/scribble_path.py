from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon


def _longest_interval(region: Polygon, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    cut = region.intersection(LineString([a, b]))
    parts = [g for g in getattr(cut, "geoms", [cut]) if isinstance(g, LineString) and not g.is_empty]
    if not parts:
        return None
    best = max(parts, key=lambda g: g.length)
    coords = np.asarray(best.coords)
    return coords[0], coords[-1]


def scribble_path(
    region: Polygon,
    rng: np.random.Generator,
    *,
    width: float,
    pitch: float = 0.08,
    fill: float = 0.7,
    margin: float = 0.5,
) -> np.ndarray:
    """Turning points of one Scribble stroke filling part of a face, in canvas coordinates.

    A random multi-directional zig-zag: sweeps across the face at a random angle, each
    turn placed just inside the boundary (openings are left empty), drifting back and
    forth so the stroke often ends near where it began.

    Parameters
    ----------
    region : shapely.Polygon
        The face on its canvas (metric coordinates, holes = openings).
    rng : numpy.random.Generator
    width : float, metres
        inkWidth of the stroke.
    pitch : float
        Distance between successive sweeps as a fraction of the face size (square root
        of its area); never below two widths.
    fill : float
        Share of the face the stroke covers (0.4–0.9).
    margin : float
        Turns land within ``[-margin, +1] × width`` of the boundary (inside ±1 width).

    Returns
    -------
    (k, 2) float64, metres
        Turning points, k >= 2, all inside the region grown by one width.
    """
    if not 0 < fill <= 1:
        raise ValueError(f"expected 0 < fill <= 1, got {fill}")
    inner = region.buffer(-margin * width)
    if inner.is_empty or inner.area <= 0:
        inner = region
    if isinstance(inner, shapely.MultiPolygon):
        inner = max(inner.geoms, key=lambda g: g.area)
    theta = rng.uniform(0, np.pi)
    d = np.array([np.cos(theta), np.sin(theta)])  # sweep direction
    n = np.array([-d[1], d[0]])  # zig-zag direction
    coords = np.asarray(inner.exterior.coords)
    proj_d, proj_n = coords @ d, coords @ n
    lo, hi = proj_d.min(), proj_d.max()
    extent = hi - lo
    covered = fill * extent
    start = lo + rng.uniform(0, max(extent - covered, 0.0))
    pitch = max(pitch * np.sqrt(region.area), 2 * width) * rng.uniform(0.7, 1.3)
    sweeps = max(int(covered / pitch), 2)
    positions = start + np.linspace(0.0, covered, sweeps)
    if rng.uniform() < 0.5:  # back and forth: the stroke returns towards its start
        positions = np.concatenate([positions, positions[::-1][1:]])
    reach = proj_n.max() - proj_n.min() + 2 * width
    # a turn is kept only if the straight move to it stays on the face (never across an opening)
    allowed = region.buffer(0.9 * width)
    points: list[np.ndarray] = []
    side = 1.0
    for p in positions + rng.normal(0, 0.15 * pitch, len(positions)):
        a = d * p + n * (proj_n.min() - width)
        interval = _longest_interval(inner, a, a + n * reach)
        if interval is None:
            continue
        lo_pt, hi_pt = interval
        inset = rng.uniform(0.0, 0.12)  # turns reach close to the boundary curves
        for t in ((1 - inset), inset) if side > 0 else (inset, 1 - inset):
            candidate = lo_pt + (hi_pt - lo_pt) * t
            if not points or allowed.contains(LineString([points[-1], candidate])):
                points.append(candidate)
                side = -side
                break
        if points and rng.uniform() < 0.08:  # a small loop
            c = points[-1]
            r = rng.uniform(1.0, 3.0) * width
            ang = np.linspace(0, 2 * np.pi, 9)[1:] + rng.uniform(0, 2 * np.pi)
            for pt in c + r * np.column_stack([np.cos(ang), np.sin(ang)]):
                if allowed.contains(LineString([points[-1], pt])):
                    points.append(pt)
    if len(points) < 2:
        c = np.asarray(inner.representative_point().coords[0])
        points = [c - d * width, c + d * width]
    return np.asarray(points)
