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
from mjlander.core.jit import clip1, entry, kernel, layout, max1, wrap1
from mjlander.vehicle import frame
from mjlander.vehicle.observer import (
    DisturbanceObserver,
    TorqueObserver,
    observer_thrust,
    observer_update,
    torque_observer_input,
)
from mjlander.vehicle.pid import anti_windup, filter_reference, pid3

# loop order of the gain arrays
LOOPS = ("z", "x", "y", "theta", "phi", "psi")
ZXY = (2, 0, 1)   # world axes of the position loops, in LOOPS order
NLOOPS = len(LOOPS)
# eq. (25) divides by cos(theta) cos(phi): floored here so that a tumbling vehicle's thrust
# demand stays finite (the Table 2 saturation clips it in any case)
TILT_COMPENSATION_FLOOR = 0.1

# the cascade's per-simulation state (CascadePID.state), one row per simulation
CONTROLLER_STATE = layout(
    ("integral", "f8", (NLOOPS,)),     # the loops' error integrals (LOOPS order)
    ("prev", "f8", (NLOOPS,)),         # last errors
    ("prev_y", "f8", (NLOOPS,)),       # last measurements
    ("dfilt", "f8", (NLOOPS,)),        # filtered derivatives
    ("prev_att_d", "f8", (3,)),        # last desired (theta, phi, psi), rad
    ("ref_y", "f8", (3,)),             # filtered reference position, m (filter_reference)
    ("vel_y", "f8", (3,)),             # filtered reference velocity, m/s
    ("a_ref", "f8"),                   # the reference filter's gain, 1 - exp(-omega_c dt)
    ("kp", "f8", (NLOOPS,)),           # gains as flown (per simulation: the tuner's search)
    ("ki", "f8", (NLOOPS,)),
    ("kd", "f8", (NLOOPS,)),
    ("observer", "f8", (4, 3)),        # DisturbanceObserver's (p, v, d, a), one row per axis
    # the position loops' demand for the attitude loops (CascadePID.outer): u_z N (tilt-
    # compensated, saturated), theta_d, phi_d, psi_d rad; and u_z, theta, phi before saturation
    ("demand", "f8", (4,)),
    ("raw", "f8", (3,)),
    ("torque_observer", "f8", (4, 3)),   # TorqueObserver's (p, v, d, a): theta, phi, unused
)

# the attitude loops' demand vector (CONTROLLER_STATE.demand, CascadePID.demand, the
# environments' thrust_attitude action): its components by name. A vector rather than four
# fields: an outside driver sends the attitude loops a whole (nsim, 4) array (Override.attitude)
DEMAND_U_Z, DEMAND_THETA, DEMAND_PHI, DEMAND_PSI = 0, 1, 2, 3   # N, rad, rad, rad

# the cascade's constants and options (CascadePID.prm)
CONTROLLER_PARAMS = layout(
    ("dt", "f8"),                      # s, control period
    ("mass", "f8"),                    # kg
    ("gravity", "f8"),                 # m/s^2, from the model
    ("a_d", "f8"),                     # the derivative filter's gain
    ("max_tilt", "f8"),                # rad, Table 2
    ("uz_max", "f8"),                  # N
    ("u_rp_max", "f8"),                # N m
    ("u_psi_max", "f8"),               # N m
    ("l1", "f8"), ("l2", "f8"), ("l3", "f8"),   # the observer's gains
    ("d_max", "f8"),                   # m/s^2, the observer's bound
    ("feedforward", "?"),
    ("gravity_feedforward", "?"),
    ("derivative_on_measurement", "?"),
    ("derivative_filter", "?"),
    ("anti_windup", "?"),
    ("filter_reference", "?"),
    ("observer", "?"),
    ("torque_observer", "?"),
    ("t1", "f8"), ("t2", "f8"), ("t3", "f8"),   # the torque observer's gains
    ("t_max", "f8"),                   # rad/s^2, its bound
    ("j_theta", "f8"), ("j_phi", "f8"),   # kg m^2
    ("t_lag", "f8"),                   # the motors' lag over a period, 1 - exp(-dt / tau)
    ("rate_limit", "f8"),              # rad/s, attitude_rate_limit (0: none)
    ("tilt_feedforward", "?"),         # feedforward into x, y and the attitude (not z alone)
)


@dataclasses.dataclass(frozen=True)
class Limits:
    """Table 2 saturation limits."""

    max_tilt: float      # theta_d, phi_d, rad
    uz_max: float        # N, 4 K omega_max (min 0)
    u_rp_max: float      # N m, L K omega_max
    u_psi_max: float     # N m, 2 K K_psi omega_max

    @classmethod
    def of(cls, vehicle: Vehicle, max_tilt_deg: float) -> Limits:
        """Table 2's for the paper's frame; for another (vehicle.frame) the same bounds of what
        its rotors give at [0, omega_max]: every rotor full (u_z), the rotors on one side of an
        axis full and the rest stopped (u_theta, u_phi: the smaller axis'), the rotors of one
        spin full (u_psi)."""
        K, w = vehicle.thrust_constant, vehicle.omega_max
        if frame.is_paper(vehicle):
            return cls(max_tilt=math.radians(max_tilt_deg), uz_max=4 * K * w,
                       u_rp_max=vehicle.arm_length * K * w,
                       u_psi_max=2 * K * vehicle.torque_constant * w)
        B = frame.mixer_matrix(vehicle) * w
        return cls(max_tilt=math.radians(max_tilt_deg), uz_max=float(B[0].sum()),
                   u_rp_max=float(min(np.clip(B[1], 0, None).sum(),
                                      np.clip(B[2], 0, None).sum())),
                   u_psi_max=float(np.clip(B[3], 0, None).sum()))


# one control step's outputs, one row per simulation (Command.rows)
COMMAND = layout(
    ("u", "f8", (4,)),
    ("angle_d", "f8", (2,)),
    ("error", "f8", (NLOOPS,)),
)


class Command:
    """One control step's outputs, all (nsim, ...), views of rows (COMMAND), the array the
    cascade's kernel fills.

    Attributes:
      u: saturated (u_z N, u_theta N m, u_phi N m, u_psi N m), (nsim, 4).
      angle_d: desired (theta_d, phi_d), rad, (nsim, 2).
      error: loop errors (z, x, y m; theta, phi, psi rad), (nsim, 6).
    """

    def __init__(self, n: int):
        self.rows = np.zeros(n, COMMAND)
        self.u, self.angle_d, self.error = self.rows["u"], self.rows["angle_d"], \
            self.rows["error"]


class CascadePID:
    """Position/attitude PID cascade of the paper, with optional improvements.

    With every option off (the ``paper`` profile) this is eqs. (22)-(34): derivative on the error,
    no feed-forward, free integrators. Options (Controller config):
      gravity_feedforward: m g added to u_zb, so the integrator need not hold the weight.
      feedforward: the reference's acceleration into the tilt (a / g) and thrust (m a_z), and,
        with derivative_on_measurement, its velocity into the derivative term; tilt_feedforward
        false keeps only the vertical part (z's acceleration and velocity), no attitude
        demand's rate either.
      derivative_on_measurement: D acts on -dy/dt (plus the reference velocity), not de/dt: no
        kick when the reference jumps.
      derivative_filter: omega_f of a first-order filter on the derivative, rad/s (0: off).
      anti_windup: an integrator stops while its loop's output is saturated the same way.
      filter_reference: the position reference (and its velocity) passes through the same
        first-order filter as the position measurement, so that the filter's lag (1 / omega_c,
        77 ms at 13 rad/s) cancels instead of leaving the vehicle v / omega_c behind its path.
      torque_observer: omega_o of an observer of the external angular acceleration about the
        pitch and roll axes (mjlander.vehicle.observer.TorqueObserver), J d subtracted from u_theta,
        u_phi: a steady torque (the airwake's rotor-to-rotor gradient) leaves no steady error.
      attitude_rate_limit: bound, rad/s, on the attitude demand's rate fed forward (feedforward
        with derivative_on_measurement): a demand that jumps to the tilt limit in one period
        (the approach's start) kicks the loop with kd x rate otherwise.

    Args:
      cfg: controller settings (gains of Table 3, tilt limit, options).
      vehicle: vehicle, for the Table 2 limits.
      nsim: number of simulations.
      dt: control period, s.
      gains: optional per-simulation gains, {"kp"|"ki"|"kd": (nsim, 6)} in LOOPS order.
      translation_cutoff: the position filter's omega_c, rad/s, scalar or (nsim, 1), for
        filter_reference.
      gravity: m/s^2, the model's (mjlander.vehicle.model.gravity).
    """

    def __init__(self, cfg: Controller, vehicle: Vehicle, nsim: int, dt: float,
                 gains: dict | None = None, translation_cutoff=None, *, gravity: float):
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
        # the per-simulation state and gains, one row per simulation (CONTROLLER_STATE); the
        # named attributes are views of its fields
        self.state = np.zeros(nsim, CONTROLLER_STATE)
        for name in CONTROLLER_STATE.names:
            setattr(self, name if name in _PUBLIC_STATE else "_" + name, self.state[name])
        self.started = False
        self._cmd = Command(nsim)   # inner's outputs
        self._outer_entry = self._inner_entry = None   # kernels' entries (same_types)
        self.dom = cfg.derivative_on_measurement
        # filter_reference: the reference position and velocity through LowPass(omega_c)
        wc = 13.0 if translation_cutoff is None else translation_cutoff
        self._a_ref[:] = (1.0 - np.exp(-np.asarray(wc, dtype=float) * dt)).reshape(-1)
        a_d = 1.0 - math.exp(-cfg.derivative_filter * dt) if cfg.derivative_filter > 0 else 0.0
        omega = cfg.disturbance_observer
        self.observer = (DisturbanceObserver(omega, vehicle.mass, nsim, dt, gravity=gravity)
                         if omega > 0 else None)
        if self.observer is not None:
            # the observer is the x, y integral action: their integrators, which wind up over
            # a long approach (errors of metres for minutes), are switched off
            self.ki = np.array(self.ki, dtype=float)
            self.ki[..., 1:3] = 0.0
            self.observer.state = self._observer   # the observer's rows live in self.state
        ob = self.observer or DisturbanceObserver(0.0, vehicle.mass, nsim, dt, gravity=gravity)
        self._kp[:], self._ki[:], self._kd[:] = self.kp, self.ki, self.kd
        self.prm = np.zeros(1, CONTROLLER_PARAMS)
        p = self.prm[0]
        p["dt"], p["mass"], p["gravity"], p["a_d"] = dt, vehicle.mass, gravity, a_d
        p["max_tilt"], p["uz_max"] = lim.max_tilt, lim.uz_max
        p["u_rp_max"], p["u_psi_max"] = lim.u_rp_max, lim.u_psi_max
        p["l1"], p["l2"], p["l3"], p["d_max"] = ob.l1, ob.l2, ob.l3, ob.d_max
        p["feedforward"], p["gravity_feedforward"] = cfg.feedforward, cfg.gravity_feedforward
        p["derivative_on_measurement"] = self.dom
        p["derivative_filter"] = cfg.derivative_filter > 0
        p["anti_windup"], p["filter_reference"] = cfg.anti_windup, cfg.filter_reference
        p["observer"] = self.observer is not None
        tob = TorqueObserver(cfg.torque_observer, vehicle.inertia,
                             min(cfg.torque_observer_limit or lim.u_rp_max, lim.u_rp_max),
                             vehicle.motor_time_constant, dt)
        p["torque_observer"] = cfg.torque_observer > 0
        p["t1"], p["t2"], p["t3"], p["t_max"] = tob.l1, tob.l2, tob.l3, tob.d_max
        p["j_theta"], p["j_phi"], p["t_lag"] = tob.j_theta, tob.j_phi, tob.lag
        p["rate_limit"] = cfg.attitude_rate_limit
        p["tilt_feedforward"] = cfg.tilt_feedforward
        self._zero3 = np.zeros((nsim, 3))

    def attitude_gains(self) -> tuple[np.ndarray, np.ndarray]:
        """The theta and phi loops' (kp, kd) per simulation, each (nsim, 2), as flown."""
        return (np.ascontiguousarray(self._kp[:, 3:5]), np.ascontiguousarray(self._kd[:, 3:5]))

    def __call__(self, pos: np.ndarray, euler: np.ndarray, pos_d: np.ndarray,
                 psi_d: np.ndarray, acc_d: np.ndarray | None = None,
                 vel_d: np.ndarray | None = None) -> Command:
        """Demands for one control step: the position loops (outer) then the attitude loops
        (inner) on their demand.

        Args:
          pos: measured position, m, world frame, (nsim, 3).
          euler: measured (theta, phi, psi), rad, (nsim, 3).
          pos_d: desired position, m, (nsim, 3).
          psi_d: desired yaw, rad, (nsim,).
          acc_d: desired acceleration, m/s^2, (nsim, 3), for cfg.feedforward.
          vel_d: desired velocity, m/s, (nsim, 3), for cfg.feedforward with
            derivative_on_measurement.
        """
        self.outer(pos, euler, pos_d, psi_d, acc_d, vel_d)
        return self.inner(euler)

    def outer(self, pos: np.ndarray, euler: np.ndarray, pos_d: np.ndarray, psi_d: np.ndarray,
              acc_d: np.ndarray | None = None, vel_d: np.ndarray | None = None, *,
              same_types: bool = False) -> None:
        """The position loops, eqs. (24)-(29) (arguments as __call__): their demand for the
        attitude loops goes into ``self.demand`` (nsim, 4): u_z N, theta_d, phi_d, psi_d rad.
        same_types: the arguments have the types of the last such call (the loop's, with a
        task's Setpoint of the same arrays): its compiled version is called directly
        (core.jit.entry)."""
        n = len(pos)
        has_acc, has_vel = acc_d is not None, vel_d is not None
        z3 = self._zero3
        c = np.asarray
        psi_d = psi_d if np.shape(psi_d) == (n,) else np.broadcast_to(psi_d, (n,))
        args = (c(pos, float), c(euler, float), c(pos_d, float), c(psi_d, float),
                c(acc_d, float) if has_acc else z3, c(vel_d, float) if has_vel else z3,
                has_acc, has_vel, self.state, self.prm, self.started)
        if same_types and self._outer_entry is not None:
            self._outer_entry(*args)
            return
        _outer(*args)
        self._outer_entry = entry(_outer) if same_types else None

    def inner(self, euler: np.ndarray, demand: np.ndarray | None = None, *,
              same_types: bool = False) -> Command:
        """The attitude loops, eqs. (30)-(34), on demand (nsim, 4: u_z N, theta_d, phi_d,
        psi_d rad; default the position loops' ``self.demand``; an outside driver such as
        mjlander.envs passes its own). u_z is clipped to [0, uz_max], the angles to the tilt
        limit, as the position loops' are. The Command returned is the controller's own,
        overwritten by the next call (a new one cost a tenth of the Python of a control step
        for one simulation). same_types: as outer's."""
        cmd = self._cmd   # every field of every row written by _inner
        d = self.demand if demand is None else np.asarray(demand, float)
        args = (np.asarray(euler, float), d, self.state, self.prm, self.started, cmd.rows)
        if same_types and self._inner_entry is not None:
            self._inner_entry(*args)
        else:
            _inner(*args)
            self._inner_entry = entry(_inner) if same_types else None
        self.started = True
        return cmd


# the state fields that are public attributes of CascadePID (the rest: _name)
_PUBLIC_STATE = ("integral", "prev", "prev_y", "dfilt", "prev_att_d", "demand")


@kernel
def _outer(pos, euler, pos_d, psi_d, acc_d, vel_d, has_acc, has_vel, state, params, started):
    """CascadePID.outer for every simulation: state (CONTROLLER_STATE, (nsim,)) is updated in
    place (its demand and raw fields), params (CONTROLLER_PARAMS, (1,)) holds the constants."""
    const = params[0]
    ff, dt, mass, g = const.feedforward, const.dt, const.mass, const.gravity
    tff = ff and const.tilt_feedforward
    max_tilt, uz_max = const.max_tilt, const.uz_max
    e = np.empty(6)
    yv = np.empty(6)
    vref = np.zeros(6)
    out = np.empty(6)
    pd = np.empty(3)
    vd = np.empty(3)
    for i in range(pos.shape[0]):
        row = state[i]
        for j in range(3):
            pd[j], vd[j] = pos_d[i, j], vel_d[i, j]
        if const.filter_reference:
            filter_reference(row, pd, vd, started)
        theta, phi, psi = euler[i, 0], euler[i, 1], euler[i, 2]
        # position loops, eqs. (24), (26), (27): columns z, x, y of world axes 2, 0, 1
        for k in range(3):
            ax = ZXY[k]
            yv[k] = pos[i, ax]
            e[k] = pd[ax] - yv[k]
            vref[k] = vd[ax] if (ff and has_vel and (k == 0 or tff)) else 0.0
        pid3(row, 0, e, yv, vref, ff and has_vel, started, const, out)
        u_zb, u_x, u_y = out[0], out[1], out[2]
        if const.gravity_feedforward:
            u_zb = u_zb + mass * g
        if ff and has_acc:
            u_zb = u_zb + mass * acc_d[i, 2]
            if tff:
                u_x = u_x + acc_d[i, 0] / g
                u_y = u_y + acc_d[i, 1] / g
        if const.observer:
            observer_update(row.observer, pos[i], started, dt, const.l1, const.l2, const.l3,
                            const.d_max)
            u_zb = u_zb - mass * row.observer[2, 2]
            u_x = u_x - row.observer[2, 0] / g
            u_y = u_y - row.observer[2, 1] / g
        # tilt compensation, eq. (25)
        u_z_raw = u_zb / max1(math.cos(theta) * math.cos(phi), TILT_COMPENSATION_FLOOR)
        # desired angles, eqs. (28)-(29), saturated at +-pi/4 (Table 2)
        cs, sn = math.cos(psi), math.sin(psi)
        theta_raw, phi_raw = u_x * cs + u_y * sn, u_x * sn - u_y * cs
        row.raw[0], row.raw[1], row.raw[2] = u_z_raw, theta_raw, phi_raw
        row.demand[DEMAND_U_Z] = clip1(u_z_raw, 0.0, uz_max)
        row.demand[DEMAND_THETA] = clip1(theta_raw, -max_tilt, max_tilt)
        row.demand[DEMAND_PHI] = clip1(phi_raw, -max_tilt, max_tilt)
        row.demand[DEMAND_PSI] = psi_d[i]


@kernel
def _inner(euler, demand, state, params, started, cmd):
    """CascadePID.inner for every simulation on demand (nsim, 4): state (CONTROLLER_STATE rows)
    updated in place, the outputs into cmd (COMMAND rows)."""
    const = params[0]
    ff, dom = const.feedforward, const.derivative_on_measurement
    dt, mass, g = const.dt, const.mass, const.gravity
    max_tilt, uz_max = const.max_tilt, const.uz_max
    u_rp_max, u_psi_max = const.u_rp_max, const.u_psi_max
    e = np.empty(6)
    yv = np.empty(6)
    vref = np.zeros(6)
    out = np.empty(6)
    att = np.zeros(3)
    for i in range(euler.shape[0]):
        row = state[i]
        theta, phi, psi = euler[i, 0], euler[i, 1], euler[i, 2]
        u_z = clip1(demand[i, DEMAND_U_Z], 0.0, uz_max)
        theta_d = clip1(demand[i, DEMAND_THETA], -max_tilt, max_tilt)
        phi_d = clip1(demand[i, DEMAND_PHI], -max_tilt, max_tilt)
        psi_d = demand[i, DEMAND_PSI]
        for k in range(3):
            e[k] = row.prev[k]   # the position loops' errors of this step (pid3 keeps them)
        # attitude loops, eqs. (30)-(34)
        # the yaw error the shorter way round, eqs. (33)-(34)
        e[3], e[4], e[5] = theta_d - theta, phi_d - phi, wrap1(psi_d - psi)
        yv[3], yv[4], yv[5] = theta, phi, psi
        has_aref = ff and dom and started and const.tilt_feedforward
        if ff and dom:
            # the desired attitude's rate into the derivative term (finite difference)
            if started:
                vref[3] = (theta_d - row.prev_att_d[0]) / dt
                vref[4] = (phi_d - row.prev_att_d[1]) / dt
                vref[5] = wrap1(psi_d - row.prev_att_d[2]) / dt
                if const.rate_limit > 0.0:   # attitude_rate_limit: a demand's jump is no rate
                    for k in range(3, 6):
                        vref[k] = clip1(vref[k], -const.rate_limit, const.rate_limit)
            row.prev_att_d[0], row.prev_att_d[1], row.prev_att_d[2] = theta_d, phi_d, psi_d
        pid3(row, 3, e, yv, vref, has_aref, started, const, out)
        if const.torque_observer:
            # the external angular acceleration cancelled (TorqueObserver)
            t = row.torque_observer
            att[0], att[1] = theta, phi
            observer_update(t, att, started, dt, const.t1, const.t2, const.t3, const.t_max)
            out[3] = out[3] - const.j_theta * t[2, 0]
            out[4] = out[4] - const.j_phi * t[2, 1]
        o = cmd[i]
        o.u[0] = u_z
        o.u[1] = clip1(out[3], -u_rp_max, u_rp_max)
        o.u[2] = clip1(out[4], -u_rp_max, u_rp_max)
        o.u[3] = clip1(out[5], -u_psi_max, u_psi_max)
        if const.anti_windup:
            anti_windup(row, const, e, out, row.raw[0], row.raw[1], row.raw[2])
        if const.observer:
            observer_thrust(row.observer, u_z, theta, phi, psi, mass, g)
        if const.torque_observer:
            torque_observer_input(row.torque_observer, o.u[1], o.u[2], const.j_theta, const.j_phi,
                                  const.t_lag)
        o.angle_d[0], o.angle_d[1] = theta_d, phi_d
        for k in range(6):
            o.error[k] = e[k]
