"""The MJCF model: compiles, steps cleanly, hover keyframe holds, Table 1 values are in it."""

import mujoco
import numpy as np
import pytest

from mjlander import config
from mjlander.vehicle import model


@pytest.mark.parametrize("with_deck", [False, True])
def test_model_steps_one_second_with_random_controls_without_warnings(with_deck):
    plant = model.load(config.Vehicle(), with_deck=with_deck)
    m = plant.model
    d = mujoco.MjData(m)
    if with_deck:  # park the deck well below the vehicle
        d.qpos[plant.deck_qpos_adr + 2] = -20.0
    rng = np.random.default_rng(0)
    lo, hi = m.actuator_ctrlrange[:, 0], m.actuator_ctrlrange[:, 1]
    for _ in range(1000):
        d.ctrl[:] = rng.uniform(lo, hi)
        mujoco.mj_step(m, d)
    assert np.all(d.warning.number == 0)
    assert np.isfinite(d.qpos).all()


def test_hover_keyframe_holds_with_total_thrust_equal_to_weight():
    vehicle = config.Vehicle()
    plant = model.load(vehicle, with_deck=False)
    m = plant.model
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("hover").id)
    mujoco.mj_forward(m, d)
    thrust = (d.ctrl[plant.thrust_ids] * vehicle.thrust_constant).sum()
    weight = vehicle.mass * -m.opt.gravity[2]
    assert thrust == pytest.approx(weight, rel=1e-12)
    assert np.abs(d.qacc[:6]).max() < 1e-6
    for _ in range(1000):
        mujoco.mj_step(m, d)
    assert np.linalg.norm(d.qpos[:3]) < 1e-6


def test_total_mass_and_inertia_are_table1():
    vehicle = config.Vehicle()
    plant = model.load(vehicle, with_deck=False)
    m = plant.model
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert m.body_subtreemass[plant.body] == pytest.approx(100.0, rel=1e-12)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    np.testing.assert_allclose(np.diag(M)[3:6], [0.1, 0.1, 0.01], rtol=1e-4)


def test_vehicle_overrides_reach_the_model():
    v = config.Vehicle(mass=80.0, arm_length=1.0, thrust_constant=2.0, torque_constant=0.1,
                       omega_max=300.0)
    plant = model.load(v, with_deck=False)
    m = plant.model
    assert m.body_subtreemass[plant.body] == pytest.approx(80.0)
    np.testing.assert_allclose(m.actuator_gear[plant.thrust_ids[0]], [0, 0, 2, 0, 0, 0.2])
    np.testing.assert_allclose(m.actuator_gear[plant.thrust_ids[2]], [0, 0, 2, 0, 0, -0.2])
    np.testing.assert_allclose(m.actuator_ctrlrange[plant.thrust_ids], [[0, 300]] * 4)
    np.testing.assert_allclose(m.site("rotor2").pos[:2], [1.0, 0.0])
    np.testing.assert_allclose(m.site("rotor3").pos[:2], [0.0, 1.0])


@pytest.mark.parametrize("name", ["ship_landing", "ship_landing_envelope"])
def test_flight_physics_leaves_the_constraint_stage_nothing(name):
    # stepping.FLIGHT_PHYSICS["full"] skips MuJoCo's constraint stage as well as contacts and
    # limits: that is exact only while nothing else makes a constraint (frictionloss, tendon
    # limits, an engaged weld) on the vehicle or the deck in flight
    from mjlander.resources import scenarios_dir
    from mjlander.sim.stepping import FLIGHT_PHYSICS

    plant = model.for_scenario(config.load_scenario(scenarios_dir() / f"{name}.yaml"))
    m = plant.model
    assert not m.dof_frictionloss.any() and m.ntendon == 0 and not m.eq_active0.any()
    limits_off = int(mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_LIMIT)
    assert FLIGHT_PHYSICS["full"] == limits_off | int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    runs = []
    for flags in (limits_off, FLIGHT_PHYSICS["full"]):
        m.opt.disableflags = flags
        d = mujoco.MjData(m)
        mujoco.mj_resetDataKeyframe(m, d, m.key("hover").id)
        d.qpos[plant.qpos_adr + 2] = 20.0      # 20 m above the deck, the legs at their stops
        d.qvel[plant.deck_qvel_adr] = 0.5     # the deck moving on its driven joints
        for _ in range(200):
            mujoco.mj_step(m, d)
            assert d.nefc == 0
        runs.append(np.concatenate([d.qpos, d.qvel, d.qacc_warmstart]))
    assert np.array_equal(runs[0], runs[1])
