from __future__ import annotations

import numpy as np


def spectrum(signal: np.ndarray) -> np.ndarray:
    """Magnitude spectrum.

    Parameters
    ----------
    signal : (n,) float64
        Input samples.

    Returns
    -------
    (n // 2 + 1,) float64
    """
    return np.abs(np.fft.rfft(signal))
