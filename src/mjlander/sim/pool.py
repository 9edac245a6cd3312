"""mujoco.batch.Batch objects of one model kept for reuse: a vector environment starts a batch of
episodes every time some end (mjlander.envs.vector), and building a Batch (MuJoCo's copy of the
model, its per-simulation rows, the MjData template of its bindings) was about a third of an
episode start (docs/speed.md, issue 31).

A batch handed back is made as new before it is handed out again: every model field the loop
and its tasks give per-simulation values (EXPANDED) is set back to the model's value, and the
loop's BatchSim resets the state to the hover keyframe as it does for a new batch. A test runs
landings that use each of those fields through the pool and checks that no other field was
expanded and that a reused batch gives the episodes of a new one bit for bit.
"""

from __future__ import annotations

import os

import mujoco
import numpy as np
from mujoco import batch as mjbatch

# the model fields that mjlander expands per simulation (mujoco.batch.Batch.expand): the
# actuators' gear and gain (the loop's actuation), the physics step and the disable flags
# (multi-rate and flight physics: mjlander.sim.loop, mjlander.sim.stepping) and the weld's data
# (the deck lock: mjlander.sim.physics.Physics.weld)
EXPANDED = ("actuator_gear", "actuator_gainprm", "opt.timestep", "opt.disableflags", "eq_data")


def threads(nsim: int, nthread: int | None = None) -> int:
    """The batch threads BatchSim uses for nsim simulations: nthread, or min(nsim, CPUs)."""
    return nthread if nthread is not None else max(1, min(nsim, os.cpu_count() or 1))


class BatchPool:
    """Batches of one model by (nsim, nthread), at most `keep` of each size held.

    Args:
      model: the compiled model (mjlander.vehicle.model.Plant.model).
      keep: batches of one size held for reuse; more handed back are dropped.
    """

    def __init__(self, model: mujoco.MjModel, keep: int = 4):
        self.model = model
        self.keep = int(keep)
        self._free: dict[tuple[int, int], list[mjbatch.Batch]] = {}
        # the model's values of EXPANDED, as each field's per-simulation row
        self._model_values = {name: _model_value(model, name) for name in EXPANDED}

    def take(self, nsim: int, nthread: int | None = None) -> mjbatch.Batch:
        """A batch of nsim simulations: one handed back earlier, else a new one. Its state is
        whatever it was: BatchSim resets it."""
        key = (int(nsim), threads(nsim, nthread))
        free = self._free.get(key)
        if free:
            return free.pop()
        return mjbatch.Batch(self.model, *key)

    def give(self, batch: mjbatch.Batch) -> None:
        """Hand a batch back (its simulations have ended): its expanded fields are set back to
        the model's values now."""
        if batch.model is not self.model:
            raise ValueError("BatchPool.give: a batch of another model")
        for name in EXPANDED:
            if batch.expanded(name) is not None:
                batch.expand(name)[:] = self._model_values[name]
        free = self._free.setdefault((batch.nsim, batch.nthread), [])
        if len(free) < self.keep:
            free.append(batch)


def _model_value(model: mujoco.MjModel, name: str) -> np.ndarray:
    if name.startswith("opt."):
        return np.asarray(getattr(model.opt, name[4:])).copy()
    return np.asarray(getattr(model, name)).copy()
