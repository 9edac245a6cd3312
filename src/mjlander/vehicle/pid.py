"""One step of the cascade's PID loops (eqs. (24), (26)-(27), (30)-(32)) and the options that
act inside them: the reference filter and the integrators' anti-windup. Kernels on one
simulation's row of the cascade's state (mjlander.vehicle.controller.CONTROLLER_STATE) and its constants
(CONTROLLER_PARAMS)."""

from __future__ import annotations

from mjlander.core.filters import lowpass1
from mjlander.core.jit import kernel, wrap1


@kernel
def filter_reference(r, pd, vd, started):
    """filter_reference: the desired position pd and velocity vd (3,) through LowPass(omega_c),
    in place (row r's filter state)."""
    for j in range(3):
        if started:
            r.ref_y[j] = lowpass1(r.ref_y[j], pd[j], r.a_ref, False)
            r.vel_y[j] = lowpass1(r.vel_y[j], vd[j], r.a_ref, False)
        else:
            r.ref_y[j], r.vel_y[j] = pd[j], vd[j]
        pd[j], vd[j] = r.ref_y[j], r.vel_y[j]


@kernel
def anti_windup(r, c, e, out, u_z_raw, theta_raw, phi_raw):
    """anti_windup: an integrator's step (row r) is undone where its loop's output is saturated
    by its error (e, the loops' errors; out, the PID outputs; the unsaturated thrust N and tilt
    demands rad)."""
    dt = c.dt
    ez = e[0]
    if ((u_z_raw >= c.uz_max) and (ez > 0)) or ((u_z_raw <= 0) and (ez < 0)):
        r.integral[0] -= ez * dt
    if abs(theta_raw) > c.max_tilt or abs(phi_raw) > c.max_tilt:
        r.integral[1] -= e[1] * dt
        r.integral[2] -= e[2] * dt
    for k in range(3, 6):
        m = c.u_psi_max if k == 5 else c.u_rp_max
        if abs(out[k]) > m and out[k] * e[k] > 0:
            r.integral[k] -= e[k] * dt


@kernel
def pid3(r, c0, e, y, vref, has_vref, started, prm, out):
    """Three PID loops, columns c0..c0+2 of one simulation's state r (a CONTROLLER_STATE row;
    derivative on the error or on the measurement, optionally filtered); the last attitude
    column (psi) differences wrapped. prm: a CONTROLLER_PARAMS row."""
    dt = prm.dt
    for c in range(c0, c0 + 3):
        r.integral[c] += e[c] * dt
        if not started:
            d = 0.0
        elif prm.derivative_on_measurement:
            d = y[c] - r.prev_y[c]
            if c == 5:
                d = wrap1(d)
            d = d / -dt
            if has_vref:
                d = d + vref[c]
        else:
            d = e[c] - r.prev[c]
            if c == 5:   # psi: the difference of wrapped errors, wrapped
                d = wrap1(d)
            d = d / dt
        r.prev[c] = e[c]
        r.prev_y[c] = y[c]
        if prm.derivative_filter:
            f = r.dfilt[c]
            f = f + (prm.a_d * (d - f) if started else d - f)
            r.dfilt[c] = f
            d = f
        out[c] = r.kp[c] * e[c] + r.ki[c] * r.integral[c] + r.kd[c] * d
