"""An L-shaped block with storey bands."""
from __future__ import annotations

import numpy as np

from nodes.simulate.archetypes._common import Draft, check_args, jitter, partition, prism
from nodes.simulate.blueprint import Blueprint

#: Largest supported complexity.
MAX_COMPLEXITY = 8


def l_block(rng: np.random.Generator, *, scale: float, complexity: int = 1) -> Blueprint:
    """A flat-roofed block on an L-shaped footprint, its walls split into storey bands.

    Overall length and depth, both arm widths (25–40 % of the overall size) and the height vary;
    storey heights vary by ±20 %. Complexity ``c`` is the number of storeys: ``12c + 6`` edges
    and ``6c + 1`` faces (18 / 7 at ``c = 1``, 102 / 49 at the maximum ``c = 8``). Manifold, open
    at the bottom (no ground face), with one concave (reflex) corner.

    Parameters
    ----------
    rng : numpy.random.Generator
    scale : float
        Target diameter of the edges' axis-aligned bounding box, metres.
    complexity : int
        1 to 8.

    Returns
    -------
    Blueprint
    """
    check_args(rng, scale, complexity, MAX_COMPLEXITY)
    a_len, b_len, height = jitter(rng, 1.6), jitter(rng, 1.2), jitter(rng, 0.9)
    arm_a, arm_b = a_len * rng.uniform(0.25, 0.4), b_len * rng.uniform(0.25, 0.4)
    footprint = [(0, 0), (a_len, 0), (a_len, arm_b), (arm_a, arm_b), (arm_a, b_len), (0, b_len)]
    if rng.random() < 0.5:  # mirror the L (keeping the footprint counter-clockwise)
        footprint = [(-x, y) for x, y in footprint[::-1]]
    draft = Draft("l_block")
    prism(draft, footprint, partition(rng, 0.0, height, complexity), roof=True)
    return draft.build(scale)
