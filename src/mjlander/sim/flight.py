"""The vehicle alone, for the simulations far from the deck (simulation.flight_model, issue 31).

Where a landing's plan puts a simulation in flight physics at the flight step (no foot can reach
the deck before the next control step), the loop may step it on a second batch whose model is
the vehicle alone (mjlander.vehicle.model.flight_model: no deck, the legs rigid and fused into
the body, no geoms: 6 degrees of freedom instead of 14-16), with the state handed over both ways
around every such step: MuJoCo's state rows hold everything a step reads (time, the free
joint's position and velocity, the motors' activations, the warm start, the controls, the
applied forces), so the handover copies the vehicle's columns of the full model's row into the
flight model's row (and the actuators' gear and gain, which the loop sets per simulation),
steps, and copies the physics state back. The wind's force, which MuJoCo applies at a body's
centre of mass, gets the moment of the ~3 um by which the legs' 0.4 g fused in move it. The full
model's deck and leg joints are not stepped meanwhile: the loop drives the deck before every
control step and, for these, after it (so that the recorded state has the ship's deck), and a
leg in flight rests at its extended stop (docs/speed.md). Everything the loop and the task read
stays in the full batch.

What it changes: the legs' joints are gone (a 0.1 g leg riding ~1e-7 m on its spring in flight),
and the vehicle alone is stepped with semi-implicit Euler, as MuJoCo's implicitfast steps the
full model's body (mjlander.vehicle.model.flight_model says why). One 10 ms step agrees with the
full model's to 1e-10 m and 1e-6 rad/s (tests/test_flight_model.py), and Table 5 landings touch
down within 1e-9 m and m/s of the full model's (docs/speed.md); `mjlander equivalence --set
simulation.flight_model=true` judges the statistics.
"""

from __future__ import annotations

import weakref

import mujoco
import numpy as np
from mujoco import batch as mjbatch

from mjlander.core.jit import kernel
from mjlander.sim.stepping import FLIGHT_PHYSICS
from mjlander.vehicle import model as model_mod

# MuJoCo's state row (mjSTATE_INTEGRATION): its components in the order they are laid out
_COMPONENTS = sorted((int(getattr(mujoco.mjtState, n)), n) for n in dir(mujoco.mjtState)
                     if n.startswith("mjSTATE_") and bin(int(getattr(mujoco.mjtState, n)))
                     .count("1") == 1 and int(getattr(mujoco.mjtState, n))
                     & int(mujoco.mjtState.mjSTATE_INTEGRATION))
# those a step changes (copied back)
_PHYSICS = ("mjSTATE_TIME", "mjSTATE_QPOS", "mjSTATE_QVEL", "mjSTATE_ACT", "mjSTATE_HISTORY",
            "mjSTATE_WARMSTART")


def _layout(m: mujoco.MjModel) -> dict[str, tuple[int, int]]:
    """Each state component's (offset, size) in m's state row."""
    out, at = {}, 0
    for bit, name in _COMPONENTS:
        size = mujoco.mj_stateSize(m, bit)
        out[name] = (at, size)
        at += size
    return out


def state_columns(full: mujoco.MjModel, flight: mujoco.MjModel, plant) -> np.ndarray:
    """For each column of flight's state row, the column of full's row it is (plant: full's
    Plant): time; the vehicle's free joint (qpos 7, qvel 6, warm start 6, applied forces 6);
    the actuators' activations and controls (the same actuators in the same order); the applied
    wrench on the world and on the vehicle's body. A component the vehicle alone has that the
    full model does not (or of another size) raises ValueError."""
    if flight.nbody != 2:
        raise ValueError(f"flight model: {flight.nbody - 1} bodies, expected 1")
    a, b = _layout(full), _layout(flight)
    cols = np.empty(mujoco.mj_stateSize(flight, int(mujoco.mjtState.mjSTATE_INTEGRATION)),
                    np.int64)
    fbody = mujoco.mj_name2id(flight, mujoco.mjtObj.mjOBJ_BODY,
                              mujoco.mj_id2name(full, mujoco.mjtObj.mjOBJ_BODY, plant.body))
    vehicle = {"mjSTATE_QPOS": plant.qpos_adr, "mjSTATE_QVEL": plant.qvel_adr,
               "mjSTATE_WARMSTART": plant.qvel_adr, "mjSTATE_QFRC_APPLIED": plant.qvel_adr}
    for name, (at, size) in b.items():
        if size == 0:
            continue
        src, full_size = a[name]
        if name in vehicle:
            cols[at:at + size] = src + vehicle[name] + np.arange(size)
        elif name == "mjSTATE_XFRC_APPLIED":   # (nbody, 6): the world's and the vehicle's
            for body, full_body in ((0, 0), (fbody, plant.body)):
                cols[at + 6 * body:at + 6 * body + 6] = src + 6 * full_body + np.arange(6)
        elif name in ("mjSTATE_TIME", "mjSTATE_ACT", "mjSTATE_CTRL") and size == full_size:
            cols[at:at + size] = src + np.arange(size)
        else:
            raise ValueError(f"flight model: state component {name} ({size}) has no "
                             f"counterpart in the full model ({full_size})")
    return cols


# the vehicle alone compiled once per full model and settings (an environment starts many
# batches on one plant)
_MODELS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _model(scenario, plant) -> mujoco.MjModel:
    sim = scenario.simulation
    key = (sim.flight_step, sim.flight_physics, scenario.controller.mixer)
    models = _MODELS.setdefault(plant.model, {})
    if key not in models:
        m = model_mod.flight_model(scenario, plant)
        m.opt.disableflags |= FLIGHT_PHYSICS[sim.flight_physics]
        models[key] = m
    return models[key]


class FlightBatch:
    """The vehicle-alone batch beside a BatchSim's batch (same simulations, same threads).

    Args:
      scenario: the scenario (its flight step and flight physics).
      plant: the full model's Plant.
      batch: the full model's mujoco.batch.Batch.
      gear, gain: the full batch's per-simulation actuator gear and gain (its expanded arrays).
    """

    def __init__(self, scenario, plant, batch: mjbatch.Batch, gear: np.ndarray,
                 gain: np.ndarray):
        m = _model(scenario, plant)
        self.model = m
        self.batch = fb = mjbatch.Batch(m, batch.nsim, batch.nthread)
        fb.reset(keyframe=np.zeros(batch.nsim, np.int32))
        self._full, self._state = batch.state, fb.state
        self._gear, self._gain = gear, gain
        self._fgear, self._fgain = fb.expand("actuator_gear"), fb.expand("actuator_gainprm")
        cols = state_columns(plant.model, m, plant)
        lay = _layout(m)
        back = np.concatenate([np.arange(lay[n][0], lay[n][0] + lay[n][1]) for n in _PHYSICS])
        self._cols, self._from, self._to = cols, back, cols[back]
        self._warning = np.zeros_like(batch.warning)
        self._all = np.arange(batch.nsim)
        # the simulations stepped alone since the loop last drove their deck (their deck
        # joints were not stepped: mjlander.sim.loop puts the ship's pose there after the step)
        self.flown = np.zeros(batch.nsim, bool)
        # the wind's force acts at the vehicle body's centre of mass, which the legs' 0.4 g
        # fused in moves by ~3 um (Table 5): the flight model gets the same force at its own
        # centre and the moment of that offset (world frame), so the wrench is the full model's
        fbody = m.body(plant.model.body(plant.body).name).id
        self._lever = np.asarray(plant.model.body_ipos[plant.body] - m.body_ipos[fbody], float)
        self._quat_col = 1 + plant.qpos_adr + 3   # the vehicle's quaternion in the full row
        self._wrench_col = lay["mjSTATE_XFRC_APPLIED"][0] + 6 * fbody

    def step(self, ids: np.ndarray | None, nstep: int) -> None:
        """Simulations ids (None: all) by nstep steps of the vehicle alone, from and back into
        the full batch's state. Raises mujoco.batch.SimulationError as Batch.step does."""
        rows = self._all if ids is None else ids
        self.flown[rows] = True
        hand_over(rows, self._full, self._cols, self._state, self._gear, self._fgear,
                  self._gain, self._fgain, self._quat_col, self._wrench_col, self._lever)
        try:
            self.batch.step(ids=ids, nstep=nstep)
        finally:
            hand_back(rows, self._state, self._from, self._full, self._to)

    def warnings(self, full_warning: np.ndarray) -> np.ndarray:
        """MuJoCo's warning counts of both batches, per simulation (the larger of each)."""
        return np.maximum(full_warning, self.batch.warning, out=self._warning)


@kernel
def hand_over(rows, full, cols, state, gear, fgear, gain, fgain, quat_col, wrench_col, lever):
    """Rows of the full model's state into the vehicle alone's: state[i, j] = full[i,
    cols[j]]; the actuators' gear and gain (nsim, nu, k) row by row; the applied wrench's
    moment (at state's wrench_col + 3) plus (R lever) x force, lever m in the body frame from the
    alone's centre of mass to the full model's body's, R from the quaternion at full's
    quat_col."""
    for i in rows:
        for j in range(cols.shape[0]):
            state[i, j] = full[i, cols[j]]
        w, x, y, z = (full[i, quat_col], full[i, quat_col + 1], full[i, quat_col + 2],
                      full[i, quat_col + 3])
        lx, ly, lz = lever[0], lever[1], lever[2]
        # R lever (w, x, y, z), then its cross product with the force
        rx = (1 - 2 * (y * y + z * z)) * lx + 2 * (x * y - w * z) * ly + 2 * (x * z + w * y) * lz
        ry = 2 * (x * y + w * z) * lx + (1 - 2 * (x * x + z * z)) * ly + 2 * (y * z - w * x) * lz
        rz = 2 * (x * z - w * y) * lx + 2 * (y * z + w * x) * ly + (1 - 2 * (x * x + y * y)) * lz
        fx, fy, fz = (state[i, wrench_col], state[i, wrench_col + 1],
                      state[i, wrench_col + 2])
        state[i, wrench_col + 3] += ry * fz - rz * fy
        state[i, wrench_col + 4] += rz * fx - rx * fz
        state[i, wrench_col + 5] += rx * fy - ry * fx
        for a in range(gear.shape[1]):
            for c in range(gear.shape[2]):
                fgear[i, a, c] = gear[i, a, c]
            for c in range(gain.shape[2]):
                fgain[i, a, c] = gain[i, a, c]


@kernel
def hand_back(rows, state, src, full, dst):
    """The physics state of rows back: full[i, dst[j]] = state[i, src[j]]."""
    for i in rows:
        for j in range(src.shape[0]):
            full[i, dst[j]] = state[i, src[j]]
