"""Noisy, filtered sensing (paper section 2.4, Table 5).

Position and Euler angles come from MuJoCo's true state; white Gaussian noise of the configured
variance is added, sampled and held every sample time, and each channel then passes a first-order
low-pass filter omega_c / (s + omega_c), discretised exactly at the control period.
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Sensors
from mjlander.rng import BlockStream
from mjlander.rotations import quat_to_euler, wrap


class LowPass:
    """First-order low-pass omega_c / (s + omega_c) on (nsim, dim) signals, exact ZOH form.

    y_k = y_{k-1} + a (x_k - y_{k-1}) with a = 1 - exp(-omega_c dt): the sampled step response is
    1 - exp(-omega_c t), so the time constant is 1 / omega_c. The first sample initialises y.

    Args:
      cutoff: omega_c, rad/s, scalar or broadcastable to (nsim, dim).
      dt: sample period, s.
      angular: columns that are angles: their innovation is wrapped to [-pi, pi).
    """

    def __init__(self, cutoff, dt: float, *, angular=None):
        cutoff = np.asarray(cutoff, dtype=float)
        if np.any(cutoff <= 0):
            raise ValueError(f"cutoff must be > 0 rad/s, got {cutoff}")
        self.a = 1.0 - np.exp(-cutoff * dt)
        self.angular = angular
        self.y = None

    def reset(self) -> None:
        self.y = None

    def __call__(self, x: np.ndarray) -> np.ndarray:
        if self.y is None:
            self.y = np.array(x, dtype=float)
            return self.y.copy()
        d = x - self.y
        if self.angular is not None:
            d[..., self.angular] = wrap(d[..., self.angular])
        self.y += self.a * d
        if self.angular is not None:
            self.y[..., self.angular] = wrap(self.y[..., self.angular])
        return self.y.copy()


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
        self._stream = BlockStream(seeds, purpose, dim)
        self._next = 0.0
        self.value = np.zeros((len(np.atleast_1d(seeds)), dim))

    def __call__(self, t: float) -> np.ndarray:
        # a new sample at every multiple of sample_time (tolerant of float drift)
        while t >= self._next - 1e-9:
            self.value = self.std * self._stream.next()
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
        self.pos_filter = LowPass(wt, dt)
        self.ang_filter = LowPass(wr, dt, angular=[2])

    def measure(self, t: float, pos: np.ndarray, quat: np.ndarray):
        """Filtered measurements.

        Args:
          t: time, s.
          pos: true position, world frame, m, (nsim, 3).
          quat: true attitude, w x y z, (nsim, 4).

        Returns:
          pos_f: filtered position, m, (nsim, 3); euler_f: filtered (theta, phi, psi), rad, (nsim, 3).
        """
        euler = quat_to_euler(quat)
        if self.cfg.noise:
            pos = pos + self.pos_noise(t)
            euler = euler + self.ang_noise(t)
            euler[:, 2] = wrap(euler[:, 2])
        return self.pos_filter(pos), self.ang_filter(euler)
