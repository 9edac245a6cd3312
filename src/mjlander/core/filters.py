"""The first-order low-pass filter omega_c / (s + omega_c), discretised exactly (zero-order
hold) at the sample period: the sensors' filters (paper section 2.4), the reference prefilter of
the PID loops and the landing's spot and profile smoothing use this one implementation.
"""

from __future__ import annotations

import numpy as np

from mjlander.core.jit import kernel, wrap1


@kernel
def lowpass1(y, x, a, angular):
    """One step of the first-order low-pass (LowPass): y + a (x - y); for an angle the
    innovation and the result are wrapped to [-pi, pi)."""
    if angular:
        return wrap1(y + a * wrap1(x - y))
    return y + a * (x - y)


@kernel
def lowpass_step(y, x, a, angular, started):
    """One low-pass step in place on y (nsim, dim) with input x (nsim, dim), gains a (nsim,);
    angular (dim,) marks the columns whose innovation and output are wrapped. started False:
    y = x (the first sample)."""
    for i in range(y.shape[0]):
        for j in range(y.shape[1]):
            y[i, j] = lowpass1(y[i, j], x[i, j], a[i], angular[j]) if started else x[i, j]


class LowPass:
    """First-order low-pass omega_c / (s + omega_c) on (nsim, dim) signals, exact ZOH form.

    y_k = y_{k-1} + a (x_k - y_{k-1}) with a = 1 - exp(-omega_c dt): the sampled step response is
    1 - exp(-omega_c t), so the time constant is 1 / omega_c. The first sample initialises y.

    Args:
      cutoff: omega_c, rad/s, scalar, (nsim,) or (nsim, 1): one per simulation.
      dt: sample period, s.
      angular: columns that are angles: their innovation is wrapped to [-pi, pi).

    Signals are (nsim, dim) or (nsim,).
    """

    def __init__(self, cutoff, dt: float, *, angular=None):
        cutoff = np.asarray(cutoff, dtype=float)
        if np.any(cutoff <= 0):
            raise ValueError(f"cutoff must be > 0 rad/s, got {cutoff}")
        self.a = 1.0 - np.exp(-cutoff * dt)
        self.angular = angular
        self.y = None

    def __call__(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        x2 = x.reshape(len(x), -1) if x.ndim else x.reshape(1, 1)
        started = self.y is not None
        if not started:
            self.y = np.empty_like(x2)
            self._a = np.ascontiguousarray(np.broadcast_to(self.a.ravel(), (len(x2),))
                                           if self.a.size == 1 else self.a.reshape(len(x2)))
            self._ang = np.zeros(x2.shape[1], dtype=bool)
            if self.angular is not None:
                self._ang[self.angular] = True
        lowpass_step(self.y, np.ascontiguousarray(x2), self._a, self._ang, started)
        return self.y.reshape(x.shape).copy()
