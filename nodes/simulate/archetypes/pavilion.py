"""A pavilion: a faceted canopy on slender legs."""
from __future__ import annotations

import numpy as np

from nodes.simulate.archetypes._common import Draft, check_args, jitter
from nodes.simulate.blueprint import Blueprint

#: Largest supported complexity.
MAX_COMPLEXITY = 8


def pavilion(rng: np.random.Generator, *, scale: float, complexity: int = 1) -> Blueprint:
    """A faceted umbrella (or funnel) canopy on ``3c`` legs.

    The canopy is a fan of ``m = 6c`` planar triangles around a raised or lowered apex; its rim
    corners vary in angle (±15 % of the step), radius (±10 %) and height (a random tilt). The
    legs are straight edges from the ground to every other rim corner; they bound no face (free
    edges). ``15c`` edges and ``6c`` faces (15 / 6 at ``c = 1``, 120 / 48 at the maximum
    ``c = 8``). An open shell (the rim edges bound one face each) plus free edges.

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
    m, legs = 6 * complexity, 3 * complexity
    radius, rim = jitter(rng, 1.0, 0.1), jitter(rng, 1.0)
    step = 2.0 * np.pi / m
    theta = rng.uniform(0.0, 2.0 * np.pi) + step * (np.arange(m) + rng.uniform(-0.15, 0.15, m))
    r = radius * rng.uniform(0.9, 1.1, m)
    tilt, towards = rng.uniform(0.0, 0.2), rng.uniform(0.0, 2.0 * np.pi)
    z = rim + tilt * r * np.cos(theta - towards)
    corners = np.column_stack([r * np.cos(theta), r * np.sin(theta), z])
    rise = radius * rng.uniform(0.15, 0.35) * rng.choice([-1.0, 1.0])
    apex = np.array([*(0.1 * radius * rng.uniform(-1.0, 1.0, 2)), rim + rise])

    draft = Draft("pavilion")
    for k in range(m):
        draft.face([apex, corners[k], corners[(k + 1) % m]])
    for j in range(legs):
        k = (j * m) // legs
        foot = rng.uniform(0.75, 0.95) * r[k]
        angle = theta[k] + rng.uniform(-0.2, 0.2) * step
        draft.free([np.array([foot * np.cos(angle), foot * np.sin(angle), 0.0]), corners[k]])
    return draft.build(scale)
