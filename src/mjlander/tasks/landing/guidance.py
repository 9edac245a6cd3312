"""The landing controller's step: from the filtered vehicle state and the noisy deck
measurement to the setpoint, through the phase machine (mjlander.tasks.landing.phases).

Per simulation and control step, in this order: the deck measurement (landing.deck), the spot's
filter, the vertical speed estimate and the heave amplitude (landing.estimator), the approach
setpoint (landing.approach), the flight guards and, on entering hold, the descent plan
(landing.planner), the height reference (hold, descent profile with its abort test, go-around
climb) and the setpoint.

The kernel takes two named structures: LANDING_PARAMS (the batch's constants) and
LANDING_STATE (one row per simulation).
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.core.filters import lowpass1
from mjlander.core.geometry import quat1, rotate1
from mjlander.core.jit import held_since, kernel, layout, min1, wrap1
from mjlander.tasks.landing.approach import RABBIT_ACCEL, rabbit_ride, rabbit_start, rabbit_step
from mjlander.tasks.landing.estimator import (
    heave_phase_amplitude,
    update_amplitude,
    update_sink_rate,
)
from mjlander.tasks.landing.phases import (
    ALIGN,
    APPROACH,
    DESCEND,
    GO_AROUND,
    HOLD,
    TOUCHDOWN,
    abort,
    arrived,
    climbed,
    drifted,
    due,
    enter,
    steady,
)
from mjlander.tasks.landing.planner import descent_profile, plan_descent
from mjlander.tasks.landing.tracking import REFUSED, plan_tracking, tracking_descent

HEIGHT_TRIM = 1.0   # 1/s, integral gain of the descent's height trim (filter_reference only)
NFEET = 4

LANDING_PARAMS = layout(
    ("dt", "f8"),                  # s, control period
    ("approach_speed", "f8"),      # m/s
    ("position_tolerance", "f8"),  # m
    ("hold_time", "f8"),           # s
    ("deck_height", "f8"),         # m, the deck's mean height
    ("hold_z", "f8"),              # m, the holding altitude's height
    ("foot_radius", "f8"),         # m
    ("clearance", "f8"),           # m, from the vehicle's origin down to its soles (legs out)
    ("touchdown_speed", "f8"),     # m/s
    ("final_segment", "f8"),       # s
    ("abort_error", "f8"),         # m
    ("abort_height", "f8"),        # m
    ("abort_speed", "f8"),         # m/s
    ("decision_error", "f8"),      # m
    ("climb_rate", "f8"),          # m/s
    ("max_descent_speed", "f8"),   # m/s
    ("max_go_arounds", "i8"),
    ("own_compensation", "?"),     # the landing compensates the position filter's lag itself
    ("compensate", "?"),           # landing.compensation: lag (else none: no compensation)
    ("sink_rate_gain", "f8"),      # estimator.sink_rate_gain(dt)
    ("amplitude_gain", "f8"),      # estimator.amplitude_gain(dt)
    ("feet", "f8", (NFEET, 3)),    # m, foot centres in the vehicle frame, legs extended
    # the deck-motion predictor's descent (landing.tracking; predictor: ar)
    ("predictor", "i8"),           # landing.predictor: PREDICT_SINUSOID, PREDICT_AR, PREDICT_NONE
    ("decision_height", "f8"),     # m, the feet above the deck while waiting
    ("quiet_roll", "f8"),          # rad, landing.quiescence
    ("quiet_pitch", "f8"),         # rad
    ("quiet_rate", "f8"),          # m/s
    ("quiet_after", "f8"),         # s
    ("lead", "f8"),                # s
    ("max_deck_roll", "f8"),       # rad, success.max_deck_roll_deg
    ("max_deck_pitch", "f8"),      # rad
    ("ts", "f8"),                  # s, the predictor's sample period
    ("nh", "i8"),                  # its forecast samples
)

LANDING_STATE = layout(
    ("within_since", "f8"),        # s, since when within position_tolerance (NaN: not)
    ("plan_start", "f8"),          # s, descent start time
    ("plan_crest", "f8"),          # s, planned contact time
    ("plan_z", "f8"),              # m, planned vehicle height at contact
    ("plan_T1", "f8"),             # s, duration of the descent's cubic
    ("plan_crest_height", "f8"),   # m, predicted deck height at the crest
    ("amp_est", "f8"),             # m, heave amplitude estimate
    ("z_ref", "f8"),               # m, go-around height reference
    ("height_bias", "f8"),         # m, the descent's height trim (filter_reference)
    ("filter_lag", "f8"),          # s, the height profile's delay (1 / omega_c)
    ("vz_est", "f8"),              # m/s, filtered vertical speed
    ("prev_z", "f8"),              # m, last measured height
    ("prof_y", "f8"),              # m, the height profile's filter state
    ("a_spot", "f8"),              # the spot's and the profile's filter gain, 1 - exp(-w_c dt)
    ("wave_frequency", "f8"),      # rad/s, the dominant wave frequency the controller is told
    ("spot_y", "f8", (3,)),        # m, the filtered spot
    ("rabbit", "f8", (2,)),        # m, the approach setpoint
    ("rabbit_vel", "f8", (2,)),    # m/s
    ("rabbit_acc", "f8", (2,)),    # m/s^2
    ("target_z", "f8"),            # m, the planned height now, without any lag compensation
    ("plan_still", "?"),           # the deck hardly heaves: descend now, onto the spot's height
    ("close_best", "f8"),          # m, the closest the vehicle has come to the spot, far out
    ("close_since", "f8"),         # s, when it last came CLOSE_PROGRESS m closer
    ("go_arounds", "i8"),
    ("gave_up", "i8"),             # this step: GAVE_UP_* (0: carries on)
    # the deck-motion predictor's descent (landing.tracking)
    ("h0", "f8"),                  # m, the feet's height above the deck as the descent began
    ("committed", "?"),            # into a predicted quiescent window
    ("commit_start", "f8"),        # s
    ("commit_T", "f8"),            # s, from decision height to contact
    ("commits", "i8"),
    ("refusals", "i8"),            # commits refused at the decision checks (go-arounds)
    ("commit_peaks", "f8", (3,)),  # the window's predicted |roll| rad, |pitch| rad, |rate| m/s
)

# landing.predictor (config.landing.PREDICTORS' order)
PREDICT_SINUSOID, PREDICT_AR, PREDICT_NONE = 0, 1, 2

# why a landing gives up (LANDING_STATE.gave_up)
GAVE_UP_GO_AROUNDS = 1       # more than max_go_arounds go-arounds
GAVE_UP_CANNOT_CLOSE = 2     # the vehicle makes no progress toward the ship (too fast for it)
# "cannot close": while the vehicle is more than CLOSE_FAR m from the spot, it must come
# CLOSE_PROGRESS m closer than ever before at least every CLOSE_PATIENCE s plus twice the time
# the approach setpoint needs to reach the deck's speed plus approach_speed (RABBIT_ACCEL)
CLOSE_FAR = 20.0             # m
CLOSE_PROGRESS = 1.0         # m
CLOSE_PATIENCE = 30.0        # s
# a deck whose heave speed amplitude (A w) is below this fraction of touchdown_speed is still
# for the plan: the descent starts at once, onto the spot's measured height, not a crest
STILL_DECK_FRACTION = 0.1


@kernel
def lowest_foot(params, theta, phi, psi):
    """The height of the lowest foot centre below the vehicle's origin at attitude (theta, phi,
    psi) rad, m (negative)."""
    qw, qx, qy, qz = quat1(theta, phi, psi)
    low = np.inf
    for k in range(params.feet.shape[0]):
        low = min1(low, rotate1(qw, qx, qy, qz, params.feet[k, 0], params.feet[k, 1],
                                params.feet[k, 2])[2])
    return low


@kernel
def plan(row, params, t, spot_z, deck_vz):
    """Plan row r's descent onto the next reachable crest from the measured spot height m and
    vertical speed m/s (the heave's phase and amplitude now)."""
    w = row.wave_frequency
    theta, amp = heave_phase_amplitude(spot_z - params.deck_height, deck_vz, w)
    row.plan_still = amp * w <= STILL_DECK_FRACTION * params.touchdown_speed or \
        params.predictor == PREDICT_NONE
    row.plan_crest_height = row.spot_y[2] if row.plan_still else params.deck_height + amp
    row.plan_T1, row.plan_crest, row.plan_start, row.plan_z = plan_descent(
        t, row.plan_crest_height, theta, w, params.hold_z, params.clearance, params.touchdown_speed,
        params.final_segment, params.max_descent_speed, row.plan_still)


@kernel
def guidance_step(t, pos, euler, meas, started, params, state, phase, active, log, sp, pred):
    """The landing controller's step for every simulation (see the module docstring).

    pos, euler: the filtered vehicle position m and (theta, phi, psi) rad, (nsim, 3); meas: the
    deck measurement (landing.mru.MEASUREMENT rows); started: not the first step; params:
    LANDING_PARAMS (1,); state: LANDING_STATE (nsim,); phase, active (nsim,) and log (PHASE_LOG):
    the phases, for enter; sp: the setpoint written (SETPOINT rows); pred: the
    deck-motion predictor's rows (landing.predictor.PREDICTOR_STATE; read with predictor: ar).
    Returns how many simulations gave up (state.gave_up)."""
    const = params[0]
    nabort = 0
    for i in range(pos.shape[0]):
        row, m = state[i], meas[i]
        row.gave_up = 0
        _horizontal(i, row, const, pos, m, started, phase, active, log)
        _closing(i, row, const, t, pos, active, phase, m.vel)
        zr, vr, ar = _vertical(i, row, const, t, pos, euler, started, phase, active, log, m,
                               pred[i])
        nabort += row.gave_up != 0
        o = sp[i]
        o.pos[0], o.pos[1], o.pos[2] = row.rabbit[0], row.rabbit[1], zr
        o.vel[0], o.vel[1], o.vel[2] = m.vel[0], m.vel[1], vr
        if phase[i] == APPROACH:
            o.acc[0], o.acc[1] = row.rabbit_acc[0], row.rabbit_acc[1]
        else:
            o.acc[0], o.acc[1] = m.acc[0], m.acc[1]
        o.acc[2] = ar
        o.psi = wrap1(m.yaw)
    return nabort


@kernel
def _horizontal(i, row, const, pos, m, started, phase, active, log):
    """Simulation i's spot filter, vertical speed estimate, approach setpoint and heave
    amplitude from its deck measurement m (a MEASUREMENT row)."""
    spot, dvel = m.spot, m.vel
    # the same filter as the vehicle's own position: the relative position carries no lag
    for j in range(3):
        row.spot_y[j] = lowpass1(row.spot_y[j], spot[j], row.a_spot, False) if started else spot[j]
    own = const.own_compensation and const.compensate
    rx, ry = (row.spot_y[0], row.spot_y[1]) if own else (spot[0], spot[1])
    z = pos[i, 2]
    row.vz_est = update_sink_rate(row.vz_est, row.prev_z, z, const.dt, const.sink_rate_gain,
                                  started)
    row.prev_z = z
    # horizontal: the approach setpoint, then the spot
    if not started:
        rabbit_start(row, pos[i, 0], pos[i, 1])
    app = phase[i] == APPROACH
    dist, speed_error = rabbit_step(row, rx, ry, dvel, const.approach_speed, const.dt)
    if app and arrived(dist, speed_error):
        enter(i, ALIGN, phase, active, log)
    if phase[i] != APPROACH:
        rabbit_ride(row, rx, ry, dvel)
    # heave amplitude, averaged from the deck measurements since alignment began
    if phase[i] >= ALIGN:
        row.amp_est = update_amplitude(row.amp_est, spot[2] - const.deck_height, dvel[2],
                                     row.wave_frequency, const.amplitude_gain)


@kernel
def _closing(i, row, const, t, pos, active, phase, dvel):
    """Simulation i's progress toward the spot while far from it (approach, align): gives up
    (GAVE_UP_CANNOT_CLOSE) when it has come no closer for too long (CLOSE_*)."""
    hx, hy = pos[i, 0] - row.spot_y[0], pos[i, 1] - row.spot_y[1]
    d = math.sqrt(hx * hx + hy * hy)
    if not (phase[i] <= ALIGN and d > CLOSE_FAR):   # close, or past the approach: no test
        row.close_best, row.close_since = math.inf, t
        return
    if d < row.close_best - CLOSE_PROGRESS:
        row.close_best, row.close_since = d, t
        return
    ship = math.sqrt(dvel[0] * dvel[0] + dvel[1] * dvel[1])
    patience = CLOSE_PATIENCE + 2.0 * (ship + const.approach_speed) / RABBIT_ACCEL
    if t - row.close_since > patience and active[i]:
        row.gave_up = GAVE_UP_CANNOT_CLOSE


@kernel
def _go_around(i, row, const, zr, phase, active, log):
    """Simulation i leaves its descent at the height reference zr m and climbs back; it gives up
    (GAVE_UP_GO_AROUNDS) after more than max_go_arounds."""
    if active[i]:
        row.go_arounds += 1
    row.z_ref = zr
    enter(i, GO_AROUND, phase, active, log)
    if active[i] and row.go_arounds > const.max_go_arounds:
        row.gave_up = GAVE_UP_GO_AROUNDS


@kernel
def _vertical(i, row, const, t, pos, euler, started, phase, active, log, m, pr):
    """Simulation i's align -> hold -> descend guards, the descent plan, the height reference
    (hold, descent profile with its abort test, go-around climb): (z m, vz m/s, az m/s^2). m:
    its deck measurement (MEASUREMENT row), pr: its predictor (PREDICTOR_STATE row)."""
    dt, hold_z, z = const.dt, const.hold_z, pos[i, 2]
    spot, dvel = m.spot, m.vel
    # the filtered vehicle against the filtered spot (lag-free), or, with no compensation, the
    # measured spot as it is
    sx, sy = (row.spot_y[0], row.spot_y[1]) if const.compensate else (spot[0], spot[1])
    hx, hy = pos[i, 0] - sx, pos[i, 1] - sy
    herr = math.sqrt(hx * hx + hy * hy)
    within = herr <= const.position_tolerance
    held, row.within_since = held_since(phase[i] == ALIGN and within, row.within_since, t)
    if steady(held, const.hold_time, active[i]):
        if const.predictor == PREDICT_AR:
            plan_tracking(row, const, t)
        else:
            plan(row, const, t, spot[2], dvel[2])
        enter(i, HOLD, phase, active, log)
    if phase[i] == HOLD and drifted(within):
        enter(i, ALIGN, phase, active, log)
    if phase[i] == HOLD and due(t, row.plan_start):
        enter(i, DESCEND, phase, active, log)
    zr, vr, ar = hold_z, 0.0, 0.0
    row.target_z = hold_z
    if phase[i] == DESCEND and const.predictor == PREDICT_AR:
        low = lowest_foot(const, euler[i, 0], euler[i, 1], euler[i, 2])
        zr, vr, ar, event = tracking_descent(row, const, t, z, herr, low, dvel[2], pr, active[i])
        row.target_z = zr
        lost = herr > const.abort_error or abs(z - zr) > const.abort_error
        if event == REFUSED or lost:
            if active[i]:
                row.refusals += event == REFUSED
            row.committed = False
            _go_around(i, row, const, zr, phase, active, log)
    elif phase[i] == DESCEND:
        # a tilted vehicle meets the deck with its lowest foot: aim that foot at the crest
        low = lowest_foot(const, euler[i, 0], euler[i, 1], euler[i, 2])
        row.plan_crest_height = row.spot_y[2] if row.plan_still else const.deck_height + row.amp_est
        row.plan_z = row.plan_crest_height + const.foot_radius - low
        tau = t - row.plan_start - row.filter_lag
        T1 = 1.0 if math.isnan(row.plan_T1) else row.plan_T1
        zr, vr, ar = descent_profile(tau, T1, hold_z, row.plan_z, const.touchdown_speed,
                                     const.final_segment)
        row.target_z = descent_profile(t - row.plan_start, T1, hold_z, row.plan_z,
                                     const.touchdown_speed, const.final_segment)[0]
        height = z - spot[2] - const.clearance
        if abort(herr, z, zr, t, row.plan_crest, dvel[2], height, -row.vz_est, const):
            _go_around(i, row, const, zr, phase, active, log)
    if const.compensate and not const.own_compensation:
        # with a filtered reference, the height loop's steady error (vertical drag changes as
        # the sink rate builds up: a few cm, i.e. tens of ms at the crest) is integrated out
        row.prof_y = lowpass1(row.prof_y, zr, row.a_spot, False) if started else zr
        if phase[i] == DESCEND:
            row.height_bias = row.height_bias + HEIGHT_TRIM * (z - row.prof_y) * dt
        else:
            row.height_bias = 0.0
        zr = zr - row.height_bias
    if phase[i] == GO_AROUND:
        row.z_ref = min1(row.z_ref + const.climb_rate * dt, hold_z)
        zr = row.z_ref
        row.target_z = zr
        if climbed(row.z_ref, hold_z):
            enter(i, ALIGN, phase, active, log)
        else:
            vr = const.climb_rate
    if phase[i] >= TOUCHDOWN:  # on the gear: no more pull toward the deck
        zr = z
        row.target_z = spot[2] + const.clearance
    return zr, vr, ar
