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
from mjlander.reference import Setpoint
from mjlander.rng import BlockStream
from mjlander.rotations import clip, euler_to_quat, quat_rotate, rownorm, wrap
from mjlander.sensors import LowPass
from mjlander.ship import Ship
from mjlander.simulation import BatchSim, ExitStatus, Observation
from mjlander.touchdown import TouchdownMonitor, deck_frame, elapsed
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


def ship_from_config(sc: Scenario, params: dict) -> Ship:
    """The batch's ship, with the per-simulation values of mjlander.variation."""
    s = sc.ship
    n = len(params["ship.speed"])
    return Ship(start=np.broadcast_to(s.start, (n, 2)), heading_deg=params["ship.heading_deg"],
                speed=params["ship.speed"], turn_rate_deg=params["ship.turn_rate_deg"],
                deck_height=s.deck_height, wave_amplitude=params["ship.wave_amplitude"],
                wave_frequency=params["ship.wave_frequency"], wave_phase=params["ship.wave_phase"],
                changes=[(c[0], c[1], c[2]) for c in s.changes])


def hermite(t, T, p0, v0, p1, v1):
    """Cubic Hermite position, velocity, acceleration at t in [0, T] (arrays broadcast)."""
    s = clip(t / T, 0.0, 1.0)
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, \
        s**3 - s**2
    d00, d10, d01, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
    a00, a10, a01, a11 = 12 * s - 6, 6 * s - 4, -12 * s + 6, 6 * s - 2
    p = h00 * p0 + h10 * T * v0 + h01 * p1 + h11 * T * v1
    v = (d00 * p0 + d10 * T * v0 + d01 * p1 + d11 * T * v1) / T
    a = (a00 * p0 + a10 * T * v0 + a01 * p1 + a11 * T * v1) / T**2
    return p, v, a


def entry_duration(drop: float, v_end: float, v_max: float, a_max: float = 1.0) -> float:
    """Shortest cubic from rest over a drop of drop m, ending at v_end m/s, within v_max, a_max."""
    s = np.linspace(0.0, 1.0, 201)
    for T in np.arange(1.0, 120.0, 0.25):
        _, v, a = hermite(s * T, T, drop, 0.0, 0.0, -v_end)
        if np.abs(v).max() <= v_max and np.abs(a).max() <= a_max:
            return float(T)
    return 120.0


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
        self.rabbit = None                 # approach setpoint, m, (n, 2)
        self.z_ref = np.full(n, self.hold_z)
        self.within_since = np.full(n, np.nan)
        self.plan_start = np.full(n, np.nan)     # descent start time, s
        self.plan_crest = np.full(n, np.nan)     # planned contact time, s
        self.plan_z = np.full(n, np.nan)         # planned vehicle height at contact, m
        self.plan_T1 = np.full(n, np.nan)
        self.plan_crest_height = np.full(n, np.nan)  # predicted deck height at the crest, m
        self.go_arounds = np.zeros(n, int)
        self.touchdown_at = np.full(n, np.nan)   # weight on gear detected, s
        self.locked_at = np.full(n, np.nan)
        self.creep = np.full(n, np.nan)          # m/s, deck-frame drift before the lock
        self._settle_xy = np.full((n, 2), np.nan)
        self._vz_est = np.zeros(n)
        self._prev_z = None
        self._prev_euler = None
        self._truth_t = None
        self.monitor = TouchdownMonitor(n, scenario.vehicle.mass * 9.81)
        wc = params["sensors.translation_cutoff"]
        self.spot_filter = LowPass(wc[:, None], scenario.simulation.control_period)
        # the position filter delays the vehicle's height estimate by 1 / omega_c: the height
        # profile is commanded that much late so that the true height follows it on time
        self.filter_lag = 1.0 / wc
        # a controller that filters its reference itself (filter_reference) gets the raw spot
        # and the undelayed profile: compensating here as well would count the lag twice
        self.own_compensation = not scenario.controller.filter_reference
        # with a filtered reference, the height loop's steady error (vertical drag changes as the
        # sink rate builds up: a few cm, i.e. tens of ms at the crest) is integrated out here
        self.profile_filter = LowPass(wc, scenario.simulation.control_period)
        self.height_bias = np.zeros(n)
        self.amp_est = np.full(n, np.nan)      # heave amplitude estimate, m
        self.cull = scenario.simulation.flight_physics   # see CULL_MARGIN
        self.culled = 0      # control steps x simulations stepped in flight physics
        if not self.own_compensation:
            self.filter_lag = 0.0 * wc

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
        self._drive_deck(sim)
        sim.batch.forward()

    def _drive_deck(self, sim: BatchSim) -> None:
        """Write the ship's state into the deck joints and its acceleration as a force."""
        p = sim.plant
        st = self.truth if self._truth_t == self.ship.t else self.ship.state()
        a, v = p.deck_qpos_adr, p.deck_qvel_adr
        act = sim.active
        mass = sim.plant.model.body_mass[p.deck]
        if act.all():
            sim.qpos[:, a:a + 3], sim.qpos[:, a + 3] = st.pos, st.yaw
            sim.qvel[:, v:v + 3], sim.qvel[:, v + 3] = st.vel, st.yaw_rate
            sim.qfrc_applied[:, v:v + 3], sim.qfrc_applied[:, v + 3] = mass * st.acc, 0.0
            self.truth = st
            return
        q = sim.qpos[:, a:a + 4].copy()
        q[:, :3], q[:, 3] = st.pos, st.yaw
        qd = np.concatenate([st.vel, st.yaw_rate[:, None]], axis=1)
        sim.qpos[act, a:a + 4] = q[act]
        sim.qvel[act, v:v + 4] = qd[act]
        f = np.zeros((self.n, 4))
        f[:, :3] = mass * st.acc
        sim.qfrc_applied[act, v:v + 4] = f[act]
        self.truth = st

    # --- Task protocol --------------------------------------------------------------------------
    def measure_deck(self):
        """Noisy deck measurement: spot position m, velocity m/s, yaw rad, each (nsim, ...)."""
        st = self.truth = self.ship.state()
        self._truth_t = self.ship.t
        noise = self._deck_noise.next() * self._dn
        return st.pos + noise[:, :3], st.vel + noise[:, 3:6], st.yaw + noise[:, 6], st.acc

    def setpoint(self, t: float, obs: Observation) -> Setpoint:
        cfg = self.cfg
        dt = self.sim.dt
        spot, dvel, dyaw, dacc = self.measure_deck()
        # the same filter as the vehicle's own position: the relative position carries no lag
        spot_f = self.spot_filter(spot)
        spot_ref = spot_f if self.own_compensation else spot
        self._euler = obs.euler
        z = obs.pos[:, 2]
        if self._prev_z is not None:
            a = 1.0 - math.exp(-5.0 * dt)
            self._vz_est += a * ((z - self._prev_z) / dt - self._vz_est)
        self._prev_z = z.copy()
        # horizontal: a setpoint ("rabbit") that starts at rest on the vehicle and accelerates
        # (at most rabbit_accel) to close on the spot at approach_speed, then rides on it
        if self.rabbit is None:
            self.rabbit = obs.pos[:, :2].copy()
            self.rabbit_vel = np.zeros((self.n, 2))
        app = self.phase == APPROACH
        rel = spot_ref[:, :2] - self.rabbit
        dist = rownorm(rel)
        closing = np.minimum(cfg.approach_speed, np.sqrt(2.0 * RABBIT_ACCEL * dist))
        want = dvel[:, :2] + rel / np.maximum(dist, 1e-9)[:, None] * closing[:, None]
        dv = want - self.rabbit_vel
        dvn = rownorm(dv)
        dv *= np.minimum(1.0, RABBIT_ACCEL * dt / np.maximum(dvn, 1e-12))[:, None]
        self.rabbit_acc = dv / dt
        self.rabbit_vel += dv
        self.rabbit += self.rabbit_vel * dt
        arrived = app & (dist < 0.05) & (rownorm(self.rabbit_vel - dvel[:, :2])
                                         < 0.2)
        self._to(arrived, ALIGN, t)
        on = self.phase != APPROACH
        self.rabbit[on] = spot_ref[on, :2]
        self.rabbit_vel[on] = dvel[on, :2]
        # heave amplitude, averaged from the deck measurements since alignment began
        w = self.ship.freq
        amp_now = np.hypot(spot[:, 2] - self.sc.ship.deck_height, dvel[:, 2] / w)
        est = self.phase >= ALIGN
        first = est & ~np.isfinite(self.amp_est)
        self.amp_est = np.where(first, amp_now, self.amp_est)
        self.amp_est = np.where(est & ~first, self.amp_est + AMP_GAIN * (amp_now - self.amp_est),
                                self.amp_est)
        herr = rownorm(obs.pos[:, :2] - spot_f[:, :2])
        within = herr <= cfg.position_tolerance
        # align -> hold once within tolerance for hold_time; plan the descent then
        al = self.phase == ALIGN
        self.within_since = np.where(al & within, np.where(np.isfinite(self.within_since),
                                                           self.within_since, t), np.nan)
        ready = al & within & (elapsed(self.within_since, t) >= cfg.hold_time)
        if ready.any():
            self._plan(np.flatnonzero(ready), t, spot, dvel)
            self._to(ready, HOLD, t)
        hold = self.phase == HOLD
        self._to(hold & ~within, ALIGN, t)
        self._to((self.phase == HOLD) & (t >= self.plan_start), DESCEND, t)
        # vertical reference
        zr = np.full(self.n, self.hold_z)
        vr = np.zeros(self.n)
        ar = np.zeros(self.n)
        d = self.phase == DESCEND
        if d.any():
            # a tilted vehicle meets the deck with its lowest foot: aim that foot at the crest
            q = euler_to_quat(obs.euler[:, 0], obs.euler[:, 1], obs.euler[:, 2])
            low = np.min([quat_rotate(q, np.broadcast_to(f, (self.n, 3)))[:, 2]
                          for f in self.feet], axis=0)
            self.plan_crest_height = np.where(d, self.sc.ship.deck_height + self.amp_est,
                                              self.plan_crest_height)
            self.plan_z = np.where(d, self.plan_crest_height + self.foot_radius - low,
                                   self.plan_z)
            tau = t - self.plan_start - self.filter_lag
            T1 = np.nan_to_num(self.plan_T1, nan=1.0)
            end1 = self.plan_z + cfg.touchdown_speed * cfg.final_segment
            zc, vc, ac = hermite(tau, T1, self.hold_z, 0.0, end1, -cfg.touchdown_speed)
            lin = tau > T1
            zl = end1 - cfg.touchdown_speed * (tau - T1)
            zr = np.where(d, np.where(lin, zl, zc), zr)
            vr = np.where(d, np.where(lin, -cfg.touchdown_speed, vc), vr)
            ar = np.where(d & ~lin, ac, ar)
            # abort: alignment lost, the profile not followed, or, close to the deck (below
            # abort_height, the decision height), a touchdown predicted too hard (the vehicle's
            # sink rate against the deck's vertical speed predicted for the planned contact:
            # still, at the crest) or off the spot by more than decision_error; or the crest
            # missed (past the planned contact with the deck falling away faster than the
            # descent: the next contact would be the rising deck hitting the vehicle mid-wave)
            height = z - spot[:, 2] - self.clearance
            sink = -self._vz_est
            missed = (t > self.plan_crest) & (dvel[:, 2] < -cfg.touchdown_speed)
            bad = d & ((herr > cfg.abort_error) | (np.abs(z - zr) > cfg.abort_error) | missed
                       | ((height < cfg.abort_height)
                          & ((sink > cfg.abort_speed) | (herr > cfg.decision_error))))
            if bad.any():
                self.go_arounds[bad] += 1
                self.z_ref[bad] = zr[bad]
                self._to(bad, GO_AROUND, t)
                over = bad & (self.go_arounds > cfg.max_go_arounds)
                self.sim.finish(over, ExitStatus.ABORTED,
                                f"gave up after {cfg.max_go_arounds} go-arounds",
                                int(round(t / dt)) - 1)
        if not self.own_compensation:
            zf = self.profile_filter(zr)
            dsc = self.phase == DESCEND
            self.height_bias = np.where(dsc, self.height_bias + HEIGHT_TRIM * (z - zf) * dt, 0.0)
            zr = zr - self.height_bias
        g = self.phase == GO_AROUND
        if g.any():
            self.z_ref = np.where(g, np.minimum(self.z_ref + cfg.climb_rate * dt, self.hold_z),
                                  self.z_ref)
            zr = np.where(g, self.z_ref, zr)
            vr = np.where(g & (self.z_ref < self.hold_z), cfg.climb_rate, vr)
            self._to(g & (self.z_ref >= self.hold_z), ALIGN, t)
        td = self.phase >= TOUCHDOWN
        if td.any():  # on the gear: no more pull toward the deck
            zr = np.where(td, z, zr)
        pos = np.zeros((self.n, 3))
        pos[:, :2] = self.rabbit
        pos[:, 2] = zr
        vel = np.concatenate([dvel[:, :2], vr[:, None]], axis=1)
        app = (self.phase == APPROACH)[:, None]
        acc = np.concatenate([np.where(app, self.rabbit_acc, dacc[:, :2]), ar[:, None]], axis=1)
        psi = np.asarray(wrap(dyaw), dtype=float)
        return Setpoint(pos=pos, vel=vel, acc=acc, psi=psi)

    def _plan(self, ids: np.ndarray, t: float, spot: np.ndarray, dvel: np.ndarray) -> None:
        """Plan descents for simulations ids to meet the deck at the next reachable crest."""
        cfg, ship = self.cfg, self.sc.ship
        w = self.ship.freq[ids]
        dz = spot[ids, 2] - ship.deck_height
        theta = np.arctan2(dz, dvel[ids, 2] / w)            # heave phase now
        amp = np.hypot(dz, dvel[ids, 2] / w)
        z_contact = ship.deck_height + amp + self.clearance
        self.plan_crest_height[ids] = ship.deck_height + amp
        for j, i in enumerate(ids):
            drop = self.hold_z - (z_contact[j] + cfg.touchdown_speed * cfg.final_segment)
            T1 = entry_duration(max(drop, 0.1), cfg.touchdown_speed, cfg.max_descent_speed)
            total = T1 + cfg.final_segment
            first = ((np.pi / 2 - theta[j]) % (2 * np.pi)) / w[j]
            period = 2 * np.pi / w[j]
            n_wait = max(0, math.ceil((total - first) / period - 1e-9))
            crest = t + first + n_wait * period
            self.plan_T1[i] = T1
            self.plan_crest[i] = crest
            self.plan_start[i] = crest - total
            self.plan_z[i] = z_contact[j]

    def _to(self, mask: np.ndarray, phase: int, t: float) -> None:
        if not mask.any():
            return
        mask = mask & (self.phase != phase) & self.sim.active
        name = Phase(phase).name.lower()
        for i in np.flatnonzero(mask):
            self.phase_log[i].append((name, round(t, 3)))
        self.phase[mask] = phase

    def shape_command(self, t: float, sim: BatchSim, cmd) -> None:
        """After touchdown: level the vehicle on its gear while thrust ramps to zero, yaw off."""
        euler = self._euler
        rate = (euler - self._prev_euler) / sim.dt if self._prev_euler is not None else 0 * euler
        self._prev_euler = euler.copy()
        td = self.phase >= TOUCHDOWN
        if not td.any():
            return
        s = clip(elapsed(self.touchdown_at, t) / self.cfg.thrust_cut_time,
                    0.0, 1.0)
        g = sim.scenario.controller.gains
        lim = sim.controller.limits.u_rp_max
        level = np.stack([-g.theta.kp * euler[:, 0] - g.theta.kd * rate[:, 0],
                          -g.phi.kp * euler[:, 1] - g.phi.kd * rate[:, 1]], axis=1)
        keep = (1.0 - s)[td, None]
        cmd.u[td, 0] *= keep[:, 0]
        cmd.u[td, 1:3] = clip(level[td], -lim, lim) * keep
        cmd.u[td, 3] = 0.0

    def before_step(self, t: float, sim: BatchSim) -> None:
        self._drive_deck(sim)

    def step(self, t: float, sim: BatchSim, k: int) -> None:
        """Coarse steps in flight and once settled; one physics step at a time from just above
        the deck until settled, so that contact figures are resolved at the physics rate."""
        p = sim.plant
        cfg = self.cfg
        mon = self.monitor
        height = sim.pos[:, 2] - self.truth.pos[:, 2] - self.clearance
        landed = self.phase >= LANDED
        near = sim.active & ~landed & ((height < NEAR_DECK) | mon.touched)
        coarse = np.flatnonzero(sim.active & ~near)
        if self.cull != "off":
            # every foot more than CULL_MARGIN above the deck's top after this control period,
            # whatever the attitude: no contact is possible, step in flight physics
            closing = np.abs(sim.vel[:, 2] - self.truth.vel[:, 2]) * sim.dt
            gap = sim.pos[:, 2] - self.truth.pos[:, 2] - self.reach - closing
            far = (gap > CULL_MARGIN) & ~landed & ~mon.touched
            self._flags[:] = np.where(far, self._flags_cull, self._flags_base)
            self.culled += far.sum()
        sim.step(coarse, sim.substeps, k)
        force = self.sim.recording.extra["contact_force"]
        force[k] = 0.0
        a, v = p.deck_qpos_adr, p.deck_qvel_adr

        def feed(ids, tt, dt):
            f = self.sensordata[ids][:, p.touch_adr]
            force[k, ids] = np.maximum(force[k, ids], f.sum(axis=1))
            q, qd = sim.qpos[ids], sim.qvel[ids]
            mon.update(ids, tt, dt, f, q[:, p.qpos_adr:p.qpos_adr + 3],
                       qd[:, p.qvel_adr:p.qvel_adr + 3], q[:, p.qpos_adr + 3:p.qpos_adr + 7],
                       q[:, a:a + 3], qd[:, v:v + 3], q[:, a + 3], qd[:, v + 3],
                       cfg.settle_speed, cfg.settle_time)

        on_deck = coarse[landed[coarse] & sim.active[coarse]]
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
        p = sim.plant
        # weight on gear, from the legs' own compression sensors
        comp = sim.qpos[:, p.leg_qpos_adr].max(axis=1)
        wog = sim.active & (comp > cfg.contact_compression) & (self.phase < TOUCHDOWN)
        self.touchdown_at[wog] = t
        self._to(wog, TOUCHDOWN, t)
        mon = self.monitor
        if not (mon.touched & sim.active).any():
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


