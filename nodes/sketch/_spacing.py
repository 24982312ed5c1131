"""The spacing of strokes drawn beside each other, measured from the strokes themselves.

Over-sketched strokes of one curve lie within about the paper's matching radius,
1.5 inkWidths, of each other. This measures that spacing directly: each stroke is resampled
every ``d / 500`` of arc length (``d`` the diagonal of the axis-aligned bounding box of all
vertices; coarser when that would exceed 50,000 samples), every sample gets the distance to
the nearest sample of another stroke (among its 64 nearest samples), and the spacing is the
median of those distances not above ``0.05 d`` (samples beside another stroke:
over-sketching and junctions). The median is robust to the strokes that merely pass near
each other; the ``0.05 d`` bound leaves out the samples of strokes drawn alone. Written by
hand: no library estimates a stroke spacing.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

#: Resampling step, as a fraction of the diagonal (2 mm on a 1 m sketch: well below the
#: centimetre spacings it measures), and the most samples it may make.
SPACING_STEP = 1 / 500
SPACING_MAX_SAMPLES = 50_000
#: Nearest samples searched for one of another stroke: 64 covers ±32 steps (0.064 d) of a
#: sample's own stroke, beyond the 0.05 d bound of a nearby stroke.
SPACING_NEIGHBOURS = 64
#: Samples farther than this fraction of the diagonal from every other stroke are not beside one.
SPACING_REACH = 0.05


def _resampled(offsets: np.ndarray, positions: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Samples every *step* of arc length along each stroke (both ends kept) and their stroke index."""
    samples, owner = [], []
    for i in range(len(offsets) - 1):
        points = positions[offsets[i]:offsets[i + 1]]
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
        at = np.append(np.arange(0.0, arc[-1], step), arc[-1])
        samples.append(np.stack([np.interp(at, arc, points[:, k]) for k in range(3)], axis=1))
        owner.append(np.full(len(at), i, dtype=np.int64))
    return np.concatenate(samples), np.concatenate(owner)


def stroke_spacing(offsets: np.ndarray, positions: np.ndarray) -> float | None:
    """Median distance from the samples beside another stroke to its nearest sample.

    Parameters
    ----------
    offsets : (n + 1,) int64
        Start of each stroke's vertices in *positions*, then the vertex count.
    positions : (V, 3) float64, metres
        All vertices, stroke after stroke.

    Returns
    -------
    float, metres, or None
        The spacing (module docstring); None with fewer than 2 strokes, a sketch of zero
        extent, or no sample beside another stroke.
    """
    offsets = np.asarray(offsets, dtype=np.int64)
    positions = np.asarray(positions, dtype=np.float64)
    if len(offsets) < 3 or len(positions) == 0:
        return None
    diagonal = float(np.linalg.norm(positions.max(axis=0) - positions.min(axis=0)))
    if not diagonal > 0:
        return None
    length = float(np.sum(np.linalg.norm(np.diff(positions, axis=0), axis=1)))
    step = max(SPACING_STEP * diagonal, length / SPACING_MAX_SAMPLES)
    samples, owner = _resampled(offsets, positions, step)
    k = min(SPACING_NEIGHBOURS, len(samples))
    distance, index = cKDTree(samples).query(samples, k=k)
    other = np.where(owner[index] != owner[:, None], distance, np.inf).min(axis=1)
    beside = other[other <= SPACING_REACH * diagonal]
    return float(np.median(beside)) if len(beside) else None
