"""How far ahead the deck-motion predictor sees: its error against the true deck motion at
1, 2, 4 and 8 s, per sea state, beside the paper's sinusoid estimator's.

The ship sails its scenario's track in its scenario's sea; the MRU (landing.mru) measures the
deck with its noise; the predictor (landing.predictor) is fed every control step exactly as in a
landing. At every sample after the first fit the forecast at t + h is kept and later compared
with the truth then. The sinusoid estimator predicts the spot's height as the paper's controller
does: the heave's phase and amplitude now from the measured height and vertical speed at the
told (peak) frequency, run forward as one sinusoid.

  mjlander prediction [--out DIR] [--seeds N] [--duration S]

writes prediction.md (the table) and prediction.png (error against horizon) into DIR.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from mjlander import config
from mjlander.sim.deck import Deck
from mjlander.sim.variation import draw
from mjlander.tasks.landing.estimator import heave_phase_amplitude
from mjlander.tasks.landing.mru import MotionReferenceUnit
from mjlander.tasks.landing.predictor import (
    HEIGHT,
    NCHANNELS,
    PITCH,
    ROLL,
    forecast_at,
    initial_state,
    predictor_params,
    predictor_update,
)

HORIZONS = (1.0, 2.0, 4.0, 8.0)      # s
CHANNELS = ("spot height, m", "roll, deg", "pitch, deg")


def forecast_errors(sc: config.Scenario, seeds, duration: float = 600.0,
                    horizons=HORIZONS) -> dict:
    """The predictor's and the sinusoid estimator's errors on sc's deck (seeds: one ship and
    sea each): {"ar": (nchannels, nhorizons, samples), "sinusoid": (nhorizons, samples) for the
    spot's height, "sigma": (nchannels,) the truth's standard deviations}; roll and pitch in
    deg."""
    seeds = np.atleast_1d(seeds)
    n, dt = len(seeds), sc.simulation.control_period
    deck, mru = Deck(sc, seeds, draw(sc, seeds)), MotionReferenceUnit(sc, seeds)
    prm = predictor_params(sc.landing.ar, dt)
    ts, nh = float(prm[0]["ts"]), int(prm[0]["nh"])
    st = initial_state(n)
    steps = int(round(duration / dt))
    h = np.asarray(horizons, float)
    lag = np.round(h / dt).astype(int)
    truth = np.empty((steps + lag.max() + 1, n, NCHANNELS))
    pending = []        # (step, forecasts (n, NCHANNELS, nh), sinusoid (n, nh))
    w = deck.wave_frequency
    for k in range(steps + lag.max() + 1):
        t = k * dt
        d = deck.state().rows
        truth[k, :, HEIGHT] = d["pos"][:, 2]
        truth[k, :, ROLL] = d["roll"][:, 0]
        truth[k, :, PITCH] = d["pitch"][:, 0]
        m = mru.measure(d)
        if k < steps:
            predictor_update(t, m, prm, st)
            if st["ready"].all() and k % prm[0]["steps"] == 0:
                out = np.empty((n, NCHANNELS, len(h)))
                forecast_at(st, t + h, ts, nh, out)
                dz = m["spot"][:, 2] - sc.ship.deck_height
                theta, amp = np.vectorize(heave_phase_amplitude)(dz, m["vel"][:, 2], w)
                sin = sc.ship.deck_height + amp[:, None] * np.sin(theta[:, None] + w[:, None] * h)
                pending.append((k, out, sin))
        deck.advance(dt)
    ar = np.stack([o - truth[k + lag].transpose(1, 2, 0) for k, o, _ in pending], axis=-1)
    ar = ar.transpose(1, 2, 0, 3).reshape(NCHANNELS, len(h), -1)        # (ch, h, n * samples)
    sin = np.stack([s - truth[k + lag, :, HEIGHT].T for k, _, s in pending], axis=-1)
    sin = sin.transpose(1, 0, 2).reshape(len(h), -1)
    sigma = truth[:steps].reshape(-1, n, NCHANNELS).std(axis=0).mean(axis=0)
    deg = np.array([1.0, math.degrees(1.0), math.degrees(1.0)])
    return {"ar": ar * deg[:, None, None], "sinusoid": sin, "sigma": sigma * deg}


def rms(e: np.ndarray) -> np.ndarray:
    """RMS over the last axis, ignoring NaN."""
    return np.sqrt(np.nanmean(np.square(e), axis=-1))


def table(results: dict, horizons=HORIZONS) -> str:
    """The markdown table of RMS errors per sea state (results: {label: forecast_errors})."""
    hs = " | ".join(f"{h:g} s" for h in horizons)
    lines = [f"| sea state | channel | RMS of the truth | predictor (ar): {hs} | "
             f"sinusoid estimator: {hs} |",
             "|---" * (3 + 2 * len(horizons)) + "|"]
    for label, r in results.items():
        ar = rms(r["ar"])
        for ch, name in enumerate(CHANNELS):
            sin = " | ".join(f"{v:.2f}" for v in rms(r["sinusoid"])) if ch == HEIGHT else \
                " | ".join("-" for _ in horizons)
            lines.append(f"| {label} | {name} | {r['sigma'][ch]:.2f} | "
                         + " | ".join(f"{v:.2f}" for v in ar[ch]) + f" | {sin} |")
    return "\n".join(lines)


def plot(results: dict, path: Path, horizons=HORIZONS) -> None:
    """Error / RMS of the truth against horizon, per channel and sea state."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, NCHANNELS, figsize=(12, 3.6), sharey=True)
    for label, r in results.items():
        ar = rms(r["ar"]) / r["sigma"][:, None]
        for ch, ax in enumerate(axes):
            line, = ax.plot(horizons, ar[ch], "o-", label=f"{label}: ar")
            if ch == HEIGHT:
                ax.plot(horizons, rms(r["sinusoid"]) / r["sigma"][HEIGHT], "s--",
                        color=line.get_color(), alpha=0.6, label=f"{label}: sinusoid")
    for ch, ax in enumerate(axes):
        ax.axhline(1.0, color="0.5", lw=0.8)
        ax.set_title(CHANNELS[ch].split(",")[0])
        ax.set_xlabel("horizon, s")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("RMS error / RMS of the motion")
    axes[0].legend(fontsize=7)
    fig.suptitle("Deck-motion prediction error (the Table 5 track, 15 m/s, turning 2 deg/s)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
