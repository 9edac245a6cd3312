"""Noisy, filtered sensing (paper section 2.4, Table 5).

Position and Euler angles come from MuJoCo's true state; white Gaussian noise of the configured
variance is added, sampled and held every sample time, and each channel then passes a first-order
low-pass filter omega_c / (s + omega_c), discretised exactly at the control period.
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Sensors
from mjlander.core.filters import LowPass, lowpass1
from mjlander.core.geometry import euler1
from mjlander.core.jit import kernel, wrap1
from mjlander.core.rng import BlockStream


@kernel
def _measure(pos, quat, pos_noise, ang_noise, noise, y_pos, y_ang, a_pos, a_ang, started):
    """Sensing of SensorSuite.measure, in place on the filter states y_pos, y_ang (nsim, 3)."""
    for i in range(pos.shape[0]):
        th, ph, ps = euler1(quat[i, 0], quat[i, 1], quat[i, 2], quat[i, 3])
        e = (th, ph, ps)
        for j in range(3):
            p = pos[i, j]
            ang = e[j]
            if noise:
                p = p + pos_noise[i, j]
                ang = ang + ang_noise[i, j]
                if j == 2:
                    ang = wrap1(ang)
            if started:
                y_pos[i, j] = lowpass1(y_pos[i, j], p, a_pos[i], False)
                y_ang[i, j] = lowpass1(y_ang[i, j], ang, a_ang[i], j == 2)   # psi wraps
            else:
                y_pos[i, j], y_ang[i, j] = p, ang


class HeldNoise:
    """Gaussian noise of a given variance, drawn every sample time and held in between.

    Args:
      seeds: per-simulation seeds, (nsim,).
      purpose: rng stream name.
      dim: channels.
      variance: per-channel variance (unit^2).
      sample_time: s.
    """

    def __init__(self, seeds, purpose: str, dim: int, variance: float, sample_time: float):
        self.std = math.sqrt(variance)
        self.sample_time = sample_time
        # the draws scaled by std as each block is drawn (std * x, as it was per sample)
        self._stream = BlockStream(seeds, purpose, dim, scale=self.std)
        self._next = 0.0
        self.value = np.zeros((len(np.atleast_1d(seeds)), dim))

    def __call__(self, t: float) -> np.ndarray:
        """The sample held at t, (nsim, dim) (valid until the next sample)."""
        # a new sample at every multiple of sample_time (tolerant of float drift)
        while t >= self._next - 1e-9:
            self.value = self._stream.next()
            self._next += self.sample_time
        return self.value


class SensorSuite:
    """True state -> measured, filtered position (m) and Euler angles (rad).

    Args:
      cfg: sensor settings.
      seeds: per-simulation seeds, (nsim,).
      dt: control period, s (the filters' sample time).
      translation_cutoff, rotation_cutoff: per-simulation omega_c, rad/s, (nsim, 1); default cfg's.
    """

    def __init__(self, cfg: Sensors, seeds, dt: float, *, translation_cutoff=None,
                 rotation_cutoff=None):
        self.cfg = cfg
        self.pos_noise = HeldNoise(seeds, "position_noise", 3, cfg.position_variance,
                                   cfg.position_sample_time)
        self.ang_noise = HeldNoise(seeds, "angle_noise", 3, cfg.angle_variance,
                                   cfg.angle_sample_time)
        wt = cfg.translation_cutoff if translation_cutoff is None else translation_cutoff
        wr = cfg.rotation_cutoff if rotation_cutoff is None else rotation_cutoff
        n = len(np.atleast_1d(seeds))
        # the filters of LowPass (position; angles with psi wrapped), fused into one kernel
        self._a_pos = np.ascontiguousarray(
            np.broadcast_to(LowPass(wt, dt).a.reshape(-1), (n,)), dtype=float)
        self._a_ang = np.ascontiguousarray(
            np.broadcast_to(LowPass(wr, dt).a.reshape(-1), (n,)), dtype=float)
        self._y_pos = self._y_ang = None
        self._zero = np.zeros((n, 3))

    def measure(self, t: float, pos: np.ndarray, quat: np.ndarray):
        """Filtered measurements.

        Args:
          t: time, s.
          pos: true position, world frame, m, (nsim, 3).
          quat: true attitude, w x y z, (nsim, 4).

        Returns:
          pos_f: filtered position, m, (nsim, 3); euler_f: filtered (theta, phi, psi), rad, (nsim,
          3).
        """
        noise = self.cfg.noise
        pn = self.pos_noise(t) if noise else self._zero
        an = self.ang_noise(t) if noise else self._zero
        started = self._y_pos is not None
        if not started:
            n = len(pos)
            self._y_pos, self._y_ang = np.empty((n, 3)), np.empty((n, 3))
        _measure(pos, quat, pn, an, noise, self._y_pos, self._y_ang, self._a_pos, self._a_ang,
                 started)
        return self._y_pos.copy(), self._y_ang.copy()
