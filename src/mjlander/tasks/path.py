"""Reference paths (paper section 4.4): a desired position and heading at time t.

Fixed so that results compare across versions (core issue): hover at a point; Lissajous
x = cx + ax sin(wx t), y = cy + ay sin(wy t), z = cz + vz t; spiral climb x = cx + r sin(w t),
y = cy + r (1 - cos(w t)), z = cz + vz t. Heading fixed (nautical degrees) or facing along the path.
"""

from __future__ import annotations

import numpy as np

from mjlander.config import Reference as ReferenceConfig
from mjlander.config import Scenario
from mjlander.core.contract import Ends, Observation, Setpoint, Task
from mjlander.core.geometry import nautical_to_yaw
from mjlander.sim.loop import BatchSim
from mjlander.sim.recording import BatchResult


class PathReference:
    """A configured path, the same for every simulation of a batch.

    Args:
      cfg: reference settings.
      nsim: number of simulations.
    """

    def __init__(self, cfg: ReferenceConfig, nsim: int):
        self.cfg = cfg
        self.nsim = nsim
        self._psi_fixed = float(nautical_to_yaw(cfg.heading_deg))
        self._last_psi = self._psi_fixed

    def point(self, t: float):
        """Position, velocity, acceleration at t, each (3,)."""
        c = self.cfg
        p0 = np.asarray(c.center, dtype=float)
        if c.kind == "hover":
            return p0, np.zeros(3), np.zeros(3)
        if c.kind == "lissajous":
            (ax, ay), (wx, wy) = c.amplitude, c.frequency
            p = p0 + [ax * np.sin(wx * t), ay * np.sin(wy * t), c.climb_rate * t]
            v = np.array([ax * wx * np.cos(wx * t), ay * wy * np.cos(wy * t), c.climb_rate])
            a = np.array([-ax * wx**2 * np.sin(wx * t), -ay * wy**2 * np.sin(wy * t), 0.0])
            return p, v, a
        r, w = c.radius, c.angular_rate
        p = p0 + [r * np.sin(w * t), r * (1.0 - np.cos(w * t)), c.climb_rate * t]
        v = np.array([r * w * np.cos(w * t), r * w * np.sin(w * t), c.climb_rate])
        a = np.array([-r * w**2 * np.sin(w * t), r * w**2 * np.cos(w * t), 0.0])
        return p, v, a

    def __call__(self, t: float) -> Setpoint:
        p, v, a = self.point(t)
        if self.cfg.heading_mode == "path" and np.hypot(v[0], v[1]) > 1e-6:
            self._last_psi = float(np.arctan2(v[1], v[0]))
            psi = self._last_psi
        elif self.cfg.heading_mode == "path":
            psi = self._last_psi
        else:
            psi = self._psi_fixed
        n = self.nsim
        return Setpoint(pos=np.broadcast_to(p, (n, 3)), vel=np.broadcast_to(v, (n, 3)),
                        acc=np.broadcast_to(a, (n, 3)), psi=np.full(n, psi))


class PathTask(Task):
    """Follow the scenario's reference path for the whole duration (Table 4 scenarios)."""

    def __init__(self, scenario: Scenario, nsim: int):
        self.reference = PathReference(scenario.reference, nsim)

    def setpoint(self, t: float, obs: Observation, ends: Ends) -> Setpoint:
        return self.reference(t)


def run_flight(scenario: Scenario, seeds, *, nthread: int | None = None,
               progress=None, overrides: dict | None = None,
               gains: dict | None = None, lean: bool = False) -> BatchResult:
    """Fly the scenario's reference path with nsim = len(seeds) simulations."""
    seeds = np.atleast_1d(seeds)
    sim = BatchSim(scenario, seeds, nthread=nthread, overrides=overrides, gains=gains)
    return sim.run(PathTask(scenario, len(seeds)), progress=progress, lean=lean)
