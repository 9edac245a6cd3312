"""Touchdown analysis from MuJoCo's contact forces, batched.

The feet carry MuJoCo touch sensors (the sum of the normal contact forces that the engine
computes for each foot's contacts, the same numbers mj_contactForce returns). Near the deck the
loop steps one physics step at a time and feeds every step's forces here, so the peak, the impulse
and the first contact are resolved at the physics rate (1 ms).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from mjlander.jit import kernel, max1
from mjlander.rotations import tilt1

DECK_HALF = np.array([12.0, 8.0])     # m, deck box half extents (models/deck.xml)
DECK_CENTER = np.array([-2.0, 0.0])   # m, deck box centre relative to the landing spot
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


@kernel
def held_for(cond, since, i, t):
    """Seconds that cond has held for simulation i at time t, -inf while it does not; since[i]
    keeps when it began (NaN while it does not hold)."""
    if not cond:
        since[i] = np.nan
        return -np.inf
    if not math.isfinite(since[i]):
        since[i] = t
    return t - since[i]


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


@dataclasses.dataclass
class TouchdownMonitor:
    """Per-simulation touchdown figures, updated every physics step near the deck.

    All arrays have a leading nsim axis; NaN until the event happens.
    """

    nsim: int
    weight: float

    def __post_init__(self):
        n = self.nsim
        nan = lambda *s: np.full((n, *s), np.nan)  # noqa: E731
        self.first_contact = nan()        # s
        self.error_deck = nan(2)          # vehicle minus spot, deck frame, m
        self.rel_vel = nan(3)             # vehicle minus deck velocity at the contact point, m/s
        self.deck_vz = nan()              # deck vertical speed at first contact, m/s
        self.tilt = nan()                 # rad
        self.peak_force = np.zeros(n)     # N, over the whole touchdown
        self.first_peak = np.zeros(n)     # N, first impact
        self.impulse = np.zeros(n)        # N s, first impact
        self.in_first = np.zeros(n, bool)
        self.bounces = np.zeros(n, int)
        self.bounce_height = np.zeros(n)  # m, highest rise of the vehicle after first contact
        self.z_contact = nan()            # vehicle height above deck at first contact, m
        self.max_tilt = np.zeros(n)       # rad, after first contact
        self.off_deck = np.zeros(n, bool)
        self.in_contact = np.zeros(n, bool)
        self._lost_since = nan()
        self.settled_at = nan()
        self._calm_since = nan()
        self.grounded_at = nan()          # s, all four feet loaded for GROUNDED_TIME
        self._four_since = nan()
        self.force = np.zeros(n)          # latest total normal force, N
        self.feet = np.zeros(n, int)      # feet in contact

    @property
    def touched(self) -> np.ndarray:
        return np.isfinite(self.first_contact)

    def update(self, ids: np.ndarray, t: float, dt: float, forces: np.ndarray, pos: np.ndarray,
               vel: np.ndarray, quat: np.ndarray, deck_pos: np.ndarray, deck_vel: np.ndarray,
               deck_yaw: np.ndarray, deck_yaw_rate: np.ndarray, settle_speed: float,
               settle_time: float) -> None:
        """Feed one physics step for simulations ids.

        Args:
          ids: simulation indices, (k,).
          t: time, s. dt: the step, s.
          forces: touch sensor readings per foot, N, (k, 4).
          pos, vel, quat: vehicle position m, velocity m/s (world), attitude, (k, 3|4).
          deck_pos, deck_vel: landing spot position m and deck velocity m/s, (k, 3).
          deck_yaw, deck_yaw_rate: rad, rad/s, (k,).
          settle_speed: m/s, settle_time: s, for the settled test.
        """
        _update(np.asarray(ids, np.int64), t, dt, forces, pos, vel, quat, deck_pos, deck_vel,
                deck_yaw, deck_yaw_rate, settle_speed, settle_time, self.weight,
                self.first_contact, self.error_deck, self.rel_vel, self.deck_vz, self.tilt,
                self.peak_force, self.first_peak, self.impulse, self.in_first, self.bounces,
                self.bounce_height, self.z_contact, self.max_tilt, self.off_deck,
                self.in_contact, self._lost_since, self.settled_at, self._calm_since,
                self.grounded_at, self._four_since, self.force, self.feet)


@kernel
def _update(ids, t, dt, forces, pos, vel, quat, deck_pos, deck_vel, deck_yaw, deck_yaw_rate,
            settle_speed, settle_time, weight, first_contact, error_deck, rel_vel, deck_vz,
            tilt_at, peak_force, first_peak, impulse, in_first, bounces, bounce_height,
            z_contact, max_tilt, off_deck, in_contact, lost_since, settled_at, calm_since,
            grounded_at, four_since, force, feet):
    """TouchdownMonitor.update for rows r of the inputs, simulations ids[r]."""
    for r in range(ids.shape[0]):
        i = ids[r]
        total = 0.0
        nfeet = 0
        for j in range(forces.shape[1]):
            total += forces[r, j]
            nfeet += forces[r, j] > 1e-6
        contact = nfeet > 0
        force[i], feet[i] = total, nfeet
        # deck velocity at the vehicle's position (deck turns about the spot)
        rx, ry = pos[r, 0] - deck_pos[r, 0], pos[r, 1] - deck_pos[r, 1]
        w = deck_yaw_rate[r]
        relx = vel[r, 0] - (deck_vel[r, 0] + -w * ry)
        rely = vel[r, 1] - (deck_vel[r, 1] + w * rx)
        relz = vel[r, 2] - (deck_vel[r, 2] + 0.0)
        height = pos[r, 2] - deck_pos[r, 2]
        qt = tilt1(quat[r, 1], quat[r, 2])
        if contact and not math.isfinite(first_contact[i]):
            first_contact[i] = t
            error_deck[i, 0], error_deck[i, 1] = deck_frame1(pos[r, 0], pos[r, 1],
                                                             deck_pos[r, 0], deck_pos[r, 1],
                                                             deck_yaw[r])
            rel_vel[i, 0], rel_vel[i, 1], rel_vel[i, 2] = relx, rely, relz
            deck_vz[i] = deck_vel[r, 2]
            tilt_at[i] = qt
            z_contact[i] = height
            in_first[i] = True
        touched = math.isfinite(first_contact[i])
        # first impact: from first contact until the force falls back below the weight after
        # exceeding it, a bounce, or FIRST_IMPACT s
        if in_first[i]:
            impulse[i] += total * dt
            first_peak[i] = max1(first_peak[i], total)
            if (total < weight and first_peak[i] > weight) or \
                    t - first_contact[i] >= FIRST_IMPACT:
                in_first[i] = False
        if not touched:
            continue
        peak_force[i] = max1(peak_force[i], total)
        # tilt while standing on the deck (a vehicle in the air after a bounce is not tipping)
        if contact:
            max_tilt[i] = max1(max_tilt[i], qt)
        bounce_height[i] = max1(bounce_height[i], height - z_contact[i])
        # bounces: contact lost for CONTACT_LOST s after first contact
        was = in_contact[i]
        if not contact and was:
            lost_since[i] = t
        back = contact and not was
        if contact:
            in_contact[i] = True
        gone = not contact and math.isfinite(lost_since[i]) and \
            t - lost_since[i] >= CONTACT_LOST
        if gone:
            bounces[i] += 1
            in_first[i] = False
            in_contact[i] = False
        if gone or back:
            lost_since[i] = np.nan
        # off the deck: outside the box, or fallen below its surface
        x, y = deck_frame1(pos[r, 0], pos[r, 1], deck_pos[r, 0], deck_pos[r, 1], deck_yaw[r])
        if abs(x - DECK_CENTER[0]) > DECK_HALF[0] or abs(y - DECK_CENTER[1]) > DECK_HALF[1] \
                or height < -1.0:
            off_deck[i] = True
        # grounded: all four feet loaded for GROUNDED_TIME (the deck lock may engage)
        four = nfeet == 4
        if held_for(four, four_since, i, t) >= GROUNDED_TIME and \
                not math.isfinite(grounded_at[i]):
            grounded_at[i] = t
        # settled: all four feet loaded and slow relative to the deck for settle_time
        calm = four and math.sqrt(relx * relx + rely * rely + relz * relz) < settle_speed
        if held_for(calm, calm_since, i, t) >= settle_time and not math.isfinite(settled_at[i]):
            settled_at[i] = t
