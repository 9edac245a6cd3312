"""Pure parts without MuJoCo: wind, heading wrap, filters, noise, saturations."""

import math

import numpy as np
import pytest

from mjlander import config
from mjlander.core.filters import LowPass
from mjlander.core.geometry import euler_to_quat, nautical_to_yaw, quat_to_euler, wrap
from mjlander.vehicle.controller import CascadePID
from mjlander.vehicle.drag import drag_coefficient, drag_force
from mjlander.vehicle.sensors import HeldNoise
from mjlander.world.air.wind import WindField


def test_drag_opposes_relative_velocity_with_paper_magnitude():
    k_d = drag_coefficient(config.Vehicle(), 1.225)
    assert k_d == pytest.approx(0.5 * 0.5 * 1.225 * 1.0)
    vel = np.array([[0.0, 0.0, 0.0], [5.0, -2.0, 1.0]])
    wind = np.array([[10.0, -20.0, 0.0], [5.0, 3.0, -1.0]])
    f = drag_force(k_d, vel, wind)
    # still vehicle in a +x wind is pushed +x; K_d (v - w)^2 (-sign(v - w)), eq. (14)
    np.testing.assert_allclose(f[0], [k_d * 100.0, -k_d * 400.0, 0.0])
    np.testing.assert_allclose(f[1], [0.0, k_d * 25.0, -k_d * 4.0])


def test_steady_wind_within_range_with_random_signs_and_gusts_within_20_percent():
    cfg = config.Wind(enabled=True, min=10.0, max=20.0, gust_fraction=0.2, gust_sample_time=0.1)
    wf = WindField(cfg, np.arange(200))
    mag = np.abs(wf.steady)
    assert mag.min() >= 10.0 and mag.max() <= 20.0
    assert (wf.steady > 0).mean() == pytest.approx(0.5, abs=0.1)
    ts = np.arange(0, 5, 0.01)
    gusts = np.array([wf.velocity(t) - wf.steady for t in ts])    # (n, nsim, 3)
    ratio = np.abs(gusts) / mag
    assert ratio.max() <= 0.2 + 1e-12 and ratio.max() > 0.19
    # sample and hold: a new gust every 0.1 s (10 control steps), constant in between
    changes = np.any(np.diff(gusts[:, 0, :], axis=0) != 0, axis=1)
    assert changes.sum() == pytest.approx(len(ts) / 10 - 1, abs=1)


def test_wind_off_means_still_air():
    wf = WindField(config.Wind(enabled=False), [0, 1])
    assert np.all(wf.velocity(1.0) == 0)


@pytest.mark.parametrize("frm,to,turn", [(5, 345, -20), (345, 5, 20), (10, 200, -170),
                                         (350, 160, 170), (90, 100, 10), (0, 720 + 30, 30)])
def test_heading_error_wraps_across_north(frm, to, turn):
    # nautical headings: a turn of -20 deg is 20 deg to port (anticlockwise from above),
    # psi = -heading, so the heading turn is -e_psi
    psi, psi_d = nautical_to_yaw(frm), nautical_to_yaw(to)
    err = wrap(psi_d - psi)
    assert -math.pi <= err < math.pi
    assert math.degrees(-err) == pytest.approx(turn, abs=1e-9)


def test_yaw_controller_takes_the_short_way_from_005_to_345():
    cfg = config.Controller()
    pid = CascadePID(cfg, config.Vehicle(), 1, 0.01, gravity=9.81)
    euler = np.array([[0.0, 0.0, nautical_to_yaw(5.0)]])
    cmd = pid(np.zeros((1, 3)), euler, np.zeros((1, 3)), np.array([nautical_to_yaw(345.0)]))
    assert math.degrees(cmd.error[0, 5]) == pytest.approx(20.0)   # +20 deg of yaw, not -340
    assert cmd.u[0, 3] > 0


def test_low_pass_step_response_has_time_constant_one_over_omega_c():
    for wc in (13.0, 31.0):
        dt = 0.001
        f = LowPass(wc, dt)
        f(np.zeros((1, 1)))
        n = int(round(1 / wc / dt * 5))
        y = np.array([f(np.ones((1, 1)))[0, 0] for _ in range(n)])
        t = dt * np.arange(1, n + 1)
        np.testing.assert_allclose(y, 1 - np.exp(-wc * t), rtol=1e-12)
        k = np.searchsorted(y, 1 - math.exp(-1))
        assert t[k] == pytest.approx(1 / wc, abs=dt)


def test_low_pass_wraps_angles_across_pi():
    f = LowPass(31.0, 0.01, angular=[0])
    f(np.array([[math.pi - 0.01]]))
    y = f(np.array([[-math.pi + 0.01]]))
    assert abs(abs(y[0, 0]) - math.pi) < 0.02


def test_low_pass_rejects_nonpositive_cutoff():
    with pytest.raises(ValueError, match="cutoff"):
        LowPass(0.0, 0.01)


def test_sensor_noise_has_configured_variance_and_sample_time():
    n = HeldNoise(np.arange(50), "position_noise", 3, 0.001, 0.02)
    vals = np.array([n(k * 0.01).copy() for k in range(2000)])   # 100 Hz calls, 50 Hz noise
    assert np.all(vals[0::2] == vals[1::2])                      # held for two calls
    assert vals[0::2].var() == pytest.approx(0.001, rel=0.05)


def test_saturations_hold_under_huge_errors():
    cfg = config.Controller()
    v = config.Vehicle()
    pid = CascadePID(cfg, v, 3, 0.01, gravity=9.81)
    pos = np.array([[0, 0, 0], [1e4, -1e4, 1e4], [-1e3, 1e3, -1e4]], dtype=float)
    euler = np.array([[0.0, 0.0, 0.0], [0.5, -0.5, 3.0], [-1.0, 1.0, -3.0]])
    for k in range(20):
        cmd = pid(pos * (k + 1), euler, np.zeros((3, 3)), np.array([3.0, -3.0, 0.0]))
        assert np.all(np.abs(cmd.angle_d) <= math.pi / 4 + 1e-12)
        assert np.all(cmd.u[:, 0] >= 0) and np.all(cmd.u[:, 0] <= 4 * 1 * 500)
        assert np.all(np.abs(cmd.u[:, 1:3]) <= 0.75 * 1 * 500 + 1e-9)
        assert np.all(np.abs(cmd.u[:, 3]) <= 2 * 1 * 0.5 * 500 + 1e-9)


def test_desired_angles_rotate_with_heading_eqs_28_29():
    cfg = config.Controller(gains=config.Gains(x=config.PID(kp=0.1), y=config.PID(kp=0.1)))
    pid = CascadePID(cfg, config.Vehicle(), 1, 0.01, gravity=9.81)
    # facing +y (psi = 90 deg), target 1 m to +y: pitch forward, no roll
    cmd = pid(np.zeros((1, 3)), np.array([[0.0, 0.0, math.pi / 2]]), np.array([[0.0, 1.0, 0.0]]),
              np.array([math.pi / 2]))
    np.testing.assert_allclose(cmd.angle_d[0], [0.1, 0.0], atol=1e-12)


def test_euler_quaternion_round_trip():
    rng = np.random.default_rng(0)
    e = rng.uniform([-1.2, -1.2, -3.1], [1.2, 1.2, 3.1], (100, 3))
    q = euler_to_quat(e[:, 0], e[:, 1], e[:, 2])
    np.testing.assert_allclose(quat_to_euler(q), e, atol=1e-12)
