"""A gable-roofed house with eave overhangs and windows."""
from __future__ import annotations

import numpy as np

from nodes.simulate.archetypes._common import Draft, check_args, jitter, window_ring
from nodes.simulate.blueprint import Blueprint

#: Largest supported complexity.
MAX_COMPLEXITY = 10


def gable_house(rng: np.random.Generator, *, scale: float, complexity: int = 1) -> Blueprint:
    """A rectangular house with a gable roof whose planes overhang both long walls.

    Length, width and eave height vary by ±20 %, the roof pitch in [25°, 45°], the overhang in
    [10 %, 20 %] of the width, window sizes and positions by ±10 %. Complexity ``c`` puts
    ``c - 1`` windows (holes) in each long wall: ``8c + 13`` edges and 8 faces (21 edges at
    ``c = 1``, 93 at the maximum ``c = 10``).

    Non-manifold: each eave line (top of a long wall) is shared by the wall, the roof plane and
    its overhang strip (3 faces), the roof plane continuing past the wall. Open at the bottom.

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
    length, width, eave = jitter(rng, 1.6), jitter(rng, 1.0), jitter(rng, 0.65)
    slope = np.tan(np.radians(rng.uniform(25.0, 45.0)))
    over = width * rng.uniform(0.10, 0.20)
    ridge = eave + slope * width / 2
    low = eave - slope * over

    def p(x: float, y: float, z: float) -> np.ndarray:
        return np.array([x, y, z])

    g00, g10, g11, g01 = p(0, 0, 0), p(length, 0, 0), p(length, width, 0), p(0, width, 0)
    e00, e10, e11, e01 = p(0, 0, eave), p(length, 0, eave), p(length, width, eave), p(0, width, eave)
    r0, r1 = p(0, width / 2, ridge), p(length, width / 2, ridge)
    o00, o10, o11, o01 = p(0, -over, low), p(length, -over, low), p(length, width + over, low), p(0, width + over, low)

    n = complexity - 1
    bays = np.linspace(0.0, 1.0, n + 1)
    windows: dict[str, list] = {"front": [], "back": []}
    for side, (a, b) in (("front", ((0, 0), (length, 0))), ("back", ((length, width), (0, width)))):
        for k in range(n):
            mid = 0.5 * (bays[k] + bays[k + 1]) + rng.uniform(-0.03, 0.03) / n
            half = 0.22 * jitter(rng, 1.0, 0.1) / n
            sill = eave * jitter(rng, 0.3, 0.1)
            windows[side].append(window_ring(a, b, mid - half, mid + half, sill, sill + eave * jitter(rng, 0.42, 0.1)))

    draft = Draft("gable_house")
    draft.face([g00, g10, e10, e00], windows["front"])
    draft.face([g11, g01, e01, e11], windows["back"])
    draft.face([g10, g11, e11, r1, e10])
    draft.face([g01, g00, e00, r0, e01])
    draft.face([e00, e10, r1, r0])
    draft.face([e11, e01, r0, r1])
    draft.face([o00, o10, e10, e00])
    draft.face([o11, o01, e01, e11])
    return draft.build(scale)
