"""The descent plan: when to leave the holding altitude and the height profile down to the deck.

The descent meets the deck at a wave crest (where the deck is momentarily still): a cubic from
rest at the holding altitude to touchdown_speed, then a final segment of final_segment s at
constant touchdown_speed that ends at the crest. The cubic's duration is the shortest on a grid
that keeps its speed within max_descent_speed and its acceleration within 1 m/s^2; the crest is
the first one that this whole descent can still reach.

Pure functions of scalars, so each can be tested alone.
"""

from __future__ import annotations

import math

from mjlander.core.jit import clip1, kernel

# the cubic's durations tried, shortest first: PLAN_GRID_START + k PLAN_GRID_STEP s, k < COUNT
# (1 s to 119.75 s); each is checked at PLAN_CHECKS evenly spaced points; beyond the grid the
# plan takes PLAN_LONGEST s
PLAN_GRID_START = 1.0      # s
PLAN_GRID_STEP = 0.25      # s
PLAN_GRID_COUNT = 476
PLAN_CHECKS = 201
PLAN_LONGEST = 120.0       # s
PLAN_MIN_DROP = 0.1        # m, the smallest drop a cubic is planned for
DESCENT_ACCEL_MAX = 1.0    # m/s^2, the cubic's acceleration limit


@kernel
def hermite(t, T, p0, v0, p1, v1):
    """Cubic Hermite position, velocity, acceleration at t in [0, T] (scalars)."""
    s = clip1(t / T, 0.0, 1.0)
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, \
        s**3 - s**2
    d00, d10, d01, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
    a00, a10, a01, a11 = 12 * s - 6, 6 * s - 4, -12 * s + 6, 6 * s - 2
    p = h00 * p0 + h10 * T * v0 + h01 * p1 + h11 * T * v1
    v = (d00 * p0 + d10 * T * v0 + d01 * p1 + d11 * T * v1) / T
    a = (a00 * p0 + a10 * T * v0 + a01 * p1 + a11 * T * v1) / T**2
    return p, v, a


@kernel
def entry_duration(drop, v_end, v_max, a_max=DESCENT_ACCEL_MAX):
    """Shortest cubic from rest over a drop of drop m, ending at v_end m/s, within v_max m/s and
    a_max m/s^2 (the grid PLAN_GRID_*, each duration checked at PLAN_CHECKS points), s."""
    last = PLAN_CHECKS - 1
    for k in range(PLAN_GRID_COUNT):
        T = PLAN_GRID_START + PLAN_GRID_STEP * k
        ok = True
        for j in range(PLAN_CHECKS):
            _, v, a = hermite((1.0 if j == last else j * (1.0 / last)) * T, T, drop, 0.0, 0.0,
                              -v_end)
            if not (abs(v) <= v_max and abs(a) <= a_max):
                ok = False
                break
        if ok:
            return T
    return PLAN_LONGEST


@kernel
def next_crest(t, theta, w, lead):
    """The first wave crest (s) at least lead s after t, for a heave at phase theta rad now and
    frequency w rad/s (crests where the phase is pi/2)."""
    first = ((math.pi / 2 - theta) % (2 * math.pi)) / w
    period = 2 * math.pi / w
    n_wait = max(0, math.ceil((lead - first) / period - 1e-9))
    return t + first + n_wait * period


@kernel
def plan_descent(t, crest_height, theta, w, hold_z, clearance, touchdown_speed, final_segment,
                 v_max, still):
    """The descent from hold_z m onto a crest of height crest_height m (the deck's mean plus the
    estimated amplitude) at the heave phase theta rad now, frequency w rad/s: (duration of the
    cubic s, contact time s, start time s, the vehicle's height at contact m). clearance: m from
    the vehicle's origin down to its feet's soles. still: the deck hardly heaves, so the descent
    starts now and meets it (at crest_height: its height now) without waiting for a crest."""
    z_contact = crest_height + clearance
    drop = hold_z - (z_contact + touchdown_speed * final_segment)
    T1 = entry_duration(max(drop, PLAN_MIN_DROP), touchdown_speed, v_max)
    total = T1 + final_segment
    crest = t + total if still else next_crest(t, theta, w, total)
    return T1, crest, crest - total, z_contact


@kernel
def descent_profile(tau, T1, hold_z, z_end, touchdown_speed, final_segment):
    """Height reference (m, m/s, m/s^2) tau s into the descent: the cubic from rest at hold_z to
    touchdown_speed at z_end + touchdown_speed final_segment, then touchdown_speed down to
    z_end (and on)."""
    end1 = z_end + touchdown_speed * final_segment
    zc, vc, ac = hermite(tau, T1, hold_z, 0.0, end1, -touchdown_speed)
    if tau > T1:
        return end1 - touchdown_speed * (tau - T1), -touchdown_speed, 0.0
    return zc, vc, ac
