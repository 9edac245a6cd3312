"""Ship model (paper section 3.5): a point moving on a heading at a speed, turning at a rate,
heaving sinusoidally. Batched over simulations; speed and turn rate may change during a run.

World frame x north, y west, z up (m). Heading h is nautical (deg clockwise from north); the
deck's yaw about +z is psi = -h. A positive turn rate turns clockwise seen from above (to
starboard).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from mjlander.jit import kernel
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

    @classmethod
    def empty(cls, n: int) -> ShipState:
        """Zeroed state of n simulations (a buffer for Ship.state(out=))."""
        return cls(pos=np.zeros((n, 3)), vel=np.zeros((n, 3)), acc=np.zeros((n, 3)),
                   yaw=np.zeros(n), yaw_rate=np.zeros(n))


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

    def state(self, out: ShipState | None = None) -> ShipState:
        """The deck's kinematics now; into out (overwritten) if given, else a new ShipState."""
        out = ShipState.empty(len(self.yaw)) if out is None else out
        _state(self.xy, self.yaw, self.speed, self.turn, self.deck_height, self.amp, self.freq,
               self.phase, self.t, out.pos, out.vel, out.acc, out.yaw, out.yaw_rate)
        return out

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
        _advance(self.xy, self.yaw, self.speed, self.turn, dt)
        self.t += dt


@kernel
def _state(xy, yaw, speed, turn, deck_height, amp, freq, phase, t, pos, vel, acc, yaw_out,
           rate_out):
    """Ship.state into pos, vel, acc (nsim, 3), yaw_out and rate_out (nsim,): the spot on its
    track, heaving (Ship.heave)."""
    for i in range(xy.shape[0]):
        yaw_out[i], rate_out[i] = yaw[i], turn[i]
        c, s = math.cos(yaw[i]), math.sin(yaw[i])
        arg = freq[i] * t + phase[i]
        sa = math.sin(arg)
        pos[i, 0], pos[i, 1], pos[i, 2] = xy[i, 0], xy[i, 1], deck_height[i] + amp[i] * sa
        vel[i, 0], vel[i, 1] = speed[i] * c, speed[i] * s
        vel[i, 2] = amp[i] * freq[i] * math.cos(arg)
        vt = speed[i] * turn[i]
        acc[i, 0], acc[i, 1], acc[i, 2] = -vt * s, vt * c, -amp[i] * freq[i] ** 2 * sa


@kernel
def _advance(xy, yaw, speed, turn, dt):
    """Ship.advance's arc, in place on xy (nsim, 2) and yaw (nsim,)."""
    for i in range(xy.shape[0]):
        w = turn[i]
        yaw1 = yaw[i] + w * dt
        if abs(w) < 1e-9:
            dx = speed[i] * math.cos(yaw[i]) * dt
            dy = speed[i] * math.sin(yaw[i]) * dt
        else:
            dx = speed[i] / w * (math.sin(yaw1) - math.sin(yaw[i]))
            dy = speed[i] / w * (math.cos(yaw[i]) - math.cos(yaw1))
        xy[i, 0] += dx
        xy[i, 1] += dy
        yaw[i] = yaw1
