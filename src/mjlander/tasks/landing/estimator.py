"""What the landing controller estimates from its noisy deck measurements: the heave's
amplitude and phase (the controller is told the deck's mean height and the dominant wave
frequency, not the amplitude or phase), and its own vertical speed.

The amplitude and the speed are first-order averages whose gains are derived from the control
period, so that changing simulation.control_period keeps their time constants.
"""

from __future__ import annotations

import math

from mjlander.core.jit import kernel

AMPLITUDE_TIME_CONSTANT = 3.0     # s, averaging of the heave amplitude estimate
SINK_RATE_CUTOFF = 5.0            # rad/s, filter of the vehicle's vertical speed estimate


def amplitude_gain(dt: float) -> float:
    """The amplitude average's gain at control period dt s."""
    return 1.0 - math.exp(-dt / AMPLITUDE_TIME_CONSTANT)


def sink_rate_gain(dt: float) -> float:
    """The vertical speed filter's gain at control period dt s."""
    return 1.0 - math.exp(-SINK_RATE_CUTOFF * dt)


@kernel
def heave_phase_amplitude(dz, vz, w):
    """The heave's phase (rad) and amplitude (m) from the deck's height above its mean dz m and
    vertical speed vz m/s, for a sinusoid of frequency w rad/s: z = A sin(theta)."""
    return math.atan2(dz, vz / w), math.hypot(dz, vz / w)


@kernel
def update_amplitude(est, dz, vz, w, gain):
    """The averaged amplitude estimate (m; NaN before the first) after one measurement."""
    now = math.hypot(dz, vz / w)
    if math.isfinite(est):
        return est + gain * (now - est)
    return now


@kernel
def update_sink_rate(vz_est, prev_z, z, dt, gain, started):
    """The filtered vertical speed (m/s) from the measured height z m (prev_z: the last one)."""
    if started:
        vz_est += gain * ((z - prev_z) / dt - vz_est)
    return vz_est
