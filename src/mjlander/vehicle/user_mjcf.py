"""A user's own vehicle MJCF (vehicle.mjcf): the part of the model loader that reads it.

The convention (docs/aircraft.md; the names as Menagerie's Skydio X2 names its thrust sites and
actuators, the gear as our own quadrotor.xml's):

* the file's worldbody holds **one body**, the vehicle, with a free joint (added if it has
  none) and no other joint of its own;
* **rotor sites** ``rotor1`` .. ``rotorN`` (N >= 4, numbered from 1 without gaps) on that body
  itself: each site's position is the rotor hub, its z axis the thrust's direction (a tilted
  site is a tilted rotor);
* a **thrust actuator** ``thrust<k>`` on site ``rotor<k>`` for every rotor, whose gear's yaw
  torque (gear[5]) gives the sign of the rotor's drag torque on the body (its spin: +1 for +z,
  as vehicle.frame.rotors'); its force must be along the site's z (gear[0], gear[1] zero). The
  file's actuators are replaced by the scenario's rotors (vehicle.thrust_constant,
  torque_constant, omega_max: the linear rotor of eqs. (8)-(9), the same on every rotor); no
  other actuator (rudders are the paper frame's only);
* **feet**: sphere geoms ``foot1`` .. ``foot4`` that collide (contype or conaffinity not 0),
  each below a **sprung leg**: a slide joint ``leg1`` .. ``leg4`` along the vehicle's +z (the
  leg's travel up into the body positive, from 0 at full extension) with a stiffness; the
  landing's touchdown is a leg compressed (mjlander.tasks.landing.contact), its contact the
  feet's touch sensors, which the loader adds;
* its **mass and inertia** are the file's (MuJoCo's compiler: explicit inertials or the geoms'
  densities), the vehicle's composite about its centre of mass; the loader moves the body's
  origin to the centre of mass (the controller's state is the centre of mass' motion), and a
  vehicle whose principal axes are not its body axes within 2 % is refused (the controller
  holds a diagonal inertia).

Each missing or wrong part is a one-line ConfigError naming it.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import re
import warnings
from pathlib import Path

import mujoco
import numpy as np

from mjlander.config import ConfigError

KEY = "vehicle.mjcf"
# the largest product of inertia the controller's diagonal inertia may leave out, a fraction of
# the largest principal moment (our choice)
PRODUCTS_TOLERANCE = 0.02
# the deck's contype and conaffinity (models/deck.xml): a foot must share a bit with them
DECK_BITS = 1


@dataclasses.dataclass(frozen=True)
class UserVehicle:
    """What the model loader and the allocation need of a user's vehicle file.

    Attributes:
      path: the file.
      body: the vehicle body's name in the file.
      com: its centre of mass in the body's frame as the file has it, m (3,).
      mass: kg, the composite's (legs included).
      inertia: principal moments about the centre of mass along the body's axes, kg m^2 (3,).
      hubs: the rotor sites from the centre of mass, body axes, m (N, 3).
      axes: each rotor's thrust direction, a unit vector in body axes (N, 3).
      spins: +1 or -1 per rotor (N,).
    """

    path: Path
    body: str
    com: np.ndarray
    mass: float
    inertia: np.ndarray
    hubs: np.ndarray
    axes: np.ndarray
    spins: np.ndarray


def read(path: str | Path) -> UserVehicle:
    """The file's vehicle, checked against the convention (cached while the file is unchanged)."""
    p = Path(path)
    try:
        st = p.resolve().stat()
    except OSError:
        raise ConfigError(f"{KEY}: no such file: {path}") from None
    return _read(str(p.resolve()), st.st_mtime_ns, st.st_size)


def spec_of(path: str | Path) -> tuple[mujoco.MjSpec, mujoco.MjsBody]:
    """The file as an MjSpec and its vehicle body (one line for what MuJoCo cannot parse)."""
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except Exception as e:   # MuJoCo's parser raises ValueError with the file's line
        raise ConfigError(f"{KEY}: MuJoCo cannot read {path}: {' '.join(str(e).split())}") \
            from None
    tops = list(spec.worldbody.bodies)
    if len(tops) != 1:
        names = ", ".join(b.name or "(unnamed)" for b in tops) or "none"
        raise ConfigError(f"{KEY}: the file's worldbody must hold one body, the vehicle; it holds "
                          f"{len(tops)} ({names})")
    return spec, tops[0]


def _free(body) -> bool:
    """Whether body has a free joint; a joint of any other kind on it is refused."""
    kinds = [j.type for j in body.joints]
    if any(k != mujoco.mjtJoint.mjJNT_FREE for k in kinds) or len(kinds) > 1:
        raise ConfigError(f"{KEY}: the vehicle body {body.name!r} may have one free joint and no "
                          "other (its legs' joints go on bodies of their own)")
    return bool(kinds)


@functools.lru_cache(maxsize=16)
def _read(path: str, mtime_ns: int, size: int) -> UserVehicle:
    spec, body = spec_of(path)
    name = body.name
    if not _free(body):
        body.add_freejoint()
    try:
        model = spec.compile()
    except ValueError as e:
        raise ConfigError(f"{KEY}: MuJoCo cannot compile {path}: {' '.join(str(e).split())}") \
            from None
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name) if name else 1
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)

    def named(kind, prefix):
        out, k = [], 1
        while mujoco.mj_name2id(model, kind, f"{prefix}{k}") >= 0:
            out.append(mujoco.mj_name2id(model, kind, f"{prefix}{k}"))
            k += 1
        return out

    # mass, centre of mass and inertia of the whole vehicle (legs at full extension), from
    # MuJoCo's mass matrix: the free joint's block is m I, m [c]x and the inertia about the
    # body's origin in its axes
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    dof = int(model.jnt_dofadr[model.body_jntadr[bid]])
    blk = M[dof:dof + 6, dof:dof + 6]
    mass = float(blk[0, 0])
    R = data.xmat[bid].reshape(3, 3)
    com = R.T @ (data.subtree_com[bid] - data.xpos[bid])
    i_origin = blk[3:, 3:]
    i_com = i_origin - mass * (com @ com * np.eye(3) - np.outer(com, com))
    off = np.abs(i_com - np.diag(np.diag(i_com))).max()
    if off > PRODUCTS_TOLERANCE * np.diag(i_com).max():
        raise ConfigError(f"{KEY}: the vehicle's principal axes are not its body axes (a product "
                          f"of inertia of {off:.4g} kg m^2 against moments "
                          f"{np.round(np.diag(i_com), 4).tolist()}; at most "
                          f"{PRODUCTS_TOLERANCE:g} of the largest): align the body's frame with "
                          "them")

    sites = named(mujoco.mjtObj.mjOBJ_SITE, "rotor")
    if len(sites) < 4:
        raise ConfigError(f"{KEY}: the vehicle needs rotor sites rotor1, rotor2, ... (at least 4, "
                          f"numbered from 1), found {len(sites)}")
    n = len(sites)
    later = [int(m.group(1)) for i in range(model.nsite)
             if (m := re.fullmatch(r"rotor(\d+)", mujoco.mj_id2name(
                 model, mujoco.mjtObj.mjOBJ_SITE, i) or "")) and int(m.group(1)) > n]
    if later:
        raise ConfigError(f"{KEY}: rotor sites must be numbered from 1 without gaps: rotor{n + 1} "
                          f"is missing (found rotor{min(later)})")
    hubs, axes, spins = np.empty((n, 3)), np.empty((n, 3)), np.empty(n)
    for k, sid in enumerate(sites, start=1):
        if int(model.site_bodyid[sid]) != bid:
            raise ConfigError(f"{KEY}: site rotor{k} must be on the vehicle body {name!r} itself")
        hubs[k - 1] = model.site_pos[sid] - com
        q = model.site_quat[sid]
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, q)
        axes[k - 1] = rot.reshape(3, 3)[:, 2]
        aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"thrust{k}")
        if aid < 0 or model.actuator_trntype[aid] != mujoco.mjtTrn.mjTRN_SITE \
                or int(model.actuator_trnid[aid, 0]) != sid:
            raise ConfigError(f"{KEY}: rotor{k} needs a thrust actuator thrust{k} on site "
                              f"rotor{k} (its gear's yaw torque gives the spin)")
        gear = model.actuator_gear[aid]
        if abs(gear[0]) > 1e-12 or abs(gear[1]) > 1e-12 or gear[2] <= 0:
            raise ConfigError(f"{KEY}: thrust{k}'s force must be along its site's +z (gear 0 0 "
                              f"F ...; tilt the site to tilt the rotor), got gear "
                              f"{gear[:3].tolist()}")
        if gear[5] == 0:
            raise ConfigError(f"{KEY}: thrust{k}'s gear has no yaw torque (gear[5]): its sign is "
                              "the rotor's spin (+: drag torque on the body +z)")
        spins[k - 1] = np.sign(gear[5])
    extra = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a) or f"#{a}"
             for a in range(model.nu) if a not in
             [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"thrust{k}")
              for k in range(1, n + 1)]]
    if extra:
        raise ConfigError(f"{KEY}: the file may have only the thrust actuators thrust1..{n}, "
                          f"found also {', '.join(extra)}")

    for k in range(1, 5):
        g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"foot{k}")
        if g < 0:
            raise ConfigError(f"{KEY}: the vehicle needs four feet, sphere geoms foot1..foot4; "
                              f"foot{k} is missing")
        if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_SPHERE:
            raise ConfigError(f"{KEY}: foot{k} must be a sphere (the landing's foot), got a "
                              f"{mujoco.mjtGeom(model.geom_type[g]).name[7:].lower()}")
        if not (model.geom_contype[g] & DECK_BITS or model.geom_conaffinity[g] & DECK_BITS):
            raise ConfigError(f"{KEY}: foot{k} does not collide with the deck (contype "
                              f"{model.geom_contype[g]}, conaffinity {model.geom_conaffinity[g]}: "
                              f"one of them must have the deck's bit {DECK_BITS})")
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"leg{k}")
        if j < 0 or model.jnt_type[j] != mujoco.mjtJoint.mjJNT_SLIDE:
            raise ConfigError(f"{KEY}: foot{k} needs a sprung leg, a slide joint leg{k} (the "
                              "touchdown is a leg compressed)")
        b = int(model.geom_bodyid[g])
        chain = []
        while b not in (0, bid):
            chain.extend(range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b]))
            b = int(model.body_parentid[b])
        if b != bid or j not in chain:
            raise ConfigError(f"{KEY}: foot{k} must hang from the vehicle through its leg{k}")
        axis = data.xaxis[j] @ R
        if axis[2] < 0.99:
            raise ConfigError(f"{KEY}: leg{k} must slide along the vehicle's +z (compression "
                              f"positive), its axis is {np.round(axis, 3).tolist()}")
        if model.jnt_stiffness[j] <= 0 or not model.jnt_limited[j] or \
                abs(model.jnt_range[j, 0]) > 1e-9:
            raise ConfigError(f"{KEY}: leg{k} must be sprung (stiffness > 0) and limited to "
                              f"[0, stroke] m, got stiffness {model.jnt_stiffness[j]:g}, range "
                              f"{model.jnt_range[j].tolist() if model.jnt_limited[j] else 'none'}")
    return UserVehicle(path=Path(path), body=name, com=com, mass=mass,
                       inertia=np.diag(i_com).copy(), hubs=hubs, axes=axes, spins=spins)


@contextlib.contextmanager
def quiet_attach():
    """MuJoCo's warning that a spec attached without a prefix may not save (at the attach and
    again at the compile), silenced: the scene is compiled, never saved."""
    keep = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(lambda msg: None)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="Attaching a spec with an empty prefix",
                                    category=UserWarning)
            yield
    finally:
        mujoco.set_mju_user_warning(keep)


def attach(scene: mujoco.MjSpec, vehicle: UserVehicle, name: str) -> mujoco.MjsBody:
    """The file's vehicle put into scene in place of its own (deleted first by the caller) as a
    body named name whose origin is the vehicle's centre of mass: every child of its body moved
    by -com, its actuators taken off (the loader adds the rotors'), its sensors too (it adds the
    feet's touch sensors), a tracking camera added if it has none."""
    spec, body = spec_of(vehicle.path)
    if not _free(body):
        body.add_freejoint()
    c = np.asarray(vehicle.com, float)
    for el in [*body.geoms, *body.sites, *body.bodies, *body.cameras, *body.lights]:
        if getattr(el, "frame", None) is not None:
            continue                    # placed in a frame: the frame moves
        fromto = getattr(el, "fromto", None)
        if fromto is not None and not np.isnan(fromto[0]):
            el.fromto = np.asarray(fromto) - np.concatenate([c, c])
        else:
            el.pos = np.asarray(el.pos) - c
    for fr in body.frames:
        if getattr(fr, "frame", None) is None:
            fr.pos = np.asarray(fr.pos) - c
    if body.explicitinertial:
        body.ipos = np.asarray(body.ipos) - c
    for a in list(spec.actuators):
        spec.delete(a)
    for s in list(spec.sensors):
        spec.delete(s)
    # attached without a prefix, so that the file's names and its references between them
    # (excludes, equalities, tendons, camera targets) stay the convention's; MuJoCo warns that
    # such a spec may not save, which it need not here
    try:
        with quiet_attach():
            new = scene.worldbody.add_frame().attach_body(body, "", "")
    except ValueError as e:   # a name the scene has too (deck, bridge, ...)
        raise ConfigError(f"{KEY}: {vehicle.path.name} cannot join the scene: "
                          f"{' '.join(str(e).split())} (the scene's names: the deck, bridge, "
                          "sun, ...; rename the file's)") from None
    new.name = name
    new.pos, new.quat = [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]   # at rest where ours stands
    if not any(cam.name == "track" for cam in new.cameras):
        new.add_camera(name="track", mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACK,
                       pos=[-6, 0, 2.5], xyaxes=[0, -1, 0, 0.35, 0, 1])
    return new
