"""The vehicle alone for simulations far from the deck (simulation.flight_model: mjlander.vehicle
.model.flight_model, mjlander.sim.flight): the same mass, inertia and actuators as the vehicle
as flown, one flight step within a stated tolerance of the full model's, the state handed over
exactly, and landings that land as on the full model."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from mjlander import config
from mjlander.sim.flight import FlightBatch
from mjlander.sim.loop import BatchSim
from mjlander.sim.stepping import FLIGHT_PHYSICS
from mjlander.tasks.landing import run_landing
from mjlander.vehicle import model as mm


def _scenario(name):
    if name.endswith(".yaml"):
        from pathlib import Path

        return config.load_scenario(Path(__file__).parent / "data" / "vehicles" / name)
    return config.load_scenario(name)


@pytest.mark.parametrize("name", ["ship_landing", "ship_landing_heavy", "ship_landing_hexa",
                                  "ship_landing_user_hexa.yaml"])
def test_the_vehicle_alone_keeps_its_mass_inertia_and_actuators(name):
    sc = _scenario(name)
    plant = mm.for_scenario(sc)
    m = mm.flight_model(sc, plant)   # raises if mass, centre of mass or inertia moved
    full = plant.model
    assert m.nv == 6 and m.nbody == 2 and m.nu == full.nu and m.na == full.na
    assert [m.actuator(i).name for i in range(m.nu)] == \
        [full.actuator(i).name for i in range(full.nu)]
    body = m.body(full.body(plant.body).name).id
    assert m.body_subtreemass[body] == pytest.approx(full.body_subtreemass[plant.body],
                                                     rel=1e-12)
    assert m.opt.timestep == sc.simulation.flight_step


def test_one_flight_step_is_the_full_models_to_the_stated_tolerance():
    # 256 states of the Table 5 vehicle in flight, realistic to violent (attitude ~0.15 rad,
    # 2 m/s, 0.5 rad/s, rotors +-10 rad/s about hover, rudders +-0.3 rad, 50 N of wind), one
    # 10 ms step on the vehicle alone (through the handover) and on the full model in flight
    # physics. The stated tolerance (docs/speed.md): 1e-10 m, 1e-8 of a quaternion, 1e-8 m/s,
    # 1e-6 rad/s (measured 1.0e-13, 6.7e-10, 1.0e-11, 1.3e-7); the legs' joints are what is
    # gone (a 0.1 g leg riding ~1e-7 m on its spring)
    n = 256
    sc = config.override(config.load_scenario("ship_landing"), "simulation.flight_model", True)
    sim = BatchSim(sc, np.arange(n))
    p, rng = sim.plant, np.random.default_rng(1)
    q = rng.normal(0, 0.15, (n, 3))
    quat = np.concatenate([np.ones((n, 1)), q / 2], axis=1)
    sim.qpos[:, p.qpos_adr:p.qpos_adr + 3] = [5.0, -3.0, 30.0]
    sim.qpos[:, p.qpos_adr + 3:p.qpos_adr + 7] = quat / np.linalg.norm(quat, axis=1)[:, None]
    sim.qvel[:, p.qvel_adr:p.qvel_adr + 6] = np.concatenate(
        [rng.normal(0, 2, (n, 3)), rng.normal(0, 0.5, (n, 3))], axis=1)
    sim.ctrl[:, :4] += rng.normal(0, 10, (n, 4))
    sim.ctrl[:, 4:] = rng.uniform(-0.3, 0.3, (n, 4))
    sim.xfrc[:, p.body, :3] = rng.normal(0, 50, (n, 3))
    start = sim.batch.state.copy()
    sim._flight.step(None, 1)
    alone = sim.batch.state.copy()
    sim.batch.state[:] = start
    sim.batch.expand("opt.disableflags")[:] |= FLIGHT_PHYSICS["full"]
    sim.batch.expand("opt.timestep")[:] = sc.simulation.flight_step
    sim.batch.step(nstep=1)
    full = sim.batch.state
    a = 1 + p.qpos_adr
    v = 1 + sim.plant.model.nq + p.qvel_adr
    worst = [abs(full[:, c] - alone[:, c]).max() for c in
             (slice(a, a + 3), slice(a + 3, a + 7), slice(v, v + 3), slice(v + 3, v + 6))]
    assert (np.array(worst) < [1e-10, 1e-8, 1e-8, 1e-6]).all(), worst


def test_the_handover_moves_the_state_exactly_and_only_the_rows_flown():
    sc = config.override(config.load_scenario("ship_landing_heavy"), "simulation.flight_model",
                         True)   # motor lag: the activations are handed over too
    sim = BatchSim(sc, [0, 1, 2])
    fb = sim._flight
    assert isinstance(fb, FlightBatch)
    p = sim.plant
    rng = np.random.default_rng(0)
    sim.qpos[:, p.qpos_adr:p.qpos_adr + 3] = rng.normal(0, 5, (3, 3))
    sim.qvel[:, p.qvel_adr:p.qvel_adr + 6] = rng.normal(0, 1, (3, 6))
    sim.ctrl[:] += rng.normal(0, 5, sim.ctrl.shape)
    sim.xfrc[:, p.body, :3] = rng.normal(0, 30, (3, 3))
    act = sim.batch.bind("act")
    act[:] = rng.uniform(200, 260, act.shape)
    before = sim.batch.state.copy()
    # the same step by hand, on an MjData of the vehicle alone
    d = mujoco.MjData(fb.model)
    mujoco.mj_resetDataKeyframe(fb.model, d, 0)
    d.time = sim.time[1]
    d.qpos[:] = sim.qpos[1, p.qpos_adr:p.qpos_adr + 7]
    d.qvel[:] = sim.qvel[1, p.qvel_adr:p.qvel_adr + 6]
    d.act[:] = act[1]
    d.ctrl[:] = sim.ctrl[1]
    d.xfrc_applied[1] = sim.xfrc[1, p.body]
    # the wind's moment about the vehicle alone's centre of mass (FlightBatch's lever)
    lever = np.zeros(3)
    mujoco.mju_rotVecQuat(lever, fb._lever, sim.qpos[1, p.qpos_adr + 3:p.qpos_adr + 7])
    d.xfrc_applied[1, 3:] += np.cross(lever, d.xfrc_applied[1, :3])
    fb.model.actuator_gear[:] = sim.gear[1]
    fb.model.actuator_gainprm[:] = sim.gain[1]
    mujoco.mj_step(fb.model, d)
    fb.step(np.array([1]), 1)
    # (to rounding: the moment's arithmetic is the kernel's, in another order)
    np.testing.assert_allclose(sim.qpos[1, p.qpos_adr:p.qpos_adr + 7], d.qpos, rtol=0,
                               atol=1e-13)
    np.testing.assert_allclose(sim.qvel[1, p.qvel_adr:p.qvel_adr + 6], d.qvel, rtol=0,
                               atol=1e-11)
    np.testing.assert_array_equal(act[1], d.act)
    assert sim.time[1] == d.time
    after = sim.batch.state
    np.testing.assert_array_equal(after[[0, 2]], before[[0, 2]])   # the others untouched
    legs = list(p.leg_qpos_adr) + list(range(p.deck_qpos_adr, p.deck_qpos_adr + 4))
    np.testing.assert_array_equal(sim.qpos[1, legs], before[1, 1 + np.array(legs)])


@pytest.mark.parametrize("name,seed", [("ship_landing", 3), ("ship_landing_heavy", 33)])
def test_a_landing_on_the_vehicle_alone_lands_as_on_the_full_model(name, seed):
    sc = config.load_scenario(name)
    on = config.override(sc, "simulation.flight_model", True)
    ref, ref_task = run_landing(sc, [seed])
    new, task = run_landing(on, [seed])
    assert ref.status[0].name == new.status[0].name == "LANDED"
    a = ref_task.report(0, ref.status[0], ref.reason[0])
    b = task.report(0, new.status[0], new.reason[0])
    # the step's differences (the test above) carried through the closed loop to touchdown:
    # measured 1e-10 m and 1e-9 m/s on Table 5 seeds 0-7
    assert abs(a["position_error"] - b["position_error"]) < 1e-6
    assert abs(a["relative_vertical_speed"] - b["relative_vertical_speed"]) < 1e-6
    assert task.culled > 0.9 * ref.end_step[0]   # most of the flight was flown alone
