"""Ship landing: the deck driven by the ship model, the landing controller, the deck lock.

Landing controller (the logic of the paper's Figure 9, in our design), per simulation:

  APPROACH   a setpoint ("rabbit") closes from the start point onto the measured landing spot
             at approach_speed, at the holding altitude above the deck's mean height
  ALIGN      the setpoint is the spot; wait until the horizontal error is within tolerance
  HOLD       within tolerance for hold_time: plan a descent that meets the deck at the next
             reachable wave crest, then wait at the holding altitude until it starts
  DESCEND    follow the planned height profile: a cubic from rest to touchdown_speed, then a
             final segment at constant touchdown_speed that reaches the deck at the crest
  GO_AROUND  (alignment lost, or sinking too fast near the deck) climb back and align again
  TOUCHDOWN  weight on the gear (leg compression): thrust ramps to zero
  LANDED     on all four feet inside the grid; after lock_delay the deck lock (a weld, as a
             harpoon) engages: LOCKED. The run ends post_landing_time later; it must have
             settled (slow relative to the deck) within settle_within of first contact

The controller sees only its filtered sensors and a noisy measurement of the deck's pose and
velocity (as from the ship's motion reference unit over a datalink), and knows the deck's mean
height and the dominant wave frequency; it estimates the heave amplitude and phase itself.
Touchdown figures come from MuJoCo's contact forces (landing.touchdown).

One job per module:
  deck        the ship's motion, the deck's drive in MuJoCo, the noisy deck measurement
  estimator   the heave amplitude and phase, the vertical speed
  approach    the approach setpoint
  planner     the descent plan and its height profile (pure functions)
  phases      the phases and their transitions as named guards
  guidance    the landing controller's step, from measurements to the setpoint
  contact     the step plan near the deck, weight on gear, levelling on the gear, the lock
  touchdown   the touchdown monitor (contact figures at the physics rate)
  judge       success criteria and the touchdown report
  step        the hooks' fused bodies: one compiled call each for setpoint and after_step
  task        ShipLanding, the task the loop runs; run_landing
"""

from mjlander.tasks.landing.phases import Phase

__all__ = ["Phase", "ShipLanding", "run_landing"]


def __getattr__(name):
    # the task imports MuJoCo: loaded on first use, so that the phase names can be read (by
    # mjlander.viz.render) before the rendering backend is chosen
    if name in ("ShipLanding", "run_landing"):
        from mjlander.tasks.landing import task

        return getattr(task, name)
    raise AttributeError(f"module 'mjlander.tasks.landing' has no attribute {name!r}")
