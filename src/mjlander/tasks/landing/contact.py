"""Near and on the deck: which simulations the loop steps finely, weight on the gear, the
vehicle's attitude on its gear after touchdown, and the deck lock.

Step plan (what the landing asks of the loop each control step):
  fine     feet within simulation.fine_height of the deck or touched, not yet landed: one
           physics step (simulation.timestep) at a time, so that contact figures are resolved at
           the physics rate and the last metres of the descent are flown at it;
  coarse   the rest: control_period / timestep steps at once;
  flight   (simulation.flight_physics not "off") every foot more than CULL_MARGIN above the
           deck's top after this control period, whatever the attitude: no contact is possible,
           so the loop steps it in flight physics (see mjlander.sim.stepping.FLIGHT_PHYSICS);
  locked   of the coarse ones, the vehicle welded to the deck (LOCKED): the loop steps it at
           simulation.locked_timestep.
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.core.jit import clip1, kernel, layout, max1
from mjlander.tasks.landing.phases import LANDED, LOCKED, TOUCHDOWN, enter
from mjlander.tasks.landing.touchdown import elapsed1

# m of vertical room, beyond the vehicle's bounding sphere and its closing over one control
# period, above which no foot can reach the deck before the next control step
CULL_MARGIN = 0.1

# the batch's constants near and on the deck, one record (ShipLanding.allocate fills it)
NEAR_DECK_PARAMS = layout(
    ("z_adr", "i8"),          # the vehicle's height in qpos
    ("vz_adr", "i8"),         # its vertical speed in qvel
    ("clearance", "f8"),      # m, from the vehicle's origin down to its soles
    ("reach", "f8"),          # m, the radius about its origin that holds every foot
    ("dt", "f8"),             # s, the control period
    ("fine_height", "f8"),    # m, feet to deck below which one physics step at a time
    ("thrust_cut", "f8"),     # s, over which thrust ramps to zero after touchdown
    ("level_limit", "f8"),    # N m, the bound on the levelling torques (the controller's)
)


@kernel
def step_plan(qpos, qvel, deck, active, phase, first_contact, params, plan):
    """The step plan of every simulation into plan (STEP_PLAN rows; see the module docstring;
    watch: the landed ones, stepped coarsely and observed after; locked: the welded ones of
    those). deck: the true deck (DECK_STATE rows); first_contact: s, NaN before (nsim,);
    params: NEAR_DECK_PARAMS (1,). Returns how many are (coarse, fine, watched, marked for
    flight physics)."""
    const = params[0]
    z_adr, vz_adr, clearance, reach, dt = const.z_adr, const.vz_adr, const.clearance, \
        const.reach, const.dt
    fine_height = const.fine_height
    ncoarse, nfine, nwatch, nfar = 0, 0, 0, 0
    for i in range(qpos.shape[0]):
        p, d = plan[i], deck[i]
        touched = math.isfinite(first_contact[i])
        landed = phase[i] >= LANDED
        dz = qpos[i, z_adr] - d.pos[2]
        near = active[i] and not landed and (dz - clearance < fine_height or touched)
        p.fine = near
        p.coarse = active[i] and not near
        p.watch = p.coarse and landed
        p.locked = p.coarse and phase[i] == LOCKED
        # every foot more than CULL_MARGIN above the deck's top after this control period,
        # whatever the attitude: no contact is possible
        closing = abs(qvel[i, vz_adr] - d.vel[2]) * dt
        p.flight = (dz - reach - closing > CULL_MARGIN) and not landed and not touched
        ncoarse += p.coarse
        nfine += near
        nwatch += p.watch
        nfar += p.flight
    return ncoarse, nfine, nwatch, nfar


@kernel
def weight_on_gear(qpos, leg_adr, phase, active, log, compression, touchdown_at, t,
                   first_contact):
    """The guard (in flight) -> touchdown: a leg compressed beyond compression m; the phase and
    touchdown_at (s) set for the active simulations where it holds (log: PHASE_LOG). Returns
    whether any active simulation has touched the deck."""
    any_touched = False
    for i in range(qpos.shape[0]):
        comp = -np.inf
        for j in leg_adr:
            comp = max1(comp, qpos[i, j])
        if active[i] and comp > compression and phase[i] < TOUCHDOWN:
            touchdown_at[i] = t
            enter(i, TOUCHDOWN, phase, active, log)
        any_touched |= active[i] and math.isfinite(first_contact[i])
    return any_touched


@kernel
def level_on_gear(t, euler, prev_euler, started, phase, touchdown_at, kp, kd, params, u):
    """After touchdown the thrust ramps to zero over thrust_cut s while a PD on the measured
    attitude (euler (nsim, 3), rad; the controller's own theta and phi gains kp, kd, (nsim, 2))
    levels the vehicle on its gear, within +-level_limit N m; yaw off (params: NEAR_DECK_PARAMS
    (1,)). u: the controller's demands, (nsim, 4), changed in place."""
    const = params[0]
    cut, lim, dt = const.thrust_cut, const.level_limit, const.dt
    for i in range(euler.shape[0]):
        r0 = (euler[i, 0] - prev_euler[i, 0]) / dt if started else 0.0
        r1 = (euler[i, 1] - prev_euler[i, 1]) / dt if started else 0.0
        prev_euler[i, 0], prev_euler[i, 1], prev_euler[i, 2] = euler[i, 0], euler[i, 1], euler[i, 2]
        if phase[i] < TOUCHDOWN:
            continue
        s = clip1(elapsed1(touchdown_at[i], t) / cut, 0.0, 1.0)
        keep = 1.0 - s
        u[i, 0] *= keep
        u[i, 1] = clip1(-kp[i, 0] * euler[i, 0] - kd[i, 0] * r0, -lim, lim) * keep
        u[i, 2] = clip1(-kp[i, 1] * euler[i, 1] - kd[i, 1] * r1, -lim, lim) * keep
        u[i, 3] = 0.0


class DeckLock:
    """The deck lock (a harpoon): the model's weld equality ``deck_lock`` that holds the vehicle
    (body2) at its pose in the deck's (body1) frame once engaged.

    Args:
      physics: the batch as the task sees it (mjlander.sim.physics.Physics).
    """

    def __init__(self, physics):
        self._physics = physics

    def engage(self, ids: np.ndarray) -> None:
        """Weld the vehicles of simulations ids to the deck where they stand now."""
        self._physics.weld(ids, self._physics.plant.lock)
