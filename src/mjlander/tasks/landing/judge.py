"""Judging and reporting a landing from the touchdown monitor's figures."""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Success
from mjlander.core.contract import ExitStatus
from mjlander.tasks.landing.touchdown import TouchdownMonitor
from mjlander.vehicle.faults import describe, fault_times


def judge(success: Success, mon: TouchdownMonitor, i: int) -> tuple[bool, str]:
    """Whether simulation i's touchdown met the success criteria, and why not."""
    s = success
    problems = []
    err = float(np.linalg.norm(mon.error_deck[i]))
    vz = float(mon.sink_normal[i])   # toward the deck along its normal (flat: -rel_vel z)
    if err > s.max_position_error:
        problems.append(f"position error {err:.3f} m > {s.max_position_error:g} m")
    if vz > s.max_vertical_speed:
        problems.append(f"touchdown too hard: {vz:.2f} m/s > {s.max_vertical_speed:g} m/s")
    if not np.isfinite(mon.settled_at[i]) or \
            mon.settled_at[i] - mon.first_contact[i] > s.settle_within:
        problems.append(f"did not settle within {s.settle_within:g} s")
    if mon.max_tilt[i] > math.radians(s.max_tilt_deg):
        problems.append("tipped over")
    if mon.off_deck[i]:
        problems.append("slid off the deck")
    roll, pitch = abs(math.degrees(mon.deck_roll[i])), abs(math.degrees(mon.deck_pitch[i]))
    if roll > s.max_deck_roll_deg:
        problems.append(f"deck rolled {roll:.1f} deg at contact > {s.max_deck_roll_deg:g} deg")
    if pitch > s.max_deck_pitch_deg:
        problems.append(f"deck pitched {pitch:.1f} deg at contact > "
                        f"{s.max_deck_pitch_deg:g} deg")
    if problems:
        return False, "; ".join(problems)
    return True, "landed within the success criteria"


def _num(x):
    x = float(x)
    return None if not math.isfinite(x) else x


# the feet by their geoms in models/quadrotor.xml, in the touch sensors' order (foot_order's
# index): foot1 front left, foot2 rear left, foot3 rear right, foot4 front right
FEET = ("foot1", "foot2", "foot3", "foot4")


def _first_foot(order) -> str | None:
    """The name of the foot that touched first (order: each foot's place, 0 never)."""
    return FEET[int(np.argmin(np.where(order > 0, order, 99)))] if (order > 0).any() else None


def touchdown_report(task, i: int, status: ExitStatus, reason: str) -> dict:
    """Simulation i's touchdown report (ShipLanding.report), as plain data; None where an
    event did not happen."""
    mon, f = task.monitor, _num
    report = {
        "status": status.name.lower(),
        "success": status == ExitStatus.LANDED,
        "reason": reason,
        "phases": [{"phase": p, "t": t} for p, t in task.phase_log[i]],
        "go_arounds": int(task.go_arounds[i]),
        # predictor: ar: commits into a predicted quiescent window, and those the decision
        # checks refused (each a go-around)
        "commits": int(task.commits[i]),
        "refusals": int(task.refusals[i]),
        "planned_contact_time": f(task.plan_crest[i]),
        "first_contact_time": f(mon.first_contact[i]),
        "position_error": f(np.linalg.norm(mon.error_deck[i])),
        "position_error_deck_xy": [f(v) for v in mon.error_deck[i]],
        "relative_velocity": [f(v) for v in mon.rel_vel[i]],
        "relative_vertical_speed": f(-mon.rel_vel[i, 2]),
        "relative_horizontal_speed": f(np.linalg.norm(mon.rel_vel[i, :2])),
        "deck_vertical_speed": f(mon.deck_vz[i]),
        "peak_normal_force": f(mon.peak_force[i]),
        "first_impact_peak_force": f(mon.first_peak[i]),
        "load_factor": f(mon.peak_force[i] / mon.weight),
        "first_impact_impulse": f(mon.impulse[i]),
        "bounces": int(mon.bounces[i]),
        "bounce_height": f(mon.bounce_height[i]),
        "tilt_at_touchdown_deg": f(np.degrees(mon.tilt[i])),
        "max_tilt_deg": f(np.degrees(mon.max_tilt[i])),
        "tipped_over": bool(mon.max_tilt[i] > math.radians(task.cfg.success.max_tilt_deg)),
        "slid_off": bool(mon.off_deck[i]),
        "settled": bool(np.isfinite(mon.settled_at[i])),
        "settle_time_after_contact": f(mon.settled_at[i] - mon.first_contact[i]),
        "creep_before_lock": f(task.creep[i]),
        # in the deck's frame (on a flat deck: its yaw frame)
        "deck_roll_at_contact_deg": f(np.degrees(mon.deck_roll[i])),
        "deck_pitch_at_contact_deg": f(np.degrees(mon.deck_pitch[i])),
        "sink_rate_deck_normal": f(mon.sink_normal[i]),
        "speed_in_deck_plane": f(mon.plane_speed[i]),
        "first_foot": _first_foot(mon.foot_order[i]),
        "foot_order": [int(k) for k in mon.foot_order[i]],
        "peak_leg_force": f(mon.leg_peak[i]),
        "max_tilt_from_deck_normal_deg": f(np.degrees(mon.max_tilt_deck[i])),
        "slide_on_deck": f(mon.slide[i]) if np.isfinite(mon.four_xy[i, 0]) else None,
        # the wind relative to the ship at first contact: speed and where it comes from off
        # the bow (positive from starboard)
        "wind_over_deck_speed": f(task.wod_at_contact[i, 0]),
        "wind_over_deck_from_deg": f(np.degrees(task.wod_at_contact[i, 1])),
        "lock_time": f(task.locked_at[i]),
    }
    if task.sc.faults is not None:     # the fault the run flew (mjlander.vehicle.faults)
        t_fault = fault_times(task.sc, task.seeds[i:i + 1])[0]
        if task.sc.faults.phase is not None:   # timed from the run's entry into the phase
            t_fault = t_fault + task.phase_entered(task.sc.faults.phase)[i]
        report["fault"] = describe(task.sc, t_fault)
    return report
