"""The ship's deck in the loop: its motion (the ship model of mjlander.world.ship.ship), its drive
into MuJoCo, and its pose read back from MuJoCo's joints. The loop (mjlander.sim.loop) builds it
when the scenario has a ship, gives it to the wind when the wind is built, drives it before every
control period's physics and moves it on after; a task reads it (Physics.deck) and never
drives it. What the landing controller measures of it is mjlander.tasks.landing.mru's.

A mocap body has no velocity for the contact solver, so the deck rides on four driven joints
(x, y, z, yaw) whose positions and velocities are set to the ship's every control step, with its
acceleration applied as a force (gravity compensated). What moves the ship lives here alone: a
new sea or ship model replaces Deck.ship and nothing else.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

from mjlander.config import ConfigError, Scenario
from mjlander.core.geometry import lever_velocity1, rotate_zyx1
from mjlander.core.jit import entry, kernel
from mjlander.world.ship.ship import DeckState, Ship, SpectralShip


class DeckPose(NamedTuple):
    """Rows of the deck's state, (k, ...): the landing spot's pos m and vel m/s (world), yaw
    rad and yaw_rate rad/s."""

    pos: np.ndarray
    vel: np.ndarray
    yaw: np.ndarray
    yaw_rate: np.ndarray


class DeckAttitude(NamedTuple):
    """Rows of a rolling deck's attitude, (k,): pitch (bow down) and roll (port up), rad, and
    their rates, rad/s (zeros on a flat deck)."""

    pitch: np.ndarray
    roll: np.ndarray
    pitch_rate: np.ndarray
    roll_rate: np.ndarray


def ship_from_config(sc: Scenario, var, seeds=None) -> Ship:
    """The batch's ship, with the per-simulation values var (mjlander.sim.variation.Variation); in
    a spectral sea (Scenario.sea: ship.sea or the weather's) a SpectralShip whose sea comes from
    each simulation's seed."""
    s = sc.ship
    n = len(var)
    kw = dict(start=np.broadcast_to(s.start, (n, 2)), heading_deg=var.ship_heading_deg,
              speed=var.ship_speed, turn_rate_deg=var.ship_turn_rate_deg,
              deck_height=s.deck_height, wave_amplitude=var.wave_amplitude,
              wave_frequency=var.wave_frequency, wave_phase=var.wave_phase,
              changes=[(c[0], c[1], c[2]) for c in s.changes])
    if not sc.rolls:
        return Ship(**kw)
    if s.motion is not None:
        motion = _recording(s.motion)
        ship = SpectralShip(**kw, motion=motion, heel=None,   # the record holds any heel
                            lever=s.spot)
        ship.freq[:] = motion.dominant_frequency()
        return ship
    from mjlander.world.ship.turning import TurnHeel
    from mjlander.world.ship.wave_motion import ShipMotion

    check_ship_inputs(sc)
    sea = sc.sea
    response = _response(s.stabilisers, sea, s.response)
    motion = ShipMotion(sea, seeds, response, speeds=var.ship_speed,
                        directions_deg=wave_directions(sc, var))
    i = response.info
    heel = TurnHeel(var.ship_speed, -np.radians(var.ship_turn_rate_deg), i["kg"],
                    i["draught"], i["gm"], response.roll_oscillator)
    ship = SpectralShip(**kw, motion=motion, heel=heel, lever=s.spot)
    ship.freq[:] = 2 * math.pi / sea.peak_period   # what the controller is told: the peak
    return ship


def wave_directions(sc: Scenario, var) -> np.ndarray:
    """Where each simulation's wind sea comes from, nautical deg (nsim,): the sea's
    wave_direction_deg, or with sea.from_wind the true wind's direction (the wind over deck
    of wind.relative_to: ship made true with the ship's velocity at the start)."""
    n = len(var)
    sea, air = sc.sea, sc.air
    if not sea.from_wind or not air.enabled or air.model == "paper":
        return np.full(n, sea.wave_direction_deg)
    if air.relative_to == "earth":
        return np.asarray(var.wind_direction_deg, float).copy()
    # the wind over deck comes from heading + angle off the bow (nautical); its velocity (world
    # x north, y west) is -V (cos b, -sin b), the true wind that plus the ship's
    b = np.radians(var.ship_heading_deg + var.wind_direction_deg)
    h = np.radians(var.ship_heading_deg)
    ax = -var.wind_speed * np.cos(b) + var.ship_speed * np.cos(h)
    ay = var.wind_speed * np.sin(b) - var.ship_speed * np.sin(h)
    calm = np.hypot(ax, ay) < 1e-9       # no true wind: the sea from ahead of the ship
    return np.where(calm, var.ship_heading_deg, np.degrees(np.arctan2(ay, -ax)) % 360.0)


def check_ship_inputs(sc: Scenario) -> None:
    """The ship's data files against the scenario, before work: a recording (ship.motion) is
    readable and lasts the run; a hull database (ship.response, default the frigate's) is
    readable and goes as fast as the ship sails (ship.speed, the top of randomize.ship_speed,
    ship.changes). Each a one-line error naming the key or the file."""
    s = sc.ship
    if s is not None and s.motion is not None:
        rec = _recording(s.motion)
        if sc.simulation.duration > rec.duration + 1e-9:
            raise ConfigError(f"simulation.duration [s]: the recording ship.motion lasts "
                              f"{rec.duration:g} s, got {sc.simulation.duration:g}")
        return
    if s is None or not sc.spectral:
        return
    top = float(_hull(s.response).speed[-1])
    asked = [("ship.speed", s.speed)] + [(f"ship.changes[{i}]", c[1])
                                         for i, c in enumerate(s.changes) if c[1] is not None]
    if sc.randomize is not None and sc.randomize.ship_speed is not None:
        asked.append(("randomize.ship_speed", sc.randomize.ship_speed[1]))
    for key, v in asked:
        if v > top:
            raise ConfigError(f"{key} [m/s]: the ship's response in a spectral sea is "
                              f"tabulated up to {top:g} m/s, got {v:g}")


# the ship's data, read once per process: hull databases and recordings by their path, and
# the response tables solved from them by (fins, sea, path)
_HULLS: dict = {}
_RECORDINGS: dict = {}
_RESPONSES: dict = {}


def _hull(path=None):
    """The hull database at path (default the frigate's), or the imported response table there
    (mjlander.world.ship.response_table), read and checked once per process (by its absolute
    path)."""
    key = None if path is None else Path(path).resolve()
    if key not in _HULLS:
        from mjlander.world.ship.hydrodynamics import HullData
        from mjlander.world.ship.response_table import ResponseTable, is_table

        _HULLS[key] = (ResponseTable.load(path) if path is not None and is_table(path)
                       else HullData(path))
    return _HULLS[key]


def _recording(name: str):
    """The recording ship.motion names, read and checked once per process (by its absolute
    path)."""
    from mjlander.world.ship.recorded import RecordedMotion, resolve

    key = resolve(name).resolve()
    if key not in _RECORDINGS:
        _RECORDINGS[key] = RecordedMotion(name)
    return _RECORDINGS[key]


def _response(stabilisers=None, sea=None, path=None):
    """The frigate's response table linearised in the scenario's sea (its roll damping at the
    sea's roll amplitudes, its fins' gains at their saturation: mjlander.world.ship.rao.in_sea),
    solved once per process for each (fins, sea, hull database: path, default the frigate's)
    (a few seconds; without a sea: the table at ROLL_AMPLITUDE)."""
    key = (stabilisers, sea, None if path is None else Path(path).resolve())
    if key not in _RESPONSES:
        from mjlander.world.ship.rao import ShipResponse, in_sea
        from mjlander.world.ship.response_table import ResponseTable

        hull = _hull(path)
        if isinstance(hull, ResponseTable):      # imported: final, whatever the sea
            if stabilisers is not None:
                raise ConfigError("ship.stabilisers: an imported response table holds its own "
                                  "roll damping; fins need a hydrodynamic database")
            _RESPONSES[key] = hull
        else:
            _RESPONSES[key] = (ShipResponse(hull) if sea is None else
                               in_sea(sea, stabilisers, hull))
    return _RESPONSES[key]


class Deck:
    """The batch's deck: true state and its drive into MuJoCo.

    Args:
      scenario: a scenario with a ship section.
      seeds: per-simulation seeds, (nsim,).
      variation: the per-simulation values (mjlander.sim.variation.Variation).
    """

    def __init__(self, scenario: Scenario, seeds, variation):
        self.ship = ship_from_config(scenario, variation, seeds)
        self.truth = DeckState.empty(len(np.atleast_1d(seeds)))
        self._truth_t: float | None = None

    @property
    def wave_frequency(self) -> np.ndarray:
        """The dominant wave frequency the landing controller is told, rad/s, (nsim,)."""
        return self.ship.freq

    def state(self) -> DeckState:
        """The deck's true state now (self.truth, computed once per ship time)."""
        if self._truth_t != self.ship.t:
            self.ship.state(out=self.truth)
            self._truth_t = self.ship.t
        return self.truth

    def bind(self, plant, qpos: np.ndarray, qvel: np.ndarray, qfrc_applied: np.ndarray,
             active: np.ndarray) -> None:
        """The deck's joints and mass in plant's model (mjlander.vehicle.model.Plant), and the
        batch's arrays it drives: qpos (nsim, nq), qvel and qfrc_applied (nsim, nv), bound to
        MuJoCo, and the loop's active mask (nsim,) (read)."""
        p = plant
        self._qpos, self._qvel, self._qfrc, self._active = qpos, qvel, qfrc_applied, active
        self._mass = float(p.model.body_mass[p.deck])
        self._inertia = np.array(p.model.body_inertia[p.deck], dtype=float)
        self._qpos_adr, self._qvel_adr = p.deck_qpos_adr, p.deck_qvel_adr
        self._joints = p.deck_joints
        self._drive = None

    def drive(self, rows: np.ndarray | None = None) -> None:
        """Write the ship's state now into the deck joints of the active simulations (or of
        rows, a mask (nsim,)), and its acceleration as a force."""
        rows = self._active if rows is None else np.ascontiguousarray(rows, dtype=bool)
        if self._joints == 6:
            args = (self._qpos, self._qvel, self._qfrc, self._qpos_adr, self._qvel_adr,
                    self._mass, self._inertia, self.ship.lever, self.state().rows, rows)
        else:
            args = (self._qpos, self._qvel, self._qfrc, self._qpos_adr, self._qvel_adr,
                    self._mass, self.state().rows, rows)
        if self._drive is None:   # the same arrays every call: one entry point (core.jit)
            fn = _drive_rolling if self._joints == 6 else _drive
            fn(*args)
            self._drive = entry(fn)
        else:
            self._drive(*args)

    def advance(self, dt: float) -> None:
        """Move the ship on by dt s."""
        self.ship.advance(dt)


@kernel
def deck_from_joints(q, qd, a, v, rolling, lever):
    """The landing spot's world position m and velocity m/s, the deck's yaw rad and yaw rate
    rad/s (DeckPose), and its pitch and roll rad and their rates rad/s (DeckAttitude; zeros on
    a flat deck) from rows of MuJoCo's state q (k, nq), qd (k, nv): the deck's joints (at
    qpos[a:], qvel[v:]) as they are at a physics step. A flat deck's slides are the spot; a
    rolling deck's (rolling: six joints) carry the centre of motion plus the unrotated lever
    (m, ship axes), and the spot is the centre plus the rotated one."""
    n = q.shape[0]
    yaw, yaw_rate = q[:, a + 3].copy(), qd[:, v + 3].copy()
    if rolling:
        spot, spot_vel = np.empty((n, 3)), np.empty((n, 3))
        _spot_from_joints(q, qd, a, v, lever, spot, spot_vel)
        att = DeckAttitude(q[:, a + 4].copy(), q[:, a + 5].copy(), qd[:, v + 4].copy(),
                           qd[:, v + 5].copy())
    else:
        spot, spot_vel = q[:, a:a + 3].copy(), qd[:, v:v + 3].copy()
        z = np.zeros(n)
        att = DeckAttitude(z, z, z, z)
    return DeckPose(spot, spot_vel, yaw, yaw_rate), att


@kernel
def _drive(qpos, qvel, qfrc, a, v, mass, deck, active):
    """The deck joints (x, y, z, yaw at qpos[a:a+4], qvel[v:v+4]) of the active simulations
    set to the ship's state deck (DECK_STATE rows), and its acceleration applied as a force
    (gravity compensated)."""
    for i in range(qpos.shape[0]):
        if not active[i]:
            continue
        d = deck[i]
        for j in range(3):
            qpos[i, a + j] = d.pos[j]
            qvel[i, v + j] = d.vel[j]
            qfrc[i, v + j] = mass * d.acc[j]
        qpos[i, a + 3], qvel[i, v + 3], qfrc[i, v + 3] = d.yaw, d.yaw_rate, 0.0


@kernel
def _spot_from_joints(q, qd, a, v, lever, spot, spot_vel):
    """A rolling deck's spot (position m, velocity m/s, (k, 3) into spot, spot_vel) from rows
    of MuJoCo's state: the slides less the unrotated lever are the centre of motion."""
    for i in range(q.shape[0]):
        yaw, pitch, roll = q[i, a + 3], q[i, a + 4], q[i, a + 5]
        rx, ry, rz = rotate_zyx1(yaw, pitch, roll, lever)
        _, _, _, vx, vy, vz = lever_velocity1(yaw, pitch, qd[i, v + 3], qd[i, v + 4],
                                              qd[i, v + 5], rx, ry, rz)
        spot[i, 0] = q[i, a] - lever[0] + rx
        spot[i, 1] = q[i, a + 1] - lever[1] + ry
        spot[i, 2] = q[i, a + 2] - lever[2] + rz
        spot_vel[i, 0] = qd[i, v] + vx
        spot_vel[i, 1] = qd[i, v + 1] + vy
        spot_vel[i, 2] = qd[i, v + 2] + vz


@kernel
def _drive_rolling(qpos, qvel, qfrc, a, v, mass, inertia, lever, deck, active):
    """A rolling deck's six joints (x, y, z, yaw, pitch, roll): the slides carry the centre of
    motion (less its offset from the spot, unrotated: every hinge turns about the centre), the
    hinges the ship's angles; accelerations applied as forces and torques (the deck's mass sits
    at the centre, so slides and hinges do not couple; the inertia is taken diagonal)."""
    for i in range(qpos.shape[0]):
        if not active[i]:
            continue
        d = deck[i]
        for j in range(3):
            qpos[i, a + j] = d.centre[j] + lever[j]
            qvel[i, v + j] = d.centre_vel[j]
            qfrc[i, v + j] = mass * d.centre_acc[j]
        qpos[i, a + 3], qvel[i, v + 3] = d.yaw, d.yaw_rate
        qfrc[i, v + 3] = inertia[2] * d.yaw_acc
        qpos[i, a + 4], qvel[i, v + 4] = d.pitch[0], d.pitch[1]
        qfrc[i, v + 4] = inertia[1] * d.pitch[2]
        qpos[i, a + 5], qvel[i, v + 5] = d.roll[0], d.roll[1]
        qfrc[i, v + 5] = inertia[0] * d.roll[2]

