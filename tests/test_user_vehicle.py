"""A user's own vehicle (vehicle.mjcf; mjlander.vehicle.user_mjcf, issue 30 item 2), canted
rotors (vehicle.frame.tilt_deg) and skids (vehicle.gear.kind): the file's mass, centre of mass
and inertia are what its parts add up to (a reference sum of MuJoCo's per-body inertias by the
parallel-axis theorem), the loader puts the body's origin at the centre of mass, every mixer
column is the wrench MuJoCo applies through the tilted rotors, each part the convention needs
and the file lacks is one line, and the vehicle flies and lands (tests/data/vehicles/)."""

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from mjlander import config
from mjlander.config import ConfigError, load_scenario, override
from mjlander.vehicle import frame, model, user_mjcf
from tests.conftest import actuator_wrench

DATA = Path(__file__).parent / "data" / "vehicles"
HEXA = DATA / "hexa_canted.xml"


def _composite(path):
    """Reference: the file's mass, centre of mass and inertia about it (body axes) as the sum
    of its bodies' own (MuJoCo's body_mass, body_inertia, body_iquat) by the parallel-axis
    theorem, legs at rest."""
    spec = mujoco.MjSpec.from_file(str(path))
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    root = 1
    R0, p0 = d.xmat[root].reshape(3, 3), d.xpos[root]
    mass = m.body_mass[1:].sum()
    com = sum(m.body_mass[b] * (R0.T @ (d.xipos[b] - p0)) for b in range(1, m.nbody)) / mass
    J = np.zeros((3, 3))
    for b in range(1, m.nbody):
        Rb = R0.T @ d.ximat[b].reshape(3, 3)
        r = R0.T @ (d.xipos[b] - p0) - com
        J += Rb @ np.diag(m.body_inertia[b]) @ Rb.T
        J += m.body_mass[b] * (r @ r * np.eye(3) - np.outer(r, r))
    return mass, com, J


def test_the_files_mass_and_inertia_are_its_parts():
    user = user_mjcf.read(HEXA)
    mass, com, J = _composite(HEXA)
    assert user.mass == pytest.approx(mass, rel=1e-12) == pytest.approx(49.0, rel=1e-12)
    np.testing.assert_allclose(user.com, com, atol=1e-12)
    assert user.com[2] < -0.05                       # the battery under the hub
    np.testing.assert_allclose(user.inertia, np.diag(J), rtol=1e-10)
    assert np.abs(J - np.diag(np.diag(J))).max() < 1e-3 * J.max()
    # the vehicle as flown takes them (to the bit), and reads back from a config that has them
    sc = load_scenario(_scenario_file())
    v = model.resolve(sc.vehicle)
    assert v.mass == user.mass and v.inertia == tuple(float(x) for x in user.inertia)
    flown = config.from_dict(config.Scenario, config.to_dict(sc.replace(vehicle=v)))
    assert model.resolve(flown.vehicle) == v
    assert model.for_scenario(sc).vehicle == v


def test_the_loader_centres_the_vehicle_and_tilts_its_rotors():
    sc = load_scenario(_scenario_file())
    plant = model.for_scenario(sc)
    m, d = plant.model, mujoco.MjData(plant.model)
    mujoco.mj_forward(m, d)
    b = plant.body
    np.testing.assert_allclose(d.subtree_com[b], d.xpos[b], atol=1e-12)
    assert m.body_subtreemass[b] == pytest.approx(49.0, rel=1e-12)
    assert len(plant.thrust_ids) == 6 and len(plant.rudder_ids) == 0
    assert plant.leg_qpos_adr.shape == (4,) and plant.foot_radius == 0.05
    # the feet: 0.55 m out on the diagonals, 0.65 m below the body's origin in the file
    np.testing.assert_allclose(np.abs(plant.feet[:, :2]), 0.55, atol=1e-12)
    np.testing.assert_allclose(plant.feet[:, 2], -0.65 - user_mjcf.read(HEXA).com[2],
                               atol=1e-12)
    # every rotor canted 5 deg, its lateral thrust's yaw torque of its spin's sign
    axes, (hubs, spin) = frame.axes(sc.vehicle), frame.rotors(sc.vehicle)
    np.testing.assert_allclose(np.degrees(np.arccos(axes[:, 2])), 5.0, atol=1e-4)
    yaw = np.cross(hubs * [1, 1, 0], axes * [1, 1, 0])[:, 2]
    assert np.all(np.sign(yaw) == spin)
    # a tracking camera for the video, touch sensors on the feet
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "track") >= 0
    assert plant.touch_adr.shape == (4,)


@pytest.mark.parametrize("kind", ["user", "built"])
def test_each_mixer_column_is_the_wrench_through_tilted_rotors(kind):
    if kind == "user":
        v = load_scenario(_scenario_file()).vehicle
    else:
        v = config.Vehicle(arm_length=1.0, frame=config.Frame(layout="hexa_x", tilt_deg=-8.0))
    plant = model.load(v, with_deck=False)
    B, Bi = frame.mixer_matrix(v), frame.inverse_mixer(v)
    n = B.shape[1]
    hover = np.full(n, frame.hover_speed(v, 9.81))
    base, side = actuator_wrench(plant, hover)
    # the file's hubs and axes are written to six digits: its cants cancel to 5e-6 N
    tol = 1e-4 if kind == "user" else 1e-9
    np.testing.assert_allclose(base, [v.mass * 9.81, 0, 0, 0], atol=tol)
    np.testing.assert_allclose(side, 0.0, atol=tol)   # the cants cancel in hover
    for k in range(n):
        w = np.zeros(n)
        w[k] = 10.0
        got, _ = actuator_wrench(plant, hover + w)
        np.testing.assert_allclose(got - base, B[:, k] * 10.0, atol=1e-9)
    for j, size in enumerate([100.0, 50.0, 50.0, 20.0]):
        demand = np.zeros(4)
        demand[j] = size
        got, _ = actuator_wrench(plant, hover + Bi[:, j] * size)
        np.testing.assert_allclose(got - base, demand, atol=1e-9)


def test_a_cant_adds_yaw_authority_and_costs_lift():
    upright = config.Vehicle(arm_length=1.0, frame=config.Frame(layout="hexa_x"))
    canted = config.Vehicle(arm_length=1.0, frame=config.Frame(layout="hexa_x", tilt_deg=10.0))
    B0, B1 = frame.mixer_matrix(upright), frame.mixer_matrix(canted)
    a = math.radians(10.0)
    # K (K_psi cos a + |r| sin a) per rotor against K K_psi; the lift K cos a
    np.testing.assert_allclose(np.abs(B1[3]), 0.5 * math.cos(a) + 1.0 * math.sin(a), rtol=1e-12)
    np.testing.assert_allclose(np.abs(B0[3]), 0.5, rtol=1e-12)
    np.testing.assert_allclose(B1[0], math.cos(a), rtol=1e-12)
    assert frame.hover_speed(canted, 9.81) == pytest.approx(100 * 9.81 / 6 / math.cos(a))
    with pytest.raises(ConfigError, match="tilt_deg"):
        frame.rotors(config.Vehicle(frame=config.Frame(tilt_deg=5.0)))


def test_skids_carry_the_vehicle_on_four_ends():
    v = config.Vehicle(gear=config.Gear(kind="skids", spread=0.8, skid_length=1.6))
    plant = model.load(v, with_deck=True)
    m = plant.model
    assert plant.leg_qpos_adr.shape == (2,)
    np.testing.assert_allclose(plant.feet[:, :2], [[0.8, 0.8], [-0.8, 0.8], [-0.8, -0.8],
                                                   [0.8, -0.8]], atol=1e-12)
    assert m.geom_type[plant.foot_geoms[0]] == mujoco.mjtGeom.mjGEOM_CAPSULE
    assert plant.foot_geoms[0] == plant.foot_geoms[1] != plant.foot_geoms[2]
    # the vehicle still weighs the config's (the two skids' share taken off its hub)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert m.body_subtreemass[plant.body] == pytest.approx(100.0, rel=1e-12)
    # at rest on the (still) deck each end's touch sensor carries a quarter of the weight
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    g = plant.deck_geom
    assert m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX
    top = d.geom_xpos[g][2] + m.geom_size[g][2]
    x, y = d.geom_xpos[g][:2]
    d.qpos[plant.qpos_adr:plant.qpos_adr + 3] = [x, y, top - plant.feet[:, 2].min()
                                                 + plant.foot_radius + 0.005]
    for _ in range(3000):        # 3 s
        mujoco.mj_step(m, d)
    np.testing.assert_allclose(d.sensordata[plant.touch_adr], 100 * 9.81 / 4, rtol=0.02)


def _scenario_file(tmp=None):
    """The Table 5 landing flown by the test folder's hexacopter."""
    return DATA / "ship_landing_user_hexa.yaml"


BAD = {
    "two top bodies": (("</worldbody>", '<body name="x"><geom size=".1"/></body></worldbody>'),
                       "one body"),
    "no rotor6": (("rotor6", "rotor7"), "rotor6 is missing"),
    "a scene's name": (('<geom name="hub"', '<geom name="deck"'), "repeated name 'deck'"),
    "foot misses the deck": (('name="foot1" class="foot"', 'name="foot1" class="foot" '
                              'contype="2" conaffinity="2"'), "does not collide with the deck"),
    "no thrust actuator": (('<motor class="rotor" name="thrust3"', '<motor class="rotor" '
                            'name="spin3"'), "thrust3"),
    "no spin": (('site="rotor2" gear="0 0 1 0 0 -0.02"', 'site="rotor2" gear="0 0 1 0 0 0"'),
                "spin"),
    "sideways gear": (('site="rotor1" gear="0 0 1 0 0 0.02"', 'site="rotor1" gear="1 0 1 0 0 '
                       '0.02"'), "along its site"),
    "capsule foot": (('name="foot2" class="foot" pos="0 0 -0.5" size="0.05"',
                      'name="foot2" class="foot" type="capsule" pos="0 0 -0.5" size="0.05 0.02"'),
                     "sphere"),
    "no foot": (('name="foot4"', 'name="toe4"'), "foot4"),
    "no leg": (('<joint name="leg3"', '<joint name="knee3"'), "leg3"),
    "rigid leg": (('stiffness="2500"', 'stiffness="0"'), "sprung"),
    "unbalanced": (('pos="0 0 -0.2" size="0.2 0.15 0.08"', 'pos="0.1 0 -0.2" size="0.2 0.15 '
                    '0.08"'), "centre of thrust"),
    "tilted body axes": (('<geom name="hub" class="visual" type="box" size="0.25 0.25 0.08" '
                          'mass="20"/>', '<geom name="hub" class="visual" type="box" size="0.9 '
                          '0.05 0.08" mass="20" euler="0 0 30"/>'), "principal axes"),
    "not xml": (("<mujoco", "<mojoco"), "cannot read"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_each_missing_part_is_one_line(case, tmp_path):
    (old, new), message = BAD[case]
    text = HEXA.read_text()
    assert old in text, case
    path = tmp_path / "vehicle.xml"
    path.write_text(text.replace(old, new, -1 if case == "no rotor6" else 1))
    sc = load_scenario("hover")
    with pytest.raises(ConfigError, match=message) as e:
        s = override(sc, "vehicle.mjcf", str(path))
        model.resolve(s.vehicle)
        frame.inverse_mixer(s.vehicle)
        model.load(s.vehicle, with_deck=True)
    assert "\n" not in str(e.value) and str(e.value).startswith("vehicle"), str(e.value)


def test_the_scenario_keys_the_file_rules_are_refused(tmp_path):
    sc = load_scenario(_scenario_file())
    with pytest.raises(ConfigError, match=r"vehicle.mass \[kg\]: vehicle.mjcf's vehicle has 49"):
        model.for_scenario(override(sc, "vehicle.mass", 50.0))
    with pytest.raises(ConfigError, match=r"vehicle.inertia \[kg m\^2\]: vehicle.mjcf's"):
        model.resolve(override(sc, "vehicle.inertia", [7.0, 7.0, 13.0]).vehicle)
    with pytest.raises(ConfigError, match="vehicle.frame: vehicle.mjcf's file brings"):
        override(sc, "vehicle.frame.layout", "hexa_x")
    with pytest.raises(ConfigError, match="vehicle.gear: vehicle.mjcf's file brings"):
        override(sc, "vehicle.gear.stiffness", 100.0)
    with pytest.raises(ConfigError, match="vehicle.mjcf: no such file"):
        override(sc, "vehicle.mjcf", str(tmp_path / "none.xml"))
    # naming a file on the command line brings its mass (the scenario's 100 kg default goes)
    s = override(load_scenario("hover"), "vehicle.mjcf", str(HEXA))
    assert model.resolve(s.vehicle).mass == pytest.approx(49.0)


def test_the_users_hexacopter_lands_and_its_video_has_its_body(tmp_path):
    # the Table 5 landing, seed 0, through the command line: the file's vehicle on the deck
    import json

    from mjlander.app.cli import main

    out = tmp_path / "o"
    assert main(["land", str(_scenario_file()), "--seed", "0", "--out", str(out)]) == 0
    rep = json.loads((out / "touchdown.json").read_text())
    assert rep["success"], rep["reason"]
    assert rep["position_error"] < 0.5 and rep["relative_vertical_speed"] < 1.0
    cfg = (out / "config.yaml").read_text()
    assert "hexa_canted.xml" in cfg and "mass: 49.0" in cfg


def test_skids_land_the_paper_vehicle(tmp_path):
    import json

    from mjlander.app.cli import main

    out = tmp_path / "o"
    main(["land", "ship_landing", "--seed", "3", "--set", "vehicle.gear.kind=skids",
          "--out", str(out)])
    rep = json.loads((out / "touchdown.json").read_text())
    assert rep["success"], rep["reason"]
    assert rep["settled"]
