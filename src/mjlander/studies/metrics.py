"""Tracking metrics of Table 4: 3D position error over the final part of a run."""

from __future__ import annotations

import numpy as np

from mjlander.config import Metrics


def tracking_metrics(t: np.ndarray, pos: np.ndarray, pos_ref: np.ndarray, cfg: Metrics) -> dict:
    """Error statistics of one simulation.

    Args:
      t: times, s, (n,).
      pos: true position, m, (n, 3).
      pos_ref: reference position, m, (n, 3).
      cfg: window and settle tolerance.

    Returns:
      mean_error, max_error, rms_error (m) over t >= window_start_fraction * t[-1]; settle_time (s):
      the first time after which the error stays within settle_tolerance, or None.
    """
    err = np.linalg.norm(pos - pos_ref, axis=1)
    start = cfg.window_start_fraction * t[-1]
    w = t >= start - 1e-9
    outside = np.flatnonzero(err > cfg.settle_tolerance)
    if len(outside) == 0:
        settle = 0.0
    elif outside[-1] == len(err) - 1:
        settle = None
    else:
        settle = float(t[outside[-1] + 1])
    return {
        "mean_error": float(err[w].mean()),
        "max_error": float(err[w].max()),
        "rms_error": float(np.sqrt(np.mean(err[w] ** 2))),
        "settle_time": settle,
        "window_start": float(start),
        "duration": float(t[-1]),
    }


def final_error(t: np.ndarray, pos: np.ndarray, target: np.ndarray, end: float | None = None,
                fraction: float = 0.1) -> float:
    """Figure 12's metric: the mean 3D error, m, between pos and target (n, 3) over the final
    fraction of [0, end] s (end: default t[-1]; a landing's first contact, so that the time
    parked on the deck afterwards does not count)."""
    end = float(t[-1]) if end is None else end
    w = (t >= (1.0 - fraction) * end - 1e-9) & (t <= end + 1e-9)
    return float(np.linalg.norm(pos[w] - target[w], axis=1).mean())
