"""The landing's sections: the controller, its deck-motion prediction and when a landing counts
as a success."""

from __future__ import annotations

import dataclasses

from mjlander.config.fields import nonnegative, one_of, param, positive, section

# landing.predictor, in the kernels' numbering (mjlander.tasks.landing.guidance)
PREDICTORS = ("sinusoid", "ar", "none")


# the predictor's fixed buffers (mjlander.tasks.landing.predictor): samples kept and the shortest
# sample period its 12 s forecast fits
AR_WINDOW_MAX = 400
AR_SAMPLE_PERIOD_MIN = 0.05    # s


@dataclasses.dataclass(frozen=True, kw_only=True)
class ArModel:
    """The deck-motion predictor's autoregressive model (mjlander.tasks.landing.predictor)."""

    sample_period: float = param(
        0.25, "s", lambda v: None if AR_SAMPLE_PERIOD_MIN <= v <= 2.0 else
        f"must be in [{AR_SAMPLE_PERIOD_MIN:g}, 2]", doc="block-mean sample period")
    order: int = param(8, "-", lambda v: None if 1 <= v <= 40 else "must be 1 to 40")
    window: float = param(20.0, "s", positive, doc="history each fit uses (refit every sample)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Quiescence:
    """When the predicted deck motion is quiet enough to commit to a touchdown (ar)."""

    roll_deg: float = param(3.0, "deg", positive, doc="largest predicted |roll| in the window")
    pitch_deg: float = param(2.0, "deg", positive, doc="largest predicted |pitch|")
    heave_rate: float = param(1.0, "m/s", positive,
                              doc="largest predicted |vertical speed| of the spot")
    after: float = param(1.0, "s", nonnegative,
                         doc="the window runs from now to this long after the planned contact")
    lead: float = param(0.3, "s", nonnegative,
                        doc="the deck-tracking reference leads the measured deck by this much "
                            "of its forecast (the height loop's delay)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Success:
    """When a landing counts as a success."""

    max_position_error: float = param(0.5, "m", positive)
    max_vertical_speed: float = param(2.0, "m/s", positive)
    max_tilt_deg: float = param(30.0, "deg", positive, doc="beyond this the vehicle tipped over")
    settle_within: float = param(5.0, "s", positive)
    max_deck_roll_deg: float = param(5.0, "deg", positive,
                                     doc="the deck's roll at first contact, at most")
    max_deck_pitch_deg: float = param(3.0, "deg", positive,
                                      doc="the deck's pitch at first contact, at most")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Landing:
    """Landing controller (Figure 9 logic, our design) and touchdown handling."""

    holding_altitude: float = param(20.0, "m", positive, doc="above the deck's mean height")
    position_tolerance: float = param(1.0, "m", positive)
    hold_time: float = param(2.0, "s", nonnegative, doc="time within tolerance before planning")
    approach_speed: float = param(8.0, "m/s", positive, doc="closing speed toward the ship")
    touchdown_speed: float = param(1.0, "m/s", positive, doc="target relative vertical speed")
    max_descent_speed: float = param(2.5, "m/s", positive)
    final_segment: float = param(3.0, "s", nonnegative,
                                 doc="constant-speed descent at touchdown_speed before contact")
    abort_error: float = param(2.5, "m", positive, doc="horizontal error that aborts a descent")
    abort_speed: float = param(2.5, "m/s", positive,
                               doc="relative sink rate near the deck that aborts a descent")
    abort_height: float = param(3.0, "m", positive,
                                doc="height above deck below which abort_speed and "
                                    "decision_error apply")
    decision_error: float = param(2.5, "m", positive,
                                  doc="horizontal error that aborts a descent below "
                                      "abort_height (a go-around rather than a touchdown off "
                                      "the spot)")
    climb_rate: float = param(2.0, "m/s", positive, doc="go-around climb rate")
    max_go_arounds: int = param(3, "-", lambda v: None if 0 <= v <= 100 else "must be 0 to 100")
    contact_compression: float = param(0.001, "m", positive,
                                       doc="leg compression that signals weight on gear")
    thrust_cut_time: float = param(0.5, "s", positive, doc="thrust ramp-down after touchdown")
    settle_speed: float = param(0.05, "m/s", positive,
                                doc="relative speed under which, on four loaded feet, it settles")
    settle_time: float = param(0.5, "s", positive)
    lock: bool = param(True, "-", doc="engage the deck lock (harpoon grid) once settled")
    lock_delay: float = param(0.3, "s", nonnegative,
                              doc="time on four feet before the lock engages (creep measured)")
    post_landing_time: float = param(3.0, "s", nonnegative, doc="time simulated after the lock")
    compensation: str = param(
        "lag", "-", one_of("lag", "none"),
        doc="lag (ours): the deck measurement through the vehicle's own position filter, the "
            "height profile commanded 1/omega_c late (or, with filter_reference, trimmed); none: "
            "the paper's description taken literally, the measured spot and the planned profile "
            "as they are")
    predictor: str = param(
        "sinusoid", "-", one_of(*PREDICTORS),
        doc="how the descent meets the deck: sinusoid (the paper's sea): onto the next crest of "
            "the heave at the told frequency; ar: track the deck at decision_height, commit "
            "into a predicted quiescent window (landing.predictor); none: descend at once onto "
            "the measured deck (land when aligned)")
    decision_height: float = param(2.0, "m", positive,
                                   doc="ar: the feet's height above the deck while waiting "
                                       "for a quiescent window")
    ar: ArModel = section(ArModel)
    quiescence: Quiescence = section(Quiescence)
    success: Success = section(Success)
