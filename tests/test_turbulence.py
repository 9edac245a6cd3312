"""Dryden turbulence (mjlander.world.air.turbulence): the kernels' records have the MIL-F-8785C
intensities and spectra, and the scales follow the standard's formulas."""


import numpy as np
import pytest

from mjlander.world.air.turbulence import (
    FT,
    dryden_psd,
    dryden_scales,
    dryden_step,
    log_profile,
    stationary_start,
)


def _welch(x, dt, nseg):
    """One-sided PSD per rad/s (numpy only): Hann-windowed segments, half overlap."""
    step = nseg // 2
    win = np.hanning(nseg)
    scale = dt / (win**2).sum()
    segs = [x[k:k + nseg] for k in range(0, len(x) - nseg + 1, step)]
    p = np.mean([np.abs(np.fft.rfft(win * (s - s.mean())))**2 for s in segs], axis=0) * scale
    p[1:-1] *= 2.0                        # one-sided, per Hz
    f = np.fft.rfftfreq(nseg, dt)
    return 2 * np.pi * f, p / (2 * np.pi)  # per rad/s


def test_scales_follow_mil_f_8785c_low_altitude():
    h = 50.0 * FT
    su, sv, sw, lu, lv, lw = dryden_scales(h, 10.0)
    c = 0.177 + 0.000823 * 50.0
    assert sw == pytest.approx(1.0) and su == pytest.approx(1.0 / c**0.4) and sv == su
    assert lw == pytest.approx(h) and lu == pytest.approx(50.0 / c**1.2 * FT) and lv == lu
    # below 10 ft and above 1000 ft the model's limits hold
    assert dryden_scales(0.5, 10.0) == dryden_scales(10 * FT, 10.0)
    # the log profile: U_ref at h_ref, slower below
    assert log_profile(10.0, 15.0, 10.0, 2e-4) == pytest.approx(15.0)
    assert log_profile(2.0, 15.0, 10.0, 2e-4) < 15.0 * 0.9


def test_simulated_spectra_and_rms_match_the_dryden_model():
    n, dt, steps = 24, 0.02, 60000            # 24 records of 1200 s
    h, V, w20 = 20.0, 15.0, 12.0
    rng = np.random.default_rng(1)
    st = stationary_start(n, rng.standard_normal((n, 5)))
    out = np.empty((n, 3))
    rec = np.empty((steps, n, 3))
    hh, vv, ww = np.full(n, h), np.full(n, V), np.full(n, w20)
    for k in range(steps):
        dryden_step(st, rng.standard_normal((n, 5)), hh, vv, ww, dt, out)
        rec[k] = out
    su, sv, sw, lu, lv, lw = dryden_scales(h, w20)
    rms = np.sqrt((rec**2).mean(axis=(0, 1)))
    print("RMS u, v, w:", rms, "asked", (su, sv, sw))
    assert rms == pytest.approx([su, sv, sw], rel=0.05)
    for c, (sig, L, name) in enumerate(((su, lu, "u"), (sv, lv, "v"), (sw, lw, "w"))):
        w = _welch(rec[:, 0, c], dt, 4096)[0]
        ps = np.mean([_welch(rec[:, i, c], dt, 4096)[1] for i in range(n)], axis=0)
        ref = dryden_psd(w, sig, L, V, name)
        # octave bands from 0.1 to 10 rad/s (below, too few segments; above, the step's hold)
        for lo in (0.1, 0.2, 0.4, 0.8, 1.6, 3.2, 6.4):
            band = (w >= lo) & (w < 2 * lo)
            ratio = ps[band].mean() / ref[band].mean()
            assert ratio == pytest.approx(1.0, abs=0.12), (name, lo, ratio)
