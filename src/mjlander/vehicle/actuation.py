"""Control allocation: body force/torque demands -> motor speeds and rudder deflections.

The mixer is the inverse of the paper's eq. (10) (its eq. 22). Three ways to handle motor limits:

* ``ideal``: the paper's, literally. The paper saturates only the controller's outputs (Table 2)
  and feeds u to the dynamics (eqs. 19-21): the motor speeds B^-1 u are applied as computed, with
  no [0, omega_max] clip (a negative speed is a negative thrust; MuJoCo's control range is off).
* ``clip``: each motor speed clipped to [0, omega_max] on its own, as a real ESC does (not in the
  paper). With J_psi = 0.01 kg m^2 and K_psi = 0.5 m a clipped motor injects a large yaw torque.
* ``desaturate`` (default, as PX4's mixer): roll and pitch are kept first (scaled down together
  only if their spread alone exceeds the motor range), then the collective thrust is shifted to
  fit, and yaw is given up first, added only as far as the remaining headroom allows.

Yaw is shared between the rotors' reaction torque and the rudders so that the total yaw torque is
K_r u_psi (eq. 21): the rudders take (K_r - 1) u_psi up to their deflection limit, the rotors the
rest. Each rudder's side force is lateral_force_ratio * T_i * delta / delta_max and it costs
thrust_loss * |delta / delta_max|^thrust_loss_exponent (2) of its propeller's thrust; the allocator
compensates the loss. These numbers are ours: the paper gives K_r as a constant without a value
and one CFD point (net thrust 96.2 % of gross at 15 deg, 200 rad/s).
The rudder gains and the thrust loss reach MuJoCo as actuator gain and gear, so they show in
``qfrc_actuator``; ``actuate`` writes them, the controls and the wind's drag into MuJoCo.
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Vehicle
from mjlander.config.schema import MIXERS
from mjlander.core.geometry import rownorm
from mjlander.core.jit import clip1, kernel, layout, max1, min1
from mjlander.vehicle import frame
from mjlander.vehicle.drag import drag
from mjlander.vehicle.frame import mixer_matrix  # noqa: F401 (eq. 10's B, here since issue 9)
from mjlander.vehicle.model import ROTOR_DIRECTIONS

CLIP, DESATURATE, IDEAL = range(3)   # MIXERS.index(controller.mixer)


def allocator_params(n: int):
    """The allocator's constants (Allocator.prm) for n rotors; the paper's 4 give the layout
    its kernels were first compiled for, field for field."""
    return layout(
        ("K", "f8"),               # thrust constant, N/(rad/s)
        ("omega_max", "f8"),       # rad/s
        ("k_r", "f8"),             # eq. (21)'s yaw gain
        ("delta_max", "f8"),       # rad, the rudders' deflection limit
        ("side", "f8"),            # the rudders' lateral force ratio (0: no rudders)
        ("loss", "f8"),            # the rudders' thrust loss at full deflection
        ("arm", "f8"),             # m, the rudders' mean radial arm
        ("Binv", "f8", (n, 4)),    # the inverse mixer (B's pseudo-inverse beyond 4 rotors)
        ("mode", "i8"),            # the mixer: MIXERS.index(controller.mixer)
        # last: where a field sits changes numba's code for the others (with this field after
        # "loss" the heavy vehicle's landings moved by 1 ulp from the first 0.14 s)
        ("loss_exponent", "f8"),   # the loss law: loss |delta / delta_max|^loss_exponent
    )


def allocation_layout(n: int, rudders: int):
    """Actuator commands for one control step, one row per simulation (Allocation.rows), for n
    rotors and that many rudders (4 and 4: the paper's frame; 0 without rudders)."""
    return layout(
        ("motor", "f8", (n,)),             # rad/s
        ("rudder", "f8", (rudders,)),      # rad
        ("thrust_gear", "f8"),             # N/(rad/s), K (1 - loss): the thrust actuators' z
        ("rudder_gain", "f8", (rudders,)),  # N/rad, side force per rad of deflection
        ("rotor_factor", "f8", (n,)),      # each rotor's thrust against free air (the wind's:
                                           # ground effect, inflow; 1 in the paper's model)
    )


# the paper's frame's
ALLOCATOR_PARAMS = allocator_params(4)
ALLOCATION = allocation_layout(4, 4)


class Allocation:
    """Actuator commands for one control step, all (nsim, ...), views of rows (ALLOCATION for
    the paper's frame; allocation_layout(n, rudders)), the array the allocator's kernel fills.

    Attributes:
      motor: motor speeds, rad/s, (nsim, n).
      rudder: rudder deflections, rad, (nsim, rudders).
      thrust_gear: K (1 - loss), N/(rad/s), (nsim,): the thrust actuators' gear z.
      rudder_gain: side force per rad of deflection, N/rad, (nsim, rudders).
    """

    def __init__(self, n: int, rotors: int = 4, rudders: int = 4):
        self.rows = np.zeros(n, allocation_layout(rotors, rudders))
        self.motor, self.rudder = self.rows["motor"], self.rows["rudder"]
        self.thrust_gear, self.rudder_gain = self.rows["thrust_gear"], self.rows["rudder_gain"]


class Allocator:
    """Batched allocation for one vehicle (any frame: mjlander.vehicle.frame).

    Args:
      vehicle: vehicle parameters.
      mixer: "desaturate", "clip" or "ideal" (MIXERS).
    """

    def __init__(self, vehicle: Vehicle, mixer: str = "desaturate"):
        if mixer not in MIXERS:
            raise ValueError(f"mixer must be one of {', '.join(MIXERS)}, got {mixer!r}")
        self.vehicle = vehicle
        self.mixer = mixer
        self.B = frame.mixer_matrix(vehicle)
        self.Binv = frame.inverse_mixer(vehicle)
        self.rotors = self.B.shape[1]
        self.rudders = self.rotors if frame.has_rudders(vehicle) else 0
        self.omega_max = vehicle.omega_max
        r = vehicle.rudder
        self.k_r = r.k_r
        self.delta_max = math.radians(r.max_deflection_deg) if self.rudders else 0.0
        self.side = r.lateral_force_ratio if self.rudders else 0.0
        self.loss = r.thrust_loss if self.rudders else 0.0
        # radial arm of each rudder's tangential force, m
        self.rudder_arm = vehicle.arm_length * rownorm(ROTOR_DIRECTIONS)
        self.prm = np.zeros(1, allocator_params(self.rotors))
        p = self.prm[0]
        p["K"], p["omega_max"], p["k_r"] = vehicle.thrust_constant, self.omega_max, self.k_r
        p["delta_max"], p["side"], p["loss"] = self.delta_max, self.side, self.loss
        p["loss_exponent"] = r.thrust_loss_exponent
        p["arm"], p["Binv"], p["mode"] = float(self.rudder_arm.mean()), self.Binv, \
            MIXERS.index(mixer)

    def mix(self, u: np.ndarray) -> np.ndarray:
        """Motor speeds (rad/s, (nsim, N)) for demands u = (u_z, u_theta, u_phi, u_psi), (nsim,
        4)."""
        u = np.ascontiguousarray(u, dtype=float)
        out = np.empty((len(u), self.rotors))
        _mix_rows(u, self.Binv, self.omega_max, MIXERS.index(self.mixer), out)
        return out

    def allocate(self, u: np.ndarray) -> Allocation:
        """Split demands between rotors and rudders.

        Args:
          u: (u_z N, u_theta N m, u_phi N m, u_psi N m), (nsim, 4), already saturated (Table 2).

        Returns:
          The actuator commands.
        """
        u = np.ascontiguousarray(u, dtype=float)
        out = self.allocation(len(u))
        allocate_rows(u, self.prm, out.rows)
        return out

    def allocation(self, n: int) -> Allocation:
        """An empty Allocation of n rows for this vehicle's rotors and rudders."""
        return Allocation(n, self.rotors, self.rudders)


@kernel
def _mix_rows(u, Bi, wmax, mode, out):
    for i in range(u.shape[0]):
        _mix(u[i], Bi, wmax, mode, out[i])


@kernel
def _mix(u, Bi, wmax, mode, out):
    """Motor speeds for one demand u (4,) into out (N,) by mixer mode (MIXERS): B^-1 u as it is
    (IDEAL), clipped per motor to [0, wmax] (CLIP), or the desaturating mixer (see module
    docstring); Bi (N, 4), its collective column uniform (frame.inverse_mixer)."""
    n = out.shape[0]
    if mode == IDEAL or mode == CLIP:
        for k in range(n):
            w = u[0] * Bi[k, 0] + u[1] * Bi[k, 1] + u[2] * Bi[k, 2] + u[3] * Bi[k, 3]
            out[k] = w if mode == IDEAL else clip1(w, 0.0, wmax)
        return
    c = u[0] * Bi[0, 0]                            # the collective (equal for every motor)
    rp = np.empty(n)
    rp_max, rp_min = -np.inf, np.inf
    for k in range(n):                             # roll/pitch part
        rp[k] = u[1] * Bi[k, 1] + u[2] * Bi[k, 2]
        rp_max, rp_min = max1(rp_max, rp[k]), min1(rp_min, rp[k])
    # 1. roll/pitch alone wider than the motor range: scale them down together (a positive
    # scale keeps which motor is highest and lowest, so the extremes scale exactly)
    scale = min1(1.0, wmax / max1(rp_max - rp_min, 1e-12))
    # 2. shift the collective so that collective + roll/pitch fits [0, wmax]
    c = clip1(c, -(rp_min * scale), wmax - rp_max * scale)
    # 3. add as much of the yaw as the headroom allows
    alpha = np.inf
    for k in range(n):
        base = c + rp[k] * scale
        yaw = u[3] * Bi[k, 3]
        if yaw > 0:
            room = (wmax - base) / yaw
        elif yaw < 0:
            room = -base / yaw
        else:
            room = np.inf
        alpha = min1(alpha, room)
    alpha = clip1(alpha, 0.0, 1.0)
    for k in range(n):
        out[k] = clip1(c + rp[k] * scale + alpha * (u[3] * Bi[k, 3]), 0.0, wmax)


@kernel
def _loss(loss, frac, exponent):
    """The thrust lost at deflection fraction frac: loss |frac|^exponent (for the default 2,
    loss * frac * frac, in that order: the results stay bit for bit what they were)."""
    return loss * frac * frac if exponent == 2.0 else loss * abs(frac) ** exponent


@kernel
def allocate_rows(u, params, out):
    """Allocator.allocate for every row of u into out (ALLOCATION rows); params:
    ALLOCATOR_PARAMS."""
    const = params[0]
    K, wmax, k_r = const.K, const.omega_max, const.k_r
    side, loss, arm = const.side, const.loss, const.arm
    Bi, mode = const.Binv, const.mode
    demand = np.empty(4)
    for i in range(u.shape[0]):
        o = out[i]
        u_psi = u[i, 3]
        tau = k_r * u_psi
        if side * arm > 0:
            # yaw torque at full deflection (N m) is side * arm * uz > 0
            frac = clip1((k_r - 1.0) * u_psi / (side * arm * max1(u[i, 0], 1e-9)), -1.0, 1.0)
        else:
            frac = 0.0
        keep = 1.0 - _loss(loss, frac, const.loss_exponent)   # net / gross thrust
        gross = u[i, 0] / keep
        tau_rudder = frac * side * arm * gross
        demand[0], demand[1], demand[2] = gross, u[i, 1] / keep, u[i, 2] / keep
        demand[3] = tau - tau_rudder
        _mix(demand, Bi, wmax, mode, o.motor)
        # the mixer may have moved the collective (desaturation): re-aim the rudders at the
        # planned torque with the thrust the rotors really give
        actual = 0.0
        for k in range(o.motor.shape[0]):
            actual += o.motor[k]
        actual = K * actual
        refit = tau_rudder / (side * arm * actual) if actual > 0 and side * arm > 0 else 0.0
        _rudders(o, clip1(0.0 if math.isnan(refit) else refit, -1.0, 1.0), const)


@kernel
def _rudders(o, frac, const):
    """The rudders at deflection fraction frac of delta_max into allocation row o (ALLOCATION),
    with the thrust they cost (the thrust actuators' gear) and their side force per rad at the
    row's rotor speeds; c: an ALLOCATOR_PARAMS row."""
    keep = 1.0 - _loss(const.loss, frac, const.loss_exponent)
    o.thrust_gear = const.K * keep
    for k in range(o.rudder.shape[0]):
        o.rudder[k] = frac * const.delta_max
        o.rudder_gain[k] = (const.side * const.K / const.delta_max) * o.motor[k] \
            if const.delta_max > 0 else 0.0


@kernel
def set_motors(motors, rows, params, out):
    """Rotor speeds and rudder deflection given directly (mjlander.envs' ``action: motors``)
    into out (ALLOCATION rows) for the simulations where rows (nsim,) is True: motors (nsim, 5)
    holds the four speeds rad/s (clipped to [0, omega_max]) and the rudders' deflection as a
    fraction of delta_max (clipped to [-1, 1]; absent without rudders: motors (nsim, N));
    params: ALLOCATOR_PARAMS."""
    const = params[0]
    n = out[0].motor.shape[0] if out.shape[0] else 0
    for i in range(motors.shape[0]):
        if rows[i]:
            o = out[i]
            for k in range(n):
                o.motor[k] = clip1(motors[i, k], 0.0, const.omega_max)
            _rudders(o, clip1(motors[i, n], -1.0, 1.0) if motors.shape[1] > n else 0.0,
                     const)


def actuator_ids(rotors: int, rudders: int):
    """Where the allocation goes in MuJoCo: the thrust and rudder actuator ids and the
    vehicle's body."""
    return layout(
        ("thrust", "i8", (rotors,)),
        ("rudder", "i8", (rudders,)),
        ("body", "i8"),
    )


ACTUATOR_IDS = actuator_ids(4, 4)


@kernel
def actuate(aprm, k_d, vel, air, ctrl, gear, gain, xfrc, ids, alloc, force):
    """The allocation alloc (ALLOCATION rows, allocate_rows'), the wind drag (k_d, the
    vehicle's velocity and the air's, m/s) into force N, and both written into MuJoCo's
    bound ctrl (nsim, nu), actuator_gear (nsim, nu, 6), actuator_gainprm (nsim, nu, 10) and
    xfrc_applied (nsim, nbody, 6) (ids: ACTUATOR_IDS): motor speeds and rudder angles as
    controls, the thrust actuators' gear z (thrust loss), the rudders' gain, the wind force on
    the body."""
    drag(k_d, vel, air, force)
    a = ids[0]
    for i in range(ctrl.shape[0]):
        o = alloc[i]
        for j in range(a.thrust.shape[0]):
            ctrl[i, a.thrust[j]] = o.motor[j]
            gear[i, a.thrust[j], 2] = o.thrust_gear * o.rotor_factor[j]
        for j in range(a.rudder.shape[0]):
            ctrl[i, a.rudder[j]] = o.rudder[j]
            gain[i, a.rudder[j], 0] = o.rudder_gain[j]
        for j in range(3):
            xfrc[i, a.body, j] = force[i, j]
