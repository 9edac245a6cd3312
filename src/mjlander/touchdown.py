"""Touchdown analysis from MuJoCo's contact forces, batched.

The feet carry MuJoCo touch sensors (the sum of the normal contact forces that the engine
computes for each foot's contacts, the same numbers mj_contactForce returns). Near the deck the
loop steps one physics step at a time and feeds every step's forces here, so the peak, the impulse
and the first contact are resolved at the physics rate (1 ms).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from mjlander.rotations import rownorm, tilt

DECK_HALF = np.array([12.0, 8.0])     # m, deck box half extents (models/deck.xml)
DECK_CENTER = np.array([-2.0, 0.0])   # m, deck box centre relative to the landing spot
CONTACT_LOST = 0.005                  # s without force that counts as a bounce
FIRST_IMPACT = 1.0                    # s, longest first impact
GROUNDED_TIME = 0.2                   # s on all four feet before the deck lock may engage


def elapsed(since: np.ndarray, t: float) -> np.ndarray:
    """Seconds from each `since` (s) to t; 0 where `since` is NaN (the event has not begun)."""
    return t - np.where(np.isfinite(since), since, t)


def deck_frame(pos: np.ndarray, spot: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """Horizontal world offsets pos - spot expressed in the deck frame (x along the bow), (nsim, 2)."""
    d = pos[:, :2] - spot[:, :2]
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)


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
        total = forces.sum(axis=1)
        feet = (forces > 1e-6).sum(axis=1)
        contact = feet > 0
        self.force[ids] = total
        self.feet[ids] = feet
        # deck velocity at the vehicle's position (deck turns about the spot)
        r = pos - deck_pos
        v_deck = deck_vel + np.stack([-deck_yaw_rate * r[:, 1], deck_yaw_rate * r[:, 0],
                                      np.zeros(len(ids))], axis=1)
        rel = vel - v_deck
        height = pos[:, 2] - deck_pos[:, 2]
        new = contact & ~np.isfinite(self.first_contact[ids])
        if new.any():
            i = ids[new]
            self.first_contact[i] = t
            self.error_deck[i] = deck_frame(pos[new], deck_pos[new], deck_yaw[new])
            self.rel_vel[i] = rel[new]
            self.deck_vz[i] = deck_vel[new, 2]
            self.tilt[i] = tilt(quat[new])
            self.z_contact[i] = height[new]
            self.in_first[i] = True
        touched = np.isfinite(self.first_contact[ids])
        # first impact: from first contact until the force falls back below the weight after
        # its peak, or contact is lost
        first = self.in_first[ids]
        if first.any():
            i = ids[first]
            self.impulse[i] += total[first] * dt
            self.first_peak[i] = np.maximum(self.first_peak[i], total[first])
            # ends when the force falls back below the weight after exceeding it, at a bounce,
            # or after FIRST_IMPACT s
            done = ((total[first] < self.weight) & (self.first_peak[i] > self.weight)) | \
                (t - self.first_contact[i] >= FIRST_IMPACT)
            self.in_first[i[done]] = False
        if touched.any():
            i = ids[touched]
            self.peak_force[i] = np.maximum(self.peak_force[i], total[touched])
            # tilt while standing on the deck (a vehicle in the air after a bounce is not tipping)
            self.max_tilt[i] = np.where(contact[touched],
                                        np.maximum(self.max_tilt[i], tilt(quat[touched])),
                                        self.max_tilt[i])
            self.bounce_height[i] = np.maximum(self.bounce_height[i],
                                               height[touched] - self.z_contact[i])
            # bounces: contact lost for CONTACT_LOST s after first contact
            lost = touched & ~contact
            was = self.in_contact[ids]
            start_lost = lost & was
            self._lost_since[ids[start_lost]] = t
            back = touched & contact & ~was
            self.in_contact[ids[touched & contact]] = True
            gone = lost & np.isfinite(self._lost_since[ids]) & \
                (elapsed(self._lost_since[ids], t) >= CONTACT_LOST)
            self.bounces[ids[gone]] += 1
            self.in_first[ids[gone]] = False
            self.in_contact[ids[gone]] = False
            self._lost_since[ids[gone | back]] = np.nan
            # off the deck: outside the box, or fallen below its surface
            xy = deck_frame(pos, deck_pos, deck_yaw) - DECK_CENTER
            off = (np.abs(xy) > DECK_HALF).any(axis=1) | (height < -1.0)
            self.off_deck[ids[touched & off]] = True
            # grounded: all four feet loaded for GROUNDED_TIME (the deck lock may engage)
            four = touched & (feet == 4)
            fs = self._four_since[ids]
            fs = np.where(four, np.where(np.isfinite(fs), fs, t), np.nan)
            self._four_since[ids] = fs
            gr = four & (elapsed(fs, t) >= GROUNDED_TIME) & \
                ~np.isfinite(self.grounded_at[ids])
            self.grounded_at[ids[gr]] = t
            # settled: all four feet loaded and slow relative to the deck for settle_time
            calm = touched & (feet == 4) & (rownorm(rel) < settle_speed)
            cs = self._calm_since[ids]
            cs = np.where(calm, np.where(np.isfinite(cs), cs, t), np.nan)
            self._calm_since[ids] = cs
            ok = calm & (elapsed(cs, t) >= settle_time) & \
                ~np.isfinite(self.settled_at[ids])
            self.settled_at[ids[ok]] = t
