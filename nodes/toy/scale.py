from __future__ import annotations

import numpy as np


def scale(signal: np.ndarray, *, factor: float = 1.0) -> np.ndarray:
    """Multiply a signal by a constant.

    Parameters
    ----------
    signal : (n,) float64
        Input samples.
    factor : float
        Gain.
    """
    return signal * factor
