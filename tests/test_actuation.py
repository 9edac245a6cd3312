"""Mixer and rudders, checked against MuJoCo's own actuator forces."""

import math

import mujoco
import numpy as np
import pytest

from mjlander import config
from mjlander.vehicle import model
from mjlander.vehicle.actuation import Allocator, mixer_matrix


def body_wrench(plant, motor, rudder=np.zeros(4), thrust_gear=None, rudder_gain=None):
    """(F_z N, tau_y, tau_x, tau_z N m) that MuJoCo's qfrc_actuator applies, body frame at rest."""
    m = plant.model
    d = mujoco.MjData(m)
    if thrust_gear is not None:
        m.actuator_gear[plant.thrust_ids, 2] = thrust_gear
    if rudder_gain is not None:
        m.actuator_gainprm[plant.rudder_ids, 0] = rudder_gain
    d.ctrl[plant.thrust_ids] = motor
    d.ctrl[plant.rudder_ids] = rudder
    mujoco.mj_forward(m, d)
    f = d.qfrc_actuator[plant.qvel_adr:plant.qvel_adr + 6]
    # free joint: force in world = body frame at identity; torque in body frame
    return np.array([f[2], f[4], f[3], f[5]]), f


@pytest.fixture
def plant():
    return model.load(config.Vehicle(), with_deck=False)


def test_each_mixer_column_produces_its_body_force_and_torque_in_mujoco(plant):
    v = plant.vehicle
    B = mixer_matrix(v)
    Binv = np.linalg.inv(B)
    hover = np.full(4, 245.25)
    base, _ = body_wrench(plant, hover)
    for j, size in enumerate([100.0, 50.0, 50.0, 20.0]):
        demand = np.zeros(4)
        demand[j] = size
        motor = hover + Binv[:, j] * size
        w, f = body_wrench(plant, motor)
        np.testing.assert_allclose(w - base, demand, atol=1e-9)
        np.testing.assert_allclose(f[:2], 0.0, atol=1e-9)  # no sideways force


def test_rotor_yaw_torque_sign_follows_eq10(plant):
    w, _ = body_wrench(plant, np.array([100.0, 100.0, 0.0, 0.0]))
    assert w[3] == pytest.approx(2 * 100.0 * 0.5)  # K K_psi (u1 + u2)
    w, _ = body_wrench(plant, np.array([0.0, 0.0, 100.0, 100.0]))
    assert w[3] == pytest.approx(-100.0)


def test_rudders_add_pure_yaw_torque_visible_in_qfrc_actuator(plant):
    hover = np.full(4, 245.25)
    dmax = math.radians(15)
    gain = 0.15 * 245.25 / dmax
    base, fb = body_wrench(plant, hover, rudder_gain=np.full(4, gain))
    w, f = body_wrench(plant, hover, rudder=np.full(4, dmax), rudder_gain=np.full(4, gain))
    # four rudders, each 0.15 T_i side force at L = 0.75 m
    assert w[3] - base[3] == pytest.approx(4 * 0.75 * 0.15 * 245.25, rel=1e-9)
    np.testing.assert_allclose((f - fb)[:5], 0.0, atol=1e-9)


def test_allocator_total_yaw_torque_is_k_r_u_psi_split_between_rotors_and_rudders(plant):
    alloc = Allocator(plant.vehicle, "desaturate")
    u = np.array([[981.0, 0.0, 0.0, 20.0], [981.0, 5.0, -3.0, -35.0], [981.0, 0.0, 0.0, 0.5]])
    a = alloc.allocate(u)
    for i in range(len(u)):
        w, _ = body_wrench(plant, a.motor[i], a.rudder[i], a.thrust_gear[i], a.rudder_gain[i])
        assert w[0] == pytest.approx(u[i, 0], rel=1e-12)
        # the rudders sit 0.23 m below the rotors: unequal side forces of a pitching pair add
        # h (F2 - F1) of roll, a physical coupling the allocator leaves alone (< 1 % here)
        np.testing.assert_allclose(w[1:3], u[i, 1:3], rtol=1e-2, atol=1e-9)
        assert w[3] == pytest.approx(1.2 * u[i, 3], rel=1e-9)
        assert np.all(np.abs(a.rudder[i]) <= math.radians(15) + 1e-12)
    # rudders take (K_r - 1) u_psi: 0.2 * 20 N m needs a deflection of 4/110.4 of full
    assert a.rudder[0, 0] == pytest.approx(math.radians(15) * 4.0 / (4 * 0.75 * 0.15 * 981.0 / 4)
                                           , rel=2e-3)


def test_rudder_deflection_costs_3_8_percent_thrust_at_15_deg(plant):
    vehicle = config.Vehicle(rudder=config.Rudder(k_r=3.0))
    alloc = Allocator(vehicle, "desaturate")
    # (k_r - 1) u_psi = 300 N m is more than the rudders' 115 N m: they saturate at 15 deg
    a = alloc.allocate(np.array([[981.0, 0.0, 0.0, 150.0]]))
    assert abs(a.rudder[0, 0]) == pytest.approx(math.radians(15))
    assert a.thrust_gear[0] == pytest.approx(1.0 - 0.038)
    w, _ = body_wrench(plant, a.motor[0], a.rudder[0], a.thrust_gear[0], a.rudder_gain[0])
    assert w[0] == pytest.approx(981.0, rel=1e-9)          # loss compensated
    assert w[3] == pytest.approx(3.0 * 150.0, rel=1e-9)    # rotors cover what rudders cannot
    gross = (a.motor[0] * 1.0).sum()
    assert w[0] / gross == pytest.approx(0.962, rel=1e-9)   # net = 96.2 % of gross


def test_desaturating_mixer_keeps_roll_pitch_and_thrust_and_gives_up_yaw(plant):
    alloc = Allocator(plant.vehicle, "desaturate")
    B = mixer_matrix(plant.vehicle)
    # thrust near the top of the range plus a big yaw demand that cannot all fit
    u = np.array([[1800.0, 40.0, -30.0, 300.0]])
    motor = alloc.mix(u)
    assert np.all(motor >= 0) and np.all(motor <= 500)
    got = B @ motor[0]
    np.testing.assert_allclose(got[:3], u[0, :3], atol=1e-9)
    assert 0 < got[3] < u[0, 3]
    # a per-motor clip breaks roll/pitch or thrust instead
    clip = Allocator(plant.vehicle, "clip").mix(u)
    got_clip = B @ clip[0]
    assert np.abs(got_clip[:3] - u[0, :3]).max() > 1.0


def test_desaturating_mixer_is_exact_when_nothing_saturates(plant):
    alloc = Allocator(plant.vehicle, "desaturate")
    u = np.array([[981.0, 10.0, -10.0, 5.0]])
    np.testing.assert_allclose(alloc.mix(u), Allocator(plant.vehicle, "clip").mix(u), atol=1e-12)


def test_motor_speeds_stay_within_limits_under_extreme_demands(plant):
    rng = np.random.default_rng(1)
    u = rng.uniform([-100, -800, -800, -900], [2500, 800, 800, 900], (500, 4))
    for mixer in ("desaturate", "clip"):
        m = Allocator(plant.vehicle, mixer).mix(u)
        assert m.min() >= 0.0 and m.max() <= 500.0


def test_ideal_actuator_applies_the_inverse_mixer_unclipped_in_mujoco(plant):
    # the paper's actuator: B^-1 u as it is, beyond omega_max and below zero (negative thrust)
    u = np.array([[2500.0, 900.0, -900.0, 400.0]])
    B = mixer_matrix(plant.vehicle)
    motor = Allocator(plant.vehicle, "ideal").mix(u)
    np.testing.assert_allclose(motor[0], np.linalg.solve(B, u[0]), rtol=1e-12)
    assert motor.max() > 500.0 and motor.min() < 0.0
    ideal = model.load(plant.vehicle, with_deck=False, motor_limits=False)
    assert not ideal.model.actuator_ctrllimited[ideal.thrust_ids].any()
    assert plant.model.actuator_ctrllimited[plant.thrust_ids].all()
    wrench, _ = body_wrench(ideal, motor[0])
    np.testing.assert_allclose(wrench, u[0], rtol=1e-9)   # MuJoCo applies all of it
    clipped, _ = body_wrench(plant, motor[0])
    assert abs(clipped[0] - u[0, 0]) > 100.0               # its control range would clip it


def test_a_scenario_with_the_ideal_mixer_flies_an_unlimited_model(scenario_dir):
    from mjlander.sim.loop import BatchSim

    sc = config.override(config.load_scenario(scenario_dir / "hover.yaml"), "controller.mixer",
                         "ideal")
    sim = BatchSim(sc, [0])
    assert not sim.plant.model.actuator_ctrllimited[sim.plant.thrust_ids].any()
