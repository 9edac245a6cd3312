"""Aerodynamic drag on the vehicle (paper eqs. 14-15): per axis K_d (v - w)^2 (-sign(v - w)),
N, world frame, with K_d = 1/2 C_d rho A.
"""

from __future__ import annotations

import numpy as np

from mjlander.config import Vehicle
from mjlander.core.jit import kernel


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
