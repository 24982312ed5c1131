"""A grid for the simulator's floating-point values, so a seed draws the same bytes on any x86-64 machine.

OpenBLAS picks its matrix kernels by CPU (Haswell, SkylakeX, Zen, …), numpy and glibc pick
SIMD variants of ``sin``, ``arctan2``, ``exp`` by CPU, and open3d's Embree casts rays with
CPU-specific float32 kernels: the same program computes the same geometry to within a few
units in the last place, but not to the same bits. Rounding every value that a later choice
(a shapely containment test, a ray's hit, the number of pen samples) or the stored sketch
depends on to a grid much coarser than those differences and much finer than anything
drawn makes the results equal bit for bit, except for a value within a few units in the
last place of a grid midpoint (about one in 10^7 per value).
"""
from __future__ import annotations

import numpy as np

#: Grid step, metres (2^-24, about 6e-8 m): a power of two, so grid values are exact binary
#: fractions, coarse against float64 noise (~1e-15 m at architectural scales), and a
#: ten-thousandth of the thinnest ink (1 cm).
QUANTUM = 2.0**-24


def quantise(values: np.ndarray, *, step: float = QUANTUM) -> np.ndarray:
    """*values* rounded to the nearest multiple of *step* (half to even), as float64, no ``-0.0``.

    Parameters
    ----------
    values : array_like of float
        Any shape; NaN and inf pass through unchanged.
    step : float
        Grid step (metres for coordinates); a power of two keeps the products exact.

    Returns
    -------
    ndarray of float64, the shape of *values*
    """
    if not step > 0:
        raise ValueError(f"expected a positive grid step, got {step!r}")
    values = np.asarray(values, dtype=np.float64)
    # + 0.0 turns -0.0 into 0.0: a coordinate that is zero up to rounding noise has no sign
    return np.rint(values / step) * step + 0.0
