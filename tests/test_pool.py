"""Reused batches (mjlander.sim.pool) and mapped records (mjlander.sim.recording.zeros): a batch
handed back comes out as new, and a run on it is the run on a new batch, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
from mujoco import batch as mjbatch

from mjlander import config
from mjlander.sim.loop import BatchSim
from mjlander.sim.pool import EXPANDED, BatchPool
from mjlander.sim.recording import zeros
from mjlander.tasks.landing import ShipLanding, run_landing
from mjlander.vehicle.model import for_scenario


def _land(sc, plant, seed, batch):
    sim = BatchSim(sc, [seed], plant=plant, batch=batch)
    task = ShipLanding(sc, [seed], sim.variation)
    return sim.run(task), task


def _expanded(batch) -> dict:
    return {name: batch.expanded(name) for name in mjbatch.MODEL_FIELDS
            if batch.expanded(name) is not None}


def test_a_reused_batch_lands_as_a_new_one():
    sc = config.load_scenario("ship_landing")
    plant = for_scenario(sc)
    pool = BatchPool(plant.model)
    first = pool.take(1)
    res, _ = _land(sc, plant, 4, first)   # lands and locks: multi-rate, flight flags, weld
    assert res.status[0].name == "LANDED"
    used = _expanded(first)
    assert set(used) == set(EXPANDED)   # every field the loop expands, and no other
    pool.give(first)
    for name, values in _expanded(first).items():   # back to the model's values
        model = np.asarray(getattr(plant.model.opt, name[4:]) if name.startswith("opt.")
                           else getattr(plant.model, name))
        np.testing.assert_array_equal(values, np.broadcast_to(model, values.shape), name)
    again = pool.take(1)
    assert again is first
    reused, task = _land(sc, plant, 3, again)
    new, new_task = run_landing(sc, [3])
    assert reused.status[0] == new.status[0]
    for name in ("qpos", "qvel", "u", "motor", "pos_meas"):
        np.testing.assert_array_equal(getattr(reused.recording, name),
                                      getattr(new.recording, name), name)
    assert task.report(0, reused.status[0], reused.reason[0]) == \
        new_task.report(0, new.status[0], new.reason[0])


def test_the_pool_keeps_batches_by_size_and_model():
    sc = config.load_scenario("hover")
    plant = for_scenario(sc)
    pool = BatchPool(plant.model, keep=1)
    a, b = pool.take(2), pool.take(2)
    assert a is not b and a.nsim == 2
    pool.give(a)
    pool.give(b)   # over keep: dropped
    assert pool.take(2) is a
    assert pool.take(2) is not b
    assert pool.take(3).nsim == 3
    other = BatchPool(for_scenario(sc).model)
    with pytest.raises(ValueError, match="another model"):
        other.give(a)
    with pytest.raises(ValueError, match="simulations of another model"):
        BatchSim(sc, [0, 1, 2], plant=plant, batch=a)


@pytest.mark.parametrize("shape,dtype", [((3,), float), ((60001, 2, 3), float),
                                         ((70000, 3), np.int8)])
def test_records_start_as_zeros_and_take_writes(shape, dtype):
    a = zeros(shape, dtype)
    assert a.shape == shape and a.dtype == np.dtype(dtype) and a.flags.writeable
    assert not a.any()
    a[-1] = 1
    assert a.sum() == np.prod(shape[1:]) and a[0].sum() == 0
