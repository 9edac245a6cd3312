"""The landing's phase machine: the phases, their transitions as a table of named guards, and
the one function that moves a simulation into a phase and logs it.

  approach -> align       arrived: the approach setpoint is on the measured spot, at its speed
  align -> hold           steady: within position_tolerance of the spot for hold_time
  hold -> align           drifted: out of tolerance again before the descent starts
  hold -> descend         due: the planned descent's start time has come
  descend -> go_around    abort: alignment or the profile lost, a hard or off-spot touchdown
                          predicted below the decision height, or the crest missed
  go_around -> align      climbed: back at the holding altitude
  (in flight) -> touchdown  weight on gear: a leg compressed beyond contact_compression
  touchdown -> landed     grounded: on all four feet (the touchdown monitor's grounded_at)
  landed -> locked        lock due: lock_delay after grounded, the deck lock engages

Each guard is a small kernel below (weight_on_gear, which also reads the legs, in
mjlander.tasks.landing.contact); the table TRANSITIONS names them, a test checks that every name
is a kernel, and another every logged change of a landing against the table.
"""

from __future__ import annotations

import enum
import math
from typing import NamedTuple

from mjlander.core.jit import kernel, layout


class Phase(enum.IntEnum):
    """The phases of a landing, in the order a landing passes them."""

    APPROACH = 0
    ALIGN = 1
    HOLD = 2
    DESCEND = 3
    GO_AROUND = 4
    TOUCHDOWN = 5
    LANDED = 6
    LOCKED = 7

    @property
    def key(self) -> str:
        """The name in reports and recordings: ``go_around``."""
        return self.name.lower()

    @property
    def title(self) -> str:
        """The name in figures: ``go-around``."""
        return self.key.replace("_", "-")


# plain ints for the kernels (IntEnum attribute lookups are slow in Python's hot path)
APPROACH, ALIGN, HOLD, DESCEND, GO_AROUND, TOUCHDOWN, LANDED, LOCKED = (int(p) for p in Phase)
KEYS = tuple(p.key for p in Phase)

# approach -> align once the setpoint is this close to the spot and moves with the deck
ARRIVE_DISTANCE = 0.05   # m
ARRIVE_SPEED = 0.2       # m/s

IN_FLIGHT = (APPROACH, ALIGN, HOLD, DESCEND, GO_AROUND)


class Transition(NamedTuple):
    sources: tuple    # phases it leaves
    target: int       # phase it enters
    guard: str        # the guard's name (a kernel of this module or of landing.contact)


TRANSITIONS = (
    Transition((APPROACH,), ALIGN, "arrived"),
    Transition((ALIGN,), HOLD, "steady"),
    Transition((HOLD,), ALIGN, "drifted"),
    Transition((HOLD,), DESCEND, "due"),
    Transition((DESCEND,), GO_AROUND, "abort"),
    Transition((GO_AROUND,), ALIGN, "climbed"),
    Transition(IN_FLIGHT, TOUCHDOWN, "weight_on_gear"),
    Transition((TOUCHDOWN,), LANDED, "grounded"),
    Transition((LANDED,), LOCKED, "lock_due"),
)


# the phase changes of one control step, one row per simulation, for the Python-side log:
# simulation i entered events[:n] (cleared after each read)
PHASE_LOG = layout(
    ("n", "i8"),
    ("events", "i8", (8,)),
)


@kernel
def enter(i, new, phase, active, log):
    """Simulation i into phase new (if active and not there yet), logged in log (PHASE_LOG)."""
    if active[i] and phase[i] != new:
        phase[i] = new
        row = log[i]
        if row.n < row.events.shape[0]:
            row.events[row.n] = new
            row.n += 1


# --- the guards of the flight phases -----------------------------------------------------------
@kernel
def arrived(dist, speed_error):
    """approach -> align: the setpoint within ARRIVE_DISTANCE m of the spot, its velocity within
    ARRIVE_SPEED m/s of the deck's."""
    return dist < ARRIVE_DISTANCE and speed_error < ARRIVE_SPEED


@kernel
def steady(held, hold_time, active):
    """align -> hold: within tolerance for hold_time s (held: s so far, -inf while not)."""
    return held >= hold_time and active


@kernel
def drifted(within):
    """hold -> align: out of position tolerance."""
    return not within


@kernel
def due(t, start):
    """hold -> descend: the planned start time (s) has come."""
    return t >= start


@kernel
def abort(herr, z, zr, t, crest, deck_vz, height, sink, params):
    """descend -> go_around: alignment lost (herr m), the profile not followed (z against zr,
    m), the crest missed (past the planned contact, s, with the deck falling away faster than
    touchdown_speed), or below abort_height a touchdown predicted too hard (sink m/s against the
    deck's vertical speed at the crest: still) or off the spot by more than decision_error."""
    missed = (t > crest) and (deck_vz < -params.touchdown_speed)
    return (herr > params.abort_error or abs(z - zr) > params.abort_error or missed
            or (height < params.abort_height and (sink > params.abort_speed
                                               or herr > params.decision_error)))


@kernel
def climbed(z_ref, hold_z):
    """go_around -> align: the climb reference back at the holding altitude (m)."""
    return not z_ref < hold_z


# --- the guards on the deck (the touchdown monitor's figures) ----------------------------------
@kernel
def grounded(alive, grounded_at, phase):
    """touchdown -> landed: on all four feet inside the grid (the touchdown monitor's
    grounded_at, s: finite once it holds), not landed yet."""
    return alive and math.isfinite(grounded_at) and phase < LANDED


@kernel
def lock_due(alive, phase, locked_at, grounded_for, lock_delay):
    """landed -> locked: landed and grounded for lock_delay s (grounded_for, s), the lock not yet
    engaged (locked_at, s: NaN). Without the lock (landing.lock: false) it marks once when the
    lock would have engaged."""
    return alive and phase == LANDED and not math.isfinite(locked_at) and \
        grounded_for >= lock_delay


@kernel
def grounded_rows(alive, grounded_at, phase, out):
    """grounded for every simulation, into out (nsim,) bool; returns how many hold."""
    count = 0
    for i in range(out.shape[0]):
        out[i] = grounded(alive[i], grounded_at[i], phase[i])
        count += out[i]
    return count


@kernel
def lock_due_rows(alive, phase, locked_at, grounded_at, t, lock_delay, out):
    """lock_due for every simulation at t s (grounded for t - grounded_at s; 0 while not
    grounded), into out (nsim,) bool; returns how many hold."""
    count = 0
    for i in range(out.shape[0]):
        since = t - grounded_at[i] if math.isfinite(grounded_at[i]) else 0.0
        out[i] = lock_due(alive[i], phase[i], locked_at[i], since, lock_delay)
        count += out[i]
    return count
