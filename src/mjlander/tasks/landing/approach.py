"""The approach: a horizontal setpoint (the "rabbit") that starts at rest on the vehicle and
accelerates, at most RABBIT_ACCEL, to close on the measured landing spot at approach_speed
(slowing as it arrives, v = sqrt(2 a d)), then rides on the spot."""

from __future__ import annotations

import math

from mjlander.core.jit import kernel, max1, min1

RABBIT_ACCEL = 1.0  # m/s^2, the approach setpoint's acceleration limit


@kernel
def rabbit_step(row, rx, ry, dvel, speed, dt):
    """Advance the approach setpoint r (a LandingState row: rabbit, rabbit_vel, rabbit_acc) by
    dt s toward the spot (rx, ry) m moving at dvel (3,) m/s, closing at up to speed m/s.
    Returns (its distance to the spot before the step m, its speed relative to the deck after
    it m/s)."""
    relx, rely = rx - row.rabbit[0], ry - row.rabbit[1]
    dist = math.sqrt(relx * relx + rely * rely)
    closing = min1(speed, math.sqrt(2.0 * RABBIT_ACCEL * dist))
    dd = max1(dist, 1e-9)
    dvx = dvel[0] + relx / dd * closing - row.rabbit_vel[0]
    dvy = dvel[1] + rely / dd * closing - row.rabbit_vel[1]
    f = min1(1.0, RABBIT_ACCEL * dt / max1(math.sqrt(dvx * dvx + dvy * dvy), 1e-12))
    dvx, dvy = dvx * f, dvy * f
    row.rabbit_acc[0], row.rabbit_acc[1] = dvx / dt, dvy / dt
    row.rabbit_vel[0] += dvx
    row.rabbit_vel[1] += dvy
    row.rabbit[0] += row.rabbit_vel[0] * dt
    row.rabbit[1] += row.rabbit_vel[1] * dt
    ex, ey = row.rabbit_vel[0] - dvel[0], row.rabbit_vel[1] - dvel[1]
    return dist, math.sqrt(ex * ex + ey * ey)


@kernel
def rabbit_ride(row, rx, ry, dvel):
    """Past the approach the setpoint is the spot (rx, ry) m, moving with the deck."""
    row.rabbit[0], row.rabbit[1] = rx, ry
    row.rabbit_vel[0], row.rabbit_vel[1] = dvel[0], dvel[1]


@kernel
def rabbit_start(row, x, y):
    """The setpoint at rest on the vehicle at (x, y) m."""
    row.rabbit[0], row.rabbit[1] = x, y
    row.rabbit_vel[0], row.rabbit_vel[1] = 0.0, 0.0
