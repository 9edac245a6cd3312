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


def _monitor(n=1):
    return TouchdownMonitor(n, 981.0, deck_center=[0.0, 0.0], deck_half=[10.0, 7.0],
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


@pytest.mark.parametrize("rolling", [False, True])
def test_the_fused_observe_step_feeds_the_monitor_as_its_update_does(rolling):
    """landing.step.observe_step (ShipLanding.observe_contact in one compiled call) reads the
    feet's touch sensors, the vehicle's free joint and the deck's joints out of MuJoCo's rows
    itself: the same monitor state, bit for bit, as TouchdownMonitor.update fed rows gathered
    here, the deck's spot turned by the lever with rotation matrices; and the contact force
    record raised to the feet's sum. Five simulations, three of them observed, for 40 steps."""
    from mjlander.tasks.landing.step import CONTACT_VIEW, observe_step

    rng = np.random.default_rng(7)
    nsim, nq, nv, ids = 5, 17, 16, np.array([0, 2, 3], np.int64)
    qa, va, da, dv = 6, 5, 0, 0        # vehicle's free joint, the deck's joints first
    lever = np.array([-40.0, 1.5, 6.0])
    view = np.zeros(1, CONTACT_VIEW)
    view["qpos_adr"], view["qvel_adr"], view["deck_qpos_adr"], view["deck_qvel_adr"] = \
        qa, va, da, dv
    view["rolling"], view["lever"] = rolling, lever
    touch = np.array([1, 3, 4, 6], np.int64)
    fused, ref = _monitor(nsim), _monitor(nsim)
    force = np.zeros((3, nsim))
    force_ref = np.zeros((3, nsim))
    for s in range(40):
        t, k = 10.0 + 0.001 * s, s // 20
        qpos, qvel = rng.normal(size=(nsim, nq)), rng.normal(size=(nsim, nv))
        qpos[:, da + 4:da + 6] *= 0.1 if rolling else 0.0      # pitch, roll hinges, rad
        qpos[:, qa + 2] = qpos[:, da + 2] + 0.6 + 0.05 * rng.normal(size=nsim)
        qpos[:, qa + 3:qa + 7] /= np.linalg.norm(qpos[:, qa + 3:qa + 7], axis=1)[:, None]
        sensors = np.abs(rng.normal(size=(nsim, 8))) * 300 * (s > 5)
        observe_step(ids, t, 0.001, k, sensors, qpos, qvel, touch, view, force, fused.prm,
                     fused.state)
        q, qd, f = qpos[ids], qvel[ids], sensors[ids][:, touch]
        force_ref[k, ids] = np.maximum(force_ref[k, ids], f.sum(axis=1))
        yaw, pitch, roll = q[:, da + 3], q[:, da + 4], q[:, da + 5]
        spot = q[:, da:da + 3].copy()
        spot_vel = qd[:, dv:dv + 3].copy()
        if rolling:
            for r in range(len(ids)):
                R = _rz(yaw[r]) @ _ry(pitch[r]) @ _rx(roll[r])
                w = R @ np.array([qd[r, dv + 5], 0, 0]) + _rz(yaw[r]) @ np.array(
                    [0, qd[r, dv + 4], 0]) + np.array([0, 0, qd[r, dv + 3]])
                spot[r] += R @ lever - lever
                spot_vel[r] += np.cross(w, R @ lever)
        else:
            pitch, roll = np.zeros(len(ids)), np.zeros(len(ids))
        att = DeckAttitude(pitch.copy(), roll.copy(), *(
            (qd[:, dv + 4].copy(), qd[:, dv + 5].copy()) if rolling else
            (np.zeros(len(ids)), np.zeros(len(ids)))))
        ref.update(ids, t, 0.001, f,
                   Body(q[:, qa:qa + 3], qd[:, va:va + 3], q[:, qa + 3:qa + 7]),
                   DeckPose(spot, spot_vel, yaw.copy(), qd[:, dv + 3].copy()), att)
    assert np.isfinite(fused.first_contact[ids]).all()
    assert np.isnan(fused.first_contact[[1, 4]]).all()
    np.testing.assert_array_equal(force, force_ref)
    for name in fused.state.dtype.names:
        a, b = fused.state[name], ref.state[name]
        if rolling and a.dtype.kind == "f":   # the spot by matrices here, by rotate_zyx1 there
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12, err_msg=name)
        else:
            np.testing.assert_array_equal(a, b, err_msg=name)
