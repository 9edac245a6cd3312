"""The loop's checks of each new state (mjlander.sim.loop.BatchSim): non-finite, far from the
reference, tumbled, a MuJoCo warning, as bits per simulation."""

from __future__ import annotations

import enum
import math

from mjlander.core.jit import kernel


class Check(enum.IntFlag):
    """What the loop's check of a new state found, per simulation (the kernel check_state's bits)."""

    NONFINITE = 1    # a non-finite qpos or qvel
    FAR = 2          # the position more than divergence.max_error from the last reference
    TILT = 4         # tilt beyond divergence.max_tilt_deg
    WARNING = 8      # a MuJoCo warning


NONFINITE, FAR, TILT, WARNING = (int(c) for c in Check)


@kernel
def check_state(qpos, qvel, adr, pos_ref, max_error, cos_tilt, warning, code):
    """Checks of the state after a control step, per simulation into code as bits: 1 a
    non-finite qpos or qvel, 2 the position more than max_error m from the last reference,
    4 tilt beyond acos(cos_tilt), 8 a MuJoCo warning (warning[i, :, 1], its counts). The
    position and tilt tests are made on finite states only. Returns the union of the bits."""
    found = 0
    for i in range(qpos.shape[0]):
        c = 0
        for j in range(qpos.shape[1]):
            if not math.isfinite(qpos[i, j]):
                c = 1
        for j in range(qvel.shape[1]):
            if not math.isfinite(qvel[i, j]):
                c = 1
        if c == 0:
            dx, dy = qpos[i, adr] - pos_ref[i, 0], qpos[i, adr + 1] - pos_ref[i, 1]
            dz = qpos[i, adr + 2] - pos_ref[i, 2]
            if not math.sqrt(dx * dx + dy * dy + dz * dz) < max_error:
                c |= 2
            if 1.0 - 2.0 * (qpos[i, adr + 4] ** 2 + qpos[i, adr + 5] ** 2) < cos_tilt:
                c |= 4
        for j in range(warning.shape[1]):
            if warning[i, j, 1] > 0:
                c |= 8
        code[i] = c
        found |= c
    return found
