"""The irregular sea (mjlander.world.sea.waves) against first principles: the spectra's moments, a
30-min synthesized record's significant height and Welch spectrum, no repeat inside an hour, the
spreading function's normalisation, the encounter frequency, seeds."""

import math

import numpy as np
import pytest

from mjlander import config
from mjlander.world.sea.waves import (
    G,
    SeaComponents,
    encounter_frequency,
    jonswap,
    pierson_moskowitz,
    spectrum,
    spreading_weights,
)

W = np.linspace(1e-3, 8.0, 400_001)


def m0(s):
    return np.trapezoid(s, W)


def test_pierson_moskowitz_and_jonswap_give_the_asked_significant_height():
    for hs, tp in config.SEA_STATES.values():
        assert 4 * math.sqrt(m0(pierson_moskowitz(W, hs, tp))) == pytest.approx(hs, rel=1e-4)
        # DNV's A_gamma normalisation is good to about 1 % for gamma = 3.3
        assert 4 * math.sqrt(m0(jonswap(W, hs, tp, 3.3))) == pytest.approx(hs, rel=0.01)
        s = jonswap(W, hs, tp, 3.3)
        assert W[np.argmax(s)] == pytest.approx(2 * math.pi / tp, rel=1e-3)   # peak at 2 pi / Tp


def test_jonswap_with_gamma_1_is_pierson_moskowitz():
    np.testing.assert_allclose(jonswap(W, 2.0, 9.0, 1.0), pierson_moskowitz(W, 2.0, 9.0))


def _record(sea, seeds, duration, dt, speed=0.0, heading_deg=0.0):
    c = SeaComponents(sea, seeds)
    t = np.arange(0.0, duration, dt)
    h = math.radians(heading_deg)
    x, y = speed * t * math.cos(h), -speed * t * math.sin(h)
    return t, np.array([c.elevation(tt, xx, yy) for tt, xx, yy in zip(t, x, y)])


def _welch(x, dt, seg):
    """One-sided PSD by Welch's method (Hann window, 50 % overlap), per rad/s."""
    n = int(seg / dt)
    win = np.hanning(n)
    scale = dt / (win**2).sum()
    segs = [x[i:i + n] for i in range(0, len(x) - n + 1, n // 2)]
    p = np.mean([np.abs(np.fft.rfft(win * (s - s.mean()))) ** 2 for s in segs], axis=0) * scale
    p[1:-1] *= 2
    f = np.fft.rfftfreq(n, dt)
    return 2 * math.pi * f, p / (2 * math.pi)


@pytest.mark.parametrize("state", [4, 6])
def test_a_30_min_record_has_the_asked_hs_and_follows_the_spectrum(state):
    sea = config.Sea(sea_state=state)
    hs, tp = config.SEA_STATES[state]
    t, eta = _record(sea, range(5), 1800.0, 0.5)
    hs_rec = 4 * eta.std(axis=0)
    assert np.all(np.abs(hs_rec / hs - 1) < 0.05), hs_rec
    # Welch, averaged over the five records, in bands about the peak
    w, p = _welch(eta[:, 0], 0.5, 300.0)
    p = np.mean([_welch(eta[:, i], 0.5, 300.0)[1] for i in range(5)], axis=0)
    wp = 2 * math.pi / tp
    for lo, hi in ((0.7, 0.9), (0.9, 1.15), (1.15, 1.6), (1.6, 2.5)):
        band = (w >= lo * wp) & (w < hi * wp)
        fine = (W >= lo * wp) & (W < hi * wp)
        got = p[band].sum() * (w[1] - w[0])
        want = np.trapezoid(spectrum(sea, W[fine]), W[fine])
        assert got == pytest.approx(want, rel=0.2), (lo, hi)


def test_the_record_does_not_repeat_inside_an_hour():
    sea = config.Sea(sea_state=5)
    c = SeaComponents(sea, [2])
    t = np.arange(0.0, 7200.0, 1.0)

    def worst_correlation():   # the record's highest autocorrelation at lags of 2 min to 1 h
        x = np.array([c.elevation(tt, 0.0, 0.0)[0] for tt in t])
        x -= x.mean()
        f = np.fft.rfft(x, 2 * len(x))
        ac = np.fft.irfft(f * np.conj(f))[:len(x)]
        ac /= ac[0]
        return ac[(t >= 120.0) & (t <= 3600.0)].max()

    ours = worst_correlation()
    # the same components at their bins' centres repeat every 2 pi / d_omega (259 s here)
    wp = 2 * math.pi / 9.7
    lo, hi = 0.5 * wp, 5.0 * wp
    dw = (hi - lo) / 120
    c.omega[0] = lo + dw * (np.arange(120) + 0.5)
    c.amplitude = np.sqrt(2 * spectrum(sea, c.omega) * dw)
    c.kx, c.ky = c.omega**2 / G, 0.0 * c.omega
    assert worst_correlation() > 0.9 and ours < 0.5


def test_cos_2s_spreading_is_normalised_and_narrows_with_s():
    th = np.linspace(-math.pi, math.pi, 200_001)
    for s in (1.0, 5.0, 15.0):
        c = math.gamma(s + 1) / (2 * math.sqrt(math.pi) * math.gamma(s + 0.5))
        assert np.trapezoid(c * np.cos(th / 2) ** (2 * s), th) == pytest.approx(1.0, rel=1e-6)
    spread = []
    for s in (2.0, 10.0, 40.0):
        off, w = spreading_weights(s, 35)
        assert w.sum() == pytest.approx(1.0) and np.allclose(w, w[::-1])
        spread.append(math.sqrt((w * off**2).sum()))
    assert spread[0] > spread[1] > spread[2]
    assert spreading_weights(0.0, 9)[1].tolist() == [1.0]     # long-crested: one band


def test_a_ship_in_head_seas_meets_the_waves_at_the_encounter_frequency():
    # a long-crested sea from the north; the ship steams north (into it) at 10 m/s
    sea = config.Sea(hs=2.0, tp=10.0, wave_direction_deg=0.0)
    t, eta = _record(sea, [0], 3600.0, 0.25, speed=10.0, heading_deg=0.0)
    w, p = _welch(eta[:, 0], 0.25, 600.0)
    peak = w[np.argmax(p)]
    wp = 2 * math.pi / 10.0
    assert peak == pytest.approx(float(encounter_frequency(wp, 10.0, math.pi)), rel=0.08)
    assert encounter_frequency(0.5, 15.0, math.pi) == pytest.approx(0.5 + 0.25 * 15.0 / G)
    assert encounter_frequency(0.5, 15.0, math.pi / 2) == pytest.approx(0.5)


def test_each_simulation_draws_its_sea_from_its_own_seed():
    sea = config.Sea(sea_state=6, spreading=10.0)
    alone, batch = SeaComponents(sea, [5]), SeaComponents(sea, [3, 5, 7])
    for k in ("omega", "phase", "amplitude", "kx", "ky"):
        assert np.array_equal(getattr(alone, k)[0], getattr(batch, k)[1]), k
    assert not np.array_equal(batch.phase[0], batch.phase[1])
    assert alone.omega.shape == (1, 9 * 120)
    # frequencies inside their bins: one per bin, every bin filled, in each direction band
    wp = 2 * math.pi / 12.4
    edges = np.linspace(0.5 * wp, 5.0 * wp, 121)
    for band in alone.omega[0].reshape(9, 120):
        assert np.all((band >= edges[:-1]) & (band < edges[1:]))


def test_the_sea_section_names_its_keys():
    assert config.Sea(sea_state=3).significant_height == 0.88
    with pytest.raises(config.ConfigError, match=r"sea_state: must be 3, 4, 5, 6 or 7"):
        config.from_dict(config.Sea, {"sea_state": 9}, "ship.sea.")
    with pytest.raises(config.ConfigError, match=r"ship.sea.hs \[m\]: must be > 0"):
        config.from_dict(config.Sea, {"hs": -1.0}, "ship.sea.")
