from __future__ import annotations

import numpy as np


def clip(signal: np.ndarray, *, max_abs: float = 100.0) -> np.ndarray:
    """Clip a signal to ``[-max_abs, max_abs]``.

    Parameters
    ----------
    signal : (n,) float64
        Input samples.
    max_abs : float
        Bound; larger than every sample leaves the signal byte-identical.
    """
    if max_abs <= 0:
        raise ValueError(f"expected max_abs > 0, got {max_abs}")
    return np.clip(signal, -max_abs, max_abs)
