"""ShipLanding: the landing as a task of the loop (mjlander.core.contract), tying the deck, the
landing controller (guidance), the step plan near the deck, the touchdown monitor, the lock and the
judging together. Each of those lives in its own module of this package."""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Scenario
from mjlander.config.landing import PREDICTORS
from mjlander.core.contract import Ends, ExitStatus, Observation, Setpoint, StepPlan, Task
from mjlander.core.filters import LowPass
from mjlander.core.geometry import rownorm
from mjlander.core.jit import entry
from mjlander.sim.loop import BatchSim
from mjlander.sim.physics import Physics
from mjlander.sim.recording import zeros
from mjlander.sim.variation import draw
from mjlander.tasks.landing.contact import (
    NEAR_DECK_PARAMS,
    DeckLock,
    level_on_gear,
    step_plan,
)
from mjlander.tasks.landing.estimator import amplitude_gain, sink_rate_gain
from mjlander.tasks.landing.guidance import (
    GAVE_UP_CANNOT_CLOSE,
    GAVE_UP_GO_AROUNDS,
    LANDING_PARAMS,
    LANDING_STATE,
    PREDICT_AR,
)
from mjlander.tasks.landing.judge import judge, touchdown_report
from mjlander.tasks.landing.mru import MotionReferenceUnit
from mjlander.tasks.landing.phases import (
    APPROACH,
    KEYS,
    LANDED,
    LOCKED,
    PHASE_LOG,
    enter,
    grounded_rows,
    lock_due_rows,
)
from mjlander.tasks.landing.predictor import initial_state as predictor_state
from mjlander.tasks.landing.predictor import predictor_params
from mjlander.tasks.landing.step import CONTACT_VIEW, after_step_step, observe_step, setpoint_step
from mjlander.tasks.landing.touchdown import TouchdownMonitor, deck_frame


class ShipLanding(Task):
    """The landing task for a batch (see mjlander.tasks.landing).

    Args:
      scenario: a scenario with ship and landing sections.
      seeds: per-simulation seeds, (nsim,).
      variation: the per-simulation values (mjlander.sim.variation.Variation; default: drawn
        from the seeds).

    The deck is the world's (Physics.deck: the loop drives it); the landing reads it from
    allocate on.
    """

    def __init__(self, scenario: Scenario, seeds, variation=None):
        if scenario.ship is None or scenario.landing is None:
            raise ValueError("a landing scenario needs ship and landing sections")
        self.sc = scenario
        self.cfg = scenario.landing
        self.seeds = np.atleast_1d(seeds)
        n = self.n = len(self.seeds)
        self.variation = draw(scenario, self.seeds) if variation is None else variation
        self.deck = None   # the world's deck (Physics.deck), from allocate on
        self.mru = MotionReferenceUnit(scenario, self.seeds)
        self.phase = np.full(n, APPROACH, dtype=int)
        self.phase_log: list[list[tuple[str, float]]] = [[(KEYS[APPROACH], 0.0)]
                                                         for _ in range(n)]
        # each phase's first entry per simulation, s (inf before it): phase_entered
        self.entered = np.full((n, len(KEYS)), np.inf)
        self.entered[:, APPROACH] = 0.0
        # the deck-motion predictor (predictor: ar), fed every control step from the start
        self.pred_prm = predictor_params(self.cfg.ar, scenario.simulation.control_period)
        self.pred = predictor_state(n)
        # the landing's constants (the vehicle's feet are filled in by allocate)
        self.prm = landing_params(scenario, self.pred_prm)
        self.predicts = self.prm[0]["predictor"] == PREDICT_AR
        self.state = None   # the per-simulation state (LANDING_STATE), made by allocate
        self.touchdown_at = np.full(n, np.nan)   # weight on gear detected, s
        self.wod_at_contact = np.full((n, 2), np.nan)   # wind over deck: m/s, rad off the bow
        self.locked_at = np.full(n, np.nan)
        self.creep = np.full(n, np.nan)          # m/s, deck-frame drift before the lock
        self._settle_xy = np.full((n, 2), np.nan)
        self._started = False               # setpoint has been called
        self._prev_euler = None
        self.monitor = None   # TouchdownMonitor, made by allocate (it needs the model)
        self.cull = scenario.simulation.flight_physics != "off"
        self.culled = 0      # control steps x simulations stepped in flight physics
        self._sp = Setpoint.empty(n)
        self._plan = StepPlan(n, flight=self.cull)
        self._log_rows = np.zeros(n, PHASE_LOG)   # phase changes in kernels, for phase_log
        self._log_n = self._log_rows["n"]         # their count (a view)
        self._guard = (np.zeros(n, bool), np.zeros(n, bool))   # grounded, lock_due: (nsim,)
        # the hooks' kernels' entry points (core.jit.entry), made at their first call
        self._setpoint_step = self._after_step_step = self._observe_step = None
        self._level_on_gear = self._step_plan = None

    # --- the loop's hooks ------------------------------------------------------------------------
    def allocate(self, physics: Physics, nrec: int) -> None:
        p = physics.plant
        self.physics = physics
        self.deck = physics.deck
        # the per-simulation state, one row per simulation; the named attributes are views of
        # its fields (task.plan_crest, task.go_arounds, ...)
        self.state = initial_state(self.sc, self.variation, self.deck.wave_frequency)
        for name in LANDING_STATE.names:
            setattr(self, name, self.state[name])
        # foot centres in the vehicle frame (legs extended) and their radius, m
        self.feet, self.foot_radius = p.feet, p.foot_radius
        self.clearance = float(-self.feet[:, 2].max() + self.foot_radius)
        prm = self.prm[0]
        prm["feet"], prm["foot_radius"], prm["clearance"] = self.feet, self.foot_radius, \
            self.clearance
        rec = physics.recording
        rec.extra.update({k: zeros(shape, dtype) for k, (shape, dtype) in
                          recording_channels(nrec, self.n, rec.lean, self.sc.rolls).items()})
        self._target = rec.extra["target"]
        x = rec.extra   # the deck's track records, in after_step_step's order
        self._track = (x["phase"], x["deck_pos"], x["deck_vel"], x["deck_yaw"],
                       x.get("deck_pitch", x["deck_yaw"]), x.get("deck_roll", x["deck_yaw"]))
        self.lock = DeckLock(physics)
        # radius of the sphere about the vehicle's origin that holds every foot, any attitude
        self.reach = float(np.linalg.norm(self.feet, axis=1).max() + self.foot_radius)
        self._leg_adr = np.asarray(p.leg_qpos_adr, dtype=np.int64)
        near = self.near = np.zeros(1, NEAR_DECK_PARAMS)
        near["z_adr"], near["vz_adr"] = p.qpos_adr + 2, p.qvel_adr + 2
        near["clearance"], near["reach"], near["dt"] = self.clearance, self.reach, physics.dt
        near["thrust_cut"] = self.cfg.thrust_cut_time
        near["fine_height"] = self.sc.simulation.fine_height
        # levelling on the gear flies the controller's own pitch and roll gains
        self._level = physics.attitude_gains()
        near["level_limit"] = self._level.limit
        self._force = rec.extra["contact_force"]
        view = self._contact_view = np.zeros(1, CONTACT_VIEW)
        view["qpos_adr"], view["qvel_adr"] = p.qpos_adr, p.qvel_adr
        view["deck_qpos_adr"], view["deck_qvel_adr"] = p.deck_qpos_adr, p.deck_qvel_adr
        view["rolling"] = rolling = p.deck_joints == 6
        if rolling:
            view["lever"] = self.deck.ship.lever
        self._touch_adr = np.asarray(p.touch_adr, dtype=np.int64)
        self.monitor = TouchdownMonitor.of(p, self.n, p.vehicle.mass, self.cfg)

    def setpoint(self, t: float, obs: Observation, ends: Ends) -> Setpoint:
        self._euler = obs.euler
        mru, truth = self.mru, self.deck.state()
        spot_noise, att_noise = mru.draws()
        # one compiled call (landing.step): the deck measured, the predictor fed, guidance, and
        # what the vehicle should be at, truly: the deck's spot and the planned height (no lag)
        args = (float(t), int(round(t / self.physics.dt)), obs.pos, obs.euler, truth.rows,
                spot_noise, mru.spot_std, att_noise, mru.attitude_std, mru.rows, self.predicts,
                self.pred_prm, self.pred, self._started, self.prm, self.state, self.phase,
                self.physics.active, self._log_rows, self._sp.rows, self._target)
        if self._setpoint_step is None:   # the loop's observation arrays keep their types
            nabort, nlog = setpoint_step(*args)
            self._setpoint_step = entry(setpoint_step)
        else:
            nabort, nlog = self._setpoint_step(*args)
        self._started = True
        if nlog:
            self._log(t)
        if nabort:
            ends.add(self.gave_up == GAVE_UP_GO_AROUNDS, ExitStatus.ABORTED,
                     f"gave up after {self.cfg.max_go_arounds} go-arounds")
            ends.add(self.gave_up == GAVE_UP_CANNOT_CLOSE, ExitStatus.ABORTED,
                     "cannot close on the ship: no progress toward it (the ship is too fast "
                     "or turns too hard for this vehicle)")
        return self._sp

    def shape_command(self, t: float, cmd) -> None:
        """After touchdown: level the vehicle on its gear while thrust ramps to zero, yaw off."""
        started = self._prev_euler is not None
        if not started:
            self._prev_euler = np.empty((self.n, 3))
        g = self._level
        args = (float(t), np.ascontiguousarray(self._euler, dtype=float), self._prev_euler,
                started, self.phase, self.touchdown_at, g.kp, g.kd, self.near, cmd.u)
        if self._level_on_gear is None:   # cmd: the controller's own Command, every step
            level_on_gear(*args)
            self._level_on_gear = entry(level_on_gear)
        else:
            self._level_on_gear(*args)

    def plan_step(self, t: float, physics: Physics, k: int) -> StepPlan:
        """Coarse steps in flight and once settled; one physics step at a time from just above
        the deck until settled, so that contact figures are resolved at the physics rate."""
        plan = self._plan   # (row k of the contact force record is still the zeros it was made)
        args = (physics.qpos, physics.qvel, self.deck.truth.rows, physics.active, self.phase,
                self.monitor.first_contact, self.near, plan.rows)
        if self._step_plan is None:   # the same arrays every step
            ncoarse, nfine, nwatch, nfar = step_plan(*args)
            self._step_plan = entry(step_plan)
        else:
            ncoarse, nfine, nwatch, nfar = self._step_plan(*args)
        plan.counts = (ncoarse, nfine, nwatch)
        if self.cull:
            self.culled += nfar
        return plan

    def observe_contact(self, ids: np.ndarray, t: float, dt: float, k: int) -> None:
        """Feed the touchdown monitor and the contact force record (one compiled call,
        landing.step.observe_step)."""
        sim, mon = self.physics, self.monitor
        args = (np.ascontiguousarray(ids, np.int64), float(t), float(dt), int(k), sim.sensordata,
                sim.qpos, sim.qvel, self._touch_adr, self._contact_view, self._force,
                mon.prm, mon.state)
        if self._observe_step is None:   # the loop's state arrays keep their types
            observe_step(*args)
            self._observe_step = entry(observe_step)
        else:
            self._observe_step(*args)

    def after_step(self, t: float, sim: Physics, ends: Ends) -> None:
        k = int(round(t / sim.dt)) - 1    # the control step just taken
        st = self.deck.truth      # the deck at the step's start, t - dt (the loop has moved the
                                  # ship on; its state is computed anew when next asked for)
        mon = self.monitor
        # one compiled call (landing.step): the deck's track recorded, the guard to touchdown
        args = (float(t), k, not sim.recording.lean, self.sc.rolls, st.rows, *self._track,
                sim.qpos, self._leg_adr, self.phase, sim.active, self._log_rows,
                self.cfg.contact_compression, self.touchdown_at, mon.first_contact)
        if self._after_step_step is None:   # the same arrays every step
            touched, nlog = after_step_step(*args)
            self._after_step_step = entry(after_step_step)
        else:
            touched, nlog = self._after_step_step(*args)
        if nlog:
            self._log(t)
        if not touched:
            return   # everything below concerns simulations that have touched the deck
        new = mon.touched & np.isnan(self.wod_at_contact[:, 0])
        if new.any():
            self.wod_at_contact[new] = sim.wind_over_deck()[new]
        self._judge_contact(t, sim, ends, st)

    def _judge_contact(self, t, sim, ends, st) -> None:
        """Failures after contact; landed -> locked; the end of a landing, judged."""
        cfg, mon = self.cfg, self.monitor
        s = cfg.success
        dead = sim.active & mon.touched
        ends.add(dead & (mon.max_tilt > math.radians(s.max_tilt_deg)), ExitStatus.TIPPED_OVER,
                 f"tipped over: tilt above {s.max_tilt_deg:g} deg")
        ends.add(dead & mon.off_deck, ExitStatus.SLID_OFF, "slid off the deck")
        late = dead & ~np.isfinite(mon.settled_at) & (t - mon.first_contact > s.settle_within)
        ends.add(late, ExitStatus.CRASHED,
                 f"did not settle within {s.settle_within:g} s of first contact")
        # on all four feet inside the grid -> landed; measure creep, then lock
        alive = ends.alive
        grounded, lock_now = self._guard
        if grounded_rows(alive, mon.grounded_at, self.phase, grounded):
            self._enter(grounded, LANDED, t)
            self._settle_xy[grounded] = deck_frame(sim.pos, st.pos, st.yaw)[grounded]
        # (once: without the lock, locked_at is when it would have engaged)
        if lock_due_rows(alive, self.phase, self.locked_at, mon.grounded_at, t, cfg.lock_delay,
                         lock_now):
            xy = deck_frame(sim.pos, st.pos, st.yaw)
            self.creep[lock_now] = (rownorm(xy - self._settle_xy)
                                    / max(cfg.lock_delay, 1e-9))[lock_now]
            if cfg.lock:
                self.lock.engage(np.flatnonzero(lock_now))
                self.locked_at[lock_now] = t
                self._enter(lock_now, LOCKED, t)
            else:
                self.locked_at[lock_now] = t
        done = alive & np.isfinite(self.locked_at) & \
            (t >= self.locked_at + cfg.post_landing_time - 1e-9)
        for i in np.flatnonzero(done):
            ok, why = self.judge(i)
            ends.add(np.arange(self.n) == i, ExitStatus.LANDED if ok else ExitStatus.CRASHED,
                     why)

    def record_nbytes(self, nrec: int, lean: bool) -> int:
        return channels_nbytes(recording_channels(nrec, self.n, lean, self.sc.rolls))

    def finalize(self, sim: Physics, ends: Ends) -> None:
        ends.add(sim.active.copy(), ExitStatus.TIMED_OUT,
                 f"never landed within {self.sc.simulation.duration:g} s")

    def judge(self, i: int) -> tuple[bool, str]:
        return judge(self.cfg.success, self.monitor, i)

    def report(self, i: int, status: ExitStatus, reason: str) -> dict:
        return touchdown_report(self, i, status, reason)

    # --- the phase log ------------------------------------------------------------------------
    def _log(self, t: float) -> None:
        """Phase changes the kernels made this step into phase_log."""
        n = self._log_n
        if np.count_nonzero(n):
            events = self._log_rows["events"]
            for i in np.flatnonzero(n):
                for ph in events[i, :n[i]]:
                    self.phase_log[i].append((KEYS[ph], round(t, 3)))
                    self.entered[i, ph] = min(self.entered[i, ph], t)
            n[:] = 0

    def phase_entered(self, name: str) -> np.ndarray | None:
        """Each simulation's first entry into the landing phase name (approach, ..., locked),
        s, inf before it (the contract's query: faults.phase)."""
        return self.entered[:, KEYS.index(name)] if name in KEYS else None

    def _enter(self, mask: np.ndarray, phase: int, t: float) -> None:
        """The simulations in mask into phase (the kernels' enter), logged."""
        for i in np.flatnonzero(mask):
            enter(i, phase, self.phase, self.physics.active, self._log_rows)
        self._log(t)


def recording_channels(nrec: int, n: int, lean: bool, rolls: bool) -> dict:
    """The landing's recording channels for nrec control steps of n simulations: {name: (shape,
    dtype)}. A lean recording (batch summaries) keeps the contact force and the true target, not
    the deck's track; a rolling deck adds its pitch and roll, rad."""
    rows = 0 if lean else nrec
    f8 = np.float64
    out = dict(phase=((rows, n), np.int8), deck_pos=((rows, n, 3), f8),
               deck_vel=((rows, n, 3), f8), deck_yaw=((rows, n), f8),
               contact_force=((nrec, n), f8), target=((nrec, n, 3), f8))
    if rolls:
        out.update(deck_pitch=((rows, n), f8), deck_roll=((rows, n), f8))
    return out


def channels_nbytes(channels: dict) -> int:
    """Bytes of recording channels {name: (shape, dtype)}."""
    return sum(math.prod(shape) * np.dtype(dtype).itemsize for shape, dtype in channels.values())


def landing_params(sc: Scenario, pred_prm: np.ndarray) -> np.ndarray:
    """The landing's constants (LANDING_PARAMS, (1,)), but the vehicle's feet; pred_prm: the
    predictor's (PREDICTOR_PARAMS), whose sample period and forecast length the descent reads."""
    c, dt = sc.landing, sc.simulation.control_period
    prm = np.zeros(1, LANDING_PARAMS)
    p = prm[0]
    p["dt"], p["approach_speed"] = dt, c.approach_speed
    p["position_tolerance"], p["hold_time"] = c.position_tolerance, c.hold_time
    p["deck_height"], p["hold_z"] = sc.ship.deck_height, sc.ship.deck_height + c.holding_altitude
    p["touchdown_speed"], p["final_segment"] = c.touchdown_speed, c.final_segment
    p["abort_error"], p["abort_height"] = c.abort_error, c.abort_height
    p["abort_speed"], p["decision_error"] = c.abort_speed, c.decision_error
    p["climb_rate"], p["max_descent_speed"] = c.climb_rate, c.max_descent_speed
    p["max_go_arounds"] = c.max_go_arounds
    # a controller that filters its reference itself (filter_reference) gets the raw spot and the
    # undelayed profile: compensating here as well would count the lag twice
    p["own_compensation"] = not sc.controller.filter_reference
    p["compensate"] = c.compensation == "lag"
    p["sink_rate_gain"], p["amplitude_gain"] = sink_rate_gain(dt), amplitude_gain(dt)
    p["predictor"] = PREDICTORS.index(c.predictor)
    q = c.quiescence
    p["decision_height"] = c.decision_height
    p["quiet_roll"], p["quiet_pitch"] = math.radians(q.roll_deg), math.radians(q.pitch_deg)
    p["quiet_rate"], p["quiet_after"], p["lead"] = q.heave_rate, q.after, q.lead
    p["max_deck_roll"] = math.radians(c.success.max_deck_roll_deg)
    p["max_deck_pitch"] = math.radians(c.success.max_deck_pitch_deg)
    p["ts"], p["nh"] = pred_prm[0]["ts"], pred_prm[0]["nh"]
    return prm


def initial_state(sc: Scenario, variation, wave_frequency: np.ndarray) -> np.ndarray:
    """The landing's per-simulation state at the start (LANDING_STATE, (nsim,))."""
    n, dt = len(wave_frequency), sc.simulation.control_period
    st = np.zeros(n, LANDING_STATE)
    for name in LANDING_STATE.names:
        if LANDING_STATE[name] == np.float64:
            st[name] = np.nan
    st["z_ref"] = sc.ship.deck_height + sc.landing.holding_altitude
    for name in ("vz_est", "prev_z", "height_bias", "prof_y", "close_since"):
        st[name] = 0.0
    st["close_best"] = np.inf
    wc = variation.translation_cutoff
    # the spot's filter (LowPass(omega_c), as the vehicle's position); the height profile's
    # filter (filter_reference) has the same gain
    st["a_spot"] = LowPass(wc, dt).a
    # the position filter delays the vehicle's height estimate by 1 / omega_c: the height
    # profile is commanded that much late so that the true height follows it on time (a
    # controller with filter_reference does this itself)
    lagged = sc.landing.compensation == "lag" and not sc.controller.filter_reference
    st["filter_lag"] = 1.0 / wc if lagged else 0.0 * wc
    st["wave_frequency"] = wave_frequency
    return st


def run_landing(scenario: Scenario, seeds, *, nthread=None, progress=None,
                overrides: dict | None = None, lean: bool = False):
    """Land nsim = len(seeds) simulations; return the BatchResult and the task (its reports).

    lean: a lean recording (mjlander.sim.recording.Recording.LEAN), for batch summaries."""
    seeds = np.atleast_1d(seeds)
    sim = BatchSim(scenario, seeds, nthread=nthread, overrides=overrides)
    task = ShipLanding(scenario, seeds, sim.variation)
    res = sim.run(task, progress=progress, lean=lean)
    return res, task
