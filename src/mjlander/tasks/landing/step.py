"""The landing's per-control-step work, one compiled call per hook of the loop (issue 31's
decision: the Task contract stays; a hook's body may be one fused kernel).

setpoint_step is ShipLanding.setpoint's work: the deck measured (mru), the deck-motion predictor
fed (predictor), the landing controller's step (guidance) and the true target recorded.
after_step_step is ShipLanding.after_step's: the deck's track recorded and the guard to
touchdown (contact.weight_on_gear). observe_step is ShipLanding.observe_contact's, after each
fine physics step: the contact force record and the touchdown monitor fed from MuJoCo's rows.
Each calls the kernels of those modules in the order the hooks called them one by one, so every
number is the same bit for bit; what is fused away is numba's dispatch and the hooks' Python
between the calls. The first two return how many phase changes the kernels logged, so that the
phase log (Python) is read only on the steps that made one.
"""

from __future__ import annotations

import numpy as np

from mjlander.core.jit import kernel, layout
from mjlander.sim.deck import deck_from_joints
from mjlander.tasks.landing.contact import weight_on_gear
from mjlander.tasks.landing.guidance import guidance_step
from mjlander.tasks.landing.mru import _measure as mru_measure
from mjlander.tasks.landing.predictor import predictor_update
from mjlander.tasks.landing.touchdown import Body
from mjlander.tasks.landing.touchdown import _update as monitor_update
from mjlander.tasks.landing.touchdown import _update_deck_frame as monitor_deck_frame

# where observe_step reads MuJoCo's rows (one record; ShipLanding.allocate fills it)
CONTACT_VIEW = layout(
    ("qpos_adr", "i8"),        # the vehicle's free joint in qpos (x, y, z, w, x, y, z)
    ("qvel_adr", "i8"),        # and in qvel
    ("deck_qpos_adr", "i8"),   # the deck's joints (x, y, z, yaw; a rolling deck's pitch, roll)
    ("deck_qvel_adr", "i8"),
    ("rolling", "?"),          # six deck joints (the spot turned by the lever) or four
    ("lever", "f8", (3,)),     # m, the spot from the ship's centre of motion, ship axes
)


@kernel
def logged(log):
    """Phase changes logged this step (PHASE_LOG rows: their count)."""
    total = 0
    for i in range(log.shape[0]):
        total += log[i].n
    return total


@kernel
def setpoint_step(t, k, pos, euler, deck, spot_noise, spot_std, att_noise, att_std, meas,
                  predicts, pred_prm, pred, started, prm, state, phase, active, log, sp, target):
    """ShipLanding.setpoint at t s (control step k) for every simulation.

    pos, euler: the filtered vehicle position m and (theta, phi, psi) rad, (nsim, 3); deck: the
    true deck (DECK_STATE rows); spot_noise (nsim, 7), att_noise (nsim, 4): this step's standard
    normal draws of the MRU's channels, spot_std, att_std their std (mru); meas: the
    measurement written (MEASUREMENT rows); predicts: feed the predictor (pred_prm, pred); the
    rest guidance_step's; target: the true target record (nrec, nsim, 3), row k written (the
    deck's spot, the planned height). Returns (simulations that gave up, phase changes
    logged)."""
    mru_measure(deck, spot_noise, spot_std, att_noise, att_std, meas)
    if predicts:
        predictor_update(t, meas, pred_prm, pred)
    nabort = guidance_step(t, pos, euler, meas, started, prm, state, phase, active, log, sp,
                           pred)
    for i in range(deck.shape[0]):
        target[k, i, 0] = deck[i].pos[0]
        target[k, i, 1] = deck[i].pos[1]
        target[k, i, 2] = state[i].target_z
    return nabort, logged(log)


@kernel
def after_step_step(t, k, record, rolls, deck, rec_phase, rec_pos, rec_vel, rec_yaw, rec_pitch,
                    rec_roll, qpos, leg_adr, phase, active, log, compression, touchdown_at,
                    first_contact):
    """ShipLanding.after_step's record and guard at t s, after control step k.

    record: write the deck's track into row k of rec_phase (nrec, nsim), rec_pos, rec_vel
    (nrec, nsim, 3) m, m/s, rec_yaw rad and, with rolls, rec_pitch and rec_roll rad (nrec,
    nsim), from deck (DECK_STATE rows, the deck at the step's start); the rest
    contact.weight_on_gear's. Returns (whether any active simulation has touched the deck,
    phase changes logged)."""
    if record:
        for i in range(deck.shape[0]):
            d = deck[i]
            rec_phase[k, i] = phase[i]
            for j in range(3):
                rec_pos[k, i, j] = d.pos[j]
                rec_vel[k, i, j] = d.vel[j]
            rec_yaw[k, i] = d.yaw
            if rolls:
                rec_pitch[k, i] = d.pitch[0]
                rec_roll[k, i] = d.roll[0]
    touched = weight_on_gear(qpos, leg_adr, phase, active, log, compression, touchdown_at, t,
                             first_contact)
    return touched, logged(log)


@kernel
def observe_step(ids, t, dt, k, sensordata, qpos, qvel, touch_adr, view, force, params,
                 state):
    """ShipLanding.observe_contact after a fine physics step of dt s ending at t s (control
    step k), simulations ids: row k of the contact force record force (nrec, nsim), N, raised
    to the sum of the feet's touch sensors (sensordata at touch_adr), and the touchdown monitor
    (params, state: MONITOR_PARAMS, MONITOR_STATE) fed the vehicle's and the deck's rows of
    qpos, qvel (the deck's as sim.deck.deck_from_joints reads them) (view: CONTACT_VIEW
    (1,)). The same kernels, in the same order, as TouchdownMonitor.update."""
    v = view[0]
    n, nfeet = ids.shape[0], touch_adr.shape[0]
    forces = np.empty((n, nfeet))
    q, qd = np.empty((n, qpos.shape[1])), np.empty((n, qvel.shape[1]))
    for r in range(n):
        i = ids[r]
        total = 0.0
        for j in range(nfeet):
            forces[r, j] = sensordata[i, touch_adr[j]]
            total += forces[r, j]
        if total > force[k, i]:
            force[k, i] = total
        for j in range(qpos.shape[1]):
            q[r, j] = qpos[i, j]
        for j in range(qvel.shape[1]):
            qd[r, j] = qvel[i, j]
    a, b = v.qpos_adr, v.qvel_adr
    vehicle = Body(q[:, a:a + 3], qd[:, b:b + 3], q[:, a + 3:a + 7])
    deck, att = deck_from_joints(q, qd, v.deck_qpos_adr, v.deck_qvel_adr, v.rolling, v.lever)
    monitor_update(ids, t, dt, forces, vehicle, deck, att, params, state)
    monitor_deck_frame(ids, forces, vehicle, deck, att, state)
