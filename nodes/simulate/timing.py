from __future__ import annotations

import numpy as np


def _arc_length(path: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])


def _min_jerk(tau: np.ndarray) -> np.ndarray:
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


def timing(corners: np.ndarray, *, speed: float, hz: float, t0: float = 0.0, segmented: bool = False,
           min_movement: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Sample a pen path at the tablet rate with a minimum-jerk speed profile.

    Parameters
    ----------
    corners : (k, d) float64, metres
        The dense path (Shape stroke) or its turning points (Scribble, ``segmented``).
    speed : float, m/s
        Mean pen speed.
    hz : float
        Sampling rate; the pen is slow near the ends (and near each turning point when
        ``segmented``), so consecutive samples there nearly coincide, as on a real tablet.
    t0 : float, seconds
        Time of the first sample.
    segmented : bool
        One minimum-jerk movement per segment between turning points instead of one over
        the whole path.
    min_movement : float, seconds
        Shortest duration of one movement (of each segment when ``segmented``, else of the
        whole path): a short movement is drawn slower than *speed*, as a hand cannot make
        it faster (motor limits, not only the sampling rate).

    Returns
    -------
    samples : (m, d) float64, m >= 2
    timestamps : (m,) float64, strictly increasing, seconds
    """
    if speed <= 0 or hz <= 0:
        raise ValueError(f"expected positive speed and rate, got speed={speed}, hz={hz}")
    s = _arc_length(corners)
    total = s[-1]
    if segmented and len(corners) > 2:
        seg = np.diff(s)
        durations = np.maximum(seg / speed, max(min_movement, 2.0 / hz))
        bounds = np.concatenate([[0.0], np.cumsum(durations)])
        t = np.arange(0.0, bounds[-1], 1.0 / hz)
        t = np.append(t, bounds[-1]) if bounds[-1] - t[-1] > 0.25 / hz else t
        which = np.clip(np.searchsorted(bounds, t, side="right") - 1, 0, len(seg) - 1)
        tau = np.clip((t - bounds[which]) / durations[which], 0, 1)
        arc = s[which] + seg[which] * _min_jerk(tau)
    else:
        duration = max(total / speed, min_movement, 2.0 / hz)
        t = np.arange(0.0, duration, 1.0 / hz)
        t = np.append(t, duration) if duration - t[-1] > 0.25 / hz else t
        arc = total * _min_jerk(np.clip(t / duration, 0, 1))
    if len(t) < 2:
        t, arc = np.array([0.0, 1.0 / hz]), np.array([0.0, total])
    samples = np.column_stack([np.interp(arc, s, corners[:, d]) for d in range(corners.shape[1])])
    return samples, t0 + t
