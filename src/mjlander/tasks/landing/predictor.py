"""Deck-motion prediction from the measured deck history alone (landing.predictor: ar).

Three channels of the MRU measurement (landing.mru): the landing spot's height, the deck's roll
and its pitch. Each is averaged over blocks of sample_period s (the block mean lowers the
measurement noise and is dated at the block's centre), kept for the last `window` s, and after
every new sample an autoregressive model of order p is fitted to that window by Burg's method
(Burg 1967; the recursion as in Kay, "Modern spectral estimation", 1988, section 7.4: it keeps
every reflection coefficient inside the unit circle, so the fitted model is stable and its
forecasts decay toward the window's mean) and run forward HORIZON s. Refitting every sample on a
short window follows a sea that changes as the ship turns: on the Table 5 mission the ship turns
through every wave heading every 3 minutes, so the spectrum it meets does not stay put long
enough for a long window (docs/prediction.md has the measured errors against window and order).

The forecast is held as samples from the last block's centre on; `at` and `rate_at` read it at
any time by linear interpolation. Nothing here knows the future or the sea: only the
measurements.
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.config.landing import AR_SAMPLE_PERIOD_MIN, AR_WINDOW_MAX
from mjlander.core.jit import kernel, layout

NCHANNELS = 3            # spot height m, roll rad, pitch rad
HEIGHT, ROLL, PITCH = 0, 1, 2
WINDOW_MAX = AR_WINDOW_MAX   # samples kept, at most
ORDER_MAX = 40
HORIZON = 12.0           # s, how far each forecast runs
HORIZON_MAX = int(round(HORIZON / AR_SAMPLE_PERIOD_MIN)) + 1   # forecast samples, at most

PREDICTOR_PARAMS = layout(
    ("steps", "i8"),         # control steps per sample
    ("ts", "f8"),            # s, the sample period
    ("order", "i8"),         # p, of the AR model
    ("window", "i8"),        # samples the model is fitted to
    ("nh", "i8"),            # forecast samples (HORIZON / ts + 1)
    ("dt", "f8"),            # s, the control period
)

PREDICTOR_STATE = layout(
    ("acc", "f8", (NCHANNELS,)),        # the block's sums
    ("nacc", "i8"),                     # measurements in the block so far
    ("hist", "f8", (NCHANNELS, WINDOW_MAX)),   # samples, oldest first
    ("count", "i8"),                    # samples in hist
    ("t_last", "f8"),                   # s, the last sample's time (its block's centre)
    ("fc", "f8", (NCHANNELS, HORIZON_MAX)),    # forecast at t_last + k ts (k = 0: the sample)
    ("ready", "?"),                     # a model has been fitted and run
)


def predictor_params(ar, dt: float) -> np.ndarray:
    """PREDICTOR_PARAMS (1,) from the landing.ar section at control period dt s."""
    steps = max(1, int(round(ar.sample_period / dt)))
    ts = steps * dt                    # whole control periods (the config checked the rest)
    window = min(max(int(round(ar.window / ts)), 2 * ar.order + 2), WINDOW_MAX)
    nh = min(int(math.ceil(HORIZON / ts)) + 1, HORIZON_MAX)
    prm = np.zeros(1, PREDICTOR_PARAMS)
    p = prm[0]
    p["steps"], p["ts"], p["order"], p["window"], p["nh"], p["dt"] = steps, ts, ar.order, \
        window, nh, dt
    return prm


def initial_state(nsim: int) -> np.ndarray:
    st = np.zeros(nsim, PREDICTOR_STATE)
    st["t_last"] = np.nan
    return st


@kernel
def burg(x, n, p, a, f, b):
    """Burg's AR(p) fit of x[:n] (zero mean): a[:p+1] with a[0] = 1 and
    x[k] + a[1] x[k-1] + ... + a[p] x[k-p] = e[k]; f, b: work arrays of n."""
    for k in range(n):
        f[k] = x[k]
        b[k] = x[k]
    a[0] = 1.0
    for j in range(1, p + 1):
        a[j] = 0.0
    for m in range(p):
        num, den = 0.0, 0.0
        for k in range(m + 1, n):
            num += f[k] * b[k - 1]
            den += f[k] * f[k] + b[k - 1] * b[k - 1]
        kr = -2.0 * num / den if den > 0.0 else 0.0
        # forward and backward errors, from the top down so that b[k - 1] is still the old one
        for k in range(n - 1, m, -1):
            fk = f[k]
            f[k] = fk + kr * b[k - 1]
            b[k] = b[k - 1] + kr * fk
        # Levinson's update of the coefficients
        for j in range(1, (m + 1) // 2 + 1):
            lo, hi = a[j], a[m + 1 - j]
            if j == m + 1 - j:
                a[j] = lo + kr * lo
            else:
                a[j], a[m + 1 - j] = lo + kr * hi, hi + kr * lo
        a[m + 1] = kr


@kernel
def _fit_and_forecast(row, const, x, a, f, b):
    """Row r's AR fits (one per channel) to the last c.window samples and their forecasts."""
    n = min(row.count, const.window)
    p = const.order
    for ch in range(NCHANNELS):
        mean = 0.0
        for k in range(n):
            mean += row.hist[ch, row.count - n + k]
        mean /= n
        for k in range(n):
            x[k] = row.hist[ch, row.count - n + k] - mean
        burg(x, n, p, a, f, b)
        # run the model on: x[n + j] = -sum a[i] x[n + j - i]
        row.fc[ch, 0] = x[n - 1] + mean
        for j in range(1, const.nh):
            v = 0.0
            for i in range(1, p + 1):
                v -= a[i] * x[n - 1 + j - i]
            x[n - 1 + j] = v
            row.fc[ch, j] = v + mean
    row.ready = True


@kernel
def predictor_update(t, meas, params, state):
    """One control step's measurements (MEASUREMENT rows; at time t s) into every simulation's
    predictor (PREDICTOR_STATE rows state, PREDICTOR_PARAMS params): the block sums, and at each
    block's end a new sample, the models refitted and the forecasts run."""
    const = params[0]
    x = np.empty(WINDOW_MAX + HORIZON_MAX)
    a = np.empty(ORDER_MAX + 1)
    f, b = np.empty(WINDOW_MAX), np.empty(WINDOW_MAX)
    for i in range(state.shape[0]):
        row, m = state[i], meas[i]
        row.acc[HEIGHT] += m.spot[2]
        row.acc[ROLL] += m.roll
        row.acc[PITCH] += m.pitch
        row.nacc += 1
        if row.nacc < const.steps:
            continue
        if row.count == WINDOW_MAX:   # full: drop the oldest
            for ch in range(NCHANNELS):
                for k in range(WINDOW_MAX - 1):
                    row.hist[ch, k] = row.hist[ch, k + 1]
            row.count -= 1
        for ch in range(NCHANNELS):
            row.hist[ch, row.count] = row.acc[ch] / row.nacc
            row.acc[ch] = 0.0
        row.count += 1
        row.t_last = t - 0.5 * (row.nacc - 1) * const.dt
        row.nacc = 0
        if row.count >= const.window:
            _fit_and_forecast(row, const, x, a, f, b)


@kernel
def at(row, ch, t, ts, nh):
    """Row r's forecast of channel ch at time t s (NaN before a model is ready or beyond the
    horizon); ts: the sample period, nh: forecast samples."""
    if not row.ready:
        return np.nan
    u = (t - row.t_last) / ts
    if u <= 0.0:
        return row.fc[ch, 0]
    k = int(u)
    if k >= nh - 1:
        return np.nan
    w = u - k
    return (1.0 - w) * row.fc[ch, k] + w * row.fc[ch, k + 1]


@kernel
def rate_at(r, ch, t, ts, nh):
    """The forecast's rate of change at t (per s): a central difference over one sample."""
    return (at(r, ch, t + 0.5 * ts, ts, nh) - at(r, ch, t - 0.5 * ts, ts, nh)) / ts


@kernel
def window_peaks(r, t0, t1, ts, nh):
    """The forecast's largest |roll| rad, |pitch| rad and |height rate| m/s over [t0, t1] s,
    read at every sample time and at both ends (NaN where the forecast does not reach)."""
    roll, pitch, rate = 0.0, 0.0, 0.0
    n = max(1, int(math.ceil((t1 - t0) / ts)))
    for k in range(n + 1):
        tk = min(t0 + k * ts, t1)
        roll = max(roll, abs(at(r, ROLL, tk, ts, nh)))
        pitch = max(pitch, abs(at(r, PITCH, tk, ts, nh)))
        rate = max(rate, abs(rate_at(r, HEIGHT, tk, ts, nh)))
        if not (math.isfinite(roll) and math.isfinite(pitch) and math.isfinite(rate)):
            return np.nan, np.nan, np.nan
    return roll, pitch, rate


@kernel
def forecast_at(state, times, ts, nh, out):
    """Every simulation's forecast (PREDICTOR_STATE rows state) of each channel at times (m,) s
    into out (nsim, NCHANNELS, m); NaN before a model is ready or beyond the horizon."""
    for i in range(state.shape[0]):
        for ch in range(NCHANNELS):
            for j in range(times.shape[0]):
                out[i, ch, j] = at(state[i], ch, times[j], ts, nh)
