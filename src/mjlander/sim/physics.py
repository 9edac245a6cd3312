"""What a task sees of the batch: a typed physics view (after dm_control, whose tasks are handed
only ``physics``), never the loop itself.

The loop (mjlander.sim.loop.BatchSim) makes one Physics per batch and passes it to every hook
that may touch the simulation (mjlander.core.contract.Task). Through it a task reads and writes
MuJoCo's state as named bindings, reads the world's deck (driven by the loop), the loop's
running mask and the recording it may add channels to, and asks for the two MuJoCo operations
a task needs: recomputing derived quantities after it placed a body (forward) and holding a body
where it stands relative to another (weld). It cannot step, end a simulation or reach the
controller, the wind or the batch.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import NamedTuple

import mujoco
import numpy as np


class AttitudeGains(NamedTuple):
    """The controller's pitch and roll loops as flown: kp, kd (nsim, 2) per simulation (N m/rad,
    N m s/rad) and the bound on their torque demand, N m."""

    kp: np.ndarray
    kd: np.ndarray
    limit: float


class BodyPoses(NamedTuple):
    """Every body's world pose in one simulation after MuJoCo's kinematics: xpos (nbody, 3) m,
    xquat (nbody, 4) (w, x, y, z), xmat (nbody, 9) (copies)."""

    xpos: np.ndarray
    xquat: np.ndarray
    xmat: np.ndarray


@dataclasses.dataclass(eq=False)
class Physics:
    """The batch as a task sees it.

    Attributes:
      plant: the compiled model and the ids the rest needs (mjlander.vehicle.model.Plant).
      nsim: simulations in the batch.
      dt: the control period, s.
      qpos: MuJoCo's positions, (nsim, nq), bound to the batch (a write goes into MuJoCo).
      qvel: velocities, (nsim, nv), bound.
      qfrc_applied: applied generalised forces, (nsim, nv), bound.
      sensordata: MuJoCo's sensors, (nsim, nsensordata), bound.
      active: the loop's mask of running simulations, (nsim,) (read it; only the loop ends
        simulations).
      deck: the world's deck (mjlander.sim.deck.Deck), None without a ship: its true state and
        its pose read from MuJoCo's joints. The loop drives it.
      recording: the run's Recording (mjlander.sim.recording); its ``extra`` takes a task's
        channels. Set when a run starts.
    """

    plant: object
    nsim: int
    dt: float
    qpos: np.ndarray
    qvel: np.ndarray
    qfrc_applied: np.ndarray
    sensordata: np.ndarray
    active: np.ndarray
    deck: object | None
    _batch: object = dataclasses.field(repr=False)
    _attitude_gains: Callable[[], AttitudeGains] = dataclasses.field(repr=False)
    _wind_over_deck: Callable[[], np.ndarray] = dataclasses.field(repr=False)
    recording: object | None = None
    _eq: tuple | None = dataclasses.field(default=None, repr=False)

    @property
    def pos(self) -> np.ndarray:
        """The vehicle's position, m, world, (nsim, 3) (a view of qpos)."""
        a = self.plant.qpos_adr
        return self.qpos[:, a:a + 3]

    def attitude_gains(self) -> AttitudeGains:
        """The controller's pitch and roll gains as flown (a task that levels the vehicle on its
        gear with the controller's own gains reads them here)."""
        return self._attitude_gains()

    def wind_over_deck(self) -> np.ndarray:
        """The mean wind relative to the ship now: speed m/s and the angle it comes from off the
        bow, rad (positive from starboard), (nsim, 2)."""
        return self._wind_over_deck()

    def forward(self) -> None:
        """MuJoCo's derived quantities (mj_forward) for every simulation, after a task placed a
        body by writing qpos or qvel."""
        self._batch.forward()

    def poses(self, i: int) -> BodyPoses:
        """Every body's world pose in simulation i as its state stands (mj_kinematics)."""
        d = self._kinematics(i)
        return BodyPoses(d.xpos.copy(), d.xquat.copy(), d.xmat.copy())

    def weld(self, ids: np.ndarray, eq: int) -> None:
        """Engage weld equality eq in simulations ids, holding its body2 at the pose in body1's
        frame it has now (the relative pose written into eq_data; the anchor at body2's
        origin)."""
        if self._eq is None:   # per-simulation equality data, made on first use
            self._eq = (self._batch.expand("eq_data"), self._batch.bind("eq_active"))
        eq_data, eq_active = self._eq
        m = self.plant.model
        b1, b2 = int(m.eq_obj1id[eq]), int(m.eq_obj2id[eq])
        for i in ids:
            d = self._kinematics(int(i))
            x1, q1 = d.xpos[b1], d.xquat[b1]
            x2, q2 = d.xpos[b2], d.xquat[b2]
            q1inv = np.array([q1[0], -q1[1], -q1[2], -q1[3]])
            relpos = np.zeros(3)
            mujoco.mju_rotVecQuat(relpos, x2 - x1, q1inv)
            relq = np.zeros(4)
            mujoco.mju_mulQuat(relq, q1inv, q2)
            eq_data[i, eq, 0:3] = 0.0
            eq_data[i, eq, 3:6] = relpos
            eq_data[i, eq, 6:10] = relq
        eq_active[ids, eq] = 1.0

    def _kinematics(self, i: int):
        d = self._batch.get_data(i)
        mujoco.mj_kinematics(self._batch.get_model(i), d)
        return d
