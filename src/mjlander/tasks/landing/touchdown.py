"""Touchdown analysis from MuJoCo's contact forces, batched.

The feet carry MuJoCo touch sensors (the sum of the normal contact forces that the engine
computes for each foot's contacts, the same numbers mj_contactForce returns). Near the deck the
loop steps one physics step at a time and feeds every step's forces here, so the peak, the impulse
and the first contact are resolved at the physics rate (1 ms).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from mjlander.core.geometry import lever_velocity1, rotate_zyx1, tilt1
from mjlander.core.jit import held_since, kernel, layout, max1
from mjlander.sim.deck import DeckAttitude, DeckPose

CONTACT_LOST = 0.005                  # s without force that counts as a bounce
FIRST_IMPACT = 1.0                    # s, longest first impact
GROUNDED_TIME = 0.2                   # s on all four feet before the deck lock may engage


def elapsed(since: np.ndarray, t: float) -> np.ndarray:
    """Seconds from each `since` (s) to t; 0 where `since` is NaN (the event has not begun)."""
    return t - np.where(np.isfinite(since), since, t)


@kernel
def elapsed1(since, t):
    """elapsed for one simulation: seconds from since to t, 0 while since is NaN."""
    return t - since if math.isfinite(since) else 0.0


def deck_frame(pos: np.ndarray, spot: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """Horizontal world offsets pos - spot expressed in the deck frame (x along the bow), (nsim, 2)."""
    out = np.empty((len(pos), 2))
    _deck_frame(np.asarray(pos, dtype=float), np.asarray(spot, dtype=float),
                np.asarray(yaw, dtype=float), out)
    return out


@kernel
def _deck_frame(pos, spot, yaw, out):
    for i in range(pos.shape[0]):
        out[i, 0], out[i, 1] = deck_frame1(pos[i, 0], pos[i, 1], spot[i, 0], spot[i, 1], yaw[i])


@kernel
def deck_frame1(px, py, sx, sy, yaw):
    """(x, y) of the world point (px, py) in the deck frame at the spot (sx, sy), yaw rad."""
    dx, dy = px - sx, py - sy
    c, s = math.cos(yaw), math.sin(yaw)
    return c * dx + s * dy, -s * dx + c * dy


OFF_DECK_DEPTH = 1.0                 # m below the deck's surface that counts as off the deck

# the monitor's per-simulation figures (TouchdownMonitor.state); NaN until the event happens
MONITOR_STATE = layout(
    ("first_contact", "f8"),     # s
    ("error_deck", "f8", (2,)),  # vehicle minus spot at first contact, deck frame, m
    ("rel_vel", "f8", (3,)),     # vehicle minus deck velocity at the contact point, m/s
    ("deck_vz", "f8"),           # deck vertical speed at first contact, m/s
    ("tilt", "f8"),              # at first contact, rad
    ("peak_force", "f8"),        # N, over the whole touchdown
    ("first_peak", "f8"),        # N, first impact
    ("impulse", "f8"),           # N s, first impact
    ("in_first", "?"),           # within the first impact
    ("bounces", "i8"),
    ("bounce_height", "f8"),     # m, highest rise of the vehicle after first contact
    ("z_contact", "f8"),         # vehicle height above the deck at first contact, m
    ("max_tilt", "f8"),          # rad, after first contact, while on the deck
    ("off_deck", "?"),
    ("in_contact", "?"),
    ("lost_since", "f8"),        # s, contact lost since
    ("settled_at", "f8"),        # s
    ("calm_since", "f8"),        # s
    ("grounded_at", "f8"),       # s, all four feet loaded for GROUNDED_TIME
    ("four_since", "f8"),        # s
    ("force", "f8"),             # latest total normal force, N
    ("feet", "i8"),              # feet in contact
    # in the deck's frame (DeckAttitude; on a flat deck its yaw frame): at first contact the
    # deck's roll and pitch, rad, the vehicle's speed toward the deck along its normal and
    # across its plane, m/s; each foot's place in the order of first contacts (1 first, 0 never);
    # the largest single-leg force, N; the vehicle's tilt from the deck's normal while on it,
    # rad; how far it moved in the deck's plane after all four feet were down, m
    ("deck_roll", "f8"),
    ("deck_pitch", "f8"),
    ("sink_normal", "f8"),
    ("plane_speed", "f8"),
    ("foot_order", "i8", (4,)),
    ("feet_down", "i8"),         # feet that have touched so far
    ("leg_peak", "f8"),
    ("max_tilt_deck", "f8"),
    ("four_xy", "f8", (2,)),     # deck-plane position when all four feet were first down, m
    ("slide", "f8"),
)
_NAN = ("first_contact", "error_deck", "rel_vel", "deck_vz", "tilt", "z_contact", "lost_since",
        "settled_at", "calm_since", "grounded_at", "four_since", "deck_roll", "deck_pitch",
        "sink_normal", "plane_speed", "four_xy")

MONITOR_PARAMS = layout(
    ("weight", "f8"),            # N
    ("settle_speed", "f8"),      # m/s, slow enough relative to the deck to count as settled
    ("settle_time", "f8"),       # s, for that long on all four feet
    ("deck_center", "f8", (2,)),  # m, the deck box's centre from the landing spot, deck frame
    ("deck_half", "f8", (2,)),   # m, its half extents
)


class Body(NamedTuple):
    """Rows of a body's state, (k, ...): pos m (world), vel m/s (world), quat (w, x, y, z)."""

    pos: np.ndarray
    vel: np.ndarray
    quat: np.ndarray


class TouchdownMonitor:
    """Per-simulation touchdown figures, updated every physics step near the deck.

    Each figure is a view of a field of MONITOR_STATE (``mon.first_contact``, (nsim,)).

    Args:
      nsim: simulations.
      weight: the vehicle's weight, N.
      deck_center, deck_half: the deck box's centre from the landing spot and its half extents,
        m, deck frame (x along the bow).
      settle_speed: m/s, settle_time: s, for the settled test.
    """

    def __init__(self, nsim: int, weight: float, *, deck_center, deck_half, settle_speed: float,
                 settle_time: float):
        self.nsim, self.weight = nsim, weight
        self.prm = np.zeros(1, MONITOR_PARAMS)
        p = self.prm[0]
        p["weight"], p["settle_speed"], p["settle_time"] = weight, settle_speed, settle_time
        p["deck_center"], p["deck_half"] = deck_center, deck_half
        self.state = np.zeros(nsim, MONITOR_STATE)
        for name in _NAN:
            self.state[name] = np.nan
        for name in MONITOR_STATE.names:
            setattr(self, name, self.state[name])

    @classmethod
    def of(cls, plant, nsim: int, mass: float, landing) -> TouchdownMonitor:
        """The monitor for plant's deck and a vehicle of mass kg; landing: its Landing config."""
        from mjlander.vehicle.model import gravity

        m = plant.model
        g = plant.deck_geom
        # the deck box's geom sits in the deck body, whose origin is the landing spot
        return cls(nsim, mass * gravity(m), deck_center=m.geom_pos[g, :2].copy(),
                   deck_half=m.geom_size[g, :2].copy(), settle_speed=landing.settle_speed,
                   settle_time=landing.settle_time)

    @property
    def touched(self) -> np.ndarray:
        return np.isfinite(self.first_contact)

    def update(self, ids: np.ndarray, t: float, dt: float, forces: np.ndarray, vehicle: Body,
               deck: DeckPose, attitude: DeckAttitude) -> None:
        """Feed one physics step of dt s ending at t s for simulations ids (k,): the touch
        sensors' readings per foot, N, (k, 4), the vehicle's and the deck's state rows."""
        ids = np.asarray(ids, np.int64)
        _update(ids, t, dt, forces, vehicle, deck, attitude, self.prm, self.state)
        _update_deck_frame(ids, forces, vehicle, deck, attitude, self.state)


@kernel
def _update(ids, t, dt, forces, vehicle, deck, att, params, state):
    """TouchdownMonitor.update for rows r of the inputs, simulations ids[r]."""
    const = params[0]
    weight = const.weight
    for r in range(ids.shape[0]):
        m = state[ids[r]]
        total = 0.0
        nfeet = 0
        for j in range(forces.shape[1]):
            total += forces[r, j]
            nfeet += forces[r, j] > 1e-6
        contact = nfeet > 0
        m.force, m.feet = total, nfeet
        # the deck's velocity at the vehicle's position (it turns about the spot: yaw, and on
        # a rolling deck pitch and roll; on a flat deck the same numbers as yaw alone)
        px, py, pz = vehicle.pos[r, 0], vehicle.pos[r, 1], vehicle.pos[r, 2]
        height = pz - deck.pos[r, 2]
        rx, ry = px - deck.pos[r, 0], py - deck.pos[r, 1]
        _, _, _, ux, uy, uz = lever_velocity1(deck.yaw[r], att.pitch[r], deck.yaw_rate[r],
                                              att.pitch_rate[r], att.roll_rate[r], rx, ry,
                                              height)
        relx = vehicle.vel[r, 0] - (deck.vel[r, 0] + ux)
        rely = vehicle.vel[r, 1] - (deck.vel[r, 1] + uy)
        relz = vehicle.vel[r, 2] - (deck.vel[r, 2] + uz)
        qt = tilt1(vehicle.quat[r, 1], vehicle.quat[r, 2])
        if contact and not math.isfinite(m.first_contact):
            m.first_contact = t
            m.error_deck[0], m.error_deck[1] = deck_frame1(px, py, deck.pos[r, 0],
                                                           deck.pos[r, 1], deck.yaw[r])
            m.rel_vel[0], m.rel_vel[1], m.rel_vel[2] = relx, rely, relz
            m.deck_vz = deck.vel[r, 2]
            m.tilt = qt
            m.z_contact = height
            m.in_first = True
        touched = math.isfinite(m.first_contact)
        # first impact: from first contact until the force falls back below the weight after
        # exceeding it, a bounce, or FIRST_IMPACT s
        if m.in_first:
            m.impulse += total * dt
            m.first_peak = max1(m.first_peak, total)
            if (total < weight and m.first_peak > weight) or \
                    t - m.first_contact >= FIRST_IMPACT:
                m.in_first = False
        if not touched:
            continue
        m.peak_force = max1(m.peak_force, total)
        # tilt while standing on the deck (a vehicle in the air after a bounce is not tipping)
        if contact:
            m.max_tilt = max1(m.max_tilt, qt)
        m.bounce_height = max1(m.bounce_height, height - m.z_contact)
        # bounces: contact lost for CONTACT_LOST s after first contact
        was = m.in_contact
        if not contact and was:
            m.lost_since = t
        back = contact and not was
        if contact:
            m.in_contact = True
        gone = not contact and math.isfinite(m.lost_since) and t - m.lost_since >= CONTACT_LOST
        if gone:
            m.bounces += 1
            m.in_first = False
            m.in_contact = False
        if gone or back:
            m.lost_since = np.nan
        # off the deck: outside the box, or fallen below its surface
        x, y = deck_frame1(px, py, deck.pos[r, 0], deck.pos[r, 1], deck.yaw[r])
        if abs(x - const.deck_center[0]) > const.deck_half[0] or \
                abs(y - const.deck_center[1]) > const.deck_half[1] or height < -OFF_DECK_DEPTH:
            m.off_deck = True
        # grounded: all four feet loaded for GROUNDED_TIME (the deck lock may engage)
        four = nfeet == 4
        held, m.four_since = held_since(four, m.four_since, t)
        if held >= GROUNDED_TIME and not math.isfinite(m.grounded_at):
            m.grounded_at = t
        # settled: all four feet loaded and slow relative to the deck for settle_time
        calm = four and math.sqrt(relx * relx + rely * rely + relz * relz) < const.settle_speed
        held, m.calm_since = held_since(calm, m.calm_since, t)
        if held >= const.settle_time and not math.isfinite(m.settled_at):
            m.settled_at = t


@kernel
def _update_deck_frame(ids, forces, vehicle, deck, att, state):
    """The deck-frame figures of MONITOR_STATE for rows r of the inputs, simulations ids[r]
    (after _update has marked the first contact): the deck's normal and angular velocity from
    its yaw, pitch and roll joints, the vehicle's velocity relative to the deck's point under
    it, each foot's first contact, the largest leg force, the tilt from the normal and the
    slide in the deck's plane."""
    for r in range(ids.shape[0]):
        m = state[ids[r]]
        if not math.isfinite(m.first_contact):
            continue
        yaw, pitch, roll = deck.yaw[r], att.pitch[r], att.roll[r]
        ex, ey, ez = rotate_zyx1(yaw, pitch, roll, _E[0])
        fx, fy, fz = rotate_zyx1(yaw, pitch, roll, _E[1])
        nx, ny, nz = rotate_zyx1(yaw, pitch, roll, _E[2])
        dx = vehicle.pos[r, 0] - deck.pos[r, 0]
        dy = vehicle.pos[r, 1] - deck.pos[r, 1]
        dz = vehicle.pos[r, 2] - deck.pos[r, 2]
        _, _, _, ux, uy, uz = lever_velocity1(yaw, pitch, deck.yaw_rate[r], att.pitch_rate[r],
                                              att.roll_rate[r], dx, dy, dz)
        rx = vehicle.vel[r, 0] - (deck.vel[r, 0] + ux)
        ry = vehicle.vel[r, 1] - (deck.vel[r, 1] + uy)
        rz = vehicle.vel[r, 2] - (deck.vel[r, 2] + uz)
        rn = rx * nx + ry * ny + rz * nz
        if not math.isfinite(m.deck_roll):
            m.deck_roll, m.deck_pitch = roll, pitch
            m.sink_normal = -rn
            px, py, pz = rx - rn * nx, ry - rn * ny, rz - rn * nz
            m.plane_speed = math.sqrt(px * px + py * py + pz * pz)
        for j in range(forces.shape[1]):
            if forces[r, j] > 1e-6 and m.foot_order[j] == 0:
                m.feet_down += 1
                m.foot_order[j] = m.feet_down
            m.leg_peak = max1(m.leg_peak, forces[r, j])
        contact = m.feet > 0
        if contact:
            # the vehicle's z axis against the deck's normal
            qw, qx, qy, qz = (vehicle.quat[r, 0], vehicle.quat[r, 1], vehicle.quat[r, 2],
                              vehicle.quat[r, 3])
            bx = 2.0 * (qx * qz + qw * qy)
            by = 2.0 * (qy * qz - qw * qx)
            bz = 1.0 - 2.0 * (qx * qx + qy * qy)
            c = min(1.0, max(-1.0, bx * nx + by * ny + bz * nz))
            m.max_tilt_deck = max1(m.max_tilt_deck, math.acos(c))
        x = dx * ex + dy * ey + dz * ez
        y = dx * fx + dy * fy + dz * fz
        if m.feet == 4 and not math.isfinite(m.four_xy[0]):
            m.four_xy[0], m.four_xy[1] = x, y
        if math.isfinite(m.four_xy[0]):
            m.slide = max1(m.slide, math.hypot(x - m.four_xy[0], y - m.four_xy[1]))


# the deck's axes in its own frame: bow, port, up
_E = np.eye(3)
