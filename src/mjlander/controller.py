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
ZXY = [2, 0, 1]   # world axes of the position loops, in LOOPS order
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


class DisturbanceObserver:
    """Luenberger observer of the external acceleration acting on the vehicle, per world axis.

    Model: p' = v, v' = a_thrust + d, d' = 0, where a_thrust = (u_z / m) z_b(theta, phi, psi) -
    g e_z is the acceleration the commanded thrust gives at the measured attitude and d the
    unknown rest (wind and drag, m/s^2). The measurement is the filtered position. The observer's
    three poles sit at -omega_o (gains 3 omega_o, 3 omega_o^2, omega_o^3), integrated by forward
    Euler at the control period; the estimate is bounded to +-d_max per axis.

    Args:
      omega: observer bandwidth omega_o, rad/s.
      mass: vehicle mass, kg.
      nsim: number of simulations.
      dt: control period, s.
      d_max: bound of the estimate, m/s^2.
    """

    def __init__(self, omega: float, mass: float, nsim: int, dt: float, d_max: float = GRAVITY):
        self.l1, self.l2, self.l3 = 3.0 * omega, 3.0 * omega ** 2, omega ** 3
        self.mass, self.dt, self.d_max = mass, dt, d_max
        self.p = None
        self.v = np.zeros((nsim, 3))
        self.d = np.zeros((nsim, 3))
        self.a = np.zeros((nsim, 3))     # thrust acceleration held over the last period

    def update(self, pos: np.ndarray) -> np.ndarray:
        """Advance by one control period with the measured position pos (m, (nsim, 3)); returns
        the disturbance estimate, m/s^2, (nsim, 3)."""
        if self.p is None:
            self.p = np.array(pos, dtype=float)
            return self.d
        dt = self.dt
        e = pos - self.p
        self.p += dt * (self.v + self.l1 * e)
        self.v += dt * (self.a + self.d + self.l2 * e)
        self.d = clip(self.d + (dt * self.l3) * e, -self.d_max, self.d_max)
        return self.d

    def thrust(self, u_z: np.ndarray, euler: np.ndarray) -> None:
        """Set the thrust acceleration for the coming period from u_z (N, (nsim,)) and the
        measured (theta, phi, psi) (rad, (nsim, 3)), eqs. (11)-(13)."""
        theta, phi, psi = euler[:, 0], euler[:, 1], euler[:, 2]
        cphi, sphi, st, sp, cp = np.cos(phi), np.sin(phi), np.sin(theta), np.sin(psi), np.cos(psi)
        f = u_z / self.mass
        self.a[:, 0] = f * (cphi * st * cp + sphi * sp)
        self.a[:, 1] = f * (cphi * st * sp - sphi * cp)
        self.a[:, 2] = f * (cphi * np.cos(theta)) - GRAVITY


class CascadePID:
    """Position/attitude PID cascade of the paper, with optional improvements.

    With every option off (the ``paper`` profile) this is eqs. (22)-(34): derivative on the error,
    no feed-forward, free integrators. Options (Controller config):
      gravity_feedforward: m g added to u_zb, so the integrator need not hold the weight.
      feedforward: the reference's acceleration into the tilt (a / g) and thrust (m a_z), and,
        with derivative_on_measurement, its velocity into the derivative term.
      derivative_on_measurement: D acts on -dy/dt (plus the reference velocity), not de/dt: no
        kick when the reference jumps.
      derivative_filter: omega_f of a first-order filter on the derivative, rad/s (0: off).
      anti_windup: an integrator stops while its loop's output is saturated the same way.
      filter_reference: the position reference (and its velocity) passes through the same
        first-order filter as the position measurement, so that the filter's lag (1 / omega_c,
        77 ms at 13 rad/s) cancels instead of leaving the vehicle v / omega_c behind its path.

    Args:
      cfg: controller settings (gains of Table 3, tilt limit, options).
      vehicle: vehicle, for the Table 2 limits.
      nsim: number of simulations.
      dt: control period, s.
      gains: optional per-simulation gains, {"kp"|"ki"|"kd": (nsim, 6)} in LOOPS order.
      translation_cutoff: the position filter's omega_c, rad/s, scalar or (nsim, 1), for
        filter_reference.
    """

    def __init__(self, cfg: Controller, vehicle: Vehicle, nsim: int, dt: float,
                 gains: dict | None = None, translation_cutoff=None):
        self.cfg = cfg
        self.dt = dt
        g = cfg.gains
        self.kp = np.array([getattr(g, n).kp for n in LOOPS])
        self.ki = np.array([getattr(g, n).ki for n in LOOPS])
        self.kd = np.array([getattr(g, n).kd for n in LOOPS])
        if gains:
            self.kp = np.asarray(gains.get("kp", self.kp))
            self.ki = np.asarray(gains.get("ki", self.ki))
            self.kd = np.asarray(gains.get("kd", self.kd))
        self.limits = Limits.of(vehicle, cfg.max_tilt_deg)
        lim = self.limits
        self._att_max = np.array([lim.u_rp_max, lim.u_rp_max, lim.u_psi_max])
        self.mass = vehicle.mass
        self.integral = np.zeros((nsim, 6))
        self.prev = np.zeros((nsim, 6))
        self.prev_y = np.zeros((nsim, 6))
        self.dfilt = np.zeros((nsim, 6))
        self.started = False
        self.dom = cfg.derivative_on_measurement
        self.ref_filter = None
        if cfg.filter_reference:
            from mjlander.sensors import LowPass

            wc = 13.0 if translation_cutoff is None else translation_cutoff
            self.ref_filter = LowPass(wc, dt)
            self.vel_filter = LowPass(wc, dt)
        self.a_d = 1.0 - np.exp(-cfg.derivative_filter * dt) if cfg.derivative_filter > 0 else None
        self.observer = None
        if cfg.disturbance_observer > 0:
            self.observer = DisturbanceObserver(cfg.disturbance_observer, vehicle.mass, nsim, dt)
            # the observer is the x, y integral action: their integrators, which wind up over
            # a long approach (errors of metres for minutes), are switched off
            self.ki = np.array(self.ki, dtype=float)
            self.ki[..., 1:3] = 0.0

    def _pid(self, e: np.ndarray, y: np.ndarray, cols: slice,
             vref: np.ndarray | None = None) -> np.ndarray:
        i = self.integral[:, cols]
        i += e * self.dt
        if not self.started:
            d = np.zeros_like(e)
        elif self.dom:
            d = y - self.prev_y[:, cols]
            if cols.stop == 6:
                d[:, -1] = wrap(d[:, -1])
            d /= -self.dt
            if vref is not None:
                d += vref
        else:
            d = e - self.prev[:, cols]
            if cols.stop == 6:  # psi: the difference of wrapped errors, wrapped
                d[:, -1] = wrap(d[:, -1])
            d /= self.dt
        self.prev[:, cols] = e
        self.prev_y[:, cols] = y
        if self.a_d is not None:
            f = self.dfilt[:, cols]
            f += self.a_d * (d - f) if self.started else d - f
            d = f.copy()
        return self.kp[..., cols] * e + self.ki[..., cols] * i + self.kd[..., cols] * d

    def _unwind(self, col: int, e: np.ndarray, saturated: np.ndarray) -> None:
        """Undo this step's integration where the loop's output is saturated by its error."""
        self.integral[:, col] -= np.where(saturated, e * self.dt, 0.0)

    def __call__(self, pos: np.ndarray, euler: np.ndarray, pos_d: np.ndarray,
                 psi_d: np.ndarray, acc_d: np.ndarray | None = None,
                 vel_d: np.ndarray | None = None) -> Command:
        """Demands for one control step.

        Args:
          pos: measured position, m, world frame, (nsim, 3).
          euler: measured (theta, phi, psi), rad, (nsim, 3).
          pos_d: desired position, m, (nsim, 3).
          psi_d: desired yaw, rad, (nsim,).
          acc_d: desired acceleration, m/s^2, (nsim, 3), for cfg.feedforward.
          vel_d: desired velocity, m/s, (nsim, 3), for cfg.feedforward with
            derivative_on_measurement.
        """
        cfg = self.cfg
        lim = self.limits
        if self.ref_filter is not None:
            pos_d = self.ref_filter(pos_d)
            if vel_d is not None:
                vel_d = self.vel_filter(vel_d)
        theta, phi, psi = euler[:, 0], euler[:, 1], euler[:, 2]
        # position loops, eqs. (24), (26), (27): columns z, x, y
        y_pos = pos[:, ZXY]
        e_pos = pos_d[:, ZXY] - y_pos
        vref = vel_d[:, ZXY] if (cfg.feedforward and vel_d is not None) else None
        out = self._pid(e_pos, y_pos, slice(0, 3), vref)
        u_zb, u_x, u_y = out[:, 0], out[:, 1], out[:, 2]
        if cfg.gravity_feedforward:
            u_zb = u_zb + self.mass * GRAVITY
        if cfg.feedforward and acc_d is not None:
            u_zb = u_zb + self.mass * acc_d[:, 2]
            u_x = u_x + acc_d[:, 0] / GRAVITY
            u_y = u_y + acc_d[:, 1] / GRAVITY
        if self.observer is not None:
            dist = self.observer.update(pos)
            u_zb = u_zb - self.mass * dist[:, 2]
            u_x = u_x - dist[:, 0] / GRAVITY
            u_y = u_y - dist[:, 1] / GRAVITY
        # tilt compensation, eq. (25)
        u_z_raw = u_zb / np.maximum(np.cos(theta) * np.cos(phi), 0.1)
        u_z = clip(u_z_raw, 0.0, lim.uz_max)
        # desired angles, eqs. (28)-(29), saturated at +-pi/4 (Table 2)
        c, s = np.cos(psi), np.sin(psi)
        theta_raw, phi_raw = u_x * c + u_y * s, u_x * s - u_y * c
        theta_d = clip(theta_raw, -lim.max_tilt, lim.max_tilt)
        phi_d = clip(phi_raw, -lim.max_tilt, lim.max_tilt)
        # attitude loops, eqs. (30)-(34)
        e_att = np.empty_like(euler)
        e_att[:, 0] = theta_d - theta
        e_att[:, 1] = phi_d - phi
        e_att[:, 2] = wrap(psi_d - psi)
        aref = None
        if cfg.feedforward and self.dom:
            # the desired attitude's rate into the derivative term (finite difference)
            ad = np.stack([theta_d, phi_d, psi_d], axis=1)
            if self.started:
                aref = ad - self.prev_att_d
                aref[:, 2] = wrap(aref[:, 2])
                aref /= self.dt
            self.prev_att_d = ad
        att = self._pid(e_att, euler, slice(3, 6), aref)
        self.started = True
        u = np.empty((len(u_z), 4))
        u[:, 0] = u_z
        u[:, 1:] = clip(att, -self._att_max, self._att_max)
        if cfg.anti_windup:
            e = e_pos[:, 0]
            self._unwind(0, e, ((u_z_raw >= lim.uz_max) & (e > 0)) | ((u_z_raw <= 0) & (e < 0)))
            tilted = (np.abs(theta_raw) > lim.max_tilt) | (np.abs(phi_raw) > lim.max_tilt)
            self._unwind(1, e_pos[:, 1], tilted)
            self._unwind(2, e_pos[:, 2], tilted)
            for col, raw, m in ((3, att[:, 0], lim.u_rp_max), (4, att[:, 1], lim.u_rp_max),
                                (5, att[:, 2], lim.u_psi_max)):
                ec = e_att[:, col - 3]
                self._unwind(col, ec, (np.abs(raw) > m) & (raw * ec > 0))
        if self.observer is not None:
            self.observer.thrust(u_z, euler)
        angle_d = np.empty((len(u_z), 2))
        angle_d[:, 0], angle_d[:, 1] = theta_d, phi_d
        return Command(u=u, angle_d=angle_d, error=np.concatenate([e_pos, e_att], axis=1))
