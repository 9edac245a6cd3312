"""Ship landing: the deck driven by the ship model, the landing controller, the deck lock.

Landing controller (the logic of the paper's Figure 9, in our design), per simulation:

  APPROACH   a setpoint ("rabbit") closes from the start point onto the measured landing spot
             at approach_speed, at the holding altitude above the deck's mean height
  ALIGN      the setpoint is the spot; wait until the horizontal error is within tolerance
  HOLD       within tolerance for hold_time: plan a descent that meets the deck at the next
             reachable wave crest, then wait at the holding altitude until it starts
  DESCEND    follow the planned height profile: a cubic from rest to touchdown_speed, then a
             final segment at constant touchdown_speed that reaches the deck at the crest
  GO_AROUND  (alignment lost, or sinking too fast near the deck) climb back and align again
  TOUCHDOWN  weight on the gear (leg compression): thrust ramps to zero
  LANDED     on all four feet inside the grid; after lock_delay the deck lock (a weld, as a
             harpoon) engages: LOCKED. The run ends post_landing_time later; it must have
             settled (slow relative to the deck) within settle_within of first contact

The controller sees only its filtered sensors and a noisy measurement of the deck's pose and
velocity (as from the ship's motion reference unit over a datalink), and knows the deck's mean
height and the dominant wave frequency; it estimates the heave amplitude and phase itself.
Touchdown figures come from MuJoCo's contact forces (mjlander.touchdown).
"""

from __future__ import annotations

import enum
import math

import mujoco
import numpy as np

from mjlander.config import Scenario
from mjlander.jit import clip1, kernel, max1, min1, wrap1
from mjlander.reference import Setpoint
from mjlander.rng import BlockStream
from mjlander.rotations import quat1, rotate1, rownorm
from mjlander.sensors import LowPass, lowpass1
from mjlander.ship import Ship, ShipState
from mjlander.simulation import BatchSim, ExitStatus, Observation
from mjlander.touchdown import TouchdownMonitor, deck_frame, elapsed, elapsed1, held_for
from mjlander.variation import parameters

RABBIT_ACCEL = 1.0  # m/s^2, the approach setpoint's acceleration limit
AMP_GAIN = 1.0 - math.exp(-0.01 / 3.0)   # heave amplitude averaging, 3 s time constant
HEIGHT_TRIM = 1.0   # 1/s, integral gain of the descent's height trim (filter_reference only)
# m between the legs' feet (extended) and the deck under which the loop steps one physics step at
# a time: covers a 20 deg tilt of the 1 m foot circle and 10 ms of closing at 6 m/s
NEAR_DECK = 1.0
# m of vertical room, beyond the vehicle's bounding sphere and its closing over one control
# period, above which no foot can reach the deck before the next control step. There the loop
# steps the simulation in "flight physics" (simulation.flight_physics):
#   "contact": collision detection off. It finds nothing there: bit-identical, ~17 % of a step.
#   "full" (default): also the legs' joint limits off. In flight a leg rests at its lower stop
#     with no load (its spring is relaxed there, its mass 0.1 g): the stop only toggles a
#     constraint on and off at |q| ~ 1e-6 m and costs ~25 % of a step. Without it a leg floats
#     ~1e-6 m about the stop; the stops are back before any foot can touch the deck. Landings
#     differ from "off" by ~1e-9 m at touchdown; only where the outcome is chaotic anyway (filter
#     cut-offs at the tumble or divergence edge of Figure 12) can that flip it.
#   "off": every step with full contact and limit handling.
CULL_MARGIN = 0.1
CULL_FLAGS = {"off": 0, "contact": int(mujoco.mjtDisableBit.mjDSBL_CONTACT),
              "full": int(mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_LIMIT)}


class Phase(enum.IntEnum):
    APPROACH = 0
    ALIGN = 1
    HOLD = 2
    DESCEND = 3
    GO_AROUND = 4
    TOUCHDOWN = 5
    LANDED = 6
    LOCKED = 7


# plain ints for the hot path (IntEnum attribute lookups are slow)
APPROACH, ALIGN, HOLD, DESCEND, GO_AROUND, TOUCHDOWN, LANDED, LOCKED = (int(p) for p in Phase)
PHASE_NAMES = tuple(p.name.lower() for p in Phase)

# columns of ShipLanding's per-simulation scalars (ShipLanding._st), by attribute name
STATE = dict(
    within_since=0,        # s, since when within position_tolerance (NaN: not)
    plan_start=1,          # s, descent start time
    plan_crest=2,          # s, planned contact time
    plan_z=3,              # m, planned vehicle height at contact
    plan_T1=4,             # s, duration of the descent's cubic
    plan_crest_height=5,   # m, predicted deck height at the crest
    amp_est=6,             # m, heave amplitude estimate
    z_ref=7,               # m, go-around height reference
    height_bias=8,         # m, the descent's height trim (filter_reference)
    filter_lag=9,          # s, the height profile's delay (1 / omega_c)
    _vz_est=10,            # m/s, filtered vertical speed
    _prev_z=11,            # m, last measured height
    _prof_y=12,            # m, the height profile's filter state
    _a_spot=13,            # the spot's and the profile's filter gain, 1 - exp(-omega_c dt)
)
(S_WITHIN, S_START, S_CREST, S_Z, S_T1, S_CREST_H, S_AMP, S_ZREF, S_BIAS, S_LAG, S_VZ, S_PREV_Z,
 S_PROF, S_A_SPOT) = range(len(STATE))


def ship_from_config(sc: Scenario, params: dict) -> Ship:
    """The batch's ship, with the per-simulation values of mjlander.variation."""
    s = sc.ship
    n = len(params["ship.speed"])
    return Ship(start=np.broadcast_to(s.start, (n, 2)), heading_deg=params["ship.heading_deg"],
                speed=params["ship.speed"], turn_rate_deg=params["ship.turn_rate_deg"],
                deck_height=s.deck_height, wave_amplitude=params["ship.wave_amplitude"],
                wave_frequency=params["ship.wave_frequency"], wave_phase=params["ship.wave_phase"],
                changes=[(c[0], c[1], c[2]) for c in s.changes])


@kernel
def hermite(t, T, p0, v0, p1, v1):
    """Cubic Hermite position, velocity, acceleration at t in [0, T] (scalars)."""
    s = clip1(t / T, 0.0, 1.0)
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, \
        s**3 - s**2
    d00, d10, d01, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
    a00, a10, a01, a11 = 12 * s - 6, 6 * s - 4, -12 * s + 6, 6 * s - 2
    p = h00 * p0 + h10 * T * v0 + h01 * p1 + h11 * T * v1
    v = (d00 * p0 + d10 * T * v0 + d01 * p1 + d11 * T * v1) / T
    a = (a00 * p0 + a10 * T * v0 + a01 * p1 + a11 * T * v1) / T**2
    return p, v, a


@kernel
def entry_duration(drop, v_end, v_max, a_max=1.0):
    """Shortest cubic from rest over a drop of drop m, ending at v_end m/s, within v_max, a_max
    (durations 1, 1.25, ... 119.75 s, each checked at 201 points)."""
    for k in range(476):
        T = 1.0 + 0.25 * k
        ok = True
        for j in range(201):
            _, v, a = hermite((1.0 if j == 200 else j * 0.005) * T, T, drop, 0.0, 0.0, -v_end)
            if not (abs(v) <= v_max and abs(a) <= a_max):
                ok = False
                break
        if ok:
            return T
    return 120.0


@kernel
def _to(i, new, phase, active, events, nev):
    """Simulation i into phase new (if active and not there yet), logged in events[i, :nev[i]];
    nev[-1] counts the events of all simulations."""
    if active[i] and phase[i] != new:
        phase[i] = new
        if nev[i] < events.shape[1]:
            events[i, nev[i]] = new
            nev[i] += 1
            nev[-1] += 1


@kernel
def _logic(t, pos, euler, deck_pos, deck_vel, deck_yaw, deck_acc, noise, dn, cfg, feet, started,
           freq, st, rabbit, rabbit_vel, rabbit_acc, spot_y, phase, go_arounds, active, events,
           nev, sp_pos, sp_vel, sp_acc, sp_psi, abort):
    """ShipLanding.setpoint for every simulation (see the module docstring): the deck
    measurement, the approach setpoint, align -> hold with the descent planned, the descent
    profile and its abort tests, the go-around climb, and the setpoint (position, velocity,
    acceleration, yaw). st: the per-simulation scalars, columns S_*. Returns the number of
    simulations that gave up (abort: too many go-arounds)."""
    dt, speed, tol, hold_time, deck_h, hold_z = cfg[0], cfg[1], cfg[2], cfg[3], cfg[4], cfg[5]
    foot_r, tds, final, clearance = cfg[6], cfg[7], cfg[8], cfg[9]
    abort_err, abort_h, abort_v, decision = cfg[10], cfg[11], cfg[12], cfg[13]
    climb, max_ga, own, a_vz = cfg[14], cfg[15], cfg[16], cfg[17]
    nabort = 0
    spot, dvel = np.empty(3), np.empty(3)
    for i in range(pos.shape[0]):
        abort[i] = False
        # noisy deck measurement (spot position, velocity, yaw)
        for j in range(3):
            spot[j] = deck_pos[i, j] + noise[i, j] * dn[j]
            dvel[j] = deck_vel[i, j] + noise[i, 3 + j] * dn[3 + j]
        dyaw = deck_yaw[i] + noise[i, 6] * dn[6]
        # the same filter as the vehicle's own position: the relative position carries no lag
        for j in range(3):
            spot_y[i, j] = lowpass1(spot_y[i, j], spot[j], st[i, S_A_SPOT], False) if started \
                else spot[j]
        rx, ry = (spot_y[i, 0], spot_y[i, 1]) if own else (spot[0], spot[1])
        z = pos[i, 2]
        if started:
            st[i, S_VZ] += a_vz * ((z - st[i, S_PREV_Z]) / dt - st[i, S_VZ])
        st[i, S_PREV_Z] = z
        # horizontal: a setpoint ("rabbit") that starts at rest on the vehicle and accelerates
        # (at most RABBIT_ACCEL) to close on the spot at approach_speed, then rides on it
        if not started:
            rabbit[i, 0], rabbit[i, 1] = pos[i, 0], pos[i, 1]
            rabbit_vel[i, 0], rabbit_vel[i, 1] = 0.0, 0.0
        app = phase[i] == APPROACH
        relx, rely = rx - rabbit[i, 0], ry - rabbit[i, 1]
        dist = math.sqrt(relx * relx + rely * rely)
        closing = min1(speed, math.sqrt(2.0 * RABBIT_ACCEL * dist))
        dd = max1(dist, 1e-9)
        dvx = dvel[0] + relx / dd * closing - rabbit_vel[i, 0]
        dvy = dvel[1] + rely / dd * closing - rabbit_vel[i, 1]
        f = min1(1.0, RABBIT_ACCEL * dt / max1(math.sqrt(dvx * dvx + dvy * dvy), 1e-12))
        dvx, dvy = dvx * f, dvy * f
        rabbit_acc[i, 0], rabbit_acc[i, 1] = dvx / dt, dvy / dt
        rabbit_vel[i, 0] += dvx
        rabbit_vel[i, 1] += dvy
        rabbit[i, 0] += rabbit_vel[i, 0] * dt
        rabbit[i, 1] += rabbit_vel[i, 1] * dt
        ex, ey = rabbit_vel[i, 0] - dvel[0], rabbit_vel[i, 1] - dvel[1]
        if app and dist < 0.05 and math.sqrt(ex * ex + ey * ey) < 0.2:
            _to(i, ALIGN, phase, active, events, nev)
        if phase[i] != APPROACH:
            rabbit[i, 0], rabbit[i, 1] = rx, ry
            rabbit_vel[i, 0], rabbit_vel[i, 1] = dvel[0], dvel[1]
        # heave amplitude, averaged from the deck measurements since alignment began
        amp_now = math.hypot(spot[2] - deck_h, dvel[2] / freq[i])
        if phase[i] >= ALIGN:
            if math.isfinite(st[i, S_AMP]):
                st[i, S_AMP] = st[i, S_AMP] + AMP_GAIN * (amp_now - st[i, S_AMP])
            else:
                st[i, S_AMP] = amp_now
        hx, hy = pos[i, 0] - spot_y[i, 0], pos[i, 1] - spot_y[i, 1]
        herr = math.sqrt(hx * hx + hy * hy)
        within = herr <= tol
        # align -> hold once within tolerance for hold_time; plan the descent then
        al = phase[i] == ALIGN
        if held_for(al and within, st[:, S_WITHIN], i, t) >= hold_time and active[i]:
            _plan(i, t, spot, dvel, freq[i], cfg, st)
            _to(i, HOLD, phase, active, events, nev)
        if phase[i] == HOLD and not within:
            _to(i, ALIGN, phase, active, events, nev)
        if phase[i] == HOLD and t >= st[i, S_START]:
            _to(i, DESCEND, phase, active, events, nev)
        # vertical reference
        zr, vr, ar = hold_z, 0.0, 0.0
        if phase[i] == DESCEND:
            # a tilted vehicle meets the deck with its lowest foot: aim that foot at the crest
            qw, qx, qy, qz = quat1(euler[i, 0], euler[i, 1], euler[i, 2])
            low = np.inf
            for k in range(feet.shape[0]):
                low = min1(low, rotate1(qw, qx, qy, qz, feet[k, 0], feet[k, 1], feet[k, 2])[2])
            st[i, S_CREST_H] = deck_h + st[i, S_AMP]
            st[i, S_Z] = st[i, S_CREST_H] + foot_r - low
            tau = t - st[i, S_START] - st[i, S_LAG]
            T1 = 1.0 if math.isnan(st[i, S_T1]) else st[i, S_T1]
            end1 = st[i, S_Z] + tds * final
            zc, vc, ac = hermite(tau, T1, hold_z, 0.0, end1, -tds)
            if tau > T1:
                zr, vr, ar = end1 - tds * (tau - T1), -tds, 0.0
            else:
                zr, vr, ar = zc, vc, ac
            # abort: alignment lost, the profile not followed, or, close to the deck (below
            # abort_height, the decision height), a touchdown predicted too hard (the vehicle's
            # sink rate against the deck's vertical speed predicted for the planned contact:
            # still, at the crest) or off the spot by more than decision_error; or the crest
            # missed (past the planned contact with the deck falling away faster than the
            # descent: the next contact would be the rising deck hitting the vehicle mid-wave)
            height = z - spot[2] - clearance
            sink = -st[i, S_VZ]
            missed = (t > st[i, S_CREST]) and (dvel[2] < -tds)
            if (herr > abort_err or abs(z - zr) > abort_err or missed
                    or (height < abort_h and (sink > abort_v or herr > decision))):
                if active[i]:
                    go_arounds[i] += 1
                st[i, S_ZREF] = zr
                _to(i, GO_AROUND, phase, active, events, nev)
                abort[i] = active[i] and go_arounds[i] > max_ga
                nabort += abort[i]
        if not own:
            # with a filtered reference, the height loop's steady error (vertical drag changes as
            # the sink rate builds up: a few cm, i.e. tens of ms at the crest) is integrated out
            st[i, S_PROF] = lowpass1(st[i, S_PROF], zr, st[i, S_A_SPOT], False) if started \
                else zr
            if phase[i] == DESCEND:
                st[i, S_BIAS] = st[i, S_BIAS] + HEIGHT_TRIM * (z - st[i, S_PROF]) * dt
            else:
                st[i, S_BIAS] = 0.0
            zr = zr - st[i, S_BIAS]
        if phase[i] == GO_AROUND:
            st[i, S_ZREF] = min1(st[i, S_ZREF] + climb * dt, hold_z)
            zr = st[i, S_ZREF]
            if st[i, S_ZREF] < hold_z:
                vr = climb
            else:
                _to(i, ALIGN, phase, active, events, nev)
        if phase[i] >= TOUCHDOWN:  # on the gear: no more pull toward the deck
            zr = z
        sp_pos[i, 0], sp_pos[i, 1], sp_pos[i, 2] = rabbit[i, 0], rabbit[i, 1], zr
        sp_vel[i, 0], sp_vel[i, 1], sp_vel[i, 2] = dvel[0], dvel[1], vr
        if phase[i] == APPROACH:
            sp_acc[i, 0], sp_acc[i, 1] = rabbit_acc[i, 0], rabbit_acc[i, 1]
        else:
            sp_acc[i, 0], sp_acc[i, 1] = deck_acc[i, 0], deck_acc[i, 1]
        sp_acc[i, 2] = ar
        sp_psi[i] = wrap1(dyaw)
    return nabort


@kernel
def _plan(i, t, spot, dvel, w, cfg, st):
    """Plan simulation i's descent to meet the deck at the next reachable crest, from the
    measured spot height and vertical speed (its heave phase and amplitude)."""
    deck_h, hold_z, tds, final, clearance, v_max = cfg[4], cfg[5], cfg[7], cfg[8], cfg[9], \
        cfg[18]
    dz = spot[2] - deck_h
    theta = math.atan2(dz, dvel[2] / w)            # heave phase now
    amp = math.hypot(dz, dvel[2] / w)
    z_contact = deck_h + amp + clearance
    st[i, S_CREST_H] = deck_h + amp
    drop = hold_z - (z_contact + tds * final)
    T1 = entry_duration(max(drop, 0.1), tds, v_max)
    total = T1 + final
    first = ((math.pi / 2 - theta) % (2 * math.pi)) / w
    period = 2 * math.pi / w
    n_wait = max(0, math.ceil((total - first) / period - 1e-9))
    crest = t + first + n_wait * period
    st[i, S_T1] = T1
    st[i, S_CREST] = crest
    st[i, S_START] = crest - total
    st[i, S_Z] = z_contact


@kernel
def _drive(qpos, qvel, qfrc, a, v, mass, pos, yaw, vel, yaw_rate, acc, active):
    """The deck joints (x, y, z, yaw at qpos[a:a+4], qvel[v:v+4]) of the active simulations
    set to the ship's state, and its acceleration applied as a force (gravity compensated)."""
    for i in range(qpos.shape[0]):
        if not active[i]:
            continue
        for j in range(3):
            qpos[i, a + j] = pos[i, j]
            qvel[i, v + j] = vel[i, j]
            qfrc[i, v + j] = mass * acc[i, j]
        qpos[i, a + 3], qvel[i, v + 3], qfrc[i, v + 3] = yaw[i], yaw_rate[i], 0.0


@kernel
def _shape(t, euler, prev_euler, started, phase, touchdown_at, prm, u):
    """ShipLanding.shape_command: after touchdown the thrust ramps to zero over thrust_cut_time
    while a PD on the measured attitude levels the vehicle on its gear; yaw off. prm:
    (thrust_cut_time s, u_rp_max N m, theta kp, kd, phi kp, kd, dt s)."""
    cut, lim, kp_t, kd_t, kp_p, kd_p, dt = prm[0], prm[1], prm[2], prm[3], prm[4], prm[5], prm[6]
    for i in range(euler.shape[0]):
        r0 = (euler[i, 0] - prev_euler[i, 0]) / dt if started else 0.0
        r1 = (euler[i, 1] - prev_euler[i, 1]) / dt if started else 0.0
        prev_euler[i, 0], prev_euler[i, 1], prev_euler[i, 2] = euler[i, 0], euler[i, 1], euler[i, 2]
        if phase[i] < TOUCHDOWN:
            continue
        s = clip1(elapsed1(touchdown_at[i], t) / cut, 0.0, 1.0)
        keep = 1.0 - s
        u[i, 0] *= keep
        u[i, 1] = clip1(-kp_t * euler[i, 0] - kd_t * r0, -lim, lim) * keep
        u[i, 2] = clip1(-kp_p * euler[i, 1] - kd_p * r1, -lim, lim) * keep
        u[i, 3] = 0.0


@kernel
def _step_plan(qpos, qvel, z_adr, vz_adr, deck_pos, deck_vel, active, phase, first_contact,
               clearance, reach, dt, cull, flags, flags_base, flags_cull, near, coarse):
    """Which simulations step one physics step at a time (near: within NEAR_DECK of the deck
    or touched, not yet landed) and which coarsely; the flight-physics flags of those far above
    the deck (see CULL_MARGIN). Returns the counts (culled, near, landed coarse, coarse)."""
    nfar, nnear, nlanded, ncoarse = 0, 0, 0, 0
    for i in range(qpos.shape[0]):
        touched = math.isfinite(first_contact[i])
        landed = phase[i] >= LANDED
        dz = qpos[i, z_adr] - deck_pos[i, 2]
        near[i] = active[i] and not landed and (dz - clearance < NEAR_DECK or touched)
        coarse[i] = active[i] and not near[i]
        nnear += near[i]
        ncoarse += coarse[i]
        nlanded += coarse[i] and landed
        if cull:
            # every foot more than CULL_MARGIN above the deck's top after this control period,
            # whatever the attitude: no contact is possible
            closing = abs(qvel[i, vz_adr] - deck_vel[i, 2]) * dt
            far = (dz - reach - closing > CULL_MARGIN) and not landed and not touched
            flags[i] = flags_cull[i] if far else flags_base[i]
            nfar += far
    return nfar, nnear, nlanded, ncoarse


@kernel
def _weight_on_gear(qpos, leg_adr, active, phase, compression, touchdown_at, t, first_contact,
                    events, nev):
    """Touchdown (weight on the gear: a leg compressed beyond compression m) of the active
    simulations; returns whether any active simulation has touched the deck."""
    any_touched = False
    for i in range(qpos.shape[0]):
        comp = -np.inf
        for j in leg_adr:
            comp = max1(comp, qpos[i, j])
        if active[i] and comp > compression and phase[i] < TOUCHDOWN:
            touchdown_at[i] = t
            _to(i, TOUCHDOWN, phase, active, events, nev)
        any_touched |= active[i] and math.isfinite(first_contact[i])
    return any_touched


class ShipLanding:
    """The landing task for a batch (see module docstring).

    Args:
      scenario: a scenario with ship and landing sections.
      seeds: per-simulation seeds, (nsim,).
    """

    def __init__(self, scenario: Scenario, seeds, params: dict | None = None):
        if scenario.ship is None or scenario.landing is None:
            raise ValueError("a landing scenario needs ship and landing sections")
        self.sc = scenario
        self.cfg = scenario.landing
        self.seeds = np.atleast_1d(seeds)
        n = self.n = len(self.seeds)
        params = parameters(scenario, self.seeds) if params is None else params
        self.ship = ship_from_config(scenario, params)
        dn = scenario.ship.deck_noise
        self._deck_noise = BlockStream(self.seeds, "deck_noise", 7)
        self._dn = np.array([dn.position_std] * 3 + [dn.velocity_std] * 3
                            + [math.radians(dn.heading_std_deg)])
        self.phase = np.full(n, APPROACH, dtype=int)
        self.phase_log: list[list[tuple[str, float]]] = [[("approach", 0.0)] for _ in range(n)]
        self.hold_z = scenario.ship.deck_height + self.cfg.holding_altitude
        self.rabbit = np.zeros((n, 2))     # approach setpoint, m
        self.rabbit_vel = np.zeros((n, 2))  # m/s
        self.rabbit_acc = np.zeros((n, 2))  # m/s^2
        # the per-simulation scalars of the landing logic, one row per simulation (columns S_*);
        # the named attributes below are views of its columns
        self._st = np.full((n, len(STATE)), np.nan)
        for name, col in STATE.items():
            setattr(self, name, self._st[:, col])
        self.z_ref[:] = self.hold_z
        self._vz_est[:] = 0.0
        self._prev_z[:] = 0.0
        self.height_bias[:] = 0.0
        self._prof_y[:] = 0.0
        self.go_arounds = np.zeros(n, int)
        self.touchdown_at = np.full(n, np.nan)   # weight on gear detected, s
        self.locked_at = np.full(n, np.nan)
        self.creep = np.full(n, np.nan)          # m/s, deck-frame drift before the lock
        self._settle_xy = np.full((n, 2), np.nan)
        self._started = False               # setpoint has been called
        self._prev_euler = None
        self._truth_t = None
        self.monitor = TouchdownMonitor(n, scenario.vehicle.mass * 9.81)
        wc = params["sensors.translation_cutoff"]
        dt = scenario.simulation.control_period
        # the spot's filter (LowPass(omega_c), as the vehicle's position), its state (n, 3); the
        # height profile's filter (filter_reference) has the same gain
        self._a_spot[:] = LowPass(wc, dt).a
        self._spot_y = np.zeros((n, 3))
        # a controller that filters its reference itself (filter_reference) gets the raw spot
        # and the undelayed profile: compensating here as well would count the lag twice
        self.own_compensation = not scenario.controller.filter_reference
        # the position filter delays the vehicle's height estimate by 1 / omega_c: the height
        # profile is commanded that much late so that the true height follows it on time
        self.filter_lag[:] = 1.0 / wc if self.own_compensation else 0.0 * wc
        self.cull = scenario.simulation.flight_physics   # see CULL_MARGIN
        self.culled = 0      # control steps x simulations stepped in flight physics
        c, sh = self.cfg, scenario.ship
        self._cfgv = np.array([dt, c.approach_speed, c.position_tolerance, c.hold_time,
                               sh.deck_height, self.hold_z, np.nan, c.touchdown_speed,
                               c.final_segment, np.nan, c.abort_error, c.abort_height,
                               c.abort_speed, c.decision_error, c.climb_rate, c.max_go_arounds,
                               float(self.own_compensation), 1.0 - math.exp(-5.0 * dt),
                               c.max_descent_speed])
        # per-step buffers: give-ups, phase changes (events[i, :nev[i]], nev[-1] all of them)
        # and the step plan's near / coarse masks
        self._abort = np.zeros(n, bool)
        self._events, self._nev = np.zeros((n, 8), np.int64), np.zeros(n + 1, np.int64)
        self._near, self._coarse = np.zeros(n, bool), np.zeros(n, bool)
        self._sp = Setpoint(pos=np.zeros((n, 3)), vel=np.zeros((n, 3)), acc=np.zeros((n, 3)),
                            psi=np.zeros(n))
        self.truth = self._truth_buf = ShipState.empty(n)

    # --- set-up -------------------------------------------------------------------------------
    def allocate(self, sim: BatchSim, nrec: int) -> None:
        p = sim.plant
        m = p.model
        self.sim = sim
        fb = m.geom_bodyid[p.foot_geoms]
        # foot centres in the vehicle frame (legs extended) and their radius, m
        self.feet = m.body_pos[fb] + m.geom_pos[p.foot_geoms]
        self.foot_radius = float(m.geom_size[p.foot_geoms[0], 0])
        self.clearance = float(-self.feet[:, 2].max() + self.foot_radius)
        self.feet = np.ascontiguousarray(self.feet, dtype=float)
        self._cfgv[6], self._cfgv[9] = self.foot_radius, self.clearance
        rec = sim.recording
        # a lean recording (batch summaries) keeps the contact force, not the deck's track
        rows = 0 if rec.lean else nrec
        rec.extra.update(phase=np.zeros((rows, self.n), np.int8), deck_pos=np.zeros((rows, self.n, 3)),
                         deck_vel=np.zeros((rows, self.n, 3)), deck_yaw=np.zeros((rows, self.n)),
                         contact_force=np.zeros((nrec, self.n)))
        self.sensordata = sim.batch.bind("sensordata")
        self.eq_active = sim.batch.bind("eq_active")
        self.eq_data = sim.batch.expand("eq_data")
        # radius of the sphere about the vehicle's origin that holds every foot, any attitude
        self.reach = float(np.linalg.norm(self.feet, axis=1).max() + self.foot_radius)
        self._flags = sim.batch.expand("opt.disableflags")
        self._flags_base = self._flags.copy()
        self._flags_cull = self._flags_base | CULL_FLAGS[self.cull]
        self._leg_adr = np.asarray(p.leg_qpos_adr, dtype=np.int64)
        # constants of the per-step calls
        self._deck_mass = float(m.body_mass[p.deck])
        self._z_adr, self._vz_adr = p.qpos_adr + 2, p.qvel_adr + 2
        self._cull_on = self.cull != "off"
        self._force = rec.extra["contact_force"]
        self._all = np.arange(self.n)
        self._drive_deck(sim)
        sim.batch.forward()

    def _drive_deck(self, sim: BatchSim) -> None:
        """Write the ship's state into the deck joints and its acceleration as a force."""
        p = sim.plant
        st = self.truth if self._truth_t == self.ship.t else self.ship.state()
        _drive(sim.qpos, sim.qvel, sim.qfrc_applied, p.deck_qpos_adr, p.deck_qvel_adr,
               self._deck_mass, st.pos, st.yaw, st.vel, st.yaw_rate, st.acc, sim.active)
        self.truth = st

    # --- Task protocol --------------------------------------------------------------------------
    def setpoint(self, t: float, obs: Observation) -> Setpoint:
        st = self.truth = self.ship.state(out=self._truth_buf)
        self._truth_t = self.ship.t
        self._euler = obs.euler
        sp = self._sp
        nabort = _logic(t, obs.pos, obs.euler, st.pos, st.vel, st.yaw, st.acc,
                        self._deck_noise.next(), self._dn, self._cfgv, self.feet, self._started,
                        self.ship.freq, self._st, self.rabbit, self.rabbit_vel, self.rabbit_acc,
                        self._spot_y, self.phase, self.go_arounds, self.sim.active, self._events,
                        self._nev, sp.pos, sp.vel, sp.acc, sp.psi, self._abort)
        self._started = True
        self._log(t)
        if nabort:
            self.sim.finish(self._abort, ExitStatus.ABORTED,
                            f"gave up after {self.cfg.max_go_arounds} go-arounds",
                            int(round(t / self.sim.dt)) - 1)
        return sp

    def _log(self, t: float) -> None:
        """Phase changes the kernels made this step into phase_log."""
        nev = self._nev
        if nev[-1]:
            events = self._events
            for i in np.flatnonzero(nev[:-1]):
                for ph in events[i, :nev[i]]:
                    self.phase_log[i].append((PHASE_NAMES[ph], round(t, 3)))
            nev[:] = 0

    def _to(self, mask: np.ndarray, phase: int, t: float) -> None:
        """The simulations in mask into phase (the kernels' _to), logged."""
        for i in np.flatnonzero(mask):
            _to(i, phase, self.phase, self.sim.active, self._events, self._nev)
        self._log(t)

    def shape_command(self, t: float, sim: BatchSim, cmd) -> None:
        """After touchdown: level the vehicle on its gear while thrust ramps to zero, yaw off."""
        if self._prev_euler is None:
            self._prev_euler = np.empty((self.n, 3))
            self._level = np.array([self.cfg.thrust_cut_time, sim.controller.limits.u_rp_max,
                                    self.sc.controller.gains.theta.kp,
                                    self.sc.controller.gains.theta.kd,
                                    self.sc.controller.gains.phi.kp,
                                    self.sc.controller.gains.phi.kd, sim.dt])
            started = False
        else:
            started = True
        _shape(t, np.ascontiguousarray(self._euler), self._prev_euler, started, self.phase,
               self.touchdown_at, self._level, cmd.u)

    def before_step(self, t: float, sim: BatchSim) -> None:
        self._drive_deck(sim)

    def step(self, t: float, sim: BatchSim, k: int) -> None:
        """Coarse steps in flight and once settled; one physics step at a time from just above
        the deck until settled, so that contact figures are resolved at the physics rate."""
        mon = self.monitor
        near, coarse_mask = self._near, self._coarse
        # far above the deck (see CULL_MARGIN) the simulation steps in flight physics
        nfar, nnear, nlanded, ncoarse = _step_plan(
            sim.qpos, sim.qvel, self._z_adr, self._vz_adr, self.truth.pos, self.truth.vel,
            sim.active, self.phase, mon.first_contact, self.clearance, self.reach, sim.dt,
            self._cull_on, self._flags, self._flags_base, self._flags_cull, near, coarse_mask)
        self.culled += nfar
        coarse = self._all if ncoarse == self.n else np.flatnonzero(coarse_mask)
        sim.step(coarse, sim.substeps, k)
        force = self._force
        force[k] = 0.0
        if nnear == 0 and nlanded == 0:
            return
        p = sim.plant
        cfg = self.cfg
        a, v = p.deck_qpos_adr, p.deck_qvel_adr

        def feed(ids, tt, dt):
            f = self.sensordata[ids][:, p.touch_adr]
            force[k, ids] = np.maximum(force[k, ids], f.sum(axis=1))
            q, qd = sim.qpos[ids], sim.qvel[ids]
            mon.update(ids, tt, dt, f, q[:, p.qpos_adr:p.qpos_adr + 3],
                       qd[:, p.qvel_adr:p.qvel_adr + 3], q[:, p.qpos_adr + 3:p.qpos_adr + 7],
                       q[:, a:a + 3], qd[:, v:v + 3], q[:, a + 3], qd[:, v + 3],
                       cfg.settle_speed, cfg.settle_time)

        on_deck = coarse[(self.phase[coarse] >= LANDED) & sim.active[coarse]]
        if len(on_deck):
            feed(on_deck, t + sim.dt, sim.dt)
        ids = np.flatnonzero(near)
        h = sim.batch.model.opt.timestep
        for j in range(sim.substeps if len(ids) else 0):
            sim.step(ids, 1, k)
            ids = ids[sim.active[ids]]
            if len(ids) == 0:
                break
            feed(ids, t + (j + 1) * h, h)

    def after_step(self, t: float, sim: BatchSim, status, reason) -> None:
        cfg = self.cfg
        self.ship.advance(sim.dt)
        kk = int(round(t / sim.dt)) - 1    # the control step just taken
        k = kk
        rec = sim.recording.extra
        st = self.truth
        if not sim.recording.lean:
            rec["phase"][kk] = self.phase
            rec["deck_pos"][kk] = st.pos
            rec["deck_vel"][kk] = st.vel
            rec["deck_yaw"][kk] = st.yaw
        # weight on gear, from the legs' own compression sensors
        touched = _weight_on_gear(sim.qpos, self._leg_adr, sim.active, self.phase,
                                  cfg.contact_compression, self.touchdown_at, t,
                                  self.monitor.first_contact, self._events, self._nev)
        self._log(t)
        mon = self.monitor
        if not touched:
            return   # everything below concerns simulations that have touched the deck
        # failures after contact
        dead = sim.active & mon.touched
        tipped = dead & (mon.max_tilt > math.radians(cfg.success.max_tilt_deg))
        sim.finish(tipped, ExitStatus.TIPPED_OVER,
                   f"tipped over: tilt above {cfg.success.max_tilt_deg:g} deg", k)
        sim.finish(dead & mon.off_deck, ExitStatus.SLID_OFF, "slid off the deck", k)
        late = dead & ~np.isfinite(mon.settled_at) & \
            (t - mon.first_contact > cfg.success.settle_within)
        sim.finish(late, ExitStatus.CRASHED,
                   f"did not settle within {cfg.success.settle_within:g} s of first contact", k)
        # on all four feet inside the grid -> landed; measure creep, then lock
        grounded = sim.active & np.isfinite(mon.grounded_at) & (self.phase < LANDED)
        if grounded.any():
            self._to(grounded, LANDED, t)
            self._settle_xy[grounded] = deck_frame(sim.pos, st.pos, st.yaw)[grounded]
        lock_now = sim.active & (self.phase == LANDED) & \
            (elapsed(mon.grounded_at, t) >= cfg.lock_delay)
        if lock_now.any():
            xy = deck_frame(sim.pos, st.pos, st.yaw)
            self.creep[lock_now] = (rownorm(xy - self._settle_xy)
                                    / max(cfg.lock_delay, 1e-9))[lock_now]
            if cfg.lock:
                self._engage_lock(np.flatnonzero(lock_now))
                self.locked_at[lock_now] = t
                self._to(lock_now, LOCKED, t)
            else:
                self.locked_at[lock_now] = t
        done_at = self.locked_at + cfg.post_landing_time
        done = sim.active & np.isfinite(self.locked_at) & (t >= done_at - 1e-9)
        if done.any():
            for i in np.flatnonzero(done):
                ok, why = self.judge(i)
                sim.finish(np.arange(self.n) == i, ExitStatus.LANDED if ok else ExitStatus.CRASHED,
                           why, k)

    def _engage_lock(self, ids: np.ndarray) -> None:
        """Weld the vehicle to the deck where it stands now."""
        p = self.sim.plant
        for i in ids:
            d = self.sim.batch.get_data(i)
            m = self.sim.batch.get_model(i)
            mujoco.mj_kinematics(m, d)
            # the weld holds the vehicle (body2) at this pose in the deck's (body1) frame
            x1, q1 = d.xpos[p.deck], d.xquat[p.deck]
            x2, q2 = d.xpos[p.body], d.xquat[p.body]
            q1inv = np.array([q1[0], -q1[1], -q1[2], -q1[3]])
            relpos = np.zeros(3)
            mujoco.mju_rotVecQuat(relpos, x2 - x1, q1inv)
            relq = np.zeros(4)
            mujoco.mju_mulQuat(relq, q1inv, q2)
            self.eq_data[i, p.lock, 0:3] = 0.0
            self.eq_data[i, p.lock, 3:6] = relpos
            self.eq_data[i, p.lock, 6:10] = relq
        self.eq_active[ids, p.lock] = 1.0

    def finalize(self, sim: BatchSim) -> None:
        sim.finish(sim.active.copy(), ExitStatus.TIMED_OUT,
                   f"never landed within {self.sc.simulation.duration:g} s",
                   int(sim.end_step.max()))

    # --- report -----------------------------------------------------------------------------------
    def judge(self, i: int) -> tuple[bool, str]:
        s = self.cfg.success
        mon = self.monitor
        problems = []
        err = float(np.linalg.norm(mon.error_deck[i]))
        vz = float(-mon.rel_vel[i, 2])
        if err > s.max_position_error:
            problems.append(f"position error {err:.3f} m > {s.max_position_error:g} m")
        if vz > s.max_vertical_speed:
            problems.append(f"touchdown too hard: {vz:.2f} m/s > {s.max_vertical_speed:g} m/s")
        if not np.isfinite(mon.settled_at[i]) or \
                mon.settled_at[i] - mon.first_contact[i] > s.settle_within:
            problems.append(f"did not settle within {s.settle_within:g} s")
        if mon.max_tilt[i] > math.radians(s.max_tilt_deg):
            problems.append("tipped over")
        if mon.off_deck[i]:
            problems.append("slid off the deck")
        if problems:
            return False, "; ".join(problems)
        return True, "landed within the success criteria"

    def report(self, i: int, status, reason) -> dict:
        mon = self.monitor

        def f(x):
            x = float(x)
            return None if not math.isfinite(x) else x

        return {
            "status": status.name.lower(),
            "success": status == ExitStatus.LANDED,
            "reason": reason,
            "phases": [{"phase": p, "t": t} for p, t in self.phase_log[i]],
            "go_arounds": int(self.go_arounds[i]),
            "planned_contact_time": f(self.plan_crest[i]),
            "first_contact_time": f(mon.first_contact[i]),
            "position_error": f(np.linalg.norm(mon.error_deck[i])),
            "position_error_deck_xy": [f(v) for v in mon.error_deck[i]],
            "relative_velocity": [f(v) for v in mon.rel_vel[i]],
            "relative_vertical_speed": f(-mon.rel_vel[i, 2]),
            "relative_horizontal_speed": f(np.linalg.norm(mon.rel_vel[i, :2])),
            "deck_vertical_speed": f(mon.deck_vz[i]),
            "peak_normal_force": f(mon.peak_force[i]),
            "first_impact_peak_force": f(mon.first_peak[i]),
            "load_factor": f(mon.peak_force[i] / mon.weight),
            "first_impact_impulse": f(mon.impulse[i]),
            "bounces": int(mon.bounces[i]),
            "bounce_height": f(mon.bounce_height[i]),
            "tilt_at_touchdown_deg": f(np.degrees(mon.tilt[i])),
            "max_tilt_deg": f(np.degrees(mon.max_tilt[i])),
            "tipped_over": bool(mon.max_tilt[i] > math.radians(self.cfg.success.max_tilt_deg)),
            "slid_off": bool(mon.off_deck[i]),
            "settled": bool(np.isfinite(mon.settled_at[i])),
            "settle_time_after_contact": f(mon.settled_at[i] - mon.first_contact[i]),
            "creep_before_lock": f(self.creep[i]),
            "lock_time": f(self.locked_at[i]),
        }


def run_landing(scenario: Scenario, seeds, *, nthread=None, progress=None,
                overrides: dict | None = None, lean: bool = False):
    """Land nsim = len(seeds) simulations; return the BatchResult and the task (its reports).

    lean: a lean recording (mjlander.simulation.Recording.LEAN), for batch summaries."""
    seeds = np.atleast_1d(seeds)
    sim = BatchSim(scenario, seeds, nthread=nthread, overrides=overrides)
    task = ShipLanding(scenario, seeds, sim.params)
    res = sim.run(task, progress=progress, lean=lean)
    return res, task


