"""Disturbance observers: the external acceleration on the vehicle (wind, drag) estimated from
the filtered position and the commanded thrust, per world axis (controller option
disturbance_observer); and the external angular acceleration about the pitch and roll axes (the
airwake's rotor-to-rotor gradient, an uneven ground effect) from the filtered attitude and the
commanded torques of eqs. (19)-(20) (controller option torque_observer). Both are the same
third-order observer, observer_update."""

from __future__ import annotations

import math

import numpy as np

from mjlander.core.jit import clip1, kernel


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
      gravity: m/s^2, the model's (mjlander.vehicle.model.gravity).
      d_max: bound of the estimate, m/s^2 (default: gravity).
    """

    def __init__(self, omega: float, mass: float, nsim: int, dt: float, *, gravity: float,
                 d_max: float | None = None):
        self.l1, self.l2, self.l3 = 3.0 * omega, 3.0 * omega ** 2, omega ** 3
        self.mass, self.dt, self.gravity = mass, dt, gravity
        self.d_max = gravity if d_max is None else d_max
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
            observer_update(self.state[i], pos[i], self.started, self.dt, self.l1, self.l2,
                             self.l3, self.d_max)
        self.started = True
        return self.d.copy()

    def thrust(self, u_z: np.ndarray, euler: np.ndarray) -> None:
        """Set the thrust acceleration for the coming period from u_z (N, (nsim,)) and the
        measured (theta, phi, psi) (rad, (nsim, 3)), eqs. (11)-(13)."""
        for i in range(len(u_z)):
            observer_thrust(self.state[i], u_z[i], euler[i, 0], euler[i, 1], euler[i, 2],
                             self.mass, self.gravity)


@kernel
def observer_update(o, pos, started, dt, l1, l2, l3, d_max):
    """DisturbanceObserver.update of one simulation's state o (4, 3) with its measured
    position pos (3,) (the first call only takes the position)."""
    for j in range(3):
        if started:
            ej = pos[j] - o[0, j]
            o[0, j] = o[0, j] + dt * (o[1, j] + l1 * ej)
            o[1, j] = o[1, j] + dt * (o[3, j] + o[2, j] + l2 * ej)
            o[2, j] = clip1(o[2, j] + (dt * l3) * ej, -d_max, d_max)
        else:
            o[0, j] = pos[j]


@kernel
def observer_thrust(o, u_z, theta, phi, psi, mass, gravity):
    """DisturbanceObserver.thrust of one simulation's state o (4, 3)."""
    cphi, sphi, state, sp, cp = (math.cos(phi), math.sin(phi), math.sin(theta), math.sin(psi),
                              math.cos(psi))
    f = u_z / mass
    o[3, 0] = f * (cphi * state * cp + sphi * sp)
    o[3, 1] = f * (cphi * state * sp - sphi * cp)
    o[3, 2] = f * (cphi * math.cos(theta)) - gravity


class TorqueObserver:
    """The gains and bounds of the attitude's disturbance observer (controller.torque_observer).

    Model, eqs. (19)-(20) with an unknown angular acceleration d: theta'' = u_theta / J_theta +
    d_theta, phi'' = u_phi / J_phi + d_phi, the commanded torques seen through the motors' lag
    (first order, vehicle.motor_time_constant) and the measurement the filtered angle. The
    observer (observer_update: poles at -omega_o) runs on the cascade's rows; the attitude loops
    subtract J d from their torque (CascadePID.inner), so a steady torque leaves no steady
    attitude error. The estimate is bounded by limit / J: by default what the rotors can
    cancel, u_rp_max; the envelope scenarios bound it near the largest torque the airwake's
    gradient gives, because in a large transient (the heavy vehicle's start in a 50 m/s true
    wind, tilted 35-45 deg) the small-angle model's error is read as a torque of 10-30 N m, and
    cancelling it tumbled that vehicle.

    Args:
      omega: observer bandwidth omega_o, rad/s.
      inertia: (J_phi, J_theta, J_psi) = the vehicle's (I_xx, I_yy, I_zz), kg m^2.
      limit: N m, the bound on J d (the Table 2 torque limit u_rp_max or less).
      motor_time_constant: s (0: no lag).
      dt: control period, s.
    """

    def __init__(self, omega: float, inertia, limit: float, motor_time_constant: float,
                 dt: float):
        self.l1, self.l2, self.l3 = 3.0 * omega, 3.0 * omega ** 2, omega ** 3
        self.j_theta, self.j_phi = float(inertia[1]), float(inertia[0])
        self.d_max = limit / max(self.j_theta, self.j_phi)
        tau = motor_time_constant
        self.lag = 1.0 - math.exp(-dt / tau) if tau > 0 else 1.0


@kernel
def torque_observer_input(o, u_theta, u_phi, j_theta, j_phi, lag):
    """The angular acceleration the commanded torques (N m) give over the coming period, into
    the observer's state o (4, 3; columns theta, phi, unused), through the motors' lag (lag =
    1 - exp(-dt / tau), 1 without one)."""
    o[3, 0] = o[3, 0] + lag * (u_theta / j_theta - o[3, 0])
    o[3, 1] = o[3, 1] + lag * (u_phi / j_phi - o[3, 1])
