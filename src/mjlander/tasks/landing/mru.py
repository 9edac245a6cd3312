"""What the landing controller measures of the deck: the ship's motion reference unit (MRU),
sent over the datalink with noise.

Per control step and simulation (MEASUREMENT): the landing spot's position and velocity (its
height and vertical speed are the heave and heave rate at the spot), the ship's heading and, on
a rolling deck, roll, pitch and their rates; each channel with its own Gaussian noise
(ship.deck_noise). Nothing about the future: the deck-motion predictor (landing.predictor) works
from this history alone. The deck's acceleration rides along without noise: it is the ship's
own navigation solution, fed forward to the horizontal tracking as in the paper.

The spot's and heading's draws come from the stream "deck_noise" (7 per step, as always), the
attitude's from "mru_noise" (4 per step, drawn only on a rolling deck), so adding the attitude
channels left every flat-deck run unchanged.
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Scenario
from mjlander.core.jit import kernel, layout
from mjlander.core.rng import BlockStream

# spot position (3), velocity (3), heading; and roll, pitch, roll rate, pitch rate
SPOT_CHANNELS = 7
ATTITUDE_CHANNELS = 4

MEASUREMENT = layout(
    ("spot", "f8", (3,)),     # m, the landing spot's position (world)
    ("vel", "f8", (3,)),      # m/s, its velocity
    ("yaw", "f8"),            # rad, the ship's heading (ENU yaw)
    ("roll", "f8"),           # rad, port up (0 on a flat deck)
    ("pitch", "f8"),          # rad, bow down
    ("roll_rate", "f8"),      # rad/s
    ("pitch_rate", "f8"),     # rad/s
    ("acc", "f8", (3,)),      # m/s^2, the spot's acceleration (the ship's navigation, no noise)
)


def spot_std(sc: Scenario) -> np.ndarray:
    """The spot channels' noise: position m (3), velocity m/s (3), heading rad."""
    dn = sc.ship.deck_noise
    return np.array([dn.position_std] * 3 + [dn.velocity_std] * 3
                    + [math.radians(dn.heading_std_deg)])


def attitude_std(sc: Scenario) -> np.ndarray:
    """The attitude channels' noise: roll, pitch rad, their rates rad/s."""
    dn = sc.ship.deck_noise
    a, r = math.radians(dn.attitude_std_deg), math.radians(dn.attitude_rate_std_deg)
    return np.array([a, a, r, r])


class MotionReferenceUnit:
    """The batch's deck measurements: noise streams and the MEASUREMENT rows they fill.

    Args:
      scenario: a scenario with a ship section.
      seeds: per-simulation seeds, (nsim,).
    """

    def __init__(self, scenario: Scenario, seeds):
        seeds = np.atleast_1d(seeds)
        self.rolls = scenario.rolls
        self.spot_noise = BlockStream(seeds, "deck_noise", SPOT_CHANNELS)
        self.attitude_noise = (BlockStream(seeds, "mru_noise", ATTITUDE_CHANNELS)
                               if self.rolls else None)
        self._still = np.zeros((len(seeds), ATTITUDE_CHANNELS))   # a flat deck: no draws
        self.spot_std, self.attitude_std = spot_std(scenario), attitude_std(scenario)
        self.rows = np.zeros(len(seeds), MEASUREMENT)

    def draws(self) -> tuple[np.ndarray, np.ndarray]:
        """This control step's standard normal draws: the spot's and heading's (nsim, 7), the
        attitude's (nsim, 4; zeros on a flat deck, which draws none)."""
        att = self.attitude_noise.next() if self.rolls else self._still
        return self.spot_noise.next(), att

    def measure(self, deck: np.ndarray) -> np.ndarray:
        """This control step's measurement of the true deck (DECK_STATE rows): MEASUREMENT rows
        (self.rows, overwritten). ShipLanding makes it inside its fused setpoint_step
        (landing.step) from the same draws."""
        spot, att = self.draws()
        _measure(deck, spot, self.spot_std, att, self.attitude_std, self.rows)
        return self.rows


@kernel
def _measure(deck, noise, std, att_noise, att_std, out):
    """Every simulation's measurement (out, MEASUREMENT rows) of the true deck (DECK_STATE
    rows): truth plus standard normal draws noise (nsim, 7), att_noise (nsim, 4) times their
    channels' std."""
    for i in range(deck.shape[0]):
        d, o = deck[i], out[i]
        for j in range(3):
            o.spot[j] = d.pos[j] + noise[i, j] * std[j]
            o.vel[j] = d.vel[j] + noise[i, 3 + j] * std[3 + j]
            o.acc[j] = d.acc[j]
        o.yaw = d.yaw + noise[i, 6] * std[6]
        o.roll = d.roll[0] + att_noise[i, 0] * att_std[0]
        o.pitch = d.pitch[0] + att_noise[i, 1] * att_std[1]
        o.roll_rate = d.roll[1] + att_noise[i, 2] * att_std[2]
        o.pitch_rate = d.pitch[1] + att_noise[i, 3] * att_std[3]
