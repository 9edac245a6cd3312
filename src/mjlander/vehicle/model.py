"""Model loader: the one module that reads MJCF.

It loads ``models/scene.xml`` into a :class:`mujoco.MjSpec`, writes the scenario's vehicle
parameters into it (mass, inertia, arm length, K, K_psi, omega_max, landing gear), removes the deck
when the scenario has no ship, compiles, and wraps the result with the ids the rest of the package
needs.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import mujoco
import numpy as np

from mjlander.config import ConfigError, Vehicle
from mjlander.resources import models_dir
from mjlander.vehicle import frame

# eq. (10): the paper's rotor positions in units of L and the sign of each reaction torque
ROTOR_DIRECTIONS, SPIN = frame.PAPER_DIRECTIONS, frame.PAPER_SPIN
LEG_MASS = 1e-4  # kg, see quadrotor.xml
# the largest radius of gyration sqrt(I / m) a vehicle may have, in its span (arm_length +
# rotor_radius): every mass inside the span gives at most 1; twice leaves room for a slung or
# outrigged payload (our choice). A 1e9 kg m^2 inertia on the 100 kg vehicle is 3 km.
GYRATION_FACTOR = 2.0


@dataclasses.dataclass(frozen=True)
class Plant:
    """A compiled model and the indices into it.

    Attributes:
      model: the compiled MjModel.
      vehicle: the vehicle parameters written into it (resolve: a user file's mass and
        inertia), the ones the controller, allocation and task fly with.
      thrust_ids, rudder_ids: actuator ids, shape (N,) for the N rotors and (4,) for the paper
        frame's rudders, (0,) without rudders.
      body: the vehicle body id.
      qpos_adr, qvel_adr: start of the vehicle's free joint in qpos (7) and qvel (6).
      deck: deck body id, or -1 without a ship.
      deck_qpos_adr, deck_qvel_adr: start of the deck's joints (x, y, z, yaw, and on a rolling
        deck pitch, roll), or -1.
      deck_joints: how many (4 or 6; 0 without a ship).
      foot_geoms, deck_geom: each foot's collision geom (a skid's tube for both its ends), the
        deck's (-1 without a ship).
      feet: the four foot centres in the vehicle's frame, legs extended, m (4, 3): a leg's
        sphere, a skid's end (1 front left, 2 rear left, 3 rear right, 4 front right).
      foot_radius: the feet's radius, m.
      leg_qpos_adr: qpos address of each leg joint, shape (4,) (two skids: (2,)).
      touch_adr: sensordata address of each foot's touch sensor, shape (4,).
      lock: id of the deck-lock weld equality, or -1.
      rotor_offsets: each rotor hub (its thrust site) in the vehicle's frame, m, (N, 3).
      hangar: the deck's superstructure block ("bridge"), whose lee holds the airwake: its aft
        face's x from the landing spot along the deck, its height above the deck and its half
        width, m, (3,); NaN without a ship.
    """

    model: mujoco.MjModel
    vehicle: Vehicle
    thrust_ids: np.ndarray
    rudder_ids: np.ndarray
    body: int
    qpos_adr: int
    qvel_adr: int
    deck: int
    deck_qpos_adr: int
    deck_qvel_adr: int
    deck_joints: int
    foot_geoms: np.ndarray
    feet: np.ndarray
    foot_radius: float
    deck_geom: int
    leg_qpos_adr: np.ndarray
    touch_adr: np.ndarray
    lock: int
    rotor_offsets: np.ndarray
    hangar: np.ndarray


def gravity(model: mujoco.MjModel) -> float:
    """The model's gravitational acceleration, m/s^2 (positive; MuJoCo's gravity points down)."""
    return float(-model.opt.gravity[2])


def _check_vehicle(vehicle: Vehicle, leg_mass: float, leg_inertia: np.ndarray, g: float) -> None:
    """What MuJoCo would refuse (a hub of mass or inertia below mjMINVAL once the legs' share
    is taken off) or what cannot fly (hover above omega_max), as a config error with the key."""
    if vehicle.mass < 10 * leg_mass:
        raise ConfigError(f"vehicle.mass [kg]: must be >= {10 * leg_mass:g} (ten times the "
                          f"landing legs' {leg_mass:g} kg), got {vehicle.mass!r}")
    low = 2 * leg_inertia
    if np.any(np.asarray(vehicle.inertia) < low):
        raise ConfigError(f"vehicle.inertia [kg m^2]: must be >= [{low[0]:.3g}, {low[1]:.3g}, "
                          f"{low[2]:.3g}] (twice the landing legs' share), got "
                          f"{list(vehicle.inertia)!r}")
    span = frame.span(vehicle)
    top = vehicle.mass * (GYRATION_FACTOR * span) ** 2
    if np.any(np.asarray(vehicle.inertia) > top):
        k = float(np.sqrt(max(vehicle.inertia) / vehicle.mass))
        raise ConfigError(f"vehicle.inertia [kg m^2]: must be <= {top:.4g} (a radius of gyration "
                          f"of at most {GYRATION_FACTOR:g} x the {span:g} m span, the "
                          f"farthest hub + rotor_radius, at {vehicle.mass:g} kg), got "
                          f"{list(vehicle.inertia)!r}: a radius of gyration of {k:.3g} m")
    hover = frame.hover_speed(vehicle, g)
    if hover >= vehicle.omega_max:
        raise ConfigError(f"vehicle.mass [kg]: {vehicle.mass:g} kg needs {hover:.4g} rad/s per "
                          f"rotor to hover, not below vehicle.omega_max ({vehicle.omega_max:g} "
                          "rad/s)")


def resolve(vehicle: Vehicle) -> Vehicle:
    """The vehicle as flown: with vehicle.mjcf, its mass and inertia the file's (MuJoCo's
    compiler's composite about the centre of mass: mjlander.vehicle.user_mjcf); a mass or
    inertia the scenario gives must then be left at its default or equal the file's (a
    ConfigError naming the key otherwise). Without a file, the vehicle itself."""
    if vehicle.mjcf is None:
        return vehicle
    from mjlander.vehicle import user_mjcf

    user = user_mjcf.read(vehicle.mjcf)
    default = Vehicle()
    for key, unit, value in (("mass", "kg", user.mass), ("inertia", "kg m^2", user.inertia)):
        given = np.asarray(getattr(vehicle, key), float)
        if np.array_equal(given, np.asarray(getattr(default, key), float)):
            continue
        if not np.allclose(given, value, rtol=1e-9, atol=0.0):
            shown = f"{value:.6g}" if key == "mass" else np.round(value, 6).tolist()
            raise ConfigError(f"vehicle.{key} [{unit}]: vehicle.mjcf's vehicle has {shown} "
                              f"(its inertials); leave vehicle.{key} out or change the file, got "
                              f"{getattr(vehicle, key)!r}")
    return dataclasses.replace(vehicle, mass=float(user.mass),
                               inertia=tuple(float(v) for v in user.inertia))


def _rolling_deck(spec: mujoco.MjSpec, lever=None) -> None:
    """The deck for a spectral sea: pitch and roll hinges after the yaw, every rotation about
    the ship's centre of motion (the spot at lever m from it, ship axes: ship.spot, default
    mjlander.world.ship.wave_motion.SPOT_LEVER), and the deck's mass centred there, so that
    rotations and slides do not couple. MuJoCo applies a body's joints in order, each about the
    frame the previous left: the angles are the ship's yaw, pitch (bow down) and roll (port
    up)."""
    from mjlander.world.ship.wave_motion import SPOT_LEVER

    lever = SPOT_LEVER if lever is None else lever
    centre = [-float(v) for v in lever]   # the centre of motion in the deck's (spot's) frame
    body = spec.body("deck")
    body.ipos = centre
    spec.joint("deck_yaw").pos = centre
    for name, axis in (("deck_pitch", [0, 1, 0]), ("deck_roll", [1, 0, 0])):
        body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=axis, pos=centre,
                       damping=0.0, armature=0.0)


def build_spec(vehicle: Vehicle, *, with_deck: bool, timestep: float = 0.001,
               motor_limits: bool = True, rolling_deck: bool = False,
               spot_lever=None) -> mujoco.MjSpec:
    """The scene as an MjSpec with the vehicle's parameters written in; motor_limits False
    (controller.mixer: ideal) takes the thrust actuators' [0, omega_max] range off;
    rolling_deck: the deck also pitches and rolls (a spectral sea, ship.sea), about the centre
    of motion spot_lever m from the spot (ship.spot; default the frigate's)."""
    vehicle = resolve(vehicle)
    spec = mujoco.MjSpec.from_file(str(models_dir() / "scene.xml"))
    spec.option.timestep = timestep
    # a flat vehicle sits on the edge of the triangle inequality (J_z = J_x + J_y); the legs'
    # 0.4 g taken off the hub would push it just over: let the compiler balance that
    spec.compiler.balanceinertia = True
    L, K, Kpsi = vehicle.arm_length, vehicle.thrust_constant, vehicle.torque_constant
    g = float(-spec.option.gravity[2])   # m/s^2, the scene's

    hubs, spins = frame.rotors(vehicle)
    if vehicle.mjcf is not None:
        body = _user_vehicle(spec, vehicle, len(spins), g)
    else:
        body = _built_vehicle(spec, vehicle, g)
        if not frame.is_paper(vehicle):
            _reframe(spec, body, hubs, frame.axes(vehicle))
    for i, s in enumerate(spins, start=1):
        if frame.is_paper(vehicle):
            d = ROTOR_DIRECTIONS[i - 1]
            for name in (f"rotor{i}", f"rudder{i}"):
                site = spec.site(name)
                site.pos = [d[0] * L, d[1] * L, site.pos[2]]
        act = spec.actuator(f"thrust{i}")
        act.gear = [0, 0, K, 0, 0, s * K * Kpsi]
        act.ctrlrange = [0.0, vehicle.omega_max]
        if not motor_limits:   # the paper's ideal actuator: any speed, negative thrust too
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        if vehicle.motor_time_constant > 0:
            # motor lag: thrust follows the commanded speed through 1 / (tau s + 1)
            act.dyntype = mujoco.mjtDyn.mjDYN_FILTEREXACT
            act.dynprm[0] = vehicle.motor_time_constant
        if frame.has_rudders(vehicle):
            rud = spec.actuator(f"rudder{i}")
            dmax = math.radians(vehicle.rudder.max_deflection_deg)
            rud.ctrlrange = [-dmax, dmax]
            hover_thrust = vehicle.mass * g / len(spins)
            rud.gainprm[0] = vehicle.rudder.lateral_force_ratio * hover_thrust / dmax

    if vehicle.mjcf is None:   # a user's file keeps its own legs
        gear = vehicle.gear
        for i in range(1, 3 if gear.kind == "skids" else 5):
            j = spec.joint(f"leg{i}")
            j.stiffness[0] = gear.stiffness
            j.damping[0] = gear.damping
            j.range = [0.0, gear.stroke]
            spec.geom(f"foot{i}").friction[0] = gear.friction

    key = spec.key("hover")
    n = len(spins)
    hover = frame.hover_speed(vehicle, g)
    key.ctrl = [hover] * n + [0.0] * (n if frame.has_rudders(vehicle) else 0)
    if vehicle.motor_time_constant > 0:
        key.act = [hover] * n   # rotors already spinning at hover speed

    if with_deck and rolling_deck:
        _rolling_deck(spec, spot_lever)
    if not with_deck:
        spec.delete(spec.equality("deck_lock"))
        spec.delete(spec.body("deck"))
        # without the deck the feet have nothing to touch (every other geom is visual): collision
        # detection would find no contact, so it is switched off (same results, cheaper steps)
        spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    return spec


def _built_vehicle(spec: mujoco.MjSpec, vehicle: Vehicle, g: float):
    """The MJCF's vehicle body with the scenario's mass, inertia and gear (four legs or two
    skids): the hub carries the vehicle's mass and inertia less the legs', so the total is
    exact."""
    body = spec.body("quadrotor")
    if vehicle.gear.kind == "skids":
        _skids(spec, vehicle.gear)
        legs = [spec.body("leg1"), spec.body("leg2")]
    else:
        legs = [spec.body(f"leg{i}") for i in range(1, 5)]
        if vehicle.gear.spread is not None:   # the legs on the diagonals at that distance
            for leg in legs:
                x, y, z = leg.pos
                leg.pos = [math.copysign(vehicle.gear.spread / math.sqrt(2.0), x),
                           math.copysign(vehicle.gear.spread / math.sqrt(2.0), y), z]
    leg_mass = 0.0
    leg_inertia = np.zeros(3)
    for leg in legs:
        p = np.asarray(leg.pos) + np.asarray(leg.ipos)
        leg.mass = LEG_MASS
        leg_mass += LEG_MASS
        leg_inertia += LEG_MASS * np.array([p[1] ** 2 + p[2] ** 2, p[0] ** 2 + p[2] ** 2,
                                            p[0] ** 2 + p[1] ** 2])
    _check_vehicle(vehicle, leg_mass, leg_inertia, g)
    body.mass = vehicle.mass - leg_mass
    body.inertia = np.asarray(vehicle.inertia) - leg_inertia
    body.explicitinertial = True
    return body


def _skids(spec: mujoco.MjSpec, gear) -> None:
    """The four legs made two skids: leg1 (left, +y) and leg2 (right) each a tube along x
    (their foot geoms made capsules of the feet's radius, gear.skid_length end to end) at
    gear.spread (default the legs' 0.7 m) from the centreline, on the legs' sprung slide
    joints; legs 3 and 4 taken off. The four touch sites foot1..4 sit at the tubes' ends (1
    front left, 2 rear left, 3 rear right, 4 front right: the legs' order), so the landing sees
    four feet, the ends the deck meets."""
    for k in (3, 4):
        spec.delete(spec.sensor(f"touch{k}"))
        spec.delete(spec.body(f"leg{k}"))
    y = 0.7 if gear.spread is None else gear.spread
    half = gear.skid_length / 2
    ends = {1: (1, 2), 2: (4, 3)}              # skid -> (front foot, rear foot)
    for k, side in ((2, -1.0), (1, 1.0)):      # skid 2 first: its names free foot2, touch2
        leg = spec.body(f"leg{k}")
        leg.pos = [0.0, side * y, leg.pos[2]]
        foot = spec.geom(f"foot{k}")
        zf = float(foot.pos[2])
        foot.type = mujoco.mjtGeom.mjGEOM_CAPSULE
        foot.pos = [0.0, 0.0, 0.0]
        foot.fromto = [-half, 0.0, zf, half, 0.0, zf]
        foot.size = [foot.size[0], 0.0, 0.0]
        front, rear = ends[k]
        site, sensor = spec.site(f"foot{k}"), spec.sensor(f"touch{k}")
        site.name, site.pos = f"foot{front}", [half, 0.0, zf]
        sensor.name, sensor.objname = f"touch{front}", f"foot{front}"
        leg.add_site(name=f"foot{rear}", pos=[-half, 0.0, zf], size=site.size)
        spec.add_sensor(name=f"touch{rear}", type=mujoco.mjtSensor.mjSENS_TOUCH,
                        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"foot{rear}")


def _user_vehicle(spec: mujoco.MjSpec, vehicle: Vehicle, n: int, g: float):
    """The scene's vehicle replaced by the user's file (mjlander.vehicle.user_mjcf): its body,
    named as ours, with a thrust actuator on each of its n rotor sites, a touch sensor on a site
    around each foot, and the hover keyframe."""
    from mjlander.vehicle import user_mjcf

    user = user_mjcf.read(vehicle.mjcf)
    lock = spec.equality("deck_lock")   # the deck lock goes with the body: made again below
    kept = {k: getattr(lock, k) for k in ("type", "objtype", "name1", "name2", "active",
                                          "solref", "solimp", "data")}
    spec.delete(spec.body("quadrotor"))
    for a in list(spec.actuators):
        spec.delete(a)
    for sensor in list(spec.sensors):
        spec.delete(sensor)
    spec.delete(spec.key("hover"))
    body = user_mjcf.attach(spec, user, "quadrotor")
    if spec.equality("deck_lock") is None:
        spec.add_equality(name="deck_lock", **kept)
    hover = frame.hover_speed(vehicle, g)
    if hover >= vehicle.omega_max:
        raise ConfigError(f"vehicle.mjcf: its {vehicle.mass:g} kg need {hover:.4g} rad/s per "
                          f"rotor to hover, not below vehicle.omega_max ({vehicle.omega_max:g} "
                          "rad/s)")
    for k in range(1, n + 1):
        act = spec.add_actuator(name=f"thrust{k}", target=f"rotor{k}",
                                trntype=mujoco.mjtTrn.mjTRN_SITE)
        act.gainprm[0] = 1.0
    for k in range(1, 5):
        foot = spec.geom(f"foot{k}")
        try:
            site = foot.parent.add_site(name=f"touch{k}", pos=foot.pos,
                                        size=[1.25 * foot.size[0], 0, 0], group=4)
        except ValueError:
            raise ConfigError(f"vehicle.mjcf: the loader's touch site touch{k} clashes with the "
                              "file's; rename the file's") from None
        if foot.frame is not None:    # a foot placed in a frame: its site in the same frame
            site.set_frame(foot.frame)
        spec.add_sensor(name=f"touch{k}", type=mujoco.mjtSensor.mjSENS_TOUCH,
                        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"touch{k}")
    spec.add_key(name="hover")
    return body


def _reframe(spec: mujoco.MjSpec, body, hubs: np.ndarray, axes: np.ndarray) -> None:
    """The MJCF's plus quadrotor made the frame of hubs (N, 3) m and rotor axes (N, 3): its
    rudders (actuators, sites, fins) and arms taken off, rotor sites rotor1..N at the hubs
    (their z along the axes) with a thrust actuator each (thrust5.. as the MJCF's thrust1,
    appended after it), a propeller disc and an arm to each hub (visual)."""
    for i in range(1, 5):
        spec.delete(spec.actuator(f"rudder{i}"))
        spec.delete(spec.site(f"rudder{i}"))
        spec.delete(spec.geom(f"rudderfin{i}"))
        spec.delete(spec.geom(f"prop{i}"))
    for name in ("arm12", "arm34"):
        spec.delete(spec.geom(name))
    template = spec.actuator("thrust1")
    disc = min(0.55, _spacing(hubs))           # m, the propeller discs drawn, not overlapping
    for k, hub in enumerate(hubs, start=1):
        if k <= 4:
            site = spec.site(f"rotor{k}")
            site.pos = hub
        else:
            site = body.add_site(name=f"rotor{k}", pos=hub)
            act = spec.add_actuator(name=f"thrust{k}", target=f"rotor{k}",
                                    trntype=mujoco.mjtTrn.mjTRN_SITE)
            act.gainprm[0] = template.gainprm[0]
            act.ctrlrange = template.ctrlrange
        quat = _z_to(axes[k - 1])
        if quat is not None:
            site.quat = quat
        body.add_geom(name=f"prop{k}", type=mujoco.mjtGeom.mjGEOM_CYLINDER, pos=hub,
                      quat=[1, 0, 0, 0] if quat is None else quat,
                      size=[disc, 0.01, 0], rgba=[0.3, 0.5, 0.9, 0.35],
                      contype=0, conaffinity=0, group=2, density=0)
        body.add_geom(name=f"arm{k}", type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                      fromto=[0, 0, 0, hub[0], hub[1], 0], size=[0.04, 0, 0],
                      rgba=[0.2, 0.2, 0.2, 1], contype=0, conaffinity=0, group=2, density=0)


def _z_to(d: np.ndarray) -> np.ndarray | None:
    """The quaternion (w, x, y, z) of the shortest rotation from +z to the unit vector d; None
    for d = +z."""
    if d[2] == 1.0:
        return None
    axis = np.cross([0.0, 0.0, 1.0], d)
    s = float(np.linalg.norm(axis))
    angle = math.atan2(s, float(d[2]))
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis / s])


def _spacing(hubs: np.ndarray) -> float:
    """Half the closest distance between two hubs on different arms, m (the discs drawn)."""
    xy = hubs[:, :2]
    d = np.linalg.norm(xy[:, None] - xy[None], axis=2)
    d[d < 1e-9] = np.inf
    return float(d.min()) / 2


def load(vehicle: Vehicle, *, with_deck: bool, timestep: float = 0.001,
         motor_limits: bool = True, rolling_deck: bool = False, spot_lever=None) -> Plant:
    """Compile the scene for a vehicle; return the model and its indices (motor_limits,
    rolling_deck, spot_lever: see build_spec)."""
    spec = build_spec(vehicle, with_deck=with_deck, timestep=timestep,
                      motor_limits=motor_limits, rolling_deck=rolling_deck,
                      spot_lever=spot_lever)
    try:
        if vehicle.mjcf is None:
            model = spec.compile()
        else:                 # a user's vehicle attached without a prefix: MuJoCo warns
            from mjlander.vehicle.user_mjcf import quiet_attach

            with quiet_attach():
                model = spec.compile()
    except ValueError as e:   # a value the config's checks let through and MuJoCo refuses
        msg = ' '.join(str(e).split())
        if vehicle.mjcf is not None:   # most likely a name the file shares with the scene
            raise ConfigError(f"vehicle.mjcf: MuJoCo cannot compile the scene with "
                              f"{Path(vehicle.mjcf).name}: {msg} (the scene has the deck, "
                              "bridge, ...: rename the file's)") from None
        raise ConfigError(f"vehicle: MuJoCo cannot compile the model: {msg}") from None
    return plant_of(model, vehicle)


def flight_model(sc, plant: Plant) -> mujoco.MjModel:
    """The vehicle alone, for simulations far from the deck (simulation.flight_model): the
    scenario's scene without the deck and without geoms (nothing touches in flight; a user's
    file keeps its geoms, whose masses may be its vehicle's), the legs' (or skids') joints
    removed and every body without a joint fused into the vehicle body (MuJoCo's fusestatic),
    so its mass, centre of mass and inertia are those of the whole vehicle of plant as flown
    (checked here, to 1e-9); stepped at simulation.flight_step in flight physics. Its actuators
    are plant's, in plant's order (checked)."""
    v = sc.vehicle
    spec = build_spec(v, with_deck=False, timestep=sc.simulation.flight_step,
                      motor_limits=sc.controller.mixer != "ideal")
    legs = [j for j in spec.joints if j.name.startswith("leg")]
    for j in legs:
        spec.delete(j)
    if v.mjcf is None:   # nothing touches in flight; our bodies' masses are explicit (checked)
        for g in list(spec.geoms):   # (a user's file may take its masses from its geoms)
            spec.delete(g)
    spec.compiler.fusestatic = True
    key = spec.key("hover")
    key.qpos = list(key.qpos)[:7]   # the free joint's: the legs' are gone
    # MuJoCo's implicitfast integrates a lone free body's rotation with its gyroscopic
    # derivative, which it leaves out for the vehicle on its damped legs: at the 10 ms flight
    # step the two differed by up to 0.75 rad/s in a step of violent manoeuvres (Table 1's small
    # inertia; RK4 at 0.1 ms is as far from either). The full model's body steps as
    # semi-implicit Euler does (1.3e-7 rad/s over 256 such states: tests/test_flight_model.py),
    # so the vehicle alone is stepped with Euler
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    if v.mjcf is None:
        m = spec.compile()
    else:
        from mjlander.vehicle.user_mjcf import quiet_attach

        with quiet_attach():
            m = spec.compile()
    full = plant.model
    if m.nu != full.nu or any(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i)
                              != mujoco.mj_id2name(full, mujoco.mjtObj.mjOBJ_ACTUATOR, i)
                              for i in range(m.nu)):
        raise ConfigError("simulation.flight_model: the vehicle's actuators differ without "
                          "the deck (a user file's names?)")
    name = mujoco.mj_id2name(full, mujoco.mjtObj.mjOBJ_BODY, plant.body)
    whole = _composite(full, plant.body)
    alone = _composite(m, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name))
    if m.nv != 6 or not np.allclose(whole, alone, rtol=1e-9, atol=1e-12):
        raise ConfigError(f"simulation.flight_model: the vehicle alone does not keep its "
                          f"degrees of freedom, mass and inertia (nv {m.nv}; {alone} against "
                          f"{whole})")
    return m


def _composite(m: mujoco.MjModel, body: int) -> np.ndarray:
    """The subtree of body at qpos0 as MuJoCo's composite rigid body algorithm has it (mj_crb):
    its inertia about the subtree's centre of mass, the mass-weighted offset and the mass (crb),
    and that centre from the body's origin, m (world axes)."""
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    mujoco.mj_crb(m, d)
    return np.concatenate([d.crb[body], d.subtree_com[body] - d.xpos[body]])


def for_scenario(sc) -> Plant:
    """The plant a scenario flies: its vehicle, the deck if it has a ship (rolling in a spectral
    sea), its physics step, motor limits unless the mixer is ideal."""
    return load(sc.vehicle, with_deck=sc.ship is not None, timestep=sc.simulation.timestep,
                motor_limits=sc.controller.mixer != "ideal",
                rolling_deck=sc.rolls,
                spot_lever=sc.ship.spot if sc.ship is not None else None)


def plant_of(model: mujoco.MjModel, vehicle: Vehicle) -> Plant:
    vehicle = resolve(vehicle)
    if vehicle.mjcf is not None:
        _check_user_body(model, vehicle)
    def aid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)

    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "quadrotor")
    jnt = model.body_jntadr[body]
    deck = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "deck")
    if deck >= 0:
        djnt = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "deck_x")
        deck_qpos, deck_qvel = int(model.jnt_qposadr[djnt]), int(model.jnt_dofadr[djnt])
        deck_geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "deck")
    else:
        deck_qpos = deck_qvel = deck_geom = -1
    ndeck = int(model.body_jntnum[deck]) if deck >= 0 else 0
    n = len(frame.rotors(vehicle)[1])
    nrud = n if frame.has_rudders(vehicle) else 0
    user, skids = vehicle.mjcf is not None, vehicle.gear.kind == "skids"
    # foot k's collision geom (a skid's tube for both its ends) and the touch site at it
    feet = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM,
                              f"foot{(k + 1) // 2 if skids and not user else k}")
            for k in range(1, 5)]
    touch = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{'touch' if user else 'foot'}{k}")
             for k in range(1, 5)]
    legs = [model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"leg{i}")]
            for i in range(1, 3 if skids and not user else 5)]
    centres, radius = _feet(model, body, feet, touch, user)
    return Plant(
        model=model,
        vehicle=vehicle,
        thrust_ids=np.array([aid(f"thrust{i}") for i in range(1, n + 1)], dtype=int),
        rudder_ids=np.array([aid(f"rudder{i}") for i in range(1, nrud + 1)], dtype=int),
        body=body,
        qpos_adr=int(model.jnt_qposadr[jnt]),
        qvel_adr=int(model.jnt_dofadr[jnt]),
        deck=deck,
        deck_qpos_adr=deck_qpos,
        deck_qvel_adr=deck_qvel,
        deck_joints=ndeck,
        foot_geoms=np.array(feet),
        feet=centres,
        foot_radius=radius,
        deck_geom=deck_geom,
        leg_qpos_adr=np.array(legs, dtype=int),
        touch_adr=np.array([model.sensor_adr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR,
                                                               f"touch{i}")] for i in range(1, 5)]),
        lock=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_EQUALITY, "deck_lock"),
        rotor_offsets=_rotor_offsets(model, body, n),
        hangar=_hangar(model),
    )


def _check_user_body(model: mujoco.MjModel, vehicle: Vehicle) -> None:
    """The user's vehicle in the scene weighs what its file alone does (a compiler setting of
    the file's, settotalmass or fusestatic, does not carry into the scene: refused)."""
    b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "quadrotor")
    got = float(model.body_subtreemass[b])
    if abs(got - vehicle.mass) > 1e-9 * vehicle.mass:
        raise ConfigError(f"vehicle.mjcf: its vehicle weighs {got:.6g} kg in the scene against "
                          f"{vehicle.mass:.6g} kg alone: a compiler setting of the file's "
                          "(settotalmass, boundmass, inertiafromgeom, fusestatic, ...) does not "
                          "carry into the scene; give the masses in the bodies")


def _feet(model: mujoco.MjModel, body: int, geoms: list, sites: list, user: bool):
    """The four foot centres in the vehicle's frame with the legs extended, m (4, 3), and the
    feet's radius, m: the touch sites' places (a leg's sphere foot, a skid's ends) in their
    legs' bodies; for a user's file MuJoCo's kinematics of its feet at rest (their legs may
    hang from bodies of their own)."""
    radius = float(model.geom_size[geoms[0], 0])
    if not user:
        sb = model.site_bodyid[sites]
        return np.ascontiguousarray(model.body_pos[sb] + model.site_pos[sites], dtype=float), \
            radius
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    R = data.xmat[body].reshape(3, 3)
    out = (data.geom_xpos[geoms] - data.xpos[body]) @ R
    sizes = model.geom_size[geoms, 0]
    if np.ptp(sizes) > 1e-9:
        raise ConfigError(f"vehicle.mjcf: the four feet must have one radius, got "
                          f"{sizes.tolist()} m")
    return np.ascontiguousarray(out), radius


def _rotor_offsets(model: mujoco.MjModel, body: int, n: int) -> np.ndarray:
    """The n rotor sites' positions in the vehicle body's frame (sites of the body itself or of
    bodies fixed to it at its origin)."""
    out = np.empty((n, 3))
    for i in range(n):
        sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"rotor{i + 1}")
        if int(model.site_bodyid[sid]) != body:
            raise ConfigError(f"rotor{i + 1}: its site must be on the vehicle's body itself (a "
                              "file's fusestatic does not carry into the scene)")
        out[i] = model.site_pos[sid]
    return out


def _hangar(model: mujoco.MjModel) -> np.ndarray:
    """(aft face x, height, half width) of the deck's "bridge" box, m; NaN without one."""
    g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "bridge")
    if g < 0:
        return np.full(3, np.nan)
    pos, size = model.geom_pos[g], model.geom_size[g]
    return np.array([pos[0] - size[0], pos[2] + size[2], size[1]])
