"""The paper's PID cascade (section 3.6.1, eqs. 22-34) with the saturations of Table 2.

Batched: every array has a leading simulation axis. Derivatives are finite differences of the
error computed from the filtered measurements, integrals are forward Euler sums, both at the
control period.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from mjlander.config import Controller, Vehicle
from mjlander.rotations import clip, wrap

# loop order of the gain arrays
LOOPS = ("z", "x", "y", "theta", "phi", "psi")
GRAVITY = 9.81  # m/s^2, MuJoCo's default


@dataclasses.dataclass(frozen=True)
class Limits:
    """Table 2 saturation limits."""

    max_tilt: float      # theta_d, phi_d, rad
    uz_max: float        # N, 4 K omega_max (min 0)
    u_rp_max: float      # N m, L K omega_max
    u_psi_max: float     # N m, 2 K K_psi omega_max

    @classmethod
    def of(cls, vehicle: Vehicle, max_tilt_deg: float) -> Limits:
        K, w = vehicle.thrust_constant, vehicle.omega_max
        return cls(max_tilt=math.radians(max_tilt_deg), uz_max=4 * K * w,
                   u_rp_max=vehicle.arm_length * K * w,
                   u_psi_max=2 * K * vehicle.torque_constant * w)


@dataclasses.dataclass
class Command:
    """One control step's outputs, all (nsim, ...).

    Attributes:
      u: saturated (u_z N, u_theta N m, u_phi N m, u_psi N m), (nsim, 4).
      angle_d: desired (theta_d, phi_d), rad, (nsim, 2).
      error: loop errors (z, x, y m; theta, phi, psi rad), (nsim, 6).
    """

    u: np.ndarray
    angle_d: np.ndarray
    error: np.ndarray


class CascadePID:
    """Position/attitude PID cascade of the paper.

    Args:
      cfg: controller settings (gains of Table 3, tilt limit).
      vehicle: vehicle, for the Table 2 limits.
      nsim: number of simulations.
      dt: control period, s.
    """

    def __init__(self, cfg: Controller, vehicle: Vehicle, nsim: int, dt: float):
        self.cfg = cfg
        self.dt = dt
        g = cfg.gains
        self.kp = np.array([getattr(g, n).kp for n in LOOPS])
        self.ki = np.array([getattr(g, n).ki for n in LOOPS])
        self.kd = np.array([getattr(g, n).kd for n in LOOPS])
        self.limits = Limits.of(vehicle, cfg.max_tilt_deg)
        self.mass = vehicle.mass
        self.integral = np.zeros((nsim, 6))
        self.prev = np.zeros((nsim, 6))
        self.started = False

    def _pid(self, e: np.ndarray, cols: slice) -> np.ndarray:
        i = self.integral[:, cols]
        i += e * self.dt
        if self.started:
            d = e - self.prev[:, cols]
            if cols.stop == 6:  # psi: the difference of wrapped errors, wrapped
                d[:, -1] = wrap(d[:, -1])
            d /= self.dt
        else:
            d = np.zeros_like(e)
        self.prev[:, cols] = e
        return self.kp[cols] * e + self.ki[cols] * i + self.kd[cols] * d

    def __call__(self, pos: np.ndarray, euler: np.ndarray, pos_d: np.ndarray,
                 psi_d: np.ndarray, acc_d: np.ndarray | None = None) -> Command:
        """Demands for one control step.

        Args:
          pos: measured position, m, world frame, (nsim, 3).
          euler: measured (theta, phi, psi), rad, (nsim, 3).
          pos_d: desired position, m, (nsim, 3).
          psi_d: desired yaw, rad, (nsim,).
          acc_d: desired acceleration, m/s^2, (nsim, 3); used when cfg.feedforward is on:
            m a_z is added to u_zb and a_x / g, a_y / g to u_x, u_y (small-angle tilt).
        """
        lim = self.limits
        theta, phi, psi = euler[:, 0], euler[:, 1], euler[:, 2]
        # position loops, eqs. (24), (26), (27): columns z, x, y
        e_pos = np.stack([pos_d[:, 2] - pos[:, 2], pos_d[:, 0] - pos[:, 0],
                          pos_d[:, 1] - pos[:, 1]], axis=1)
        out = self._pid(e_pos, slice(0, 3))
        u_zb, u_x, u_y = out[:, 0], out[:, 1], out[:, 2]
        if self.cfg.feedforward and acc_d is not None:
            u_zb = u_zb + self.mass * acc_d[:, 2]
            u_x = u_x + acc_d[:, 0] / GRAVITY
            u_y = u_y + acc_d[:, 1] / GRAVITY
        # tilt compensation, eq. (25)
        u_z = u_zb / np.maximum(np.cos(theta) * np.cos(phi), 0.1)
        u_z = clip(u_z, 0.0, lim.uz_max)
        # desired angles, eqs. (28)-(29), saturated at +-pi/4 (Table 2)
        c, s = np.cos(psi), np.sin(psi)
        theta_d = clip(u_x * c + u_y * s, -lim.max_tilt, lim.max_tilt)
        phi_d = clip(u_x * s - u_y * c, -lim.max_tilt, lim.max_tilt)
        # attitude loops, eqs. (30)-(34)
        e_att = np.stack([theta_d - theta, phi_d - phi, wrap(psi_d - psi)], axis=1)
        att = self._pid(e_att, slice(3, 6))
        self.started = True
        u_theta = clip(att[:, 0], -lim.u_rp_max, lim.u_rp_max)
        u_phi = clip(att[:, 1], -lim.u_rp_max, lim.u_rp_max)
        u_psi = clip(att[:, 2], -lim.u_psi_max, lim.u_psi_max)
        u = np.stack([u_z, u_theta, u_phi, u_psi], axis=1)
        return Command(u=u, angle_d=np.stack([theta_d, phi_d], axis=1),
                       error=np.concatenate([e_pos, e_att], axis=1))
