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
from mjlander.jit import clip1, kernel, max1, wrap1
from mjlander.sensors import lowpass1

# loop order of the gain arrays
LOOPS = ("z", "x", "y", "theta", "phi", "psi")
ZXY = (2, 0, 1)   # world axes of the position loops, in LOOPS order
GRAVITY = 9.81  # m/s^2, MuJoCo's default
# columns of CascadePID's per-simulation state (CascadePID._state), by attribute name
STATE = dict(integral=slice(0, 6), prev=slice(6, 12), prev_y=slice(12, 18),
             dfilt=slice(18, 24), prev_att_d=slice(24, 27), _ref_y=slice(27, 30),
             _vel_y=slice(30, 33), _a_ref=33, _kp=slice(34, 40), _ki=slice(40, 46),
             _kd=slice(46, 52))
STATE_COLUMNS = 52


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
        # per simulation: position p m, velocity v m/s, estimate d m/s^2 and the thrust
        # acceleration a m/s^2 held over the last period, (nsim, 4, 3)
        self.state = np.zeros((nsim, 4, 3))
        self.started = False

    p = property(lambda self: self.state[:, 0])
    v = property(lambda self: self.state[:, 1])
    d = property(lambda self: self.state[:, 2])
    a = property(lambda self: self.state[:, 3])

    def update(self, pos: np.ndarray) -> np.ndarray:
        """Advance by one control period with the measured position pos (m, (nsim, 3)); returns
        the disturbance estimate, m/s^2, (nsim, 3)."""
        pos = np.ascontiguousarray(pos, dtype=float)
        for i in range(len(pos)):   # standalone use (the controller's kernel calls it per row)
            _observer_update(self.state, i, pos, self.started, self.dt, self.l1, self.l2,
                             self.l3, self.d_max)
        self.started = True
        return self.d.copy()

    def thrust(self, u_z: np.ndarray, euler: np.ndarray) -> None:
        """Set the thrust acceleration for the coming period from u_z (N, (nsim,)) and the
        measured (theta, phi, psi) (rad, (nsim, 3)), eqs. (11)-(13)."""
        for i in range(len(u_z)):
            _observer_thrust(self.state, i, u_z[i], euler[i, 0], euler[i, 1], euler[i, 2],
                             self.mass)


@kernel
def _observer_update(obs, i, pos, started, dt, l1, l2, l3, d_max):
    """DisturbanceObserver.update for simulation i (the first call only takes the position)."""
    for j in range(3):
        if started:
            ej = pos[i, j] - obs[i, 0, j]
            obs[i, 0, j] = obs[i, 0, j] + dt * (obs[i, 1, j] + l1 * ej)
            obs[i, 1, j] = obs[i, 1, j] + dt * (obs[i, 3, j] + obs[i, 2, j] + l2 * ej)
            obs[i, 2, j] = clip1(obs[i, 2, j] + (dt * l3) * ej, -d_max, d_max)
        else:
            obs[i, 0, j] = pos[i, j]


@kernel
def _observer_thrust(obs, i, u_z, theta, phi, psi, mass):
    """DisturbanceObserver.thrust for simulation i."""
    cphi, sphi, st, sp, cp = (math.cos(phi), math.sin(phi), math.sin(theta), math.sin(psi),
                              math.cos(psi))
    f = u_z / mass
    obs[i, 3, 0] = f * (cphi * st * cp + sphi * sp)
    obs[i, 3, 1] = f * (cphi * st * sp - sphi * cp)
    obs[i, 3, 2] = f * (cphi * math.cos(theta)) - GRAVITY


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
        self.mass = vehicle.mass
        # the per-simulation state and gains, one row per simulation (columns STATE); the
        # named attributes are views of its columns
        self._state = np.zeros((nsim, STATE_COLUMNS))
        for name, cols in STATE.items():
            setattr(self, name, self._state[:, cols])
        self.started = False
        self.dom = cfg.derivative_on_measurement
        # filter_reference: the reference position and velocity through LowPass(omega_c)
        wc = 13.0 if translation_cutoff is None else translation_cutoff
        self._a_ref[:] = (1.0 - np.exp(-np.asarray(wc, dtype=float) * dt)).reshape(-1)
        a_d = 1.0 - math.exp(-cfg.derivative_filter * dt) if cfg.derivative_filter > 0 else 0.0
        omega = cfg.disturbance_observer
        self.observer = DisturbanceObserver(omega, vehicle.mass, nsim, dt) if omega > 0 else None
        if self.observer is not None:
            # the observer is the x, y integral action: their integrators, which wind up over
            # a long approach (errors of metres for minutes), are switched off
            self.ki = np.array(self.ki, dtype=float)
            self.ki[..., 1:3] = 0.0
        ob = self.observer or DisturbanceObserver(0.0, vehicle.mass, nsim, dt)
        self._obs = ob.state
        self._kp[:], self._ki[:], self._kd[:] = self.kp, self.ki, self.kd
        self._opts = np.array([cfg.feedforward, cfg.gravity_feedforward, self.dom,
                               cfg.derivative_filter > 0, cfg.anti_windup, cfg.filter_reference,
                               self.observer is not None])
        self._prm = np.array([dt, vehicle.mass, a_d, lim.max_tilt, lim.uz_max, lim.u_rp_max,
                              lim.u_psi_max, ob.l1, ob.l2, ob.l3, ob.d_max])
        self._zero3 = np.zeros((nsim, 3))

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
        n = len(pos)
        has_acc, has_vel = acc_d is not None, vel_d is not None
        z3 = self._zero3
        u, angle_d, error = np.empty((n, 4)), np.empty((n, 2)), np.empty((n, 6))
        c = np.ascontiguousarray
        psi_d = psi_d if np.shape(psi_d) == (n,) else np.broadcast_to(psi_d, (n,))
        _cascade(c(pos, float), c(euler, float), c(pos_d, float),
                 c(psi_d, float), c(acc_d, float) if has_acc else z3,
                 c(vel_d, float) if has_vel else z3, has_acc, has_vel, self._state, self._obs,
                 self._opts, self._prm, self.started, u, angle_d, error)
        self.started = True
        return Command(u=u, angle_d=angle_d, error=error)


@kernel
def _cascade(pos, euler, pos_d, psi_d, acc_d, vel_d, has_acc, has_vel, st, obs, opts, prm,
             started, u_out, angle_out, err_out):
    """CascadePID.__call__ for every simulation; state arrays are updated in place.

    opts: (feedforward, gravity_feedforward, derivative_on_measurement, derivative filter on,
    anti_windup, filter_reference, observer on); prm: (dt s, mass kg, a_d, max_tilt rad,
    uz_max N, u_rp_max N m, u_psi_max N m, l1, l2, l3, d_max m/s^2); obs: the observer's
    (p, v, d, a) per simulation, (nsim, 4, 3).
    """
    integral, prev, prev_y, dfilt = st[:, 0:6], st[:, 6:12], st[:, 12:18], st[:, 18:24]
    prev_att_d, ref_y, vel_y, a_ref = st[:, 24:27], st[:, 27:30], st[:, 30:33], st[:, 33]
    kp, ki, kd = st[:, 34:40], st[:, 40:46], st[:, 46:52]
    ff, gff, dom, dfil, aw, fref, observe = (opts[0], opts[1], opts[2], opts[3], opts[4],
                                             opts[5], opts[6])
    dt, mass, a_d, max_tilt = prm[0], prm[1], prm[2], prm[3]
    uz_max, u_rp_max, u_psi_max = prm[4], prm[5], prm[6]
    l1, l2, l3, d_max = prm[7], prm[8], prm[9], prm[10]
    e = np.empty(6)
    yv = np.empty(6)
    vref = np.zeros(6)
    out = np.empty(6)
    pd = np.empty(3)
    vd = np.empty(3)
    for i in range(pos.shape[0]):
        for j in range(3):
            pd[j], vd[j] = pos_d[i, j], vel_d[i, j]
        if fref:
            for j in range(3):
                if started:
                    ref_y[i, j] = lowpass1(ref_y[i, j], pd[j], a_ref[i], False)
                    vel_y[i, j] = lowpass1(vel_y[i, j], vd[j], a_ref[i], False)
                else:
                    ref_y[i, j], vel_y[i, j] = pd[j], vd[j]
                pd[j], vd[j] = ref_y[i, j], vel_y[i, j]
        theta, phi, psi = euler[i, 0], euler[i, 1], euler[i, 2]
        # position loops, eqs. (24), (26), (27): columns z, x, y of world axes 2, 0, 1
        for c in range(3):
            ax = ZXY[c]
            yv[c] = pos[i, ax]
            e[c] = pd[ax] - yv[c]
            vref[c] = vd[ax] if (ff and has_vel) else 0.0
        _pid(i, 0, e, yv, vref, ff and has_vel, kp, ki, kd, integral, prev, prev_y, dfilt,
             started, dom, dfil, a_d, dt, out)
        u_zb, u_x, u_y = out[0], out[1], out[2]
        if gff:
            u_zb = u_zb + mass * GRAVITY
        if ff and has_acc:
            u_zb = u_zb + mass * acc_d[i, 2]
            u_x = u_x + acc_d[i, 0] / GRAVITY
            u_y = u_y + acc_d[i, 1] / GRAVITY
        if observe:
            _observer_update(obs, i, pos, started, dt, l1, l2, l3, d_max)
            u_zb = u_zb - mass * obs[i, 2, 2]
            u_x = u_x - obs[i, 2, 0] / GRAVITY
            u_y = u_y - obs[i, 2, 1] / GRAVITY
        # tilt compensation, eq. (25)
        u_z_raw = u_zb / max1(math.cos(theta) * math.cos(phi), 0.1)
        u_z = clip1(u_z_raw, 0.0, uz_max)
        # desired angles, eqs. (28)-(29), saturated at +-pi/4 (Table 2)
        cs, sn = math.cos(psi), math.sin(psi)
        theta_raw, phi_raw = u_x * cs + u_y * sn, u_x * sn - u_y * cs
        theta_d = clip1(theta_raw, -max_tilt, max_tilt)
        phi_d = clip1(phi_raw, -max_tilt, max_tilt)
        # attitude loops, eqs. (30)-(34)
        e[3], e[4], e[5] = theta_d - theta, phi_d - phi, wrap1(psi_d[i] - psi)
        yv[3], yv[4], yv[5] = theta, phi, psi
        has_aref = ff and dom and started
        if ff and dom:
            # the desired attitude's rate into the derivative term (finite difference)
            if started:
                vref[3] = (theta_d - prev_att_d[i, 0]) / dt
                vref[4] = (phi_d - prev_att_d[i, 1]) / dt
                vref[5] = wrap1(psi_d[i] - prev_att_d[i, 2]) / dt
            prev_att_d[i, 0], prev_att_d[i, 1], prev_att_d[i, 2] = theta_d, phi_d, psi_d[i]
        _pid(i, 3, e, yv, vref, has_aref, kp, ki, kd, integral, prev, prev_y, dfilt,
             started, dom, dfil, a_d, dt, out)
        u_out[i, 0] = u_z
        u_out[i, 1] = clip1(out[3], -u_rp_max, u_rp_max)
        u_out[i, 2] = clip1(out[4], -u_rp_max, u_rp_max)
        u_out[i, 3] = clip1(out[5], -u_psi_max, u_psi_max)
        if aw:
            # an integrator's step is undone where its loop's output is saturated by its error
            ez = e[0]
            if ((u_z_raw >= uz_max) and (ez > 0)) or ((u_z_raw <= 0) and (ez < 0)):
                integral[i, 0] -= ez * dt
            if abs(theta_raw) > max_tilt or abs(phi_raw) > max_tilt:
                integral[i, 1] -= e[1] * dt
                integral[i, 2] -= e[2] * dt
            for c in range(3, 6):
                m = u_psi_max if c == 5 else u_rp_max
                if abs(out[c]) > m and out[c] * e[c] > 0:
                    integral[i, c] -= e[c] * dt
        if observe:
            _observer_thrust(obs, i, u_z, theta, phi, psi, mass)
        angle_out[i, 0], angle_out[i, 1] = theta_d, phi_d
        for c in range(6):
            err_out[i, c] = e[c]


@kernel
def _pid(i, c0, e, y, vref, has_vref, kp, ki, kd, integral, prev, prev_y, dfilt, started, dom,
         dfil, a_d, dt, out):
    """Three PID loops, columns c0..c0+2 of simulation i (derivative on the error or on the
    measurement, optionally filtered); the last attitude column (psi) differences wrapped."""
    for c in range(c0, c0 + 3):
        integral[i, c] += e[c] * dt
        if not started:
            d = 0.0
        elif dom:
            d = y[c] - prev_y[i, c]
            if c == 5:
                d = wrap1(d)
            d = d / -dt
            if has_vref:
                d = d + vref[c]
        else:
            d = e[c] - prev[i, c]
            if c == 5:   # psi: the difference of wrapped errors, wrapped
                d = wrap1(d)
            d = d / dt
        prev[i, c] = e[c]
        prev_y[i, c] = y[c]
        if dfil:
            f = dfilt[i, c]
            f = f + (a_d * (d - f) if started else d - f)
            dfilt[i, c] = f
            d = f
        out[c] = kp[i, c] * e[c] + ki[i, c] * integral[i, c] + kd[i, c] * d
