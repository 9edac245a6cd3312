"""The deck measurement (mjlander.tasks.landing.mru): the ship's MRU reports the spot, heading,
roll, pitch and their rates with the configured noise about the truth, nothing on a flat deck's
attitude, and the same draws for the same seed, alone or in a batch."""

import math

import numpy as np
import pytest

from mjlander import config
from mjlander.sim.deck import Deck
from mjlander.sim.variation import draw
from mjlander.tasks.landing.mru import MotionReferenceUnit


def _record(sc, seeds, steps=3000, dt=0.01):
    deck, mru = Deck(sc, seeds, draw(sc, seeds)), MotionReferenceUnit(sc, seeds)
    truth, meas = [], []
    for _ in range(steps):
        d = deck.state().rows
        truth.append(d.copy())
        meas.append(mru.measure(d).copy())
        deck.advance(dt)
    return np.array(truth), np.array(meas)


def test_mru_reports_roll_pitch_and_rates_with_the_configured_noise():
    sc = config.load_scenario("ship_landing_ss6")
    truth, meas = _record(sc, [4])
    dn = sc.ship.deck_noise
    # the deck moves: the measurement follows the truth, with the asked noise per channel
    assert truth["roll"][:, 0, 0].std() > math.radians(0.5)
    for ch, col, std in (("roll", 0, dn.attitude_std_deg), ("pitch", 0, dn.attitude_std_deg),
                         ("roll_rate", 1, dn.attitude_rate_std_deg),
                         ("pitch_rate", 1, dn.attitude_rate_std_deg)):
        err = meas[ch][:, 0] - truth[ch.split("_")[0]][:, 0, col]
        assert abs(err.mean()) < 4 * math.radians(std) / math.sqrt(len(err))
        assert err.std() == pytest.approx(math.radians(std), rel=0.05)
    # heave and heave rate at the spot: the spot's height and vertical speed
    dz = meas["spot"][:, 0, 2] - truth["pos"][:, 0, 2]
    dvz = meas["vel"][:, 0, 2] - truth["vel"][:, 0, 2]
    assert dz.std() == pytest.approx(dn.position_std, rel=0.05)
    assert dvz.std() == pytest.approx(dn.velocity_std, rel=0.05)
    yaw = meas["yaw"][:, 0] - truth["yaw"][:, 0]
    assert yaw.std() == pytest.approx(math.radians(dn.heading_std_deg), rel=0.05)


def test_flat_deck_reports_no_attitude_and_batch_rows_equal_single_runs():
    flat = config.load_scenario("ship_landing")
    _, meas = _record(flat, [1, 2], steps=50)
    for ch in ("roll", "pitch", "roll_rate", "pitch_rate"):
        assert not meas[ch].any()
    sc = config.load_scenario("ship_landing_ss5")
    _, both = _record(sc, [7, 9], steps=200)
    _, alone = _record(sc, [9], steps=200)
    for ch in both.dtype.names:
        assert np.array_equal(both[ch][:, 1], alone[ch][:, 0])
