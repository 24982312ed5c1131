from __future__ import annotations

from typing import Any

import numpy as np


def make_signal(spec: dict[str, Any], *, length: int = 64) -> np.ndarray:
    """A seeded random walk.

    Parameters
    ----------
    spec : dict
        ``{"seed": int}``, optionally ``"length"`` to override the parameter per item.
    length : int
        Number of samples.

    Returns
    -------
    (n,) float64
        The walk.
    """
    n = spec.get("length", length)
    if not isinstance(n, int) or n < 1:
        raise ValueError(f"expected length >= 1, got {n!r}")
    if not isinstance(spec.get("seed"), int):
        raise ValueError(f"expected an integer 'seed' in the spec, got {spec.get('seed')!r}")
    rng = np.random.default_rng(spec["seed"])
    return np.cumsum(rng.standard_normal(n))
