"""How the loop steps MuJoCo within a control period, per simulation (mjlander.sim.loop's
BatchSim._advance): the flight physics' disable flags, and the coarse simulations grouped by their
physics step (multi-rate: simulation.flight_timestep, simulation.locked_timestep). docs/speed.md
has the measurements behind each choice.
"""

from __future__ import annotations

import mujoco

from mjlander.core.jit import kernel

# Flight physics (simulation.flight_physics), for the simulations a task's StepPlan marks as
# unable to touch anything before the next control step:
#   "contact": collision detection off. It finds nothing there: bit-identical, ~17 % of a step.
#   "full" (default): also the joint limits off. In flight a leg rests at its lower stop with no
#     load (its spring is relaxed there, its mass 0.1 g): the stop only toggles a constraint on
#     and off at |q| ~ 1e-6 m and costs ~25 % of a step. Without it a leg floats ~1e-6 m about
#     the stop; the stops are back before any foot can touch the deck. Landings differ from
#     "off" by ~1e-9 m at touchdown; only where the outcome is chaotic anyway (filter cut-offs at
#     the tumble or divergence edge of Figure 12) can that flip it. With contacts and limits off
#     nothing is left for the constraint stage (no joint has frictionloss, the deck lock's weld
#     is engaged only after landing), so it is skipped too: bit-identical to contacts and limits
#     off, ~10 % of the closed loop at nsim 1024 (issue 18).
#   "off": every step with full contact and limit handling.
FLIGHT_PHYSICS = {"off": 0, "contact": int(mujoco.mjtDisableBit.mjDSBL_CONTACT),
                  "full": int(mujoco.mjtDisableBit.mjDSBL_CONTACT
                              | mujoco.mjtDisableBit.mjDSBL_LIMIT
                              | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)}


@kernel
def coarse_groups(plan, use_flight, use_locked, ts, h, h_flight, h_locked, ids, count):
    """The coarse simulations of a plan (STEP_PLAN rows) by their physics step, into ids (3,
    nsim) (row g: group g's ids, count[g] of them): 0 in flight physics (if use_flight) at
    h_flight s, 1 locked (if use_locked) at h_locked s, 2 the rest; every simulation's physics
    step written into ts (opt.timestep per simulation): its group's, h for the rest and for the
    simulations not stepped coarsely (stepped one physics step at a time, or ended)."""
    count[:] = 0
    for i in range(plan.shape[0]):
        p = plan[i]
        ts[i] = h
        if not p.coarse:
            continue
        if use_flight and p.flight:
            g, ts[i] = 0, h_flight
        elif use_locked and p.locked:
            g, ts[i] = 1, h_locked
        else:
            g = 2
        ids[g, count[g]] = i
        count[g] += 1


@kernel
def flight_flags(flags, base, flight_flags, flight):
    """MuJoCo's disable flags per simulation: flight physics where flight, else the model's."""
    for i in range(flags.shape[0]):
        flags[i] = flight_flags[i] if flight[i] else base[i]
