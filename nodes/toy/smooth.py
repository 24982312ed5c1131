from __future__ import annotations

import time

import numpy as np

from s2s_graph.constraints import Annotated, Interval, check_parameters


def smooth(signal: np.ndarray, *, window: Annotated[int, Interval(1)] = 5, delay_s: float = 0.0) -> np.ndarray:
    """Moving average with edge padding.

    Parameters
    ----------
    signal : (n,) float64
        Input samples.
    window : int
        Window length in samples.
    delay_s : float
        Seconds to wait first (makes runs slow enough to interrupt in tests).
    """
    check_parameters(smooth, locals())
    if delay_s > 0:
        time.sleep(delay_s)
    padded = np.pad(signal, (window // 2, window - 1 - window // 2), mode="edge")
    return np.convolve(padded, np.full(window, 1.0 / window), mode="valid")
