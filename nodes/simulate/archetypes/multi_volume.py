"""A composition of box volumes of different heights and depths."""
from __future__ import annotations

import numpy as np
import shapely

from nodes.simulate.archetypes._common import MERGE, Draft, check_args, flat_ring, jitter, wall_ring
from nodes.simulate.blueprint import Blueprint

#: Largest supported complexity.
MAX_COMPLEXITY = 10


def multi_volume(rng: np.random.Generator, *, scale: float, complexity: int = 1) -> Blueprint:
    """A row of ``complexity + 1`` abutting boxes with different heights, set-backs and widths.

    Widths vary by ±20 %; each volume is 1–4 storeys tall (never as tall as its neighbour) and
    its front and back may be set back by a quarter of the depth. Only the outer skin is
    modelled: where two volumes meet, the exposed parts of their shared plane become faces, and
    straight edges are split wherever another face's corner lies on them (T-junctions). The
    volumes are drawn one by one, so complexity ``c + 1`` extends the row of ``c`` (same seed).
    With ``n = c + 1`` volumes there are about ``12n`` edges (10–16 per added volume) and
    about ``4.5n`` faces (22–26 edges / 9–10 faces at ``c = 1``, about 130 / 49 at the maximum
    ``c = 10``). Manifold, open at the
    bottom; coplanar neighbouring façades stay separate faces.

    Parameters
    ----------
    rng : numpy.random.Generator
    scale : float
        Target diameter of the edges' axis-aligned bounding box, metres.
    complexity : int
        1 to 10.

    Returns
    -------
    Blueprint
    """
    check_args(rng, scale, complexity, MAX_COMPLEXITY)
    n = complexity + 1
    depth, storey = jitter(rng, 1.4, 0.15), jitter(rng, 0.4, 0.15)
    widths, y0, y1, levels = [], [], [], []
    for _ in range(n):  # volume by volume, so a higher complexity extends the same row
        widths.append(jitter(rng, 1.0))
        y0.append(0.25 * depth if rng.random() < 0.4 else 0.0)
        y1.append(0.75 * depth if rng.random() < 0.4 else depth)
        levels.append(int(rng.choice([k for k in range(1, 5) if not levels or k != levels[-1]])))
    xs = np.concatenate([[0.0], np.cumsum(widths)])
    hs = storey * np.array(levels, dtype=np.float64)

    draft = Draft("multi_volume")
    for i in range(n):
        a, b = xs[i], xs[i + 1]
        draft.face(flat_ring([(a, y0[i]), (b, y0[i]), (b, y1[i]), (a, y1[i])], hs[i]))
        draft.face(wall_ring((b, y1[i]), (a, y1[i]), 0.0, hs[i]))
        draft.face(wall_ring((a, y0[i]), (b, y0[i]), 0.0, hs[i]))
    draft.face(wall_ring((0.0, y1[0]), (0.0, y0[0]), 0.0, hs[0]))
    draft.face(wall_ring((xs[-1], y0[-1]), (xs[-1], y1[-1]), 0.0, hs[-1]))
    for i in range(n - 1):
        x = xs[i + 1]
        left = shapely.box(y0[i], 0.0, y1[i], hs[i])
        right = shapely.box(y0[i + 1], 0.0, y1[i + 1], hs[i + 1])
        for region, facing in ((left.difference(right), 1.0), (right.difference(left), -1.0)):
            for ring in _rings(region):
                pts = [np.array([x, y, z]) for y, z in ring]  # counter-clockwise in (y, z): normal +x
                draft.face(pts if facing > 0 else pts[::-1])
    return draft.build(scale)


def _rings(region: shapely.Geometry) -> list[list[tuple[float, float]]]:
    """Counter-clockwise exterior rings (2D, no repeated end point) of a region's polygons."""
    region = shapely.simplify(region, 0.0)
    parts = [] if region.is_empty else list(getattr(region, "geoms", [region]))
    out = []
    for part in parts:
        if part.area <= MERGE:
            continue
        part = shapely.geometry.polygon.orient(part, 1.0)
        out.append([tuple(c) for c in part.exterior.coords[:-1]])
    return out
