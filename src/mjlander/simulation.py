"""The simulation loop: nsim simulations of one scenario stepped together with mujoco.batch.

The loop owns time. Every control period (default 10 ms, the paper's sensor sample time) it reads
MuJoCo's state, runs sensing, reference/task logic, the controller and the allocator in numpy for
all simulations at once, writes controls, actuator parameters and the wind force, and advances
the active simulations by ``control_period / timestep`` physics steps with ``Batch.step(nstep=)``.
Wind force and actuator commands are held over the substeps.

Simulation i of a batch with seed s is bit-identical to a run of that seed alone: every random
stream is per simulation (mjlander.rng), the numpy maths is row-wise, and mujoco.batch is
bit-identical to one MjData per simulation.
"""

from __future__ import annotations

import dataclasses
import enum
import math
import os
from typing import Protocol

import numpy as np
from mujoco import batch as mjbatch

from mjlander import model as model_mod
from mjlander.actuation import Allocation, Allocator, allocate_rows
from mjlander.config import Scenario
from mjlander.controller import CascadePID
from mjlander.jit import kernel
from mjlander.reference import PathReference, Setpoint
from mjlander.sensors import SensorSuite
from mjlander.variation import parameters
from mjlander.wind import WindField, drag, drag_coefficient


class ExitStatus(enum.IntEnum):
    """How a simulation ended."""

    RUNNING = 0
    COMPLETED = 1     # ran its full duration
    LANDED = 2
    DIVERGED = 3      # non-finite state or error beyond bound
    UNSTABLE = 4      # MuJoCo raised a warning (e.g. bad qacc) or an error
    TUMBLED = 5       # tilt beyond the divergence limit in flight
    CRASHED = 6
    TIPPED_OVER = 7
    SLID_OFF = 8
    TIMED_OUT = 9
    ABORTED = 10

    @property
    def ok(self) -> bool:
        return self in (ExitStatus.COMPLETED, ExitStatus.LANDED)


class Task(Protocol):
    """What a scenario asks of the vehicle: its setpoint, and when it is over."""

    def setpoint(self, t: float, obs: Observation) -> Setpoint: ...

    def before_step(self, t: float, sim: BatchSim) -> None: ...

    def after_step(self, t: float, sim: BatchSim, status: np.ndarray,
                   reason: np.ndarray) -> None: ...


@dataclasses.dataclass
class Observation:
    """What the controller knows, all (nsim, ...): filtered sensors."""

    pos: np.ndarray     # m, world
    euler: np.ndarray   # (theta, phi, psi), rad


@dataclasses.dataclass
class Recording:
    """Time-major records at the control rate, index k at t = k * control_period.

    State arrays hold the state at t_k; command arrays hold what was applied over [t_k, t_k+1).
    Rows past a simulation's end repeat its last state.
    """

    t: np.ndarray            # s, (n,)
    pos: np.ndarray          # m, (n, nsim, 3)
    quat: np.ndarray         # (n, nsim, 4)
    vel: np.ndarray          # m/s, world, (n, nsim, 3)
    angvel: np.ndarray       # rad/s, body, (n, nsim, 3)
    pos_meas: np.ndarray     # filtered, m, (n, nsim, 3)
    euler_meas: np.ndarray   # filtered, rad, (n, nsim, 3)
    pos_ref: np.ndarray      # m, (n, nsim, 3)
    psi_ref: np.ndarray      # rad, (n, nsim)
    u: np.ndarray            # (u_z, u_theta, u_phi, u_psi), (n, nsim, 4)
    motor: np.ndarray        # rad/s, (n, nsim, 4)
    rudder: np.ndarray       # rad, (n, nsim)
    wind: np.ndarray         # air velocity, m/s, (n, nsim, 3)
    wind_force: np.ndarray   # N, (n, nsim, 3)
    qpos: np.ndarray         # full MuJoCo qpos, for replay, (n, nsim, nq)
    qvel: np.ndarray         # full MuJoCo qvel, (n, nsim, nv)
    extra: dict = dataclasses.field(default_factory=dict)
    lean: bool = False       # only t, pos and pos_ref (and the task's lean extras) recorded

    # what a lean recording keeps: enough for the tracking and final-10 % errors of a sweep or
    # Monte Carlo run (the touchdown figures come from the task's monitor, not the recording)
    LEAN = ("t", "pos", "pos_ref")

    @classmethod
    def allocate(cls, n: int, nsim: int, nq: int, nv: int, *, lean: bool = False) -> Recording:
        """Zeroed records for n control steps; lean: the fields not in LEAN get no rows."""
        shapes = dict(t=(n,), pos=(n, nsim, 3), quat=(n, nsim, 4), vel=(n, nsim, 3),
                      angvel=(n, nsim, 3), pos_meas=(n, nsim, 3), euler_meas=(n, nsim, 3),
                      pos_ref=(n, nsim, 3), psi_ref=(n, nsim), u=(n, nsim, 4),
                      motor=(n, nsim, 4), rudder=(n, nsim), wind=(n, nsim, 3),
                      wind_force=(n, nsim, 3), qpos=(n, nsim, nq), qvel=(n, nsim, nv))
        return cls(**{k: np.zeros((0,) + s[1:] if lean and k not in cls.LEAN else s)
                      for k, s in shapes.items()}, lean=lean)

    def arrays(self) -> dict[str, np.ndarray]:
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
               if f.name not in ("extra", "lean")}
        out.update(self.extra)
        return out

    def select(self, i: int, end: int) -> dict[str, np.ndarray]:
        """Simulation i's records up to step end (inclusive), its axis dropped."""
        out = {}
        for k, v in self.arrays().items():
            out[k] = v[: end + 1] if v.ndim == 1 else v[: end + 1, i]
        return out


@dataclasses.dataclass
class BatchResult:
    scenario: Scenario
    seeds: np.ndarray
    status: np.ndarray       # ExitStatus per simulation, (nsim,)
    reason: np.ndarray       # text per simulation, (nsim,)
    end_step: np.ndarray     # last recorded step per simulation, (nsim,)
    recording: Recording
    wall_time: float
    task: object = None
    params: dict = dataclasses.field(default_factory=dict)  # per-simulation values, (nsim,)


class BatchSim:
    """nsim simulations of one scenario on one mujoco.batch.Batch.

    Args:
      scenario: the validated scenario.
      seeds: one seed per simulation, (nsim,).
      nthread: batch threads (default: min(nsim, CPUs)).
      plant: a prebuilt plant (else built from the scenario).
      overrides: per-simulation values of mjlander.variation.VECTOR_KEYS, {key: (nsim,)}.
      gains: per-simulation controller gains, {"kp"|"ki"|"kd": (nsim, 6)} (the tuner's search).
    """

    def __init__(self, scenario: Scenario, seeds, *, nthread: int | None = None,
                 plant: model_mod.Plant | None = None, overrides: dict | None = None,
                 gains: dict | None = None):
        self.scenario = scenario
        self.seeds = np.atleast_1d(np.asarray(seeds, dtype=np.int64))
        self.nsim = n = len(self.seeds)
        sim = scenario.simulation
        self.dt = sim.control_period
        self.substeps = sim.substeps
        self.plant = plant or model_mod.load(scenario.vehicle, with_deck=scenario.ship is not None,
                                             timestep=sim.timestep)
        m = self.plant.model
        if nthread is None:
            nthread = max(1, min(n, os.cpu_count() or 1))
        self.batch = mjbatch.Batch(m, n, nthread)
        b = self.batch
        self.qpos, self.qvel = b.bind("qpos"), b.bind("qvel")
        self.ctrl, self.xfrc = b.bind("ctrl"), b.bind("xfrc_applied")
        self.qfrc_applied = b.bind("qfrc_applied")
        self.gear = b.expand("actuator_gear")
        self.gain = b.expand("actuator_gainprm")
        self.time = b.bind("time")
        b.reset(keyframe=np.zeros(n, dtype=np.int32))  # hover controls; state at qpos0
        # per-simulation values of the keys that may vary within a batch
        self.params = parameters(scenario, self.seeds, overrides)
        prm = self.params
        self.sensors = SensorSuite(scenario.sensors, self.seeds, self.dt,
                                   translation_cutoff=prm["sensors.translation_cutoff"][:, None],
                                   rotation_cutoff=prm["sensors.rotation_cutoff"][:, None])
        self.wind = WindField(scenario.wind, self.seeds, low=prm["wind.min"], high=prm["wind.max"])
        self.k_d = drag_coefficient(scenario.vehicle, scenario.wind.air_density)
        self.controller = CascadePID(scenario.controller, scenario.vehicle, n, self.dt,
                                     gains=gains,
                                     translation_cutoff=prm["sensors.translation_cutoff"][:, None])
        self.allocator = Allocator(scenario.vehicle, scenario.controller.mixer)
        self.status = np.full(n, ExitStatus.RUNNING, dtype=object)
        self.reason = np.full(n, "", dtype=object)
        self.end_step = np.zeros(n, dtype=int)
        self.active = np.ones(n, dtype=bool)
        self.nactive = n      # active.sum(), kept by finish()
        p = self.plant
        self._pos = slice(p.qpos_adr, p.qpos_adr + 3)
        self._quat = slice(p.qpos_adr + 3, p.qpos_adr + 7)
        self._vel = slice(p.qvel_adr, p.qvel_adr + 3)
        self._angvel = slice(p.qvel_adr + 3, p.qvel_adr + 6)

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

    def step(self, ids: np.ndarray, nstep: int, k: int) -> None:
        """Advance simulations ids by nstep physics steps; a MuJoCo error ends those that raised."""
        if len(ids) == 0:
            return
        try:
            # None: all of them, without mujoco.batch's validation of the ids
            self.batch.step(ids=None if len(ids) == self.nsim else ids, nstep=nstep)
        except mjbatch.SimulationError as e:
            failed = np.zeros(self.nsim, dtype=bool)
            failed[e.ids] = True
            self.finish(failed, ExitStatus.UNSTABLE,
                        f"MuJoCo error: {self.batch.error(int(e.ids[0]))}", k)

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

    def run(self, task: Task, duration: float | None = None, *,
            progress=None, lean: bool = False) -> BatchResult:
        """Run until every simulation has ended or the duration has passed.

        lean: record only what the batch summaries need (Recording.LEAN): about a fifth of the
        memory of a full recording (600 s of 1024 landings: ~3 GB instead of ~30 GB).
        """
        import time as _time

        duration = self.scenario.simulation.duration if duration is None else duration
        nsteps = int(round(duration / self.dt))
        rec = Recording.allocate(nsteps + 1, self.nsim, self.plant.model.nq,
                                 self.plant.model.nv, lean=lean)
        self.recording = rec
        if hasattr(task, "allocate"):
            task.allocate(self, nsteps + 1)
        pa = self.plant
        thrust, rudder = pa.thrust_ids, pa.rudder_ids
        div = self.scenario.divergence
        max_tilt = np.radians(div.max_tilt_deg)
        t0 = _time.perf_counter()
        cos_tilt = np.cos(max_tilt)
        shape = getattr(task, "shape_command", None)
        task_step = getattr(task, "step", None)
        qp, qv = self._pos, self._vel
        code = np.zeros(self.nsim, np.int64)
        n = self.nsim
        alloc = Allocation(motor=np.zeros((n, 4)), rudder=np.zeros((n, 4)),
                           thrust_gear=np.zeros(n), rudder_gain=np.zeros((n, 4)))
        fw = np.zeros((n, 3))
        Binv, aprm = self.allocator.Binv, self.allocator._prm
        desaturate = self.allocator.mixer == "desaturate"
        warning = self.batch.warning
        thrust = np.asarray(thrust, np.int64)
        rudder = np.asarray(rudder, np.int64)
        for k in range(nsteps + 1):
            t = k * self.dt
            qpos, qvel = self.qpos.copy(), self.qvel.copy()
            # checks of the new state (code bits, see _check)
            found = 0
            if k > 0:
                found = _check(qpos, qvel, pa.qpos_adr, rec.pos_ref[k - 1], div.max_error,
                               cos_tilt, warning, code)
                if found & 1:
                    self.finish(code & 1 > 0, ExitStatus.DIVERGED, "non-finite MuJoCo state",
                                k - 1)
                    qpos, qvel = np.nan_to_num(qpos), np.nan_to_num(qvel)
                if found & 8:
                    self.finish(code & 8 > 0, ExitStatus.UNSTABLE, "MuJoCo instability warning",
                                k - 1)
                if found and not self.nactive:
                    break
            pos, quat, vel = qpos[:, qp], qpos[:, self._quat], qvel[:, qv]
            pos_f, euler_f = self.sensors.measure(t, pos, quat)
            obs = Observation(pos=pos_f, euler=euler_f)
            sp = task.setpoint(t, obs)
            if found & 6:
                self.finish(code & 2 > 0, ExitStatus.DIVERGED,
                            f"position error above {div.max_error:g} m", k - 1)
                self.finish(code & 4 > 0, ExitStatus.TUMBLED,
                            f"tilt above {div.max_tilt_deg:g} deg", k - 1)
            cmd = self.controller(pos_f, euler_f, sp.pos, sp.psi, sp.acc, sp.vel)
            if shape is not None:
                shape(t, self, cmd)
            # allocation, wind drag and their writes into MuJoCo (held over the substeps)
            air = self.wind.velocity(t)
            _actuate(cmd.u, Binv, aprm, desaturate, self.k_d, vel, air, self.ctrl, self.gear,
                     self.gain, self.xfrc, thrust, rudder, pa.body, alloc.motor, alloc.rudder,
                     alloc.thrust_gear, alloc.rudder_gain, fw)
            act = self.active
            # record the state at t_k and the commands held over [t_k, t_k+1)
            rec.t[k] = t
            every = k == 0 or self.nactive == self.nsim
            if lean:
                pairs = ((rec.pos, pos), (rec.pos_ref, sp.pos))
            else:
                pairs = ((rec.qpos, qpos), (rec.qvel, qvel), (rec.pos_meas, pos_f),
                         (rec.euler_meas, euler_f), (rec.pos_ref, sp.pos), (rec.u, cmd.u),
                         (rec.motor, alloc.motor), (rec.wind, air), (rec.wind_force, fw),
                         (rec.psi_ref, sp.psi), (rec.rudder, alloc.rudder[:, 0]))
            for arr, value in pairs:
                if every:
                    arr[k] = value
                else:
                    arr[k] = np.where(act.reshape((-1,) + (1,) * (value.ndim - 1)), value,
                                      arr[k - 1])
            self.end_step[act] = k
            if k == nsteps:
                break
            task.before_step(t, self)
            if task_step is not None:
                task_step(t, self, k)
            else:
                self.step(np.flatnonzero(self.active), self.substeps, k)
            task.after_step(t + self.dt, self, self.status, self.reason)
            if progress is not None:
                progress(k + 1, nsteps)
            if not self.nactive:
                break
        if not lean:  # the vehicle's pose and velocity, from the recorded MuJoCo state
            rec.pos[:] = rec.qpos[:, :, qp]
            rec.quat[:] = rec.qpos[:, :, self._quat]
            rec.vel[:] = rec.qvel[:, :, qv]
            rec.angvel[:] = rec.qvel[:, :, self._angvel]
        if hasattr(task, "finalize"):
            task.finalize(self)
        still = self.active.copy()
        self.finish(still, ExitStatus.COMPLETED, "ran the full duration", int(self.end_step.max()))
        wall = _time.perf_counter() - t0
        return BatchResult(scenario=self.scenario, seeds=self.seeds, status=self.status.copy(),
                           reason=self.reason.copy(), end_step=self.end_step.copy(),
                           recording=rec, wall_time=wall, task=task, params=self.params)


@kernel
def _check(qpos, qvel, adr, pos_ref, max_error, cos_tilt, warning, code):
    """Checks of the state after a control step, per simulation into code as bits: 1 a
    non-finite qpos or qvel, 2 the position more than max_error m from the last reference,
    4 tilt beyond acos(cos_tilt), 8 a MuJoCo warning (warning[i, :, 1], its counts). The
    position and tilt tests are made on finite states only. Returns the union of the bits."""
    found = 0
    for i in range(qpos.shape[0]):
        c = 0
        for j in range(qpos.shape[1]):
            if not math.isfinite(qpos[i, j]):
                c = 1
        for j in range(qvel.shape[1]):
            if not math.isfinite(qvel[i, j]):
                c = 1
        if c == 0:
            dx, dy = qpos[i, adr] - pos_ref[i, 0], qpos[i, adr + 1] - pos_ref[i, 1]
            dz = qpos[i, adr + 2] - pos_ref[i, 2]
            if not math.sqrt(dx * dx + dy * dy + dz * dz) < max_error:
                c |= 2
            if 1.0 - 2.0 * (qpos[i, adr + 4] ** 2 + qpos[i, adr + 5] ** 2) < cos_tilt:
                c |= 4
        for j in range(warning.shape[1]):
            if warning[i, j, 1] > 0:
                c |= 8
        code[i] = c
        found |= c
    return found


@kernel
def _actuate(u, Binv, aprm, desaturate, k_d, vel, air, ctrl, gear, gain, xfrc, thrust, rudder,
             body, motor, delta, thrust_gear, rudder_gain, force):
    """Allocator.allocate of the demands u into motor, delta, thrust_gear, rudder_gain, the
    wind drag into force, and both written into MuJoCo (_apply)."""
    allocate_rows(u, Binv, aprm, desaturate, motor, delta, thrust_gear, rudder_gain)
    drag(k_d, vel, air, force)
    _apply(ctrl, gear, gain, xfrc, thrust, rudder, body, motor, delta, thrust_gear, rudder_gain,
           force)


@kernel
def _apply(ctrl, gear, gain, xfrc, thrust, rudder, body, motor, delta, thrust_gear, rudder_gain,
           force):
    """The allocation into MuJoCo: motor speeds and rudder angles as controls, the thrust
    actuators' gear z (thrust loss), the rudders' gain, and the wind force on the body."""
    for i in range(ctrl.shape[0]):
        for j in range(thrust.shape[0]):
            ctrl[i, thrust[j]] = motor[i, j]
            gear[i, thrust[j], 2] = thrust_gear[i]
        for j in range(rudder.shape[0]):
            ctrl[i, rudder[j]] = delta[i, j]
            gain[i, rudder[j], 0] = rudder_gain[i, j]
        for j in range(3):
            xfrc[i, body, j] = force[i, j]


class PathTask:
    """Follow the scenario's reference path for the whole duration (Table 4 scenarios)."""

    def __init__(self, scenario: Scenario, nsim: int):
        self.reference = PathReference(scenario.reference, nsim)

    def setpoint(self, t: float, obs: Observation) -> Setpoint:
        return self.reference(t)

    def before_step(self, t: float, sim: BatchSim) -> None:
        pass

    def after_step(self, t: float, sim: BatchSim, status, reason) -> None:
        pass


def run_flight(scenario: Scenario, seeds, *, nthread: int | None = None,
               progress=None, overrides: dict | None = None,
               gains: dict | None = None, lean: bool = False) -> BatchResult:
    """Fly the scenario's reference path with nsim = len(seeds) simulations."""
    seeds = np.atleast_1d(seeds)
    sim = BatchSim(scenario, seeds, nthread=nthread, overrides=overrides, gains=gains)
    return sim.run(PathTask(scenario, len(seeds)), progress=progress, lean=lean)
