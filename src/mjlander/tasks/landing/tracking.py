"""The descent of landing.predictor: ar, onto a deck that heaves, rolls and pitches irregularly.

There is no crest to time in an irregular sea, so the vehicle follows the deck instead and picks
its moment, as a helicopter pilot does over a frigate's deck:

1. From the holding altitude, a rest-to-rest cubic down to decision_height (the feet above the
   deck), every height measured from the filtered spot (the same filter as the vehicle's own
   position: the relative height carries no filter lag), so the vehicle rides the deck's heave
   on the way down and while it waits there.
2. Commit: once it waits at decision height, on the spot, the deck-motion predictor's forecast
   (landing.predictor) over the next commit_T + quiescence.after s must be quiet: |roll|,
   |pitch| and the spot's vertical speed under landing.quiescence's limits. Then a cubic from
   rest at decision_height meets the deck at touchdown_speed after commit_T s
   (COMMIT_SHAPE decision_height / touchdown_speed: it arrives without acceleration) and goes
   on at touchdown_speed until the gear touches.
3. Decision checks, every step of the commit while the feet are above REFUSE_FLOOR: the deck's
   forecast roll and pitch at the planned contact within the success limits, and the vehicle
   within decision_error of the spot; otherwise a go-around (the prediction failed).

The reference is led by the forecast's change over quiescence.lead s (the height loop's delay)
and the deck's forecast vertical speed is its velocity feedforward: the touchdown uses the
predicted deck height and velocity, not a crest.
"""

from __future__ import annotations

import math

from mjlander.core.jit import kernel
from mjlander.tasks.landing.planner import PLAN_MIN_DROP, entry_duration, hermite
from mjlander.tasks.landing.predictor import HEIGHT, PITCH, ROLL, at, rate_at, window_peaks

COMMIT_SHAPE = 1.5     # commit_T = COMMIT_SHAPE decision_height / touchdown_speed
REFUSE_FLOOR = 0.3     # m, below this the commit is final (a go-around is the greater risk)
SETTLED = 0.3          # m, the vehicle's height within this of its reference before a commit

# tracking_descent's events
CARRY_ON, COMMITTED, REFUSED = 0, 1, 2


@kernel
def plan_tracking(row, const, t):
    """Row r's descent (LANDING_STATE; c: LANDING_PARAMS) as it enters hold at t s: it starts
    now, from the feet's height above the filtered spot."""
    row.h0 = const.hold_z - (row.spot_y[2] + const.clearance)
    drop = max(row.h0 - const.decision_height, PLAN_MIN_DROP)
    row.plan_T1 = entry_duration(drop, 0.0, const.max_descent_speed)
    row.plan_start = t
    row.plan_crest = math.nan
    row.plan_still = False
    row.committed = False
    row.commit_T = COMMIT_SHAPE * const.decision_height / const.touchdown_speed


@kernel
def _rest_to_rest(tau, T, h0, h1):
    """A cubic from rest at h0 m to rest at h1 m over T s, held at h1 after: (h, dh, ddh)."""
    if tau >= T:
        return h1, 0.0, 0.0
    return hermite(max(tau, 0.0), T, h0, 0.0, h1, 0.0)


@kernel
def _commit_profile(tau, T, h1, v):
    """From rest at h1 m to the deck (0) at v m/s down after T s, then on at v: (h, dh, ddh)."""
    if tau >= T:
        return -v * (tau - T), -v, 0.0
    return hermite(max(tau, 0.0), T, h1, 0.0, 0.0, -v)


@kernel
def tracking_descent(row, const, t, z, herr, low, deck_vz, pred, active):
    """Row r's height reference while it descends (LANDING_STATE r, LANDING_PARAMS c; z: the
    filtered vehicle height m, herr: its horizontal error m, low: its lowest foot m below its
    origin, deck_vz: the measured deck vertical speed m/s, pr: its PREDICTOR_STATE row):
    (z m, vz m/s, az m/s^2, event: CARRY_ON, COMMITTED or REFUSED)."""
    base = row.spot_y[2] + const.foot_radius - low    # the origin's height with a foot on the deck
    lead, vel = 0.0, deck_vz
    if pred.ready:
        z0 = at(pred, HEIGHT, t, const.ts, const.nh)
        z1 = at(pred, HEIGHT, t + const.lead, const.ts, const.nh)
        v1 = rate_at(pred, HEIGHT, t + const.lead, const.ts, const.nh)
        if math.isfinite(z0) and math.isfinite(z1) and math.isfinite(v1):
            lead, vel = z1 - z0, v1
    event = CARRY_ON
    if not row.committed:
        tau = t - row.plan_start
        h, dh, ddh = _rest_to_rest(tau, row.plan_T1, row.h0, const.decision_height)
        zr = base + lead + h
        waiting = tau >= row.plan_T1 and herr <= const.position_tolerance and abs(z - zr) < SETTLED
        if waiting and pred.ready and active:
            contact = t + row.commit_T
            roll, pitch, rate = window_peaks(pred, t, contact + const.quiet_after, const.ts,
                                             const.nh)
            if roll <= const.quiet_roll and pitch <= const.quiet_pitch and rate <= const.quiet_rate:
                row.committed, row.commit_start, row.plan_crest = True, t, contact
                row.commits += 1
                row.commit_peaks[0], row.commit_peaks[1], row.commit_peaks[2] = roll, pitch, rate
                event = COMMITTED
    if row.committed:
        h, dh, ddh = _commit_profile(t - row.commit_start, row.commit_T, const.decision_height,
                                     const.touchdown_speed)
        zr = base + lead + h
        if h > REFUSE_FLOOR and event == CARRY_ON:
            contact = max(row.plan_crest, t)
            roll = abs(at(pred, ROLL, contact, const.ts, const.nh))
            pitch = abs(at(pred, PITCH, contact, const.ts, const.nh))
            if not (roll <= const.max_deck_roll and pitch <= const.max_deck_pitch) or \
                    herr > const.decision_error:
                event = REFUSED
    row.plan_z = base + lead
    return zr, vel + dh, ddh, event
