"""Judging and reporting a landing from the touchdown monitor's figures."""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import Success
from mjlander.landing.touchdown import TouchdownMonitor
from mjlander.task import ExitStatus


def judge(success: Success, mon: TouchdownMonitor, i: int) -> tuple[bool, str]:
    """Whether simulation i's touchdown met the success criteria, and why not."""
    s = success
    problems = []
    err = float(np.linalg.norm(mon.error_deck[i]))
    vz = float(-mon.rel_vel[i, 2])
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
    if problems:
        return False, "; ".join(problems)
    return True, "landed within the success criteria"


def _num(x):
    x = float(x)
    return None if not math.isfinite(x) else x


def touchdown_report(task, i: int, status: ExitStatus, reason: str) -> dict:
    """Simulation i's touchdown report (ShipLanding.report), as plain data; None where an
    event did not happen."""
    mon, f = task.monitor, _num
    return {
        "status": status.name.lower(),
        "success": status == ExitStatus.LANDED,
        "reason": reason,
        "phases": [{"phase": p, "t": t} for p, t in task.phase_log[i]],
        "go_arounds": int(task.go_arounds[i]),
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
        "lock_time": f(task.locked_at[i]),
    }
