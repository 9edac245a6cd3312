"""Controller improvements (each alone, in the expected direction), motor lag, and the tuner."""

import mujoco
import numpy as np
import pytest

from mjlander import config, model, simulation, tune
from mjlander.controller import CascadePID
from mjlander.metrics import tracking_metrics


def short(sc, duration):
    return config.override(sc, "simulation.duration", duration)


def test_gravity_feedforward_removes_the_initial_altitude_loss(scenario_dir):
    sc = short(config.load_scenario(scenario_dir / "hover.yaml"), 5.0)
    plain = simulation.run_flight(sc, [0]).recording.pos[:, 0, 2].min()
    ff = simulation.run_flight(config.override(sc, "controller.gravity_feedforward", True),
                               [0]).recording.pos[:, 0, 2].min()
    assert plain < -2.0          # the paper's "initially loses altitude"
    assert ff > -0.1


def test_filtering_the_reference_cancels_the_sensor_filter_lag(scenario_dir):
    # the mjlander profile with only this option switched off, then on
    sc = short(config.load_scenario(scenario_dir / "lissajous.yaml", profile="mjlander"), 40.0)

    def err(s):
        r = simulation.run_flight(s, [0]).recording
        return tracking_metrics(r.t, r.pos[:, 0], r.pos_ref[:, 0], s.metrics)["mean_error"]

    lagged = err(config.override(sc, "controller.filter_reference", False))
    fixed = err(sc)
    # the 13 rad/s filter delays the position 77 ms: about 0.1 m at the curve's 1-2 m/s
    assert lagged > 0.07
    assert fixed < 0.5 * lagged


def cascade(**options):
    cfg = config.Controller(**options)
    return CascadePID(cfg, config.Vehicle(), 1, 0.01)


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
def test_mjlander_profile_is_stable_over_many_seeds(scenario_dir, name):
    sc = short(config.load_scenario(scenario_dir / f"{name}.yaml", profile="mjlander"), 40.0)
    res = simulation.run_flight(sc, list(range(100, 108)))
    assert all(s == simulation.ExitStatus.COMPLETED for s in res.status), res.reason
    r = res.recording
    errs = [tracking_metrics(r.t, r.pos[:, i], r.pos_ref[:, i], sc.metrics)["max_error"]
            for i in range(8)]
    assert max(errs) < 0.5
