"""Any multirotor frame (vehicle.frame; mjlander.vehicle.frame, issue 30): each layout's
effectiveness matrix is the rotors' geometry and MuJoCo applies it (the wrench of every mixer
column in qfrc_actuator); the allocation gives any feasible demand exactly and gives up yaw
first; the saturation limits are what the rotors give; frames that cannot fly are one line; a
hexacopter and an octocopter land on the sea state 5 ship. The paper's frame stays eq. (10)
(tests/test_actuation.py), bit for bit."""

import math

import mujoco
import numpy as np
import pytest

from mjlander import config
from mjlander.app.cli import main
from mjlander.config import ConfigError
from mjlander.vehicle import frame, model
from mjlander.vehicle.actuation import Allocator
from mjlander.vehicle.controller import Limits
from tests.conftest import actuator_wrench

LAYOUTS = ("quad_x", "hexa_x", "octo_x", "x8")
COUNT = {"quad_x": 4, "hexa_x": 6, "octo_x": 8, "x8": 8}


def _vehicle(layout, **kw):
    return config.Vehicle(arm_length=1.0, frame=config.Frame(layout=layout, **kw))


@pytest.mark.parametrize("layout", LAYOUTS)
def test_each_mixer_column_is_the_wrench_mujoco_applies(layout):
    v = _vehicle(layout)
    plant = model.load(v, with_deck=False)
    n = COUNT[layout]
    assert len(plant.thrust_ids) == n and len(plant.rudder_ids) == 0
    assert plant.model.nu == n
    B, Bi = frame.mixer_matrix(v), frame.inverse_mixer(v)
    np.testing.assert_allclose(B @ Bi, np.eye(4), atol=1e-12)
    # the rotors' geometry: every hub at the arm's length, spins balanced, neighbours opposite
    hubs, spin = frame.rotors(v)
    np.testing.assert_allclose(np.hypot(hubs[:, 0], hubs[:, 1]), 1.0, rtol=1e-12)
    assert spin.sum() == 0
    hover = np.full(n, 100.0 * 9.81 / n)
    base, side = actuator_wrench(plant, hover)
    np.testing.assert_allclose(base, [981.0, 0.0, 0.0, 0.0], atol=1e-9)
    for j, size in enumerate([100.0, 50.0, 50.0, 20.0]):
        demand = np.zeros(4)
        demand[j] = size
        w, side = actuator_wrench(plant, hover + Bi[:, j] * size)
        np.testing.assert_allclose(w - base, demand, atol=1e-9)
        np.testing.assert_allclose(side, 0.0, atol=1e-9)


def test_the_layouts_put_their_rotors_where_the_airframes_do():
    # hexa X: rotors at 30, 90, ..., 330 deg; x8: a coaxial pair of opposite spins on each arm
    hubs, spin = frame.rotors(_vehicle("hexa_x"))
    np.testing.assert_allclose(np.degrees(np.arctan2(hubs[:, 1], hubs[:, 0])) % 360,
                               [30, 90, 150, 210, 270, 330], atol=1e-9)
    assert spin.tolist() == [1, -1, 1, -1, 1, -1]
    hubs, spin = frame.rotors(_vehicle("x8"))
    np.testing.assert_allclose(hubs[0::2, :2], hubs[1::2, :2])
    assert np.all(spin[0::2] == -spin[1::2])
    assert np.all(hubs[0::2, 2] - hubs[1::2, 2] == pytest.approx(frame.COAX_SPACING))
    # a custom frame is the rotors given
    v = _vehicle("custom", rotors=((1.0, 0.0, 1.0), (0.0, 1.0, -1.0), (-1.0, 0.0, 1.0),
                                   (0.0, -1.0, -1.0)))
    B = frame.mixer_matrix(v)
    np.testing.assert_allclose(B[1], [-1.0, 0.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(B[2], [0.0, 1.0, 0.0, -1.0], atol=1e-15)


@pytest.mark.parametrize("layout", ("hexa_x", "octo_x"))
def test_the_allocation_is_exact_when_it_fits_and_gives_up_yaw_first(layout):
    v = _vehicle(layout)
    alloc = Allocator(v, "desaturate")
    B = frame.mixer_matrix(v)
    rng = np.random.default_rng(2)
    u = rng.uniform([800, -50, -50, -20], [1200, 50, 50, 20], (50, 4))
    m = alloc.mix(u)
    np.testing.assert_allclose((B @ m.T).T, u, atol=1e-9)
    # near the top of the thrust range a yaw demand that cannot all fit: thrust, pitch and roll
    # kept, the yaw cut, every motor in range
    n = COUNT[layout]
    u = np.array([[0.9 * n * 500.0, 60.0, -40.0, 400.0]])
    m = alloc.mix(u)
    got = B @ m[0]
    assert m.min() >= 0 and m.max() <= 500.0
    np.testing.assert_allclose(got[:3], u[0, :3], atol=1e-9)
    assert 0 <= got[3] < u[0, 3]
    # the whole allocation (no rudders: the rotors give all of k_r u_psi)
    a = alloc.allocate(np.array([[981.0, 10.0, -10.0, 5.0]]))
    np.testing.assert_allclose(B @ a.motor[0], [981.0, 10.0, -10.0, 5.0 * v.rudder.k_r],
                               atol=1e-9)
    assert a.rudder.shape == (1, 0) and a.thrust_gear[0] == v.thrust_constant


def test_the_saturation_limits_are_what_the_rotors_give():
    # Table 2's for the paper's frame; for a hexa X of arm L: u_z 6 K w, pitch 2 L cos 30 K w
    # (the two aft rotors full; roll's 2 L is larger), yaw 3 K K_psi w
    paper = Limits.of(config.Vehicle(), 45.0)
    assert (paper.uz_max, paper.u_rp_max, paper.u_psi_max) == (2000.0, 375.0, 500.0)
    hexa = Limits.of(_vehicle("hexa_x"), 45.0)
    assert hexa.uz_max == pytest.approx(3000.0)
    assert hexa.u_rp_max == pytest.approx(2 * math.cos(math.radians(30)) * 500.0)
    assert hexa.u_psi_max == pytest.approx(3 * 0.5 * 500.0)


@pytest.mark.parametrize("kw, says", [
    (dict(layout="custom", rotors=((1, 0, 1), (0, 1, -1), (-1, 0, 1))),
     "a custom frame needs at least 4 rotors"),
    (dict(layout="custom", rotors=((1, 0, 1), (0, 1, 1), (-1, 0, 1), (0, -1, 1))),
     "cannot give thrust, pitch, roll and yaw"),
    (dict(layout="custom", rotors=((2, 0, 1), (0, 1, -1), (-1, 0, 1), (0, -1, -1))),
     "do not share the collective thrust equally"),
    (dict(layout="hexa_x", rotors=((1, 0, 1),)), "only for layout custom"),
])
def test_a_frame_that_cannot_fly_is_one_line(kw, says):
    with pytest.raises(ConfigError) as e:
        Allocator(config.Vehicle(frame=config.Frame(**kw)))
    assert says in str(e.value) and "\n" not in str(e.value)


def test_a_bad_frame_in_a_scenario_is_one_line(tmp_path, capsys):
    assert main(["run", "hover", "--set", "vehicle.frame.layout=dodeca", "--out",
                 str(tmp_path / "a")]) == 2
    assert "vehicle.frame.layout" in capsys.readouterr().err
    assert main(["run", "hover", "--set", "vehicle.frame.layout=custom", "--set",
                 "vehicle.frame.rotors=[[1,0,2],[0,1,-1],[-1,0,1],[0,-1,-1]]", "--out",
                 str(tmp_path / "b")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "spin must be +1 or -1, got 2.0" in err[0], err


def test_the_motors_action_has_a_speed_for_each_rotor():
    gym = pytest.importorskip("gymnasium")
    import mjlander.envs  # noqa: F401 (registers the environments)

    env = gym.make("mjlander/Hover-v0", scenario=config.override(
        config.override(config.load_scenario("hover"), "vehicle.frame.layout", "hexa_x"),
        "vehicle.arm_length", 1.0), action="motors")
    assert env.action_space.shape == (6,)
    env.reset(seed=0)
    obs, *_ = env.step(np.zeros(6))
    assert np.all(np.isfinite(obs))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ship_landing_hexa", "ship_landing_octo"])
def test_a_hexacopter_and_an_octocopter_land_on_the_sea_state_5_ship(tmp_path, name):
    import json

    assert main(["land", name, "--seed", "0", "--out", str(tmp_path / "o")]) == 0
    rep = json.loads((tmp_path / "o" / "touchdown.json").read_text())
    assert rep["success"], rep
    assert rep["position_error"] < 0.5


# --- rotor faults (mjlander.vehicle.faults) -------------------------------------------------

def _faulted(layout, rotor=1, **kw):
    sc = config.override(config.load_scenario("ship_landing_hexa"), "vehicle.frame.layout",
                         layout)
    return config.override(sc, "faults", dict(rotor=rotor, time=0.0, **kw))


def _hover_margin(layout, rotor):
    """The smallest speed of the live rotors, rad/s, in the re-planned hover (0: the frame
    keeps no margin: a rotor pinned at its bound)."""
    from mjlander.vehicle.faults import RotorFault, mix_rows_general

    sc = _faulted(layout, rotor)
    a = Allocator(sc.vehicle)
    f = RotorFault(sc, [0], a)
    out = np.empty((1, 6))
    mix_rows_general(np.array([[981.0, 0.0, 0.0, 0.0]]), f.Binv, 500.0, out)
    scale = np.ones(6)
    scale[rotor - 1] = 0.0
    if not np.allclose((a.B * scale) @ out[0], [981.0, 0, 0, 0], atol=1e-6):
        return 0.0                         # not even the hover (PPNNPN without rotor 6)
    return np.delete(out[0], rotor - 1).min()


def test_a_hexa_x_loses_control_with_a_rotor_and_ppnnpn_keeps_it_but_for_rotors_5_and_6():
    # the controllability result of Du, Quan, Yang and Cai (2015) for the alternating PNPNPN
    # and the PPNNPN hexacopters, from first principles: in hover the rotors left must give
    # the weight with no moment; the alternating hexa has to stop the rotor opposite the
    # failed one (no speed to spend on a moment there), the PPNNPN keeps every live rotor
    # turning for rotors 1-4 and not for 5 and 6
    for rotor in range(1, 7):
        assert _hover_margin("hexa_x", rotor) < 1e-3, rotor
    margins = [_hover_margin("hexa_ppnnpn", rotor) for rotor in range(1, 7)]
    assert min(margins[:4]) > 50.0 and max(margins[4:]) < 1e-3, margins


def test_the_replanned_allocation_gives_the_demand_through_the_rotors_left():
    from mjlander.vehicle.faults import RotorFault, mix_rows_general

    sc = _faulted("hexa_ppnnpn", rotor=2)
    a = Allocator(sc.vehicle)
    f = RotorFault(sc, [0], a)
    rng = np.random.default_rng(3)
    u = rng.uniform([900, -40, -40, -10], [1100, 40, 40, 10], (40, 4))
    out = np.empty((40, 6))
    mix_rows_general(u, f.Binv, 500.0, out)
    scale = np.ones(6)
    scale[1] = 0.0
    np.testing.assert_allclose((a.B * scale @ out.T).T, u, atol=1e-6)
    assert out.min() >= 0.0 and out.max() <= 500.0
    # beyond what the rotors left can give (2.5 times the weight): less thrust, the pitch and
    # roll kept, every rotor in range
    big = np.array([[2500.0, 30.0, -20.0, 0.0]])
    one = np.empty((1, 6))
    mix_rows_general(big, f.Binv, 500.0, one)
    got = a.B * scale @ one[0]
    assert 981.0 < got[0] < 2500.0 and one.min() >= 0.0 and one.max() <= 500.0 + 1e-9
    np.testing.assert_allclose(got[1:3], [30.0, -20.0], atol=1e-6)
    # a half-dead rotor (thrust 0.5) is still used, at twice the command
    f = RotorFault(config.override(sc, "faults.thrust", 0.5), [0], a)
    mix_rows_general(u, f.Binv, 500.0, out)
    scale[1] = 0.5
    np.testing.assert_allclose((a.B * scale @ out.T).T, u, atol=1e-6)


def test_fault_times_come_from_each_runs_seed_alone_or_in_a_batch():
    from mjlander.vehicle.faults import fault_times

    sc = config.override(_faulted("hexa_ppnnpn"), "faults.time_range", [10.0, 50.0])
    batch = fault_times(sc, [3, 4, 5, 6])
    assert [fault_times(sc, [s])[0] for s in (3, 4, 5, 6)] == batch.tolist()
    assert np.all((batch >= 10.0) & (batch <= 50.0)) and len(set(batch.tolist())) == 4


@pytest.mark.parametrize("kw, says", [
    (dict(rotor=7), "faults.rotor: the frame has 6 rotors"),
    (dict(thrust=1.0), "faults.thrust"),
])
def test_a_fault_the_frame_cannot_have_is_one_line(tmp_path, capsys, kw, says):
    argv = ["land", "ship_landing_hexa_fault", "--out", str(tmp_path / "o")]
    for k, v in kw.items():
        argv += ["--set", f"faults.{k}={v}"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0], err
    # the paper's quadrotor with its rudders is not re-planned
    assert main(["land", "ship_landing", "--set", "faults={rotor: 1, time: 10}", "--out",
                 str(tmp_path / "p")]) == 2
    assert "faults.detected: re-planning" in capsys.readouterr().err


@pytest.mark.slow
def test_the_fault_tolerant_hexacopter_lands_with_a_dead_rotor_and_the_others_do_not(
        tmp_path):
    import json

    def land(*extra):
        main(["land", "ship_landing_hexa_fault", "--seed", "0", "--out", str(tmp_path / "o"),
              "--force", *extra])
        return json.loads((tmp_path / "o" / "touchdown.json").read_text())

    rep = land()
    assert rep["success"] and rep["fault"] == {"kind": "thrust", "rotor": 1, "time": 90.0,
                                               "thrust": 0.0, "detected": True,
                                               "detection_delay": 0.0}
    # undetected, or on the alternating hexa, the vehicle tumbles: the report says so
    for extra in (["--set", "faults.detected=false"], ["--set", "vehicle.frame.layout=hexa_x"]):
        rep = land(*extra)
        assert not rep["success"] and rep["reason"] == "tilt above 90 deg", extra


@pytest.mark.slow
def test_mjlander_tune_gives_a_new_frame_its_gains(tmp_path):
    # MuJoCo's linearisation of the hexacopter (its rotors, its allocation) through the tuner:
    # gains with the stability margins the tuner holds the paper's vehicle to
    import yaml

    out = tmp_path / "gains.yaml"
    assert main(["tune", "lissajous_wind", "--set", "vehicle.frame.layout=hexa_ppnnpn",
                 "--set", "vehicle.arm_length=1.0", "--candidates", "4", "--rounds", "1",
                 "--seeds", "1", "--duration", "20", "--cycles", "1", "--out", str(out)]) == 0
    gains = yaml.safe_load(out.read_text())["controller"]["gains"]
    for loop in ("z", "theta", "phi", "psi"):
        assert gains[loop]["kp"] > 0 and math.isfinite(gains[loop]["kd"]), loop


def test_the_gear_spreads_as_asked_and_the_vehicle_weighs_the_same():
    wide = config.Vehicle(arm_length=1.3, frame=config.Frame(layout="octo_x"),
                          gear=config.Gear(spread=1.6))
    for v, r in ((config.Vehicle(), math.hypot(0.7, 0.7)), (wide, 1.6)):
        p = model.load(v, with_deck=False)
        m, d = p.model, mujoco.MjData(p.model)
        mujoco.mj_forward(m, d)
        feet = d.geom_xpos[p.foot_geoms]
        np.testing.assert_allclose(np.hypot(feet[:, 0], feet[:, 1]), r, rtol=1e-12)
        # the legs' share is taken off the hub: the vehicle's mass and its inertia about its
        # origin (the free joint's rotational block of MuJoCo's mass matrix) are the config's
        assert mujoco.mj_getTotalmass(m) == pytest.approx(v.mass, rel=1e-12)
        M = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M)
        a = p.qvel_adr
        # (to the legs' own 4 x 1e-8 kg m^2, which the loader leaves on: 4e-7 of the paper's)
        np.testing.assert_allclose(np.diag(M[a + 3:a + 6, a + 3:a + 6]), v.inertia, rtol=1e-12,
                                   atol=4.1e-8)
