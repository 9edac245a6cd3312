"""Scenario configuration: frozen dataclasses loaded from YAML.

Every value is SI (m, s, kg, rad, N) unless its name says otherwise (``*_deg``: degrees). Loading
rejects unknown keys, wrong types, non-finite numbers and values out of range with a
:class:`ConfigError` whose message names the key, its unit and the value.

The defaults are the paper's: Table 1 (vehicle), Table 2 (limits), Table 3 (gains), Table 5
(sensors, ship, landing).
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import yaml

from mjlander.resources import gains_dir, scenario_path


class ConfigError(ValueError):
    """A scenario value that is missing, unknown, of the wrong type or out of range."""


# --- field helpers -------------------------------------------------------------------------------

Check = Callable[[Any], str | None]


def positive(v: float) -> str | None:
    return None if v > 0 else "must be > 0"


def nonnegative(v: float) -> str | None:
    return None if v >= 0 else "must be >= 0"


def fraction(v: float) -> str | None:
    return None if 0 <= v <= 1 else "must be in [0, 1]"


def open_fraction(v: float) -> str | None:
    return None if 0 < v < 1 else "must be in (0, 1)"


def one_of(*names: str) -> Check:
    def check(v: str) -> str | None:
        return None if v in names else f"must be one of {', '.join(names)}"

    return check


def all_of(check: Check) -> Check:
    """Apply a scalar check to each element of a sequence."""

    def each(v: tuple) -> str | None:
        for x in v:
            msg = check(x)
            if msg:
                return f"every element {msg}"
        return None

    return each


def length(n: int) -> Check:
    def check(v: tuple) -> str | None:
        return None if len(v) == n else f"must have {n} elements"

    return check


def param(default: Any, unit: str, *checks: Check, doc: str = "") -> Any:
    """A dataclass field carrying its unit and validators."""
    kw: dict[str, Any] = {"metadata": {"unit": unit, "checks": checks, "doc": doc}}
    if isinstance(default, (list, dict)):
        raise TypeError("use tuples for sequence defaults")
    kw["default"] = default
    return dataclasses.field(**kw)


def section(cls: type) -> Any:
    return dataclasses.field(default_factory=cls, metadata={"unit": "", "checks": ()})


def optional_section(cls: type) -> Any:
    """A section that is absent (None) unless the YAML gives it; ``{}`` means all defaults."""
    return dataclasses.field(default=None, metadata={"unit": "", "checks": (), "section": cls})


# --- sections --------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, kw_only=True)
class Rudder:
    """Rudder under each propeller (paper sections 3.1.1, 3.4 and 4.1)."""

    k_r: float = param(1.2, "-", lambda v: None if v >= 1 else "must be >= 1 (1: no rudder)",
                       doc="yaw gain of eq. (21): total yaw torque = k_r * u_psi")
    max_deflection_deg: float = param(15.0, "deg", positive,
                                      lambda v: None if v < 90 else "must be < 90")
    lateral_force_ratio: float = param(0.15, "-", nonnegative,
                                       doc="rudder side force / propeller thrust at full deflection")
    thrust_loss: float = param(0.038, "-", lambda v: None if 0 <= v < 1 else "must be in [0, 1)",
                               doc="thrust lost at full deflection (CFD: 3.8 % at 15 deg)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Gear:
    """Sprung, damped landing legs (one slide joint each)."""

    stiffness: float = param(4000.0, "N/m", positive)
    damping: float = param(400.0, "N s/m", nonnegative)
    stroke: float = param(0.3, "m", positive)
    friction: float = param(0.8, "-", nonnegative)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Vehicle:
    """Quadrotor physical parameters (Table 1)."""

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
    rudder: Rudder = section(Rudder)
    gear: Gear = section(Gear)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Simulation:
    timestep: float = param(0.001, "s", positive)
    control_period: float = param(0.01, "s", positive)
    duration: float = param(120.0, "s", positive)
    flight_physics: str = param(
        "full", "-", one_of("full", "contact", "off"),
        doc="landings, far above the deck: 'contact' skips collision detection (bit-identical), "
            "'full' also the legs' unloaded joint stops (~1e-9 m; ~25 % cheaper), 'off' neither")

    @property
    def substeps(self) -> int:
        return round(self.control_period / self.timestep)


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
    mixer: str = param("desaturate", "-", one_of("desaturate", "clip"),
                       doc="desaturate: keep roll/pitch, then thrust, give up yaw first; "
                           "clip: the paper's per-motor clip")
    max_tilt_deg: float = param(45.0, "deg", positive, lambda v: None if v < 90 else "must be < 90",
                                doc="saturation of theta_d, phi_d (Table 2: pi/4)")
    gains: Gains = section(Gains)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Wind:
    """Wind of eqs. (14)-(18): steady per axis in [min, max] with random sign, plus gusts."""

    enabled: bool = param(False, "-")
    min: float = param(10.0, "m/s", nonnegative)
    max: float = param(20.0, "m/s", nonnegative)
    gust_fraction: float = param(0.2, "-", fraction, doc="gust amplitude / steady (eq. 18: 1/5)")
    gust_sample_time: float = param(0.1, "s", positive)
    air_density: float = param(1.225, "kg/m^3", positive)
    axes: tuple[bool, bool, bool] = param((True, True, True), "-", length(3),
                                          doc="which world axes (x, y, z) have wind")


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
class DeckNoise:
    """Noise on the deck measurement the vehicle receives (ship MRU over datalink)."""

    position_std: float = param(0.02, "m", nonnegative)
    velocity_std: float = param(0.02, "m/s", nonnegative)
    heading_std_deg: float = param(0.1, "deg", nonnegative)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Ship:
    """Ship motion (section 3.5), defaults from Table 5."""

    start: tuple[float, float] = param((500.0, 300.0), "m", length(2))
    heading_deg: float = param(300.0, "deg", doc="nautical, clockwise from north")
    turn_rate_deg: float = param(2.0, "deg/s", doc="positive turns clockwise (to starboard)")
    speed: float = param(15.0, "m/s", nonnegative)
    deck_height: float = param(-20.0, "m", doc="mean height of the deck surface")
    wave_amplitude: float = param(5.0, "m", nonnegative)
    wave_frequency: float = param(0.75, "rad/s", positive)
    wave_phase: float = param(2.2, "rad")
    changes: tuple[tuple[float, float, float], ...] = param(
        (), "s, m/s, deg/s", doc="schedule of (time, speed, turn rate) changes during the run")
    deck_noise: DeckNoise = section(DeckNoise)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Success:
    """When a landing counts as a success."""

    max_position_error: float = param(0.5, "m", positive)
    max_vertical_speed: float = param(2.0, "m/s", positive)
    max_tilt_deg: float = param(30.0, "deg", positive, doc="beyond this the vehicle tipped over")
    settle_within: float = param(5.0, "s", positive)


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
    max_go_arounds: int = param(3, "-", lambda v: None if v >= 0 else "must be >= 0")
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
    success: Success = section(Success)


def _range(v: tuple) -> str | None:
    return None if v[0] <= v[1] else "must be [low, high] with low <= high"


def rng_field(unit: str) -> Any:
    return dataclasses.field(default=None, metadata={"unit": unit, "checks": (_range,)})


@dataclasses.dataclass(frozen=True, kw_only=True)
class Randomize:
    """Per-run ranges [low, high] drawn uniformly from each run's seed (Monte Carlo).

    A run with seed s draws the same values alone (mjlander land --seed s) as in a batch.
    """

    ship_speed: tuple[float, float] | None = rng_field("m/s")
    ship_heading_deg: tuple[float, float] | None = rng_field("deg")
    ship_turn_rate_deg: tuple[float, float] | None = rng_field("deg/s")
    wave_amplitude: tuple[float, float] | None = rng_field("m")
    wave_frequency: tuple[float, float] | None = rng_field("rad/s")
    wave_phase: tuple[float, float] | None = rng_field("rad")
    wind_min: tuple[float, float] | None = rng_field("m/s")
    wind_max: tuple[float, float] | None = rng_field("m/s")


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

    def replace(self, **changes: Any) -> Scenario:
        return dataclasses.replace(self, **changes)


# --- loading ---------------------------------------------------------------------------------------


def _type_name(tp: Any) -> str:
    return getattr(tp, "__name__", str(tp))


def _coerce(value: Any, tp: Any, key: str, unit: str) -> Any:
    """Check value against the annotated type tp; return it in canonical form."""
    u = f" [{unit}]" if unit and unit != "-" else ""
    origin = typing.get_origin(tp)
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key}{u}: expected true or false, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key}{u}: expected a number, got {value!r}")
        if not math.isfinite(value):
            raise ConfigError(f"{key}{u}: must be finite, got {value!r}")
        return float(value)
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key}{u}: expected an integer, got {value!r}")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{key}{u}: expected a string, got {value!r}")
        return value
    if origin is tuple and typing.get_args(tp)[-1] is Ellipsis:
        item = typing.get_args(tp)[0]
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{key}{u}: expected a list, got {value!r}")
        return tuple(_coerce(v, item, f"{key}[{i}]", unit) for i, v in enumerate(value))
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{key}{u}: expected a list of {len(args)}, got {value!r}")
        if len(value) != len(args):
            raise ConfigError(f"{key}{u}: expected {len(args)} elements, got {value!r}")
        return tuple(_coerce(v, a, f"{key}[{i}]", unit) for i, (v, a) in enumerate(zip(value, args)))
    if origin in (types.UnionType, typing.Union):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if value is None:
            return None
        return _coerce(value, args[0], key, unit)
    raise TypeError(f"unsupported config type {tp!r} for {key}")


def from_dict(cls: type, data: Any, prefix: str = "") -> Any:
    """Build dataclass cls from a mapping, validating every key."""
    where = prefix.rstrip(".") or "scenario"
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise ConfigError(f"{where}: expected a mapping of keys, got {data!r}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for k in data:
        if k not in fields:
            close = [n for n in fields if n.startswith(str(k)[:3])]
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(f"{prefix}{k}: unknown key{hint}; known keys: {', '.join(fields)}")
    kwargs = {}
    for name, f in fields.items():
        if name not in data:
            continue
        key = prefix + name
        tp = hints[name]
        value = data[name]
        sub = f.metadata.get("section")
        if sub is not None:
            kwargs[name] = None if value is None else from_dict(sub, value, key + ".")
            continue
        if dataclasses.is_dataclass(tp):
            kwargs[name] = from_dict(tp, value, key + ".")
            continue
        unit = f.metadata.get("unit", "")
        value = _coerce(value, tp, key, unit)
        for check in f.metadata.get("checks", ()) if value is not None else ():
            msg = check(value)
            if msg:
                u = f" [{unit}]" if unit and unit != "-" else ""
                raise ConfigError(f"{key}{u}: {msg}, got {value!r}")
        kwargs[name] = value
    obj = cls(**kwargs)
    _check_defaults(obj, prefix)
    return obj


def _check_defaults(obj: Any, prefix: str) -> None:
    """Cross-field checks of one section."""
    if isinstance(obj, Wind) and obj.min > obj.max:
        raise ConfigError(f"{prefix}min [m/s]: must be <= {prefix}max ({obj.max!r}), got {obj.min!r}")
    if isinstance(obj, Ship):
        for i, c in enumerate(obj.changes):
            if c[0] < 0 or c[1] < 0:
                raise ConfigError(f"{prefix}changes[{i}] [s, m/s, deg/s]: time and speed must be "
                                  f">= 0, got {list(c)!r}")
    if isinstance(obj, Simulation):
        ratio = obj.control_period / obj.timestep
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise ConfigError(
                f"{prefix}control_period [s]: must be a whole number of physics steps "
                f"({prefix}timestep = {obj.timestep!r} s), got {obj.control_period!r}")


def to_dict(obj: Any) -> Any:
    """The resolved config as plain YAML-safe data."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple):
        return [to_dict(v) for v in obj]
    return obj


def _merge(base: dict, top: dict) -> dict:
    out = dict(base)
    for k, v in top.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


# what `controller.profile: mjlander` turns on (keys given explicitly still win)
MJLANDER_PROFILE = {"feedforward": True, "gravity_feedforward": True,
                    "derivative_on_measurement": True, "anti_windup": True,
                    "filter_reference": True, "mixer": "desaturate"}


def _read_yaml(path: Path, seen: tuple = ()) -> Any:
    """A YAML file with its `include:` files merged underneath (paths relative to it)."""
    try:
        text = path.read_text()
    except OSError as e:
        raise ConfigError(f"{path}: cannot read scenario ({e.strerror})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise ConfigError(f"{path}: malformed YAML{where}: {problem}") from None
    if isinstance(data, dict) and "include" in data:
        inc = data.pop("include")
        inc = [inc] if isinstance(inc, str) else inc
        if not isinstance(inc, list) or not all(isinstance(i, str) for i in inc):
            raise ConfigError(f"{path}: include: expected a file name or a list of them, "
                              f"got {inc!r}")
        base: dict = {}
        for name in inc:
            p = (path.parent / name).resolve()
            if p in seen:
                raise ConfigError(f"{path}: include: {name} includes itself")
            sub = _read_yaml(p, seen + (p,))
            if not isinstance(sub, dict):
                raise ConfigError(f"{p}: expected a mapping of keys, got {sub!r}")
            base = _merge(base, sub)
        data = _merge(base, data)
    return data


def apply_profile(data: Any) -> Any:
    """Expand `controller.profile: mjlander` into its options and tuned gains."""
    if not isinstance(data, dict) or not isinstance(data.get("controller"), dict):
        return data
    ctrl = data["controller"]
    if ctrl.get("profile") != "mjlander":
        return data
    preset = dict(MJLANDER_PROFILE)
    tuned = gains_dir() / "mjlander.yaml"
    if tuned.exists():
        gains = (_read_yaml(tuned) or {}).get("controller", {}).get("gains", {})
        preset["gains"] = gains
    out = dict(data)
    out["controller"] = _merge(preset, ctrl)
    return out


def load_scenario(path: str | Path, *, profile: str | None = None) -> Scenario:
    """Load and validate a scenario YAML file (with its includes and profile).

    Args:
      path: the YAML file, or the name of a shipped scenario (``hover``, see
        mjlander.resources.shipped_scenarios).
      profile: force controller.profile ("paper" or "mjlander") before expanding it.

    Raises:
      ConfigError: the file is missing, is not valid YAML, or has a bad value.
    """
    path = scenario_path(path)
    data = _read_yaml(path)
    if profile is not None and isinstance(data, dict):
        ctrl = data.get("controller") if isinstance(data.get("controller"), dict) else {}
        data = dict(data, controller=dict(ctrl, profile=profile))
    return from_dict(Scenario, apply_profile(data))


def dump_yaml(obj: Any) -> str:
    return yaml.safe_dump(to_dict(obj), sort_keys=False)


def override(obj: Any, dotted: str, value: Any) -> Any:
    """Return obj with one dotted key replaced and revalidated (for sweeps and the CLI)."""
    data = to_dict(obj)
    node = data
    parts = dotted.split(".")
    for p in parts[:-1]:
        if not isinstance(node, dict) or p not in node:
            raise ConfigError(f"{dotted}: unknown key")
        if node[p] is None:
            node[p] = {}
        node = node[p]
    if not isinstance(node, dict) or parts[-1] not in node:
        raise ConfigError(f"{dotted}: unknown key")
    node[parts[-1]] = value
    return from_dict(type(obj), data)
