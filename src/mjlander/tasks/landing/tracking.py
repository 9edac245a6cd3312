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
def plan_tracking(r, c, t):
    """Row r's descent (LANDING_STATE; c: LANDING_PARAMS) as it enters hold at t s: it starts
    now, from the feet's height above the filtered spot."""
    r.h0 = c.hold_z - (r.spot_y[2] + c.clearance)
    drop = max(r.h0 - c.decision_height, PLAN_MIN_DROP)
    r.plan_T1 = entry_duration(drop, 0.0, c.max_descent_speed)
    r.plan_start = t
    r.plan_crest = math.nan
    r.plan_still = False
    r.committed = False
    r.commit_T = COMMIT_SHAPE * c.decision_height / c.touchdown_speed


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
def tracking_descent(r, c, t, z, herr, low, deck_vz, pr, active):
    """Row r's height reference while it descends (LANDING_STATE r, LANDING_PARAMS c; z: the
    filtered vehicle height m, herr: its horizontal error m, low: its lowest foot m below its
    origin, deck_vz: the measured deck vertical speed m/s, pr: its PREDICTOR_STATE row):
    (z m, vz m/s, az m/s^2, event: CARRY_ON, COMMITTED or REFUSED)."""
    base = r.spot_y[2] + c.foot_radius - low    # the origin's height with a foot on the deck
    lead, vel = 0.0, deck_vz
    if pr.ready:
        z0 = at(pr, HEIGHT, t, c.ts, c.nh)
        z1 = at(pr, HEIGHT, t + c.lead, c.ts, c.nh)
        v1 = rate_at(pr, HEIGHT, t + c.lead, c.ts, c.nh)
        if math.isfinite(z0) and math.isfinite(z1) and math.isfinite(v1):
            lead, vel = z1 - z0, v1
    event = CARRY_ON
    if not r.committed:
        tau = t - r.plan_start
        h, dh, ddh = _rest_to_rest(tau, r.plan_T1, r.h0, c.decision_height)
        zr = base + lead + h
        waiting = tau >= r.plan_T1 and herr <= c.position_tolerance and abs(z - zr) < SETTLED
        if waiting and pr.ready and active:
            contact = t + r.commit_T
            roll, pitch, rate = window_peaks(pr, t, contact + c.quiet_after, c.ts, c.nh)
            if roll <= c.quiet_roll and pitch <= c.quiet_pitch and rate <= c.quiet_rate:
                r.committed, r.commit_start, r.plan_crest = True, t, contact
                r.commits += 1
                r.commit_peaks[0], r.commit_peaks[1], r.commit_peaks[2] = roll, pitch, rate
                event = COMMITTED
    if r.committed:
        h, dh, ddh = _commit_profile(t - r.commit_start, r.commit_T, c.decision_height,
                                     c.touchdown_speed)
        zr = base + lead + h
        if h > REFUSE_FLOOR and event == CARRY_ON:
            contact = max(r.plan_crest, t)
            roll = abs(at(pr, ROLL, contact, c.ts, c.nh))
            pitch = abs(at(pr, PITCH, contact, c.ts, c.nh))
            if not (roll <= c.max_deck_roll and pitch <= c.max_deck_pitch) or \
                    herr > c.decision_error:
                event = REFUSED
    r.plan_z = base + lead
    return zr, vel + dh, ddh, event
