"""What an agent sees and does in mjlander's environments, and what it is paid: the documented
observation and action vectors, their units and normalisation, the shaped reward.

Actions (all in [-1, 1], float64):

  thrust_attitude (4): the demand the paper's attitude loops fly (eqs. 30-34) in place of the
    position loops' (eqs. 24-29): collective thrust u_z = a0 S_z N (a0 <= 0: none), pitch
    theta_d = a1 S_t and roll phi_d = a2 S_t rad, and yaw psi_d = 4 a3 rad (the heading,
    ENU yaw, as observed). The scales are the powers of two at or above Table 2's limits,
    S_z >= uz_max and S_t >= max_tilt (2048 N and 1 rad for the Table 1 vehicle: uz_max
    2000 N, 45 deg); the attitude loops clip the demand to the limits as they clip their own.
    Scaling by powers of two is exact, so a demand and its action convert bit for bit: the
    built-in controller fed back as a policy flies exactly as `mjlander land` (a map centred
    on the hover, u = m g + a S, would round near the ends, and one ulp is enough to move a
    landing's discrete decisions).
  attitude_offset (4): the same demand about the hover, for learning: u_z = m g (1 + a0) N
    (none to twice the weight), theta_d = a1 max_tilt and phi_d = a2 max_tilt rad (the
    controller's tilt limit, Table 2's 45 deg), psi_d = the reference's yaw + a3 OFFSET_YAW
    rad (0.5 rad); an action of zeros hovers level on the reference's heading. Our choice,
    after PPO on thrust_attitude learnt nothing in 434,000 steps (docs/envs.md: its Gaussian
    start, centred on zero thrust with +-1 rad of tilt, tumbled within a second); a first
    version's +-0.25 rad of tilt and half to one and a half the weight could not fly the
    hover wind's gusts (the cascade demands up to 0.56 rad at its 99th percentile, and from
    no thrust to 1.63 times the weight). Not bit for bit with the autopilot (the map is not a
    power of two).
  residual (4): a correction to the cascade's own demand (its position loops' output this
    step, as `mjlander land` flies it): u_z + a0 RESIDUAL_THRUST m g N, theta_d + a1
    RESIDUAL_TILT, phi_d + a2 RESIDUAL_TILT and psi_d + a3 RESIDUAL_YAW rad (0.2 of the
    weight, 0.1 rad, 0.1 rad; our choices); an action of zeros flies the autopilot bit for bit
    (its demand plus zero). The attitude loops clip to the limits. On a landing the residual
    acts from the hold over the spot until weight on gear: the approach, a long cruise behind
    the ship, is the autopilot's alone (our choice: a correction learnt for the descent has no
    business in a cruise hundreds of m away, states it never trained on).
  motors (5; N + 1, or N without rudders, for another frame): the rotor speeds omega_k =
    (a_k + 1) / 2 omega_max rad/s (eq. 10's numbering; vehicle.frame's) and the rudders'
    deflection a_N delta_max (the thrust loss and side force as the allocator's), bypassing the
    cascade and the allocation.

On a landing, from weight on gear the landing task's own touchdown logic acts as in
`mjlander land` (the vehicle levelled on its gear while the thrust ramps to zero; with motors,
the cascade's demand takes over).

Observation of ShipLanding (21, float64), what the landing controller measures, in the ship's
heading frame (x forward, y to port, z up; rotated by the measured heading):

  0-2    the vehicle's filtered position relative to the measured landing spot, m
  3-5    its velocity relative to the spot's, m/s (the filtered position's change over one
         control period, less the measured spot velocity)
  6-8    measured pitch theta, roll phi, and yaw less the ship's heading, rad
  9-11   the measured spot velocity, m/s
  12-15  the deck's measured roll, pitch (rad) and their rates (rad/s); 0 on the paper's deck
  16-18  the disturbance observer's acceleration estimate (the wind's), m/s^2; 0 without one
  19     time over the scenario's duration
  20     the ship's measured heading (ENU yaw, as the yaw action), rad

Observation of Hover (14, float64), world frame: 0-2 filtered position less the reference's, m;
3-5 velocity (as above) less the reference's, m/s; 6-8 theta, phi, yaw less the reference's,
rad; 9-11 the observer's estimate, m/s^2; 12 time over duration; 13 the reference's yaw, rad.

Reward per control step: progress, the decrease of the true distance (MuJoCo's state, not the
filtered one) from the vehicle to its goal, in m (a potential-based shaping: it sums to the
distance closed), less TIME_COST per simulated second, and on a path (Hover) plus
TRACK_REWARD per simulated second times exp(-distance / TRACK_SCALE) (a hover that starts
on its reference closes nothing: without it the return paid surviving, not holding the point;
a cost per m of error instead taught PPO to end its episodes, a failure's -100 being cheaper
than drifting; a term that vanished beyond 1 m, max(0, 1 - distance / 1 m), left a policy
parked 1.8 m off with nothing to climb: docs/envs.md; our choices, since issue 33's
trainings); at termination
TERMINAL_REWARD of the
outcome: +100 a landing that meets every success criterion (landing.success), -100 any failure
(crashed, tipped over, slid off, diverged, tumbled, unstable, gave up); a time limit truncates
with nothing added. The goal: a landing's spot raised by the gear's clearance, a hover's
reference position.
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Scenario
from mjlander.core.contract import ExitStatus, Override
from mjlander.core.jit import kernel, wrap1
from mjlander.vehicle import frame
from mjlander.vehicle.controller import Limits

ACTIONS = ("thrust_attitude", "attitude_offset", "residual", "motors")


def action_dim(vehicle, action: str) -> int:
    """The action vector's length: 4 (thrust_attitude), or the frame's rotors and, where it
    has them, the rudders' deflection (motors: 5 for the paper's quadrotor)."""
    if action in ("thrust_attitude", "attitude_offset", "residual"):
        return 4
    return len(frame.rotors(vehicle)[1]) + (1 if frame.has_rudders(vehicle) else 0)
YAW_SCALE = 4.0                     # rad per unit of the yaw action (a power of two above pi)
TIME_COST = 0.1                     # reward per simulated second
TRACK_REWARD = 1.0                  # reward per simulated second on the reference (paths)
TRACK_SCALE = 1.0                   # m of true error over which it falls by e
OFFSET_YAW = 0.5                    # rad per unit of attitude_offset's yaw action
RESIDUAL_THRUST = 0.2               # weights per unit of the residual's thrust action
RESIDUAL_TILT, RESIDUAL_YAW = 0.1, 0.1   # rad per unit of the residual's attitude actions
TERMINAL_REWARD = {ExitStatus.LANDED: 100.0}
FAILURE_REWARD = -100.0
LANDING_OBS, HOVER_OBS = 21, 14


def terminal_reward(status) -> float:
    """The reward added when an episode terminates with status (not for time limits)."""
    return TERMINAL_REWARD.get(ExitStatus(status), FAILURE_REWARD)


class Spaces:
    """The observation, action and reward of one environment kind, for a batch of n.

    Args:
      scenario: the scenario.
      sim: its BatchSim (the controller's limits and observer).
      landing: a landing (ShipLanding) or a path (PathTask).
      action: one of ACTIONS.
    """

    def __init__(self, scenario: Scenario, sim, landing: bool, action: str):
        if action not in ACTIONS:
            raise ValueError(f"action: one of {', '.join(ACTIONS)}, got {action!r}")
        self.landing, self.action = landing, action
        self.sim = sim
        self.limits = lim = Limits.of(scenario.vehicle, scenario.controller.max_tilt_deg)
        # the actions' scales: powers of two at or above the limits (the attitude loops clip
        # to the limits), so that a demand turns into an action and back exactly
        self.thrust_scale = 2.0 ** math.ceil(math.log2(lim.uz_max))
        self.tilt_scale = 2.0 ** math.ceil(math.log2(lim.max_tilt))
        self.omega_max = scenario.vehicle.omega_max
        self.duration = scenario.simulation.duration
        self.dt = sim.dt
        self.time_cost = TIME_COST * sim.dt
        self.track_reward = 0.0 if landing else TRACK_REWARD * sim.dt
        v = sim.plant.vehicle
        self.weight = v.mass * float(-sim.plant.model.opt.gravity[2])   # N
        self.obs_dim = LANDING_OBS if landing else HOVER_OBS
        self.rotors = sim.allocator.rotors
        self.action_dim = action_dim(scenario.vehicle, action)
        self._prev_pos = None

    # --- actions ------------------------------------------------------------------------------
    def override(self, a: np.ndarray, view=None) -> Override:
        """The loop's Override for actions a (n, action_dim) in [-1, 1] (view: the loop's
        StepView, whose setpoint's yaw attitude_offset turns about and whose demand the
        residual corrects)."""
        if self.action == "motors":
            n = self.rotors
            m = np.empty((len(a), self.action_dim))
            m[:, :n] = (a[:, :n] + 1.0) * (0.5 * self.omega_max)
            m[:, n:] = a[:, n:]
            return Override(motors=m)
        d = np.empty((len(a), 4))
        if self.action == "residual":
            base = view.demand
            d[:, 0] = base[:, 0] + a[:, 0] * (RESIDUAL_THRUST * self.weight)
            d[:, 1] = base[:, 1] + a[:, 1] * RESIDUAL_TILT
            d[:, 2] = base[:, 2] + a[:, 2] * RESIDUAL_TILT
            d[:, 3] = base[:, 3] + a[:, 3] * RESIDUAL_YAW
            return Override(attitude=d)
        if self.action == "attitude_offset":
            d[:, 0] = self.weight * (1.0 + a[:, 0])
            d[:, 1] = a[:, 1] * self.limits.max_tilt
            d[:, 2] = a[:, 2] * self.limits.max_tilt
            d[:, 3] = _wrap(np.broadcast_to(view.setpoint.psi, (len(a),)) + a[:, 3] * OFFSET_YAW)
            return Override(attitude=d)
        d[:, 0] = a[:, 0] * self.thrust_scale
        d[:, 1] = a[:, 1] * self.tilt_scale
        d[:, 2] = a[:, 2] * self.tilt_scale
        d[:, 3] = a[:, 3] * YAW_SCALE
        return Override(attitude=d)

    def normalise_demand(self, demand: np.ndarray) -> np.ndarray:
        """A demand (n, 4: u_z N, theta_d, phi_d, psi_d rad, within the limits and psi_d in
        [-pi, pi)) as the thrust_attitude action that override() turns back into it bit for
        bit (the scales are powers of two)."""
        d = np.asarray(demand, dtype=float)
        a = np.empty((len(d), 4))
        a[:, 0] = d[:, 0] / self.thrust_scale
        a[:, 1] = d[:, 1] / self.tilt_scale
        a[:, 2] = d[:, 2] / self.tilt_scale
        a[:, 3] = d[:, 3] / YAW_SCALE
        return a

    # --- observations -------------------------------------------------------------------------
    def observe(self, view, task) -> np.ndarray:
        """The observation of every row, (n, obs_dim)."""
        pos, euler = view.obs.pos, view.obs.euler
        first = self._prev_pos is None
        if first:
            self._prev_pos = np.empty_like(pos)
        d = self.sim.controller.state["observer"]   # rows (p, v, d, a): the estimate d, m/s^2
        out = np.empty((len(pos), self.obs_dim))
        frac = view.t / self.duration
        if self.landing:
            _observe_landing(pos, euler, self._prev_pos, first, task.mru.rows, d, frac, self.dt,
                             out)
        else:
            sp = view.setpoint
            n = len(pos)
            _observe_path(pos, euler, self._prev_pos, first, np.broadcast_to(sp.pos, (n, 3)),
                          np.broadcast_to(sp.vel, (n, 3)), np.broadcast_to(sp.psi, (n,)), d,
                          frac, self.dt, out)
        return out

    def progress(self, view, task) -> np.ndarray:
        """Minus the true distance to the goal, m, (n,)."""
        out = np.empty(len(view.pos))
        if self.landing:
            _distance(view.pos, task.deck.state().rows["pos"], task.clearance, out)
        else:
            _distance(view.pos, np.broadcast_to(view.setpoint.pos, view.pos.shape), 0.0, out)
        return out


@kernel
def _velocity(pos, prev, first, dt, i, v):
    """Row i's velocity from the filtered position's change (0 on the first step) into v (3,),
    and prev updated."""
    for j in range(3):
        v[j] = 0.0 if first else (pos[i, j] - prev[i, j]) / dt
        prev[i, j] = pos[i, j]


@kernel
def _observe_landing(pos, euler, prev, first, meas, obs, frac, dt, out):
    """The landing observation (module docstring) of every row into out (n, LANDING_OBS):
    meas MEASUREMENT rows, obs the controller's observer state (n, 4, 3)."""
    v = np.empty(3)
    for i in range(pos.shape[0]):
        m = meas[i]
        c, s = math.cos(m.yaw), math.sin(m.yaw)
        _velocity(pos, prev, first, dt, i, v)
        rx, ry = pos[i, 0] - m.spot[0], pos[i, 1] - m.spot[1]
        vx, vy = v[0] - m.vel[0], v[1] - m.vel[1]
        o = out[i]
        o[0], o[1], o[2] = c * rx + s * ry, -s * rx + c * ry, pos[i, 2] - m.spot[2]
        o[3], o[4], o[5] = c * vx + s * vy, -s * vx + c * vy, v[2] - m.vel[2]
        o[6], o[7], o[8] = euler[i, 0], euler[i, 1], wrap1(euler[i, 2] - m.yaw)
        o[9], o[10] = c * m.vel[0] + s * m.vel[1], -s * m.vel[0] + c * m.vel[1]
        o[11] = m.vel[2]
        o[12], o[13], o[14], o[15] = m.roll, m.pitch, m.roll_rate, m.pitch_rate
        dx, dy = obs[i, 2, 0], obs[i, 2, 1]
        o[16], o[17], o[18] = c * dx + s * dy, -s * dx + c * dy, obs[i, 2, 2]
        o[19] = frac
        o[20] = m.yaw


@kernel
def _observe_path(pos, euler, prev, first, ref_pos, ref_vel, ref_psi, obs, frac, dt, out):
    """The path observation (module docstring) into out (n, HOVER_OBS), against the reference's
    position m, velocity m/s (n, 3) and yaw rad (n,)."""
    v = np.empty(3)
    for i in range(pos.shape[0]):
        _velocity(pos, prev, first, dt, i, v)
        o = out[i]
        for j in range(3):
            o[j] = pos[i, j] - ref_pos[i, j]
            o[3 + j] = v[j] - ref_vel[i, j]
            o[9 + j] = obs[i, 2, j]
        o[6], o[7], o[8] = euler[i, 0], euler[i, 1], wrap1(euler[i, 2] - ref_psi[i])
        o[12] = frac
        o[13] = ref_psi[i]


@kernel
def _distance(pos, goal, raise_z, out):
    """-|pos - (goal + raise_z z)| per row, m, into out (n,)."""
    for i in range(pos.shape[0]):
        dx, dy = pos[i, 0] - goal[i, 0], pos[i, 1] - goal[i, 1]
        dz = pos[i, 2] - goal[i, 2] - raise_z
        out[i] = -math.sqrt(dx * dx + dy * dy + dz * dz)


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + math.pi) % (2.0 * math.pi) - math.pi
