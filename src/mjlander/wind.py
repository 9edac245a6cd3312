"""Wind and aerodynamic drag (paper eqs. 14-18).

Each axis n of the world frame has a steady wind drawn from [wind_min, wind_max] with a random
sign (eq. 17), plus a gust of +-gust_fraction of it, uniform white noise sampled and held every
gust sample time (eq. 18). The drag force on the vehicle is K_d (v - w)^2 (-sign(v - w)) per axis
with K_d = 1/2 C_d rho A (eqs. 14-15).
"""

from __future__ import annotations

import numpy as np

from mjlander.config import Vehicle, Wind
from mjlander.jit import kernel
from mjlander.rng import BlockStream, generators


def drag_coefficient(vehicle: Vehicle, air_density: float) -> float:
    """K_d = 1/2 C_d rho A, kg/m (eq. 15)."""
    return 0.5 * vehicle.drag_coefficient * air_density * vehicle.area


def drag_force(k_d: float, vel: np.ndarray, wind: np.ndarray) -> np.ndarray:
    """Per-axis drag K_d (v - w)^2 (-sign(v - w)), N, world frame, shapes (nsim, 3) (eq. 14)."""
    out = np.empty(np.shape(vel))
    drag(k_d, np.asarray(vel, dtype=float).reshape(-1, 3),
          np.broadcast_to(np.asarray(wind, dtype=float), np.shape(vel)).reshape(-1, 3),
          out.reshape(-1, 3))
    return out


@kernel
def drag(k_d, vel, wind, out):
    """drag_force into out, for (nsim, 3) arrays."""
    for i in range(vel.shape[0]):
        for j in range(3):
            rel = vel[i, j] - wind[i, j]
            out[i, j] = -k_d * rel * abs(rel)


class WindField:
    """Steady wind plus sample-and-hold gusts, per simulation.

    Args:
      cfg: wind settings.
      seeds: per-simulation seeds, (nsim,).
      low, high: per-simulation steady wind range, m/s, (nsim,); default cfg.min, cfg.max.
    """

    def __init__(self, cfg: Wind, seeds, *, low=None, high=None):
        seeds = np.atleast_1d(seeds)
        self.cfg = cfg
        n = len(seeds)
        low = np.broadcast_to(cfg.min if low is None else low, (n,))
        high = np.broadcast_to(cfg.max if high is None else high, (n,))
        self.steady = np.zeros((n, 3))
        if cfg.enabled:
            for i, s in enumerate(seeds):
                g = generators(s, "wind")
                mag = g.uniform(float(low[i]), float(high[i]), 3)
                sign = np.where(g.uniform(-1.0, 1.0, 3) < 0.0, -1.0, 1.0)
                self.steady[i] = mag * sign * np.asarray(cfg.axes, dtype=float)
        self._gusts = BlockStream(seeds, "gust", 3, kind="uniform")
        self._next = 0.0
        self.gust = np.zeros((n, 3))

    def velocity(self, t: float) -> np.ndarray:
        """Air velocity at time t, m/s, world frame, (nsim, 3) (eq. 16)."""
        if not self.cfg.enabled:
            return self.steady
        while t >= self._next - 1e-9:
            self.gust = self.cfg.gust_fraction * self.steady * self._gusts.next()
            self._next += self.cfg.gust_sample_time
        return self.steady + self.gust
