"""The scenario's sections as frozen, keyword-only dataclasses, with their units, checks and
the paper's defaults."""

from __future__ import annotations

import dataclasses
from typing import Any

from mjlander.config.fields import (
    all_of,
    fraction,
    length,
    nonnegative,
    one_of,
    optional_section,
    param,
    positive,
    section,
)
from mjlander.config.landing import Landing

# controller.mixer, in the kernels' numbering (mjlander.vehicle.actuation)
MIXERS = ("clip", "desaturate", "ideal")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Rudder:
    """Rudder under each propeller (paper sections 3.1.1, 3.4 and 4.1)."""

    k_r: float = param(1.2, "-", lambda v: None if v >= 1 else "must be >= 1 (1: no rudder)",
                       doc="yaw gain of eq. (21): total yaw torque = k_r * u_psi")
    max_deflection_deg: float = param(15.0, "deg", positive,
                                      lambda v: None if v < 90 else "must be < 90")
    lateral_force_ratio: float = param(0.15, "-", nonnegative,
                                       doc="rudder side force / propeller thrust at full "
                                           "deflection (ours: the paper plots the side force, "
                                           "Figure 11, without the numbers)")
    thrust_loss: float = param(0.038, "-", lambda v: None if 0 <= v < 1 else "must be in [0, 1)",
                               doc="thrust lost at full deflection (the paper's one CFD point: "
                                   "3.8 % at 15 deg and 200 rad/s)")
    thrust_loss_exponent: float = param(
        2.0, "-", positive, lambda v: None if v <= 10 else "must be <= 10",
        doc="the loss law: thrust_loss * |delta / delta_max|^this (ours: the paper gives one "
            "point, not a law)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Gear:
    """Sprung, damped landing gear: four legs (one slide joint each) or two skids (one slide
    joint each: the cross tubes' give), on the frames the model loader builds (a vehicle.mjcf
    brings its own)."""

    kind: str = param("legs", "-", one_of("legs", "skids"),
                      doc="legs: four on the diagonals, a sphere foot each; skids: two tubes "
                          "along x, under each side (their ends meet the deck)")
    stiffness: float = param(4000.0, "N/m", positive)
    damping: float = param(400.0, "N s/m", nonnegative)
    stroke: float = param(0.3, "m", positive)
    friction: float = param(0.8, "-", nonnegative)
    spread: float | None = param(None, "m", positive,
                                 doc="the four legs' distance from the centre, on the "
                                     "diagonals (default the MJCF's: 0.99 m, 0.7 m on each "
                                     "axis): a wider gear for a larger frame; skids: each "
                                     "tube's distance from the centreline (default 0.7 m)")
    skid_length: float = param(1.4, "m", positive,
                               doc="skids: each tube's length along x, end to end (our "
                                   "default: the legs' 1.4 m fore and aft)")


# vehicle.frame.layout (mjlander.vehicle.frame)
FRAMES = ("paper", "quad_x", "hexa_x", "octo_x", "hexa_ppnnpn", "x8", "custom")


def _spins(rotors: tuple) -> str | None:
    bad = [i for i, r in enumerate(rotors) if r[2] not in (-1.0, 1.0)]
    return f"rotor {bad[0]}'s spin must be +1 or -1, got {rotors[bad[0]][2]!r}" if bad else None


@dataclasses.dataclass(frozen=True, kw_only=True)
class Frame:
    """The rotors' layout (mjlander.vehicle.frame: each layout's positions and spins). Every
    rotor has the vehicle's thrust_constant, torque_constant and omega_max."""

    layout: str = param("paper", "-", one_of(*FRAMES),
                        doc="paper: the paper's plus quadrotor, a rudder under each rotor, "
                            "numbered as eq. (10); quad_x, hexa_x, octo_x: 4, 6, 8 rotors "
                            "arm_length from the centre, evenly spaced from half a spacing off "
                            "the nose, spins alternating; hexa_ppnnpn: hexa_x spun P P N N P N "
                            "(fault tolerant); x8: 4 arms of the X, a coaxial pair "
                            "of opposite spins on each; custom: rotors. Only paper has rudders")
    rotors: tuple[tuple[float, float, float], ...] = param(
        (), "m, m, -", _spins,
        doc="custom: each rotor's x (forward) and y (left) from the centre of mass and its "
            "spin: +1 if its drag torque on the body is +z (it turns clockwise seen from "
            "above), -1 if -z")
    tilt_deg: float = param(0.0, "deg", lambda v: None if -30 <= v <= 30 else
                            "must be in [-30, 30]",
                            doc="each rotor's axis canted about its arm, toward the side that "
                                "adds its lateral thrust's yaw torque to its drag torque (a "
                                "canted frame's yaw authority; negative: against it); not on "
                                "the paper's frame")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Vehicle:
    """The multirotor's physical parameters (Table 1's quadrotor by default)."""

    mass: float = param(100.0, "kg", positive)
    inertia: tuple[float, float, float] = param((0.1, 0.1, 0.01), "kg m^2", length(3),
                                                all_of(positive))
    arm_length: float = param(0.75, "m", positive)
    thrust_constant: float = param(1.0, "N/(rad/s)", positive, doc="K of eq. (9)")
    torque_constant: float = param(0.5, "m", positive, doc="K_psi of eq. (8)")
    omega_max: float = param(500.0, "rad/s", positive)
    area: float = param(1.0, "m^2", positive)
    drag_coefficient: float = param(0.5, "-", nonnegative)
    motor_time_constant: float = param(0.0, "s", nonnegative,
                                       doc="first-order lag of each rotor's thrust (0: none, "
                                           "as in the paper)")
    rotor_radius: float = param(0.5, "m", positive, doc="for the deck's ground effect (dryden)")
    inflow_sensitivity: float = param(0.024, "s/m", nonnegative,
                                      doc="thrust change per m/s of the air's vertical speed "
                                          "at a rotor (dryden; docs/air.md)")
    rudder: Rudder = section(Rudder)
    gear: Gear = section(Gear)
    frame: Frame = section(Frame)
    mjcf: str | None = param(
        None, "-", doc="your own vehicle: an MJCF file (a path) whose one body is the vehicle, "
                       "with rotor sites rotor1..N, thrust actuators thrust1..N on them (their "
                       "gear's yaw sign: the spin), sphere feet foot1..4 on sprung slide legs "
                       "leg1..4 (docs/aircraft.md); its mass and inertia are the file's "
                       "(vehicle.mass and inertia, if given, must equal them), its gear the "
                       "file's; frame and gear keys do not apply")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Simulation:
    timestep: float = param(0.001, "s", positive)
    control_period: float = param(0.01, "s", positive)
    duration: float = param(120.0, "s", positive)
    flight_physics: str = param(
        "full", "-", one_of("full", "contact", "off"),
        doc="landings, far above the deck: 'contact' skips collision detection (bit-identical), "
            "'full' also the legs' unloaded joint stops (~1e-9 m; ~25 % cheaper), 'off' neither")
    flight_timestep: float = param(
        0.0, "s", nonnegative,
        doc="landings, where flight physics applies: the physics step there, a whole number of "
            "timesteps that divides control_period; 0: control_period (one step per control "
            "step); the reference (every step at timestep): timestep (docs/speed.md)")
    flight_model: bool = param(
        False, "-",
        doc="landings, where flight physics applies at flight_timestep: step those simulations "
            "on a model of the vehicle alone (no deck, its legs' joints removed and their bodies "
            "fused into it: the same mass and inertia), the state handed over every control "
            "step, both ways (docs/speed.md; issue 31)")
    locked_timestep: float = param(
        0.002, "s", positive,
        doc="landings, the vehicle welded to the deck (locked): the physics step there (not "
            "below timestep), a whole number of timesteps that divides control_period; at most "
            "half the feet's contact time constant (5 ms), which MuJoCo would otherwise soften; "
            "the reference: timestep (docs/speed.md)")
    fine_height: float = param(
        3.0, "m", positive,
        doc="landings: the feet's height above the deck below which the loop steps one "
            "timestep at a time (and after a first contact until landed), so that the last "
            "metres of the descent and the contact are flown at the physics rate; 3 m keeps "
            "sea state 5's and the envelope's touchdown medians within 1 mm and 1 mm/s of the "
            "reference (docs/speed.md; 1 m moved them 2.1 mm and 5.4 mm/s)")

    @property
    def substeps(self) -> int:
        return round(self.control_period / self.timestep)

    @property
    def flight_step(self) -> float:
        """The physics step in flight (flight_timestep, 0: the control period), s."""
        return self.flight_timestep or self.control_period

    @property
    def flight_substeps(self) -> int:
        """Physics steps per control period in flight; 0: the same as elsewhere (off)."""
        return self._substeps(self.flight_step)

    @property
    def locked_step(self) -> float:
        """The physics step of a vehicle welded to the deck, s (locked_timestep, not below
        timestep)."""
        return max(self.locked_timestep, self.timestep)

    @property
    def locked_substeps(self) -> int:
        """Physics steps per control period while locked; 0: the same as elsewhere (off)."""
        return self._substeps(self.locked_step)

    def _substeps(self, h: float) -> int:
        """Physics steps of h s per control period; 0 where h is timestep (no second rate)."""
        return 0 if h == self.timestep else round(self.control_period / h)


@dataclasses.dataclass(frozen=True, kw_only=True)
class PID:
    kp: float = param(0.0, "-", nonnegative)
    ki: float = param(0.0, "-", nonnegative)
    kd: float = param(0.0, "-", nonnegative)


def _pid(kp: float, ki: float, kd: float) -> Any:
    return dataclasses.field(default_factory=lambda: PID(kp=kp, ki=ki, kd=kd),
                             metadata={"unit": "", "checks": ()})


@dataclasses.dataclass(frozen=True, kw_only=True)
class Gains:
    """PID gains (Table 3). z: N/m; x, y: rad/m; theta, phi: N m/rad; psi: N m/rad."""

    z: PID = _pid(297.08, 55.6, 389.0)
    x: PID = _pid(0.5, 0.05, 0.5)
    y: PID = _pid(0.5, 0.05, 0.5)
    theta: PID = _pid(0.324, 0.0, 0.383)
    phi: PID = _pid(0.324, 0.0, 0.383)
    psi: PID = _pid(0.00485, 3.83e-5, 0.0518)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Controller:
    """The PID cascade of section 3.6.1 and its mixer."""

    profile: str = param("paper", "-", one_of("paper", "mjlander"),
                         doc="paper: eqs. (22)-(34) with Table 3 gains; mjlander: the options "
                             "below on and tuned gains (keys given explicitly still win)")
    feedforward: bool = param(False, "-", doc="reference acceleration (and, with derivative on "
                              "measurement, velocity) into tilt and thrust (not in the paper)")
    gravity_feedforward: bool = param(False, "-", doc="m g added to u_zb")
    derivative_on_measurement: bool = param(False, "-")
    derivative_filter: float = param(0.0, "rad/s", nonnegative, doc="0: off")
    anti_windup: bool = param(False, "-")
    filter_reference: bool = param(False, "-", doc="the reference through the position filter, "
                                   "so its lag cancels")
    disturbance_observer: float = param(0.0, "rad/s", nonnegative,
                                        doc="bandwidth of an observer of the external (wind, "
                                            "drag) acceleration, fed forward into tilt and "
                                            "thrust; 0: off")
    torque_observer: float = param(0.0, "rad/s", nonnegative,
                                   doc="bandwidth of an observer of the external pitch and roll "
                                       "torque (the airwake's gradient), cancelled; 0: off")
    torque_observer_limit: float = param(0.0, "N m", nonnegative,
                                         doc="bound on its estimate; 0: the Table 2 limit")
    attitude_rate_limit: float = param(0.0, "rad/s", nonnegative,
                                       doc="bound on the attitude demand's rate fed forward; "
                                           "0: none")
    tilt_feedforward: bool = param(
        True, "-", doc="with feedforward: the reference's horizontal velocity and acceleration "
                       "into the tilt and the attitude demand's rate into the attitude loops; "
                       "false: the vertical feedforward alone (a vehicle of real inertia, whose "
                       "rotors cannot give the noise's attitude demands: docs/aircraft.md)")
    mixer: str = param("desaturate", "-", one_of(*MIXERS),
                       doc="desaturate: keep roll/pitch, then thrust, give up yaw first; "
                           "clip: each motor clipped to [0, omega_max] (a real ESC; not in the "
                           "paper); ideal: the paper's, motor speeds as computed (no clip, "
                           "negative thrust allowed)")
    max_tilt_deg: float = param(45.0, "deg", positive, lambda v: None if v < 90 else "must be < 90",
                                doc="saturation of theta_d, phi_d (Table 2: pi/4)")
    gains: Gains = section(Gains)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Airwake:
    """The airwake over the flight deck (mjlander.world.air.airwake; wind.model: dryden) for wind
    over deck from any direction: peak fractions of the wind over deck, our choices of the order
    reported (the SFS2 frigate shape in head winds; bluff-body separation in beam and stern
    winds). The hangar's place and size come from the deck model's 'bridge' block, the deck's
    from its 'deck' box, the freeboard from ship.deck_height - wind.sea_level."""

    enabled: bool = param(True, "-")
    deficit: float = param(0.4, "-", fraction, doc="along-wind velocity deficit behind the hangar")
    downwash: float = param(0.15, "-", fraction, doc="downwash in the roof's shear layer")
    intensity: float = param(0.15, "-", fraction, doc="added turbulence intensity there")
    decay: float = param(2.0, "hangar heights", positive, doc="the deficit's decay length aft")
    edge_height: float = param(0.35, "freeboards", nonnegative, lambda v: None if v <= 2 else
                               "must be <= 2", doc="the separation bubble's height over a "
                               "leading deck edge (beam: the windward edge; stern: the transom)")
    edge_length: float = param(3.0, "freeboards", positive, lambda v: None if v <= 20 else
                               "must be <= 20", doc="its reattachment length")
    edge_reverse: float = param(0.2, "-", fraction, doc="the reversed flow under it, fraction "
                                "of the crossing wind")
    edge_intensity: float = param(0.2, "-", fraction, doc="added turbulence intensity in its "
                                  "shear layer")
    face_deficit: float = param(0.5, "-", fraction, doc="stern winds: the stagnation deficit "
                                "ahead of the hangar face")
    face_upwash: float = param(0.3, "-", fraction, doc="stern winds: the upwash over the face")
    field: str | None = param(None, "-", doc="a CFD airwake in place of the parametric one: a "
                              "NetCDF or CSV mean velocity field on a regular grid per wind-over-"
                              "deck direction (mjlander.world.air.airwake_field)")
    per_rotor: bool = param(True, "-", doc="the downwash at each rotor (its gradient a torque); "
                            "false: the centre's on all four (docs/air.md: the paper's "
                            "attitude loops cannot take the gradient)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Wind:
    """Wind of eqs. (14)-(18) (model: paper): steady per axis in [min, max] with random sign,
    plus gusts; or (model: dryden) a mean wind over the sea with Dryden turbulence, the hangar's
    airwake and the deck's ground effect (mjlander.world.air.turbulence,
    mjlander.world.air.airwake)."""

    enabled: bool = param(False, "-")
    model: str = param("paper", "-", one_of("paper", "dryden"))
    min: float = param(10.0, "m/s", nonnegative)
    max: float = param(20.0, "m/s", nonnegative)
    gust_fraction: float = param(0.2, "-", fraction, doc="gust amplitude / steady (eq. 18: 1/5)")
    gust_sample_time: float = param(0.1, "s", positive)
    air_density: float = param(1.225, "kg/m^3", positive)
    axes: tuple[bool, bool, bool] = param((True, True, True), "-", length(3),
                                          doc="which world axes (x, y, z) have wind")
    # model: dryden
    speed: float = param(10.0, "m/s", nonnegative, lambda v: None if v <= 60 else
                         "must be <= 60", doc="mean wind at reference_height (dryden)")
    direction_deg: float = param(0.0, "deg", doc="where it comes from: nautical (relative_to: "
                                 "earth) or off the bow, positive from starboard (ship)")
    relative_to: str = param("earth", "-", one_of("earth", "ship"),
                             doc="ship: speed and direction are the wind over deck (a ship "
                                 "on a steady course)")
    reference_height: float = param(10.0, "m", positive, doc="above the sea")
    roughness: float = param(2e-4, "m", positive, doc="the sea's roughness length z0")
    sea_level: float = param(0.0, "m", doc="world z of the mean sea surface")
    turbulence: bool = param(True, "-", doc="turbulence (turbulence_model)")
    turbulence_model: str = param("dryden", "-", one_of("dryden", "marine"),
                                  doc="dryden: MIL-F-8785C low altitude; marine: the marine "
                                      "surface layer (u* from the log profile with Charnock's "
                                      "roughness, Kaimal spectra: "
                                      "mjlander.world.air.surface_layer)")
    charnock: float | None = param(None, "-", positive, lambda v: None if v <= 0.1 else
                                   "must be <= 0.1", doc="Charnock's alpha in z0 = alpha u*^2 / "
                                   "g (turbulence_model: marine); default COARE 3.0's, 0.011 to "
                                   "0.018 with the wind")
    ground_effect: bool = param(True, "-", doc="the deck's ground effect on each rotor "
                                "(Cheeseman-Bennett)")
    airwake: Airwake = section(Airwake)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Sensors:
    """Sensor noise and first-order filters (section 2.4, Table 5)."""

    noise: bool = param(True, "-")
    position_variance: float = param(0.001, "m^2", nonnegative)
    position_sample_time: float = param(0.01, "s", positive)
    angle_variance: float = param(0.0001, "rad^2", nonnegative)
    angle_sample_time: float = param(0.01, "s", positive)
    translation_cutoff: float = param(13.0, "rad/s", positive)
    rotation_cutoff: float = param(31.0, "rad/s", positive)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Reference:
    """Desired path. kind: hover (point), lissajous, spiral.

    hover:     p = center
    lissajous: x = cx + ax sin(wx t), y = cy + ay sin(wy t), z = cz + vz t
    spiral:    x = cx + r sin(w t), y = cy + r (1 - cos(w t)), z = cz + vz t
    """

    kind: str = param("hover", "-", one_of("hover", "lissajous", "spiral"))
    center: tuple[float, float, float] = param((0.0, 0.0, 0.0), "m", length(3))
    amplitude: tuple[float, float] = param((5.0, 5.0), "m", length(2), all_of(nonnegative))
    frequency: tuple[float, float] = param((0.2, 0.4), "rad/s", length(2), all_of(nonnegative))
    radius: float = param(5.0, "m", nonnegative)
    angular_rate: float = param(0.2, "rad/s", nonnegative)
    climb_rate: float = param(0.0, "m/s")
    heading_mode: str = param("fixed", "-", one_of("fixed", "path"))
    heading_deg: float = param(0.0, "deg", doc="nautical: clockwise from north")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Stabilisers:
    """Active fin stabilisers (mjlander.world.ship.stabilisers): a pair of fins whose angle
    follows the roll and its rate, saturating at max_angle_deg. The defaults are our sizing
    for the frigate: full fin angle at 15 m/s heels it 3.5 deg in calm water (the design rule
    of 3-4 deg quoted with the fins' 66 % roll reduction in irregular seas by the Nippon
    Foundation's ship design guidance, 2000)."""

    fin_area: float = param(1.5, "m^2", positive, doc="each fin's planform area")
    lift_slope: float = param(3.0, "1/rad", positive, doc="dC_L/d alpha of a fin")
    lever: float = param(7.5, "m", positive, doc="roll axis to each fin's centre of lift")
    max_angle_deg: float = param(25.0, "deg", lambda v: None if 0 < v <= 40 else
                                 "must be in (0, 40]", doc="the fins' angle limit")
    roll_gain: float = param(1.0, "rad/rad", nonnegative, doc="fin angle per rad of roll")
    roll_rate_gain: float = param(8.0, "s", nonnegative, doc="fin angle per rad/s of roll rate")


@dataclasses.dataclass(frozen=True, kw_only=True)
class DeckNoise:
    """Noise on the deck measurement the vehicle receives (ship MRU over datalink)."""

    position_std: float = param(0.02, "m", nonnegative)
    velocity_std: float = param(0.02, "m/s", nonnegative)
    heading_std_deg: float = param(0.1, "deg", nonnegative)
    # a rolling deck's motion reference unit (MRU) also reports roll and pitch and their rates;
    # a ship's MRU is good to about 0.02 deg (e.g. Kongsberg MRU 5: 0.008 deg roll and pitch),
    # the default allows for the datalink's quantisation and the mounting
    attitude_std_deg: float = param(0.05, "deg", nonnegative, doc="roll and pitch (MRU)")
    attitude_rate_std_deg: float = param(0.1, "deg/s", nonnegative,
                                         doc="roll and pitch rates (MRU)")


# sea states 3-7, open-ocean North Atlantic: most probable significant wave height, m, and modal
# (peak) period, s: the open-ocean North Atlantic table of NATO STANAG 4194 (1983), after
# Bales, "Designing ships to the natural environment" (1983)
SEA_STATES = {3: (0.88, 7.5), 4: (1.88, 8.8), 5: (3.25, 9.7), 6: (5.0, 12.4), 7: (7.5, 15.0)}
KNOT = 1852.0 / 3600.0    # m/s
# the same table's mean of the sustained wind that generates each sea state fully developed,
# kn at 19.5 m above the sea (Faltinsen 1990 table 2.3 after Lee et al. 1985; Bales 1983), and
# at 10 m by the table's own 1/7 power law, V(h) = V(19.5 m) (h / 19.5)^(1/7), m/s
SEA_STATE_WIND_KN = {3: 13.5, 4: 19.0, 5: 24.5, 6: 37.5, 7: 51.5}
SEA_STATE_WIND = {k: v * KNOT * (10.0 / 19.5) ** (1.0 / 7.0) for k, v in SEA_STATE_WIND_KN.items()}
# cos-2s spreading: Goda's s_max for wind waves and for swell of short decay distance (Goda,
# Random Seas and Design of Maritime Structures, 2000, sec. 2.3, after Mitsuyasu et al. 1975)
WIND_SEA_SPREADING, SWELL_SPREADING = 10.0, 25.0


@dataclasses.dataclass(frozen=True, kw_only=True)
class Swell:
    """A swell beside the wind sea: a second JONSWAP system with its own height, period,
    direction and spreading (its components from each simulation's stream "swell"; the sea is
    the two systems' sum, the ship's response their sum)."""

    hs: float = param(1.5, "m", positive, lambda v: None if v <= 20 else "must be <= 20",
                      doc="significant wave height")
    tp: float = param(14.0, "s", lambda v: None if 4 <= v <= 30 else "must be in [4, 30]",
                      doc="peak period")
    gamma: float = param(5.0, "-", lambda v: None if 1 <= v <= 10 else "must be in [1, 10]",
                         doc="JONSWAP peak enhancement (narrow for a swell: our choice)")
    direction_deg: float = param(0.0, "deg", doc="nautical: where the swell comes from")
    spreading: float = param(SWELL_SPREADING, "-", positive, lambda v: None if v <= 100 else
                             "must be <= 100", doc="cos-2s s (Goda: 25 for swell of short "
                             "decay distance, 75 long)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Sea:
    """An irregular, directional sea (mjlander.world.sea.waves): a spectrum, its direction and
    spreading.

    Either hs and tp, or sea_state (3-7, SEA_STATES), which then sets both.
    """

    model: str = param("spectrum", "-", one_of("spectrum", "sinusoid"),
                       doc="spectrum: this irregular sea moves the deck in six degrees of "
                           "freedom through the ship's response at its speed; sinusoid: the "
                           "paper's heave "
                           "(ship.wave_*), as when ship.sea is left out")
    spectrum: str = param("jonswap", "-", one_of("jonswap", "pierson_moskowitz"))
    gamma: float = param(3.3, "-", lambda v: None if 1 <= v <= 10 else "must be in [1, 10]",
                         doc="JONSWAP peak enhancement (1: Pierson-Moskowitz)")
    hs: float = param(3.25, "m", positive, lambda v: None if v <= 30 else "must be <= 30",
                      doc="significant wave height, 4 sqrt(m0)")
    tp: float = param(9.7, "s", positive, lambda v: None if 2 <= v <= 30 else
                      "must be in [2, 30]", doc="peak (modal) period")
    sea_state: int | None = param(None, "-", lambda v: None if v in SEA_STATES else
                                  "must be 3, 4, 5, 6 or 7", doc="sets hs and tp (SEA_STATES)")
    wave_direction_deg: float = param(0.0, "deg", doc="nautical: where the waves come from")
    spreading: float = param(0.0, "-", nonnegative, lambda v: None if v <= 100 else
                             "must be <= 100",
                             doc="s of the cos-2s spreading function; 0: long-crested")
    components: int = param(120, "-", lambda v: None if 100 <= v <= 2000 else
                            "must be 100 to 2000", doc="frequency components per direction band")
    directions: int = param(9, "-", lambda v: None if 1 <= v <= 36 and v % 2 else
                            "must be odd, 1 to 35", doc="direction bands when spreading > 0")
    from_wind: bool = param(False, "-", doc="the waves come from each simulation's true wind "
                            "direction (the wind sea of its weather), not wave_direction_deg")
    swell: Swell | None = optional_section(Swell)

    @property
    def significant_height(self) -> float:
        return SEA_STATES[self.sea_state][0] if self.sea_state is not None else self.hs

    @property
    def peak_period(self) -> float:
        return SEA_STATES[self.sea_state][1] if self.sea_state is not None else self.tp

    def systems(self) -> tuple[Sea, ...]:
        """The sea's wave systems, each a long- or short-crested JONSWAP of its own: this
        (the wind sea) and its swell if any (as a Sea whose wave_direction_deg is the swell's)."""
        if self.swell is None:
            return (self,)
        w = self.swell
        swell = Sea(spectrum="jonswap", gamma=w.gamma, hs=w.hs, tp=w.tp,
                    wave_direction_deg=w.direction_deg, spreading=w.spreading,
                    components=self.components, directions=self.directions)
        return (self, swell)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Weather:
    """Sea and wind that belong together (docs/weather.md): a sea state (or hs and tp) and the
    true wind at 10 m above the sea, with defaults that follow from them and can each be given:
    the sea state's mean wind (SEA_STATE_WIND), a wind sea from the wind's direction with
    cos-2s spreading, an optional swell, turbulence of the marine surface layer. It sets the
    scenario's sea (Scenario.sea: in place of ship.sea) and its wind (Scenario.air: the
    wind over the sea of wind.model dryden, on, at 10 m; the wind section's airwake, ground
    effect, sea level, roughness, Charnock and air density still apply, its mean wind and
    turbulence keys are refused beside a weather)."""

    sea_state: int | None = param(None, "-", lambda v: None if v in SEA_STATES else
                                  "must be 3, 4, 5, 6 or 7",
                                  doc="sets hs, tp and wind_speed (SEA_STATES, SEA_STATE_WIND)")
    hs: float | None = param(None, "m", positive, lambda v: None if v <= 30 else
                             "must be <= 30", doc="significant wave height (default the sea "
                             "state's)")
    tp: float | None = param(None, "s", lambda v: None if 2 <= v <= 30 else
                             "must be in [2, 30]", doc="peak period (default the sea state's)")
    gamma: float = param(3.3, "-", lambda v: None if 1 <= v <= 10 else "must be in [1, 10]",
                         doc="the wind sea's JONSWAP peak enhancement")
    wind_speed: float | None = param(None, "m/s", nonnegative, lambda v: None if v <= 60 else
                                     "must be <= 60", doc="true wind, mean at 10 m above the "
                                     "sea (default the sea state's)")
    wind_direction_deg: float = param(0.0, "deg", doc="nautical: where the wind comes from")
    wave_direction_deg: float | None = param(None, "deg", doc="where the wind sea comes from "
                                             "(default the wind's)")
    spreading: float = param(WIND_SEA_SPREADING, "-", nonnegative, lambda v: None if v <= 100
                             else "must be <= 100", doc="the wind sea's cos-2s s (Goda: 10 for "
                             "wind waves; 0: long-crested)")
    turbulence: str = param("marine", "-", one_of("marine", "dryden", "none"),
                            doc="marine: the marine surface layer; dryden: MIL-F-8785C")
    swell: Swell | None = optional_section(Swell)

    @property
    def significant_height(self) -> float:
        return self.hs if self.hs is not None else SEA_STATES[self.sea_state][0]

    @property
    def peak_period(self) -> float:
        return self.tp if self.tp is not None else SEA_STATES[self.sea_state][1]

    @property
    def mean_wind(self) -> float:
        """The true wind at 10 m, m/s."""
        return self.wind_speed if self.wind_speed is not None else SEA_STATE_WIND[self.sea_state]

    def sea(self) -> Sea:
        """The weather's sea: its wind sea (from the wind's direction unless wave_direction_deg
        is given) and swell."""
        return Sea(spectrum="jonswap", gamma=self.gamma, hs=self.significant_height,
                   tp=self.peak_period, sea_state=self.sea_state if self.hs is None and
                   self.tp is None else None,
                   wave_direction_deg=(self.wave_direction_deg if self.wave_direction_deg
                                       is not None else self.wind_direction_deg),
                   from_wind=self.wave_direction_deg is None, spreading=self.spreading,
                   swell=self.swell)

    def wind(self, wind: Wind) -> Wind:
        """wind (the scenario's wind section) with the weather's mean wind over the sea."""
        return dataclasses.replace(wind, enabled=True, model="dryden", speed=self.mean_wind,
                                   direction_deg=self.wind_direction_deg, relative_to="earth",
                                   reference_height=10.0,
                                   turbulence=self.turbulence != "none",
                                   turbulence_model=("dryden" if self.turbulence == "dryden"
                                                     else "marine"))


@dataclasses.dataclass(frozen=True, kw_only=True)
class Ship:
    """Ship motion (section 3.5), defaults from Table 5."""

    start: tuple[float, float] = param((500.0, 300.0), "m", length(2))
    heading_deg: float = param(300.0, "deg", doc="nautical, clockwise from north")
    turn_rate_deg: float = param(2.0, "deg/s", doc="positive turns clockwise (to starboard)")
    speed: float = param(15.0, "m/s", nonnegative)
    deck_height: float = param(-20.0, "m", doc="mean height of the deck surface")
    wave_amplitude: float = param(5.0, "m", nonnegative,
                                  doc="the paper's sinusoidal heave (without ship.sea)")
    wave_frequency: float = param(0.75, "rad/s", positive)
    wave_phase: float = param(2.2, "rad")
    changes: tuple[tuple[float, float, float], ...] = param(
        (), "s, m/s, deg/s", doc="schedule of (time, speed, turn rate) changes during the run")
    deck_noise: DeckNoise = section(DeckNoise)
    sea: Sea | None = optional_section(Sea)
    response: str | None = param(None, "-", doc="the ship's response in a spectral sea: a "
                                 "hydrodynamic database (an npz of mjlander.world.ship."
                                 "hydrodynamics.HullData's keys, as scripts/ship_raos.py "
                                 "writes) or an imported response table (mjlander ship "
                                 "import); default the frigate's")
    stabilisers: Stabilisers | None = optional_section(Stabilisers)
    spot: tuple[float, float, float] = param(
        (-45.0, 0.0, 5.0), "m", length(3),
        doc="on a rolling deck, the landing spot from the ship's centre of motion, ship axes (x "
            "forward, y to port, z up); the frigate's helideck is 45 m aft, 5 m up")
    motion: str | None = param(None, "-", doc="a recorded ship motion replayed on the deck (a "
                               "CSV of time and the six motions: mjlander.world.ship.recorded), "
                               "in place of a sea")


def _range(v: tuple) -> str | None:
    return None if v[0] <= v[1] else "must be [low, high] with low <= high"


def rng_field(unit: str, key: str) -> Any:
    """A [low, high] range of the scenario's key (section.field): both ends must pass that
    key's own checks (mjlander.config.load)."""
    return dataclasses.field(default=None, metadata={"unit": unit, "checks": (_range,),
                                                     "key": key})


@dataclasses.dataclass(frozen=True, kw_only=True)
class Randomize:
    """Per-run ranges [low, high] drawn uniformly from each run's seed (Monte Carlo).

    A run with seed s draws the same values alone (mjlander land --seed s) as in a batch.
    """

    ship_speed: tuple[float, float] | None = rng_field("m/s", "ship.speed")
    ship_heading_deg: tuple[float, float] | None = rng_field("deg", "ship.heading_deg")
    ship_turn_rate_deg: tuple[float, float] | None = rng_field("deg/s", "ship.turn_rate_deg")
    wave_amplitude: tuple[float, float] | None = rng_field("m", "ship.wave_amplitude")
    wave_frequency: tuple[float, float] | None = rng_field("rad/s", "ship.wave_frequency")
    wave_phase: tuple[float, float] | None = rng_field("rad", "ship.wave_phase")
    wind_min: tuple[float, float] | None = rng_field("m/s", "wind.min")
    wind_max: tuple[float, float] | None = rng_field("m/s", "wind.max")


def _open_unit(v: float) -> str | None:
    return None if 0 <= v < 1 else "must be in [0, 1) (the thrust left: 0 a dead rotor)"


@dataclasses.dataclass(frozen=True, kw_only=True)
class Faults:
    """A failure in flight (mjlander.vehicle.faults): from its time on a rotor turns at thrust x
    its commanded speed (kind thrust: its thrust and drag torque with it, a failing motor), or
    stops for duration s and comes back (kind dropout: an ESC that cuts out and re-arms), or a
    rudder holds the deflection it had (kind rudder: stuck; the paper's frame). Detected, the
    allocation re-plans on the rotors left (the demand's pseudo-inverse through them)
    detection_delay s later."""

    kind: str = param("thrust", "-", one_of("thrust", "dropout", "rudder"),
                      doc="thrust: the rotor at a fraction from the fault on; dropout: the rotor "
                          "dead for duration s, then back; rudder: the rotor's rudder stuck")
    rotor: int = param(1, "-", positive, doc="which rotor (or its rudder), counted from 1 as "
                                               "vehicle.frame's")
    phase: str | None = param(
        None, "-", one_of("approach", "align", "hold", "descend", "go_around", "touchdown"),
        doc="landings: time (or time_range) counts from the first entry into this phase, not "
            "from the start (a phase the run never enters: no fault)")
    duration: float = param(1.0, "s", positive, doc="dropout: how long the rotor is dead (our "
                            "default)")
    time: float = param(100.0, "s", nonnegative, doc="when (time_range: drawn per run)")
    time_range: tuple[float, float] | None = param(
        None, "s", _range, all_of(nonnegative),
        doc="[low, high]: each run's fault time drawn uniformly from its seed (stream 'fault'; "
            "a Monte Carlo over fault times)")
    thrust: float = param(0.0, "-", _open_unit, doc="the thrust left, a fraction of the "
                          "commanded (0: the rotor dead)")
    detected: bool = param(True, "-", doc="the controller is told: the allocation re-plans")
    detection_delay: float = param(0.0, "s", nonnegative)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Metrics:
    window_start_fraction: float = param(0.25, "-", lambda v: None if 0 <= v < 1
                                         else "must be in [0, 1)",
                                         doc="Table 4: errors over the final 75 % of the run")
    settle_tolerance: float = param(0.1, "m", positive)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Divergence:
    max_tilt_deg: float = param(90.0, "deg", positive, doc="beyond this the vehicle is tumbling")
    max_error: float = param(1000.0, "m", positive, doc="beyond this the run has diverged")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Scenario:
    name: str = param("scenario", "-")
    description: str = param("", "-")
    simulation: Simulation = section(Simulation)
    vehicle: Vehicle = section(Vehicle)
    controller: Controller = section(Controller)
    wind: Wind = section(Wind)
    sensors: Sensors = section(Sensors)
    reference: Reference = section(Reference)
    metrics: Metrics = section(Metrics)
    divergence: Divergence = section(Divergence)
    ship: Ship | None = optional_section(Ship)
    landing: Landing | None = optional_section(Landing)
    randomize: Randomize | None = optional_section(Randomize)
    weather: Weather | None = optional_section(Weather)
    faults: Faults | None = optional_section(Faults)

    def replace(self, **changes: Any) -> Scenario:
        return dataclasses.replace(self, **changes)

    @property
    def sea(self) -> Sea | None:
        """The sea the ship is in: the weather's, else ship.sea (None: none, or no ship)."""
        if self.ship is None:
            return None
        return self.weather.sea() if self.weather is not None else self.ship.sea

    @property
    def air(self) -> Wind:
        """The wind the vehicle flies in: the wind section, with the weather's mean wind over
        the sea if there is a weather section."""
        return self.weather.wind(self.wind) if self.weather is not None else self.wind

    @property
    def spectral(self) -> bool:
        """Whether a spectral sea moves the ship."""
        return self.sea is not None and self.sea.model == "spectrum"

    @property
    def rolls(self) -> bool:
        """Whether the deck rolls and pitches: a spectral sea or a recorded motion."""
        return self.spectral or (self.ship is not None and self.ship.motion is not None)


# --- loading ---------------------------------------------------------------------------------------
