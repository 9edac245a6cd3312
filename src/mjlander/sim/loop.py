"""The simulation loop: nsim simulations of one scenario stepped together with mujoco.batch.

The loop owns time, steps MuJoCo and ends simulations. Every control period (default 10 ms, the
paper's sensor sample time) it checks and reads MuJoCo's state, runs sensing, asks the task for
its setpoint (mjlander.core.contract: the hooks and their order), runs the controller and the
allocator for all simulations at once (compiled kernels, mjlander.core.jit), writes controls,
actuator parameters and the wind force, and advances the active simulations by ``control_period /
timestep`` physics steps with ``Batch.step(nstep=)``, or as the task's StepPlan says (those in
flight physics at the flight step, on the vehicle alone with simulation.flight_model:
mjlander.sim.flight). Wind force and actuator commands are held over the substeps.

Simulation i of a batch with seed s is bit-identical to a run of that seed alone: every random
stream is per simulation (mjlander.core.rng), the kernels compute row by row, and mujoco.batch is
bit-identical to one MjData per simulation.
"""

from __future__ import annotations

import time as _time

import numpy as np
from mujoco import batch as mjbatch

from mjlander.config import ConfigError, Scenario
from mjlander.core import interrupt as _interrupt
from mjlander.core.contract import Ends, ExitStatus, Observation, StepPlan, StepView, Task
from mjlander.core.jit import entry
from mjlander.core.limits import check_memory
from mjlander.sim.checks import FAR, NONFINITE, TILT, WARNING, check_state
from mjlander.sim.deck import Deck
from mjlander.sim.physics import AttitudeGains, Physics
from mjlander.sim.pool import threads
from mjlander.sim.recording import BatchResult, Recording
from mjlander.sim.stepping import FLIGHT_PHYSICS, coarse_groups, flight_flags
from mjlander.sim.variation import draw
from mjlander.vehicle import model as model_mod
from mjlander.vehicle.actuation import (
    Allocator,
    actuate,
    actuator_ids,
    allocate_rows,
    set_motors,
)
from mjlander.vehicle.controller import CascadePID
from mjlander.vehicle.drag import drag_coefficient
from mjlander.vehicle.faults import RotorFault
from mjlander.vehicle.sensors import SensorSuite
from mjlander.world.air.wind import wind_field


class BatchSim:
    """nsim simulations of one scenario on one mujoco.batch.Batch.

    Args:
      scenario: the validated scenario.
      seeds: one seed per simulation, (nsim,).
      nthread: batch threads (default: min(nsim, CPUs)).
      plant: a prebuilt plant (else built from the scenario).
      overrides: per-simulation values by scenario key (mjlander.sim.variation.VECTOR_KEYS),
        {key: (nsim,)}: a sweep's.
      gains: per-simulation controller gains, {"kp"|"ki"|"kd": (nsim, 6)} (the tuner's search).
      batch: a mujoco.batch.Batch of nsim simulations on plant's model to run on instead of a
        new one (mjlander.sim.pool.BatchPool, whose batches come back as new); its state is
        reset here.
    """

    def __init__(self, scenario: Scenario, seeds, *, nthread: int | None = None,
                 plant: model_mod.Plant | None = None, overrides: dict | None = None,
                 gains: dict | None = None, batch: mjbatch.Batch | None = None):
        self.scenario = scenario
        self.seeds = np.atleast_1d(np.asarray(seeds, dtype=np.int64))
        self.nsim = n = len(self.seeds)
        sim = scenario.simulation
        self.dt = sim.control_period
        self.substeps = sim.substeps
        self.plant = plant or model_mod.for_scenario(scenario)
        m = self.plant.model
        if batch is None:
            batch = mjbatch.Batch(m, n, threads(n, nthread))
        elif batch.model is not m or batch.nsim != n:
            raise ValueError(f"batch: {batch.nsim} simulations of another model; this batch "
                             f"needs {n} of the plant's")
        self.batch = batch
        b = self.batch
        self.qpos, self.qvel = b.bind("qpos"), b.bind("qvel")
        self.ctrl, self.xfrc = b.bind("ctrl"), b.bind("xfrc_applied")
        self.qfrc_applied = b.bind("qfrc_applied")
        self.gear = b.expand("actuator_gear")
        self.gain = b.expand("actuator_gainprm")
        self.time = b.bind("time")
        b.reset(keyframe=np.zeros(n, dtype=np.int32))  # hover controls; state at qpos0
        self.status = np.full(n, ExitStatus.RUNNING, dtype=object)
        self.reason = np.full(n, "", dtype=object)
        self.end_step = np.zeros(n, dtype=int)
        self.active = np.ones(n, dtype=bool)
        self.nactive = n      # active.sum(), kept by finish()
        # per-simulation values of the keys that may vary within a batch
        self.variation = var = draw(scenario, self.seeds, overrides)
        self.sensors = SensorSuite(scenario.sensors, self.seeds, self.dt,
                                   translation_cutoff=var.translation_cutoff[:, None],
                                   rotation_cutoff=var.rotation_cutoff[:, None])
        # the world's deck (with a ship): built before the wind, which reads its pose
        self.deck = None
        if scenario.ship is not None:
            self.deck = Deck(scenario, self.seeds, var)
            self.deck.bind(self.plant, self.qpos, self.qvel, self.qfrc_applied, self.active)
        self.wind = wind_field(scenario, self.seeds, var, self.plant, self.deck)
        self.air = np.zeros((n, 3))   # m/s, the air at each vehicle over the last period
        vehicle = self.plant.vehicle   # as flown (a user file's mass and inertia)
        self.k_d = drag_coefficient(vehicle, scenario.wind.air_density)
        self.controller = CascadePID(scenario.controller, vehicle, n, self.dt,
                                     gains=gains,
                                     translation_cutoff=var.translation_cutoff[:, None],
                                     gravity=model_mod.gravity(m))
        self.allocator = Allocator(vehicle, scenario.controller.mixer)
        self.fault = (RotorFault(scenario, self.seeds, self.allocator)
                      if scenario.faults is not None else None)
        self._all = np.arange(n)
        self._flags = None    # MuJoCo's disable flags per simulation, for flight physics
        # multi-rate physics (0: off): in flight, and for a vehicle locked to the deck
        self._flight_substeps, self._locked_substeps = sim.flight_substeps, sim.locked_substeps
        self._steps = (sim.timestep, sim.flight_step, sim.locked_step)   # s, read every step
        self._timestep = b.expand("opt.timestep") \
            if self._flight_substeps or self._locked_substeps else None
        self._groups = (np.zeros((3, n), np.int64), np.zeros(3, np.int64))   # coarse_groups'
        self._coarse = None   # coarse_groups' entry point for a run's arguments (core.jit)
        self._flight_flags = None   # flight_flags'
        self._nsteps = (self._flight_substeps, self._locked_substeps, self.substeps)
        # the vehicle alone for the simulations in flight physics (simulation.flight_model)
        self._flight = None
        if sim.flight_model and scenario.ship is not None and self._flight_substeps:
            from mjlander.sim.flight import FlightBatch

            self._flight = FlightBatch(scenario, self.plant, b, self.gear, self.gain)
        p = self.plant
        self._pos = slice(p.qpos_adr, p.qpos_adr + 3)
        self._quat = slice(p.qpos_adr + 3, p.qpos_adr + 7)
        self._vel = slice(p.qvel_adr, p.qvel_adr + 3)
        self._angvel = slice(p.qvel_adr + 3, p.qvel_adr + 6)
        # the allocation's buffers and where it goes in MuJoCo
        self._alloc = self.allocator.allocation(n)
        self._no_rudder = np.zeros(n)
        self._wind_force = np.zeros((n, 3))
        self._actuator_ids = np.zeros(1, actuator_ids(self.allocator.rotors,
                                                      self.allocator.rudders))
        ids = self._actuator_ids[0]
        ids["thrust"], ids["rudder"], ids["body"] = p.thrust_ids, p.rudder_ids, p.body
        ctrl = self.controller
        self.physics = Physics(
            plant=p, nsim=n, dt=self.dt, qpos=self.qpos, qvel=self.qvel,
            qfrc_applied=self.qfrc_applied, sensordata=b.bind("sensordata"), active=self.active,
            deck=self.deck, _batch=b,
            _attitude_gains=lambda: AttitudeGains(*ctrl.attitude_gains(), ctrl.limits.u_rp_max),
            _wind_over_deck=self.wind.over_deck)   # bound to the wind: no cycle to the loop

    # --- state views --------------------------------------------------------------------------
    @property
    def pos(self) -> np.ndarray:
        return self.qpos[:, self._pos]

    @property
    def quat(self) -> np.ndarray:
        return self.qpos[:, self._quat]

    @property
    def vel(self) -> np.ndarray:
        return self.qvel[:, self._vel]

    @property
    def angvel(self) -> np.ndarray:
        return self.qvel[:, self._angvel]

    def step(self, ids: np.ndarray, nstep: int, k: int, flight: bool = False) -> None:
        """Advance simulations ids by nstep physics steps (flight: on the vehicle alone,
        simulation.flight_model); a MuJoCo error ends those that raised."""
        if len(ids) == 0:
            return
        # None: all of them, without mujoco.batch's validation of the ids
        which = None if len(ids) == self.nsim else ids
        try:
            if flight:
                self._flight.step(which, nstep)
            else:
                self.batch.step(ids=which, nstep=nstep)
        except mjbatch.SimulationError as e:
            failed = np.zeros(self.nsim, dtype=bool)
            failed[e.ids] = True
            batch = self._flight.batch if flight else self.batch
            self.finish(failed, ExitStatus.UNSTABLE,
                        f"MuJoCo error: {batch.error(int(e.ids[0]))}", k)

    def finish(self, mask: np.ndarray, status: ExitStatus, reason: str, step: int) -> None:
        """End the active simulations in mask with a status."""
        mask = mask & self.active
        if not mask.any():
            return
        self.status[mask] = status
        self.reason[mask] = reason
        self.end_step[mask] = step
        self.active &= ~mask
        self.nactive = int(self.active.sum())

    def end(self, ends: Ends, step: int) -> None:
        """End what a task asked to end (Ends), at recorded step `step`."""
        if not ends.items:   # nothing asked: clearing would only drop its cached alive mask
            return
        for mask, status, reason in ends.items:
            self.finish(mask, status, reason, step)
        ends.clear()

    def run(self, task: Task, duration: float | None = None, *,
            progress=None, lean: bool = False) -> BatchResult:
        """Run until every simulation has ended, the duration has passed or a graceful
        interrupt (mjlander.core.interrupt) stopped it: then those still running end INTERRUPTED.

        lean: record only what the batch summaries need (Recording.LEAN): about a fifth of the
        memory of a full recording (600 s of 1024 landings: ~3 GB instead of ~30 GB).
        """
        steps = self.episode(task, duration, progress=progress, lean=lean)
        try:
            while True:
                next(steps)
        except StopIteration as stop:
            return stop.value

    def episode(self, task: Task, duration: float | None = None, *, progress=None,
                lean: bool = False):
        """run() as a generator, for an outside driver (mjlander.envs): every control step it
        yields a StepView between the position loops and the attitude loops, and takes back
        (``send``) None (the cascade flies) or an Override (mjlander.core.contract); its return
        value (StopIteration.value) is run()'s BatchResult."""
        duration = self.scenario.simulation.duration if duration is None else duration
        nsteps = int(round(duration / self.dt))
        check_memory(Recording.nbytes(nsteps + 1, self.nsim, self.plant.model.nq,
                                      self.plant.model.nv, lean=lean,
                                      rotors=self.allocator.rotors)
                     + task.record_nbytes(nsteps + 1, lean),
                     f"simulation.duration [s]: {duration:g} s of {self.nsim} simulation(s) at "
                     f"control_period {self.dt:g} s")
        rec = Recording.allocate(nsteps + 1, self.nsim, self.plant.model.nq,
                                 self.plant.model.nv, lean=lean, rotors=self.allocator.rotors)
        self.recording = self.physics.recording = rec
        deck, physics = self.deck, self.physics
        if deck is not None:   # the deck where the ship is at t = 0
            deck.drive()
            self.batch.forward()
        task.allocate(physics, nsteps + 1)
        phase = self.fault.cfg.phase if self.fault is not None else None
        if phase is not None and task.phase_entered(phase) is None:
            raise ConfigError(f"faults.phase: this scenario's task has no phase {phase!r} (a "
                              "landing's phases: approach, align, hold, descend, go_around, "
                              "touchdown)")
        ends = Ends(self.active)
        pa = self.plant
        div = self.scenario.divergence
        t0 = _time.perf_counter()
        cos_tilt = np.cos(np.radians(div.max_tilt_deg))
        qp, qv = self._pos, self._vel
        code = np.zeros(self.nsim, np.int64)
        alloc, fw, aprm, ids = self._alloc, self._wind_force, self.allocator.prm, \
            self._actuator_ids
        warning = self.batch.warning
        rotor_factor = alloc.rows["rotor_factor"]   # a view: the wind's factors go in each step
        rudder = alloc.rudder[:, 0] if self.allocator.rudders else self._no_rudder
        # the loop's kernels' entry points (core.jit.entry), made at their first call: their
        # arguments are this run's arrays, or made the same way every step
        checks = allocating = actuating = None
        self._coarse = self._flight_flags = None
        for k in range(nsteps + 1):
            t = k * self.dt
            qpos, qvel = self.qpos.copy(), self.qvel.copy()
            # checks of the new state (Check)
            found = 0
            if k > 0:
                args = (qpos, qvel, pa.qpos_adr, rec.pos_ref[k - 1], div.max_error, cos_tilt,
                        warning if self._flight is None else self._flight.warnings(warning),
                        code)
                if checks is None:
                    found = check_state(*args)
                    checks = entry(check_state)
                else:
                    found = checks(*args)
                if found:
                    if found & NONFINITE:
                        qpos, qvel = np.nan_to_num(qpos), np.nan_to_num(qvel)
                    self._end_failed(found & (NONFINITE | WARNING), code, k - 1)
                    if not self.nactive:
                        break
            pos, quat, vel = qpos[:, qp], qpos[:, self._quat], qvel[:, qv]
            pos_f, euler_f = self.sensors.measure(t, pos, quat)
            obs = Observation(pos=pos_f, euler=euler_f)
            sp = task.setpoint(t, obs, ends)
            # the same Setpoint holding the same arrays as at the episode's first step: their
            # types hold, and the calls given them may skip numba's dispatch (same_types)
            if k == 0:
                held = (sp, sp.pos, sp.vel, sp.acc, sp.psi)
            same = (k > 0 and sp is held[0] and sp.pos is held[1] and sp.vel is held[2]
                    and sp.acc is held[3] and sp.psi is held[4])
            if ends.items:
                self.end(ends, k - 1)
            if found:
                self._end_failed(found & (FAR | TILT), code, k - 1)
            ctrl = self.controller
            ctrl.outer(pos_f, euler_f, sp.pos, sp.psi, sp.acc, sp.vel, same_types=same)
            over = yield StepView(k, t, obs, sp, ctrl.demand, pos, quat, vel)
            cmd = ctrl.inner(euler_f, None if over is None else over.attitude,
                             same_types=over is None and k > 0)
            task.shape_command(t, cmd)
            # allocation, wind drag and their writes into MuJoCo (held over the substeps)
            air = self.air = self.wind.velocity(t, pos, vel, quat, self.dt)
            rotor_factor[...] = self.wind.rotor_factor
            if allocating is None:
                allocate_rows(cmd.u, aprm, alloc.rows)
                allocating = entry(allocate_rows)
            else:
                allocating(cmd.u, aprm, alloc.rows)
            if over is not None and over.motors is not None:
                set_motors(over.motors, over.motor_rows, aprm, alloc.rows)
            if self.fault is not None:
                if phase is not None:   # timed from the task's phase (faults.phase)
                    self.fault.at_phase(task.phase_entered(phase))
                self.fault.apply(t, cmd.u, alloc)
            args = (aprm, self.k_d, vel, air, self.ctrl, self.gear, self.gain, self.xfrc, ids,
                    alloc.rows, fw)
            if actuating is None:
                actuate(*args)
                actuating = entry(actuate)
            else:
                actuating(*args)
            # record the state at t_k and the commands held over [t_k, t_k+1)
            rec.t[k] = t
            mask = None if k == 0 or self.nactive == self.nsim else self.active
            if lean:
                rec.write(k, ((rec.pos, pos), (rec.pos_ref, sp.pos)), mask)
            else:
                rec.write_step(k, mask, qpos, qvel, pos_f, euler_f, sp.pos, sp.psi, cmd.u,
                               alloc.motor, rudder, air, fw, same_types=same)
            if self.nactive == self.nsim:
                self.end_step[:] = k
            else:
                self.end_step[self.active] = k
            if k == nsteps:
                break
            if deck is not None:
                deck.drive()
            task.before_step(t, physics)
            self._advance(task, task.plan_step(t, physics, k), t, k)
            if deck is not None:
                deck.advance(self.dt)
            task.after_step(t + self.dt, physics, ends)
            if ends.items:
                self.end(ends, k)
            if self._flight is not None and self._flight.flown.any():
                deck.drive(self._flight.flown)   # their deck joints were not stepped
                self._flight.flown[:] = False
            if progress is not None:
                progress(k + 1, nsteps)
            if not self.nactive:
                break
            if _interrupt.requested():   # a graceful stop (mjlander.core.interrupt): no result
                self.finish(self.active.copy(), ExitStatus.INTERRUPTED, "interrupted", k)
                break
        if not lean:  # the vehicle's pose and velocity, from the recorded MuJoCo state
            rec.vehicle_from_state(qp, self._quat, qv, self._angvel)
        last = int(self.end_step.max())
        task.finalize(physics, ends)
        self.end(ends, last)
        self.finish(self.active.copy(), ExitStatus.COMPLETED, "ran the full duration", last)
        wall = _time.perf_counter() - t0
        return BatchResult(scenario=self.scenario, seeds=self.seeds, status=self.status.copy(),
                           reason=self.reason.copy(), end_step=self.end_step.copy(),
                           recording=rec, wall_time=wall, task=task, variation=self.variation)

    def _end_failed(self, found: int, code: np.ndarray, step: int) -> None:
        """End the simulations whose state check (code, Check bits) found what found names."""
        if not found:
            return
        div = self.scenario.divergence
        for check, status, reason in (
                (NONFINITE, ExitStatus.DIVERGED, "non-finite MuJoCo state"),
                (WARNING, ExitStatus.UNSTABLE, "MuJoCo instability warning"),
                (FAR, ExitStatus.DIVERGED, f"position error above {div.max_error:g} m"),
                (TILT, ExitStatus.TUMBLED, f"tilt above {div.max_tilt_deg:g} deg")):
            if found & check:
                self.finish(code & check > 0, status, reason, step)

    def _multirate(self, plan: StepPlan, k: int) -> None:
        """The coarse simulations of plan: those in flight physics at flight_timestep, the
        locked ones at locked_timestep, the others at timestep (every simulation's step set
        in opt.timestep, timestep for those stepped one physics step at a time)."""
        h, h_flight, h_locked = self._steps
        ids, count = self._groups
        args = (plan.rows, plan.flight is not None and self._flight_substeps > 0,
                self._locked_substeps > 0, self._timestep, h, h_flight, h_locked, ids, count)
        if self._coarse is None:   # (episode resets it)
            coarse_groups(*args)
            self._coarse = entry(coarse_groups)
        else:
            self._coarse(*args)
        for g, c in enumerate(count.tolist()):
            if c:
                self.step(self._all if c == self.nsim else ids[g, :c], self._nsteps[g], k,
                          flight=g == 0 and self._flight is not None)

    def _advance(self, task: Task, plan: StepPlan | None, t: float, k: int) -> None:
        """One control period of physics as the task's plan says (None: all coarsely)."""
        if plan is None:
            self.step(np.flatnonzero(self.active), self.substeps, k)
            return
        if plan.flight is not None:
            if self._flags is None:   # per-simulation options, made on first use
                self._flags = self.batch.expand("opt.disableflags")
                self._flags_base = self._flags.copy()
                self._flags_flight = self._flags_base | FLIGHT_PHYSICS[
                    self.scenario.simulation.flight_physics]
            args = (self._flags, self._flags_base, self._flags_flight, plan.flight)
            if self._flight_flags is None:   # (episode resets it)
                flight_flags(*args)
                self._flight_flags = entry(flight_flags)
            else:
                self._flight_flags(*args)
        ncoarse, nfine, nwatch = plan.counts
        if self._timestep is not None:   # also with none coarse: it sets every step
            self._multirate(plan, k)
        elif ncoarse:
            self.step(self._all if ncoarse == self.nsim else np.flatnonzero(plan.coarse),
                      self.substeps, k)
        if nwatch:
            watch = np.flatnonzero(plan.watch & self.active)
            if len(watch):
                task.observe_contact(watch, t + self.dt, self.dt, k)
        if not nfine:
            return
        ids = np.flatnonzero(plan.fine)
        h = self.batch.model.opt.timestep
        for j in range(self.substeps if len(ids) else 0):
            self.step(ids, 1, k)
            ids = ids[self.active[ids]]
            if len(ids) == 0:
                break
            task.observe_contact(ids, t + (j + 1) * h, h, k)


