"""Controller improvements (each alone, in the expected direction), motor lag, and the tuner."""

import mujoco
import numpy as np
import pytest

from mjlander import config
from mjlander.sim import loop
from mjlander.studies import tune
from mjlander.studies.metrics import tracking_metrics
from mjlander.tasks.path import run_flight
from mjlander.vehicle import model
from mjlander.vehicle.controller import CascadePID


def short(sc, duration):
    return config.override(sc, "simulation.duration", duration)


def test_gravity_feedforward_removes_the_initial_altitude_loss(scenario_dir):
    sc = short(config.load_scenario(scenario_dir / "hover.yaml"), 5.0)
    plain = run_flight(sc, [0]).recording.pos[:, 0, 2].min()
    ff = run_flight(config.override(sc, "controller.gravity_feedforward", True),
                               [0]).recording.pos[:, 0, 2].min()
    assert plain < -2.0          # the paper's "initially loses altitude"
    assert ff > -0.1


@pytest.mark.slow
def test_filtering_the_reference_cancels_the_sensor_filter_lag(scenario_dir):
    # the mjlander profile with only this option switched off, then on
    sc = short(config.load_scenario(scenario_dir / "lissajous.yaml", profile="mjlander"), 40.0)

    def err(s):
        r = run_flight(s, [0]).recording
        return tracking_metrics(r.t, r.pos[:, 0], r.pos_ref[:, 0], s.metrics)["mean_error"]

    lagged = err(config.override(sc, "controller.filter_reference", False))
    fixed = err(sc)
    # the 13 rad/s filter delays the position 77 ms: about 0.1 m at the curve's 1-2 m/s
    assert lagged > 0.07
    assert fixed < 0.5 * lagged


def cascade(**options):
    cfg = config.Controller(**options)
    return CascadePID(cfg, config.Vehicle(), 1, 0.01, gravity=9.81)


def test_derivative_on_measurement_has_no_kick_when_the_reference_jumps():
    out = {}
    for dom in (False, True):
        pid = cascade(derivative_on_measurement=dom)
        zero = np.zeros((1, 3))
        pid(zero, zero, zero, np.zeros(1))
        cmd = pid(zero, zero, np.array([[0.1, 0.0, 0.0]]), np.zeros(1))   # 10 cm step in x
        out[dom] = cmd.angle_d[0, 0]
    assert out[False] == pytest.approx(np.pi / 4)      # 0.5 * 0.1 / 0.01 rad: saturated
    assert out[True] == pytest.approx(0.5 * 0.1 + 0.05 * 0.1 * 0.01)   # P and I only


def test_anti_windup_stops_the_integrator_while_saturated():
    res = {}
    for aw in (False, True):
        pid = cascade(anti_windup=aw)
        for _ in range(200):
            pid(np.zeros((1, 3)), np.zeros((1, 3)), np.array([[0.0, 0.0, 100.0]]), np.zeros(1))
        res[aw] = pid.integral[0, 0]
    assert res[False] == pytest.approx(200 * 100.0 * 0.01)
    assert res[True] == pytest.approx(0.0)


def test_acceleration_feedforward_tilts_toward_the_reference_acceleration():
    pid = cascade(feedforward=True, gains=config.Gains(x=config.PID(), y=config.PID()))
    cmd = pid(np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1),
              acc_d=np.array([[0.981, 0.0, 0.0]]))
    assert cmd.angle_d[0, 0] == pytest.approx(0.1)


def test_tilt_feedforward_off_keeps_the_vertical_feedforward_alone():
    # the same reference acceleration (0.981 m/s^2 forward, 1 m/s^2 up): the thrust takes m a_z
    # either way, the tilt a_x / g only with tilt_feedforward
    acc = np.array([[0.981, 0.0, 1.0]])
    out = {}
    for tff in (True, False):
        pid = cascade(feedforward=True, tilt_feedforward=tff,
                      gains=config.Gains(x=config.PID(), y=config.PID(), z=config.PID()))
        cmd = pid(np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1),
                  acc_d=acc)
        out[tff] = (cmd.angle_d[0, 0], cmd.u[0, 0])
    assert out[True][0] == pytest.approx(0.1) and out[False][0] == 0.0
    assert out[True][1] == out[False][1] == pytest.approx(100.0 * 1.0)
    # the reference velocity (derivative on measurement): into x's derivative with it, z's
    # either way; the attitude demand's rate: into the attitude loops only with it
    vel = np.array([[1.0, 0.0, 1.0]])
    for tff in (True, False):
        pid = cascade(feedforward=True, derivative_on_measurement=True, tilt_feedforward=tff,
                      gains=config.Gains(x=config.PID(kd=0.5), z=config.PID(kd=10.0),
                                         theta=config.PID(kd=2.0)))
        zero = np.zeros((1, 3))
        pid(zero, zero, zero, np.zeros(1), vel_d=vel)
        cmd = pid(zero, zero, zero, np.zeros(1), vel_d=vel)
        out[tff] = (cmd.angle_d[0, 0], cmd.u[0, 0], cmd.u[0, 1])
    assert out[True][0] == pytest.approx(0.5) and out[False][0] == 0.0
    assert out[True][1] == out[False][1]
    assert out[False][2] == 0.0 and out[True][2] != 0.0


def test_motor_lag_is_a_first_order_filter_with_the_configured_time_constant():
    plant = model.load(config.Vehicle(motor_time_constant=0.1), with_deck=False)
    m = plant.model
    d = mujoco.MjData(m)
    d.ctrl[plant.thrust_ids] = 200.0
    for _ in range(100):             # 0.1 s
        mujoco.mj_step(m, d)
    np.testing.assert_allclose(d.act, 200.0 * (1 - np.exp(-1.0)), rtol=1e-6)


def test_inner_loop_design_reaches_its_bandwidth_and_phase_margin(scenario_dir):
    sc = config.load_scenario(scenario_dir / "hover.yaml")
    designs = {d.loop: d for d in tune.tune_inner(sc, {"theta": 6.0}, pm_deg=50.0)}
    assert designs["theta"].bandwidth == pytest.approx(6.0, rel=0.05)
    assert designs["theta"].phase_margin == pytest.approx(50.0, abs=1.0)
    assert designs["theta"].gain_margin > 6.0
    # the yaw plant includes the rudders: total torque K_r u_psi on J_psi
    assert designs["psi"].gains.kp > 0 and designs["z"].gains.ki > 0


@pytest.mark.slow
def test_tuner_lowers_the_cost_from_the_papers_gains(scenario_dir):
    sc = config.load_scenario(scenario_dir / "lissajous_wind.yaml")
    opt = sc
    for k, v in config.MJLANDER_PROFILE.items():
        opt = config.override(opt, f"controller.{k}", v)
    r = tune.tune(opt, seed=1, seeds_per_candidate=1, candidates=3, rounds=1, duration=10.0,
                  baseline=sc, log=lambda *a: None)
    assert r["cost_after"] < r["cost_before"]
    again = tune.tune(opt, seed=1, seeds_per_candidate=1, candidates=3, rounds=1, duration=10.0,
                      baseline=sc, log=lambda *a: None)
    assert again["gains"] == r["gains"]          # deterministic for a given seed


@pytest.mark.parametrize("name", ["hover", "hover_wind", "lissajous", "lissajous_wind",
                                  "spiral", "spiral_wind"])
@pytest.mark.slow
def test_mjlander_profile_is_stable_over_many_seeds(scenario_dir, name):
    sc = short(config.load_scenario(scenario_dir / f"{name}.yaml", profile="mjlander"), 40.0)
    res = run_flight(sc, list(range(100, 108)))
    assert all(s == loop.ExitStatus.COMPLETED for s in res.status), res.reason
    r = res.recording
    errs = [tracking_metrics(r.t, r.pos[:, i], r.pos_ref[:, i], sc.metrics)["max_error"]
            for i in range(8)]
    assert max(errs) < 0.5


def test_disturbance_observer_converges_to_a_constant_external_acceleration():
    # a point mass pushed by thrust along body z at a fixed attitude plus an unknown constant
    # acceleration d: the estimate converges to d (three poles at -omega_o)
    from mjlander.vehicle.observer import DisturbanceObserver

    dt, m, omega, g = 0.01, 100.0, 2.0, 9.81
    d_true = np.array([[-3.0, 1.5, 0.8]])
    obs = DisturbanceObserver(omega, m, 1, dt, gravity=g)
    euler = np.array([[0.1, -0.05, 0.3]])
    u_z = np.array([m * g / (np.cos(0.1) * np.cos(-0.05))])
    p, v = np.zeros((1, 3)), np.zeros((1, 3))
    for _ in range(int(10.0 / omega / dt)):     # 10 time constants
        est = obs.update(p)
        obs.thrust(u_z, euler)
        a = obs.a + d_true                     # the thrust acceleration the observer assumes
        p, v = p + dt * v, v + dt * a
    np.testing.assert_allclose(est, d_true, rtol=0.01)
    assert abs(obs.a[0, 2]) < 1e-9             # thrust balances gravity at this attitude


@pytest.mark.slow
def test_disturbance_observer_removes_the_wind_offset_of_a_slow_vehicle(scenario_dir, tmp_path):
    # the heavy vehicle (J = diag(14, 14, 28), 0.1 s motor lag) on its slow tuned gains hovering
    # in 10-20 m/s wind: its integrators take minutes to cancel the drag; the observer seconds
    y = tmp_path / "heavy_hover_wind.yaml"
    y.write_text(f"include: [{scenario_dir / 'hover_wind.yaml'}, {scenario_dir / 'gains/heavy.yaml'}]\n"
                 "vehicle: {inertia: [14.0, 14.0, 28.0], motor_time_constant: 0.1}\n"
                 "controller: {profile: mjlander, derivative_filter: 10.0}\n")
    sc = short(config.load_scenario(y), 60.0)

    def err(s):
        r = run_flight(s, [0]).recording
        return tracking_metrics(r.t, r.pos[:, 0], r.pos_ref[:, 0], s.metrics)["mean_error"]

    plain = err(sc)
    observed = err(config.override(sc, "controller.disturbance_observer", 1.0))
    assert plain > 0.5
    assert observed < 0.3 * plain
