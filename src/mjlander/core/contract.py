"""The contract between the loop and a task (after dm_control's Task): what a scenario asks of
the vehicle and when its simulations are over.

The loop (mjlander.sim.loop.BatchSim.run) owns time, steps MuJoCo, drives the world's deck and
ends simulations. A task sees the batch only through ``physics`` (mjlander.sim.physics.Physics:
MuJoCo's state as named bindings, the deck, the running mask, the recording, forward and weld),
never the loop. Every control period the loop calls, in this order:

  allocate(physics, nrec)      once, before the first step (the deck already where the ship is)
  setpoint(t, obs, ends)       the setpoint for the controller (and what ends now)
  shape_command(t, cmd)        a last change of the controller's demands
  before_step(t, physics)      writes into MuJoCo before the physics (after the loop's deck drive)
  plan_step(t, physics, k)     how to step: None (every active simulation coarsely) or a
                               StepPlan (coarse, fine one physics step at a time, flight physics)
  observe_contact(ids, t, dt, k)  after each physics step of the finely stepped simulations
                               (and after the coarse step of those the plan asks to watch)
  after_step(t, physics, ends) after the control period's physics, the ship moved on to t (what
                               ends now)
  finalize(physics, ends)      once, after the last step
  report(i, status, reason)    simulation i's report, as plain data

and, for what a scenario times by the task's progress (faults.phase), the query

  phase_entered(name)          each simulation's first entry into the named phase, s (inf
                               before), or None if the task has no such phase

A task never steps MuJoCo and never ends a simulation itself: it adds to `ends` what should end,
with a status and a reason, and the loop ends it. A hook's body may be one fused compiled call:
that is an implementation of the contract, not a change to it.
"""

from __future__ import annotations

import abc
import dataclasses
import enum

import numpy as np

from mjlander.core.jit import layout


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
    INTERRUPTED = 11  # still running when a signal stopped the batch (no result)

    @property
    def ok(self) -> bool:
        return self in (ExitStatus.COMPLETED, ExitStatus.LANDED)


@dataclasses.dataclass
class Observation:
    """What the controller knows, all (nsim, ...): filtered sensors."""

    pos: np.ndarray     # m, world
    euler: np.ndarray   # (theta, phi, psi), rad


class Ends:
    """What a task asks the loop to end this call: (mask, status, reason) in the order added.

    Args:
      active: the loop's active mask, (nsim,) (read, never written here).
    """

    def __init__(self, active: np.ndarray):
        self._active = active
        self.items: list[tuple[np.ndarray, ExitStatus, str]] = []
        self._ending: np.ndarray | None = None

    def add(self, mask: np.ndarray, status: ExitStatus, reason: str) -> None:
        """End the simulations of mask that are still alive, with status and reason."""
        mask = mask & self.alive
        if mask.any():
            self.items.append((mask, status, reason))
            self._ending = self._ending | mask

    @property
    def alive(self) -> np.ndarray:
        """Active and not asked to end in this call, (nsim,)."""
        if self._ending is None:
            self._ending = np.zeros_like(self._active)
        return self._active & ~self._ending

    def clear(self) -> None:
        self.items.clear()
        self._ending = None


# a StepPlan's masks, one row per simulation
STEP_PLAN = layout(
    ("coarse", "?"),    # control_period / timestep physics steps at once
    ("fine", "?"),      # one physics step at a time, observed after each
    ("flight", "?"),    # in flight physics (where the plan asks for it)
    ("watch", "?"),     # of the coarse ones: observed after their step
    ("locked", "?"),    # of the coarse ones: held to the deck by an engaged constraint, stepped
                        # at simulation.locked_timestep
)


class StepPlan:
    """How the loop steps one control period: the masks coarse, fine, flight (None: flight
    physics off), watch and locked, (nsim,) views of rows (STEP_PLAN, the array kernels fill),
    and counts: how many are (coarse, fine, watched), set by whoever fills the rows."""

    def __init__(self, n: int, *, flight: bool = True):
        self.rows = np.zeros(n, STEP_PLAN)
        self.coarse, self.fine, self.watch, self.locked = (
            self.rows["coarse"], self.rows["fine"], self.rows["watch"], self.rows["locked"])
        self.flight = self.rows["flight"] if flight else None
        self.counts = (0, 0, 0)


class Task(abc.ABC):
    """A task for the loop: see the module docstring. Every hook but setpoint has a no-op
    default."""

    def allocate(self, physics, nrec: int) -> None:
        """Set up for the batch (physics: mjlander.sim.physics.Physics) and recordings of nrec
        control steps."""

    @abc.abstractmethod
    def setpoint(self, t: float, obs: Observation, ends: Ends):
        """The controller's Setpoint at t s from the filtered sensors obs."""

    def shape_command(self, t: float, cmd) -> None:
        """Change the controller's Command in place before allocation."""

    def record_nbytes(self, nrec: int, lean: bool) -> int:
        """Bytes of the recording channels allocate will add for nrec control steps (lean: a
        lean recording's), which the loop's memory check counts before it allocates; 0 by
        default."""
        return 0

    def before_step(self, t: float, physics) -> None:
        """Write into MuJoCo what must hold over the coming physics steps."""

    def plan_step(self, t: float, physics, k: int) -> StepPlan | None:
        """How to step control step k; None: every active simulation coarsely."""
        return None

    def observe_contact(self, ids: np.ndarray, t: float, dt: float, k: int) -> None:
        """After a physics step of dt s ending at t s, of simulations ids."""

    def after_step(self, t: float, physics, ends: Ends) -> None:
        """After the control period's physics, at t s."""

    def finalize(self, physics, ends: Ends) -> None:
        """After the last step."""

    def report(self, i: int, status: ExitStatus, reason: str) -> dict:
        """Simulation i's outcome as plain data."""
        return {"status": status.name.lower(), "success": bool(status.ok), "reason": reason}

    def phase_entered(self, name: str) -> np.ndarray | None:
        """Each simulation's first entry into the phase called name, s (nsim,; inf before it);
        None: the task has no such phase (the default)."""
        return None


# an outside driver of the loop (mjlander.envs) and BatchSim.episode
@dataclasses.dataclass
class StepView:
    """One control step as BatchSim.episode yields it, all (nsim, ...): the step k and time t s,
    what the controller measured (obs), the task's setpoint, the position loops' demand for the
    attitude loops (u_z N, theta_d, phi_d, psi_d rad), and MuJoCo's true vehicle position m,
    quaternion (w, x, y, z) and velocity m/s."""

    k: int
    t: float
    obs: Observation
    setpoint: object    # mjlander.tasks.path.Setpoint
    demand: np.ndarray
    pos: np.ndarray
    quat: np.ndarray
    vel: np.ndarray


@dataclasses.dataclass
class Override:
    """What an outside driver sends BatchSim.episode for one step: attitude (nsim, 4), the
    demand the attitude loops fly instead of the position loops' (None: theirs); motors
    (nsim, 5), the rotors' speeds rad/s and the rudders' deflection as a fraction of delta_max
    in [-1, 1] (actuation.set_motors), for the rows motor_rows (nsim,) bool, in place of the
    allocation's (None: the allocation's)."""

    attitude: np.ndarray | None = None
    motors: np.ndarray | None = None
    motor_rows: np.ndarray | None = None


# a setpoint, one row per simulation (Setpoint.empty's rows, which kernels fill)
SETPOINT = layout(
    ("pos", "f8", (3,)),    # m
    ("vel", "f8", (3,)),    # m/s
    ("acc", "f8", (3,)),    # m/s^2
    ("psi", "f8"),          # rad
)


class Setpoint:
    """Desired state, all (nsim, ...): position pos m, velocity vel m/s, acceleration acc m/s^2
    (nsim, 3), yaw psi rad (nsim,). Setpoint.empty(n) makes them views of rows (SETPOINT), the
    array a kernel fills."""

    def __init__(self, pos: np.ndarray, vel: np.ndarray, acc: np.ndarray, psi: np.ndarray,
                 rows: np.ndarray | None = None):
        self.pos, self.vel, self.acc, self.psi, self.rows = pos, vel, acc, psi, rows

    @classmethod
    def empty(cls, n: int) -> Setpoint:
        rows = np.zeros(n, SETPOINT)
        return cls(rows["pos"], rows["vel"], rows["acc"], rows["psi"], rows)
