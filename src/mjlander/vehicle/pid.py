"""One step of the cascade's PID loops (eqs. (24), (26)-(27), (30)-(32)) and the options that
act inside them: the reference filter and the integrators' anti-windup. Kernels on one
simulation's row of the cascade's state (mjlander.vehicle.controller.CONTROLLER_STATE) and its
constants (CONTROLLER_PARAMS)."""

from __future__ import annotations

from mjlander.core.filters import lowpass1
from mjlander.core.jit import kernel, wrap1


@kernel
def filter_reference(row, pd, vd, started):
    """filter_reference: the desired position pd and velocity vd (3,) through LowPass(omega_c),
    in place (row r's filter state)."""
    for j in range(3):
        if started:
            row.ref_y[j] = lowpass1(row.ref_y[j], pd[j], row.a_ref, False)
            row.vel_y[j] = lowpass1(row.vel_y[j], vd[j], row.a_ref, False)
        else:
            row.ref_y[j], row.vel_y[j] = pd[j], vd[j]
        pd[j], vd[j] = row.ref_y[j], row.vel_y[j]


@kernel
def anti_windup(row, const, e, out, u_z_raw, theta_raw, phi_raw):
    """anti_windup: an integrator's step (row r) is undone where its loop's output is saturated
    by its error (e, the loops' errors; out, the PID outputs; the unsaturated thrust N and tilt
    demands rad)."""
    dt = const.dt
    ez = e[0]
    if ((u_z_raw >= const.uz_max) and (ez > 0)) or ((u_z_raw <= 0) and (ez < 0)):
        row.integral[0] -= ez * dt
    if abs(theta_raw) > const.max_tilt or abs(phi_raw) > const.max_tilt:
        row.integral[1] -= e[1] * dt
        row.integral[2] -= e[2] * dt
    for k in range(3, 6):
        m = const.u_psi_max if k == 5 else const.u_rp_max
        if abs(out[k]) > m and out[k] * e[k] > 0:
            row.integral[k] -= e[k] * dt


@kernel
def pid3(row, c0, e, y, vref, has_vref, started, params, out):
    """Three PID loops, columns c0..c0+2 of one simulation's state r (a CONTROLLER_STATE row;
    derivative on the error or on the measurement, optionally filtered); the last attitude
    column (psi) differences wrapped. params: a CONTROLLER_PARAMS row."""
    dt = params.dt
    for c in range(c0, c0 + 3):
        row.integral[c] += e[c] * dt
        if not started:
            d = 0.0
        elif params.derivative_on_measurement:
            d = y[c] - row.prev_y[c]
            if c == 5:
                d = wrap1(d)
            d = d / -dt
            if has_vref:
                d = d + vref[c]
        else:
            d = e[c] - row.prev[c]
            if c == 5:   # psi: the difference of wrapped errors, wrapped
                d = wrap1(d)
            d = d / dt
        row.prev[c] = e[c]
        row.prev_y[c] = y[c]
        if params.derivative_filter:
            f = row.dfilt[c]
            f = f + (params.a_d * (d - f) if started else d - f)
            row.dfilt[c] = f
            d = f
        out[c] = row.kp[c] * e[c] + row.ki[c] * row.integral[c] + row.kd[c] * d
