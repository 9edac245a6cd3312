"""Ship model (paper section 3.5): a point moving on a heading at a speed, turning at a rate,
heaving sinusoidally. Batched over simulations; speed and turn rate may change during a run.

World frame x north, y west, z up (m). Heading h is nautical (deg clockwise from north); the
deck's yaw about +z is psi = -h. A positive turn rate turns clockwise seen from above (to
starboard).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from mjlander.rotations import nautical_to_yaw


@dataclasses.dataclass
class ShipState:
    """Deck kinematics at one instant, all (nsim, ...).

    pos: landing spot position, m, (nsim, 3); vel: m/s, (nsim, 3); acc: m/s^2, (nsim, 3);
    yaw: rad, (nsim,); yaw_rate: rad/s, (nsim,).
    """

    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray
    yaw: np.ndarray
    yaw_rate: np.ndarray


class Ship:
    """Batched ship motion.

    Args:
      start: initial horizontal position (x, y), m, (nsim, 2).
      heading_deg: initial nautical heading, deg, (nsim,).
      speed: m/s, (nsim,).
      turn_rate_deg: deg/s, clockwise positive, (nsim,).
      deck_height: mean deck height, m, (nsim,).
      wave_amplitude: m, (nsim,); wave_frequency: rad/s, (nsim,); wave_phase: rad, (nsim,).
      changes: optional schedule of (time s, speed m/s or None, turn rate deg/s or None), applied
        to every simulation when time is reached.
    """

    def __init__(self, start, heading_deg, speed, turn_rate_deg, deck_height, wave_amplitude,
                 wave_frequency, wave_phase, changes=()):
        self.xy = np.array(start, dtype=float).reshape(-1, 2)
        n = len(self.xy)

        def col(v):
            return np.broadcast_to(np.asarray(v, dtype=float), (n,)).copy()

        self.yaw = col(nautical_to_yaw(np.asarray(heading_deg, dtype=float)))
        self.speed = col(speed)
        self.turn = -np.radians(col(turn_rate_deg))   # yaw rate, rad/s (clockwise = -psi)
        self.deck_height = col(deck_height)
        self.amp, self.freq, self.phase = col(wave_amplitude), col(wave_frequency), col(wave_phase)
        self.changes = sorted(changes, key=lambda c: c[0])
        self._next_change = 0
        self.t = 0.0

    def heave(self, t: float):
        """Deck height z (m), its rate (m/s) and acceleration (m/s^2) at t, each (nsim,)."""
        arg = self.freq * t + self.phase
        z = self.deck_height + self.amp * np.sin(arg)
        return z, self.amp * self.freq * np.cos(arg), -self.amp * self.freq ** 2 * np.sin(arg)

    def state(self) -> ShipState:
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        z, zd, zdd = self.heave(self.t)
        n = len(self.yaw)
        pos, vel, acc = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
        pos[:, :2], pos[:, 2] = self.xy, z
        vel[:, 0], vel[:, 1], vel[:, 2] = self.speed * c, self.speed * s, zd
        vt = self.speed * self.turn
        acc[:, 0], acc[:, 1], acc[:, 2] = -vt * s, vt * c, zdd
        return ShipState(pos=pos, vel=vel, acc=acc, yaw=self.yaw.copy(),
                         yaw_rate=self.turn.copy())

    def advance(self, dt: float) -> None:
        """Move the ship on by dt seconds, exactly along its arc."""
        while self._next_change < len(self.changes) and \
                self.changes[self._next_change][0] <= self.t + 1e-9:
            _, v, r = self.changes[self._next_change]
            if v is not None:
                self.speed[:] = v
            if r is not None:
                self.turn[:] = -np.radians(r)
            self._next_change += 1
        w = self.turn
        yaw1 = self.yaw + w * dt
        small = np.abs(w) < 1e-9
        ws = np.where(small, 1.0, w)
        dx = np.where(small, self.speed * np.cos(self.yaw) * dt,
                      self.speed / ws * (np.sin(yaw1) - np.sin(self.yaw)))
        dy = np.where(small, self.speed * np.sin(self.yaw) * dt,
                      self.speed / ws * (np.cos(self.yaw) - np.cos(yaw1)))
        self.xy[:, 0] += dx
        self.xy[:, 1] += dy
        self.yaw = yaw1
        self.t += dt
