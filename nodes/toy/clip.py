from __future__ import annotations

import numpy as np

from s2s_graph.constraints import Annotated, Interval, check_parameters


def clip(signal: np.ndarray, *, max_abs: Annotated[float, Interval(0, closed="neither")] = 100.0) -> np.ndarray:
    """Clip a signal to ``[-max_abs, max_abs]``.

    Parameters
    ----------
    signal : (n,) float64
        Input samples.
    max_abs : float
        Bound; larger than every sample leaves the signal byte-identical.
    """
    check_parameters(clip, locals())
    return np.clip(signal, -max_abs, max_abs)
