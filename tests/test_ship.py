"""Ship model (section 3.5): heading, speed, turn rate, heave, and changes during a run."""

import math

import numpy as np
import pytest

from mjlander.core.geometry import nautical_to_yaw, wrap
from mjlander.world.ship.ship import Ship


def make(**kw):
    args = dict(start=[[500.0, 300.0]], heading_deg=300.0, speed=15.0, turn_rate_deg=2.0,
                deck_height=-20.0, wave_amplitude=5.0, wave_frequency=0.75, wave_phase=2.2)
    args.update(kw)
    return Ship(**args)


def test_straight_course_moves_along_the_nautical_heading():
    s = make(heading_deg=90.0, turn_rate_deg=0.0)   # due east: -y in the world
    for _ in range(1000):
        s.advance(0.01)
    st = s.state()
    np.testing.assert_allclose(st.pos[0, :2], [500.0, 300.0 - 150.0], atol=1e-9)
    np.testing.assert_allclose(st.vel[0, :2], [0.0, -15.0], atol=1e-12)


def test_turning_ship_follows_a_circle_of_radius_v_over_omega():
    s = make()
    w = math.radians(2.0)
    period = 2 * math.pi / w
    n = int(round(period / 0.01))
    xy = []
    for _ in range(n):
        s.advance(period / n)
        xy.append(s.state().pos[0, :2].copy())
    xy = np.array(xy)
    centre = xy.mean(axis=0)
    r = np.linalg.norm(xy - centre, axis=1)
    np.testing.assert_allclose(r, 15.0 / w, rtol=1e-6)
    np.testing.assert_allclose(xy[-1], [500.0, 300.0], atol=1e-6)   # back after one turn
    # clockwise seen from above (to starboard): the nautical heading grows
    assert s.state().yaw_rate[0] == pytest.approx(-w)
    st = s.state()
    # centripetal acceleration V omega, toward the centre
    assert np.linalg.norm(st.acc[0, :2]) == pytest.approx(15.0 * w)


def test_heave_is_sinusoidal_with_amplitude_frequency_and_phase():
    s = make()
    z, zd, zdd = s.heave(np.float64(3.0))
    arg = 0.75 * 3.0 + 2.2
    assert z[0] == pytest.approx(-20.0 + 5.0 * math.sin(arg))
    assert zd[0] == pytest.approx(5.0 * 0.75 * math.cos(arg))
    assert zdd[0] == pytest.approx(-5.0 * 0.75 ** 2 * math.sin(arg))


def test_speed_and_turn_rate_change_during_the_run():
    s = make(turn_rate_deg=0.0, changes=[(1.0, 5.0, None), (2.0, None, -3.0)])
    for _ in range(300):
        s.advance(0.01)
    assert s.speed[0] == 5.0
    assert s.turn[0] == pytest.approx(math.radians(3.0))   # -3 deg/s: to port, +psi
    # heading changed only after t = 2 s: 1 s at -3 deg/s
    turned = wrap(s.yaw[0] - nautical_to_yaw(300.0))
    assert math.degrees(turned) == pytest.approx(3.0, abs=0.05)
