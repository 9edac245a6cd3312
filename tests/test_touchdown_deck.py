"""The touchdown monitor's figures in the deck's frame (mjlander.tasks.landing.touchdown) on a
tilted, still and on a rolling deck, against values computed here by hand with rotation matrices."""

import math

import numpy as np
import pytest

from mjlander.sim.deck import DeckAttitude, DeckPose
from mjlander.tasks.landing.touchdown import Body, TouchdownMonitor


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _quat_of(R):
    w = math.sqrt(1 + np.trace(R)) / 2
    return np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w),
                     (R[1, 0] - R[0, 1]) / (4 * w)])


def _monitor():
    return TouchdownMonitor(1, 981.0, deck_center=[0.0, 0.0], deck_half=[10.0, 7.0],
                            settle_speed=0.2, settle_time=1.0)


def _step(mon, t, forces, pos, vel, quat, deck_pos, deck_vel, yaw, yaw_rate, att):
    mon.update([0], t, 0.001, np.array([forces], float),
               Body(np.array([pos], float), np.array([vel], float), np.array([quat], float)),
               DeckPose(np.array([deck_pos], float), np.array([deck_vel], float),
                        np.array([yaw]), np.array([yaw_rate])),
               DeckAttitude(*(np.array([a]) for a in att)))


def test_deck_frame_figures_on_a_tilted_still_deck_equal_hand_computed_values():
    yaw, pitch, roll = math.radians(30), math.radians(2.0), math.radians(-4.0)
    R = _rz(yaw) @ _ry(pitch) @ _rx(roll)      # the deck's axes (bow, port, up) in the world
    n = R[:, 2]
    spot = np.array([10.0, -3.0, 5.0])
    # the vehicle: its origin 0.65 m above the spot along the normal and 0.2 m toward the bow,
    # tilted 6 deg about the world x axis, moving (0.3, -0.1, -1.2) m/s; the deck still
    pos = spot + 0.65 * n + 0.2 * R[:, 0]
    vel = np.array([0.3, -0.1, -1.2])
    q = _quat_of(_rx(math.radians(6.0)))
    mon = _monitor()
    att = (pitch, roll, 0.0, 0.0)
    _step(mon, 1.0, [0, 0, 40.0, 0], pos, vel, q, spot, [0, 0, 0], yaw, 0.0, att)
    _step(mon, 1.001, [0, 120.0, 300.0, 0], pos, vel, q, spot, [0, 0, 0], yaw, 0.0, att)
    _step(mon, 1.002, [50.0, 80.0, 200.0, 10.0], pos, vel, q, spot, [0, 0, 0], yaw, 0.0, att)
    assert mon.deck_roll[0] == pytest.approx(roll)
    assert mon.deck_pitch[0] == pytest.approx(pitch)
    assert mon.sink_normal[0] == pytest.approx(-vel @ n, abs=1e-12)
    assert mon.plane_speed[0] == pytest.approx(np.linalg.norm(vel - (vel @ n) * n), abs=1e-12)
    assert list(mon.foot_order[0]) == [3, 2, 1, 4]
    assert mon.leg_peak[0] == 300.0
    body_z = _rx(math.radians(6.0))[:, 2]
    assert mon.max_tilt_deck[0] == pytest.approx(math.acos(body_z @ n), abs=1e-9)
    assert np.degrees(mon.max_tilt_deck[0]) != pytest.approx(6.0, abs=0.5)   # not the world tilt
    # all four down at the third step: the slide is measured in the deck's plane from there
    pos2 = pos + 0.03 * R[:, 0] - 0.04 * R[:, 1] + 0.01 * n   # 5 cm in the plane, 1 cm off it
    _step(mon, 1.003, [50.0, 80.0, 200.0, 10.0], pos2, vel, q, spot, [0, 0, 0], yaw, 0.0, att)
    assert mon.slide[0] == pytest.approx(0.05, abs=1e-12)


def test_sink_rate_counts_the_rolling_decks_point_velocity():
    # a deck rolling at 0.1 rad/s (its normal sweeping) under a vehicle 3 m to port of the spot
    # moves that point up at 0.3 m/s: a vehicle falling at 1 m/s meets it at 1.3 m/s
    mon = _monitor()
    spot = np.zeros(3)
    pos = np.array([0.0, 3.0, 0.6])
    _step(mon, 2.0, [10.0, 0, 0, 0], pos, [0, 0, -1.0], [1, 0, 0, 0], spot, [0, 0, 0], 0.0, 0.0,
          (0.0, 0.0, 0.0, 0.1))
    w = np.array([0.1, 0, 0])
    point = np.cross(w, pos - spot)
    assert mon.sink_normal[0] == pytest.approx(1.0 + point[2], abs=1e-12)
    assert mon.sink_normal[0] == pytest.approx(1.3, abs=1e-12)
