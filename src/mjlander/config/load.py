"""From YAML to a validated Scenario and back: includes, the `mjlander` profile, overrides."""

from __future__ import annotations

import dataclasses
import math
import re
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from mjlander.config.fields import ConfigError
from mjlander.config.landing import AR_WINDOW_MAX, ArModel
from mjlander.config.schema import (
    Frame,
    Gear,
    Randomize,
    Scenario,
    Ship,
    Simulation,
    Vehicle,
    Weather,
    Wind,
)
from mjlander.resources import gains_dir, models_dir, scenario_path, shipped_scenarios


class _Loader(yaml.SafeLoader):
    """yaml.safe_load, but 1e9 and 1.0e-6 are numbers too (YAML 1.1 wants 1.0e+9)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))


def yaml_load(text: str, what: str) -> Any:
    """Parse YAML text (a scenario file, a --set value); a syntax error is a ConfigError that
    names what and where."""
    try:
        return yaml.load(text, Loader=_Loader)   # a SafeLoader: plain data only
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise ConfigError(f"{what}: malformed YAML{where}: {problem}") from None


def _type_name(tp: Any) -> str:
    return getattr(tp, "__name__", str(tp))


def _short(value: Any) -> str:
    """repr(value), at most 60 characters (a 400-digit number stays one readable line)."""
    text = repr(value)
    return text if len(text) <= 60 else f"{text[:28]}...{text[-12:]} ({len(text)} characters)"


def _coerce(value: Any, tp: Any, key: str, unit: str) -> Any:
    """Check value against the annotated type tp; return it in canonical form."""
    u = f" [{unit}]" if unit and unit != "-" else ""
    origin = typing.get_origin(tp)
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key}{u}: expected true or false, got {_short(value)}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key}{u}: expected a number, got {_short(value)}")
        try:
            number = float(value)
        except OverflowError:   # an integer past 1.8e308
            number = math.inf
        if not math.isfinite(number):
            raise ConfigError(f"{key}{u}: must be finite, got {_short(value)}")
        return number
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key}{u}: expected an integer, got {_short(value)}")
        if abs(value) > 2**31 - 1:
            raise ConfigError(f"{key}{u}: must be within +-(2**31 - 1), got {_short(value)}")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{key}{u}: expected a string, got {_short(value)}")
        return value
    if origin is tuple and typing.get_args(tp)[-1] is Ellipsis:
        item = typing.get_args(tp)[0]
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{key}{u}: expected a list, got {_short(value)}")
        return tuple(_coerce(v, item, f"{key}[{i}]", unit) for i, v in enumerate(value))
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{key}{u}: expected a list of {len(args)}, got {_short(value)}")
        if len(value) != len(args):
            raise ConfigError(f"{key}{u}: expected {len(args)} elements, got {_short(value)}")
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
                raise ConfigError(f"{key}{u}: {msg}, got {_short(value)}")
        kwargs[name] = value
    obj = cls(**kwargs)
    _check_defaults(obj, prefix)
    return obj


def _check_user_vehicle(obj: Vehicle, prefix: str) -> None:
    """A vehicle naming its own MJCF (vehicle.mjcf): the file is there, and the frame and gear
    keys, which the file's rotors and legs replace, are left out (the model loader reads the
    file, its mass and inertia with it: mjlander.vehicle.model.resolve)."""
    if not Path(obj.mjcf).is_file():
        raise ConfigError(f"{prefix}mjcf: no such file: {obj.mjcf}")
    for key, section, what in (("frame", Frame(), "rotors"), ("gear", Gear(), "legs")):
        if getattr(obj, key) != section:
            raise ConfigError(f"{prefix}{key}: vehicle.mjcf's file brings its own {what}; "
                              f"leave {prefix}{key} out")


def _check_defaults(obj: Any, prefix: str) -> None:
    """Cross-field checks of one section."""
    if isinstance(obj, Wind) and obj.min > obj.max:
        raise ConfigError(f"{prefix}min [m/s]: must be <= {prefix}max ({obj.max!r}), got {obj.min!r}")
    if isinstance(obj, Ship):
        if obj.motion is not None and obj.sea is not None:
            raise ConfigError(f"{prefix}motion: a recorded motion replaces the sea's; give "
                              f"{prefix}motion or {prefix}sea, not both")
        if obj.response is not None and not Path(obj.response).is_file():
            raise ConfigError(f"{prefix}response: no such file: {obj.response}")
        for i, c in enumerate(obj.changes):
            if c[0] < 0 or c[1] < 0:
                raise ConfigError(f"{prefix}changes[{i}] [s, m/s, deg/s]: time and speed must be "
                                  f">= 0, got {list(c)!r}")
    if isinstance(obj, Weather) and obj.sea_state is None and (
            obj.hs is None or obj.tp is None or obj.wind_speed is None):
        raise ConfigError(f"{prefix}sea_state: a weather without a sea state needs "
                          f"{prefix}hs, {prefix}tp and {prefix}wind_speed")
    if isinstance(obj, Scenario):
        _check_scenario(obj)
    if isinstance(obj, Randomize):
        _check_ranges(obj, prefix)
    if isinstance(obj, Vehicle):
        if obj.mjcf is not None:
            _check_user_vehicle(obj, prefix)
        j = obj.inertia
        for i in range(3):
            if j[i] > (j[(i + 1) % 3] + j[(i + 2) % 3]) * (1 + 1e-9):
                raise ConfigError(f"{prefix}inertia [kg m^2]: no rigid body has one principal "
                                  f"moment above the sum of the other two, got {list(j)!r}")
    if isinstance(obj, ArModel):
        n = round(obj.window / obj.sample_period)
        if not 2 * obj.order + 2 <= n <= AR_WINDOW_MAX:
            raise ConfigError(f"{prefix}window [s]: must hold {2 * obj.order + 2} to "
                              f"{AR_WINDOW_MAX} samples of {prefix}sample_period "
                              f"({obj.sample_period!r} s) for {prefix}order {obj.order}, got "
                              f"{obj.window!r} ({n} samples)")
    if isinstance(obj, Simulation):
        if obj.duration < obj.control_period:
            raise ConfigError(f"{prefix}duration [s]: must be at least one control period "
                              f"({prefix}control_period = {obj.control_period!r} s), got "
                              f"{obj.duration!r}")
        ratio = obj.control_period / obj.timestep
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise ConfigError(
                f"{prefix}control_period [s]: must be a whole number of physics steps "
                f"({prefix}timestep = {obj.timestep!r} s), got {obj.control_period!r}")
        for key, h in (("flight_timestep", obj.flight_step), ("locked_timestep", obj.locked_step)):
            n, m = obj.control_period / h, h / obj.timestep
            if abs(n - round(n)) > 1e-9 * n or abs(m - round(m)) > 1e-9 * m or round(m) < 1:
                raise ConfigError(
                    f"{prefix}{key} [s]: must be a whole number of timesteps "
                    f"({obj.timestep!r} s) that divides control_period "
                    f"({obj.control_period!r} s), got {getattr(obj, key)!r}")


def _check_scenario(sc: Scenario) -> None:
    """Checks across sections: the weather against the ship's sea and the wind section; what
    needs a spectral sea (ship.sea or the weather's) has one."""
    if sc.weather is not None:
        if sc.ship is not None and (sc.ship.sea is not None or sc.ship.motion is not None):
            key = "ship.sea" if sc.ship.sea is not None else "ship.motion"
            raise ConfigError(f"{key}: the weather section sets the sea; give weather or {key}, "
                              "not both")
        w, default = sc.wind, Wind()
        if w.model == "paper" and w.enabled:
            raise ConfigError("wind.model: the weather's wind is the wind over the sea "
                              "(wind.model: dryden); the paper's wind takes no weather section")
        for key, unit, name in (("speed", "m/s", "wind_speed"),
                                ("direction_deg", "deg", "wind_direction_deg"),
                                ("relative_to", "-", None),
                                ("reference_height", "m", "wind_speed (at 10 m)"),
                                ("turbulence", "-", "turbulence"),
                                ("turbulence_model", "-", "turbulence")):
            if getattr(w, key) != getattr(default, key):
                to = f"weather.{name}" if name else "no weather section (a wind over deck)"
                u = f" [{unit}]" if unit != "-" else ""
                raise ConfigError(f"wind.{key}{u}: the weather sets the mean wind; give {to}, "
                                  f"got {getattr(w, key)!r}")
    sea = sc.sea
    if sea is not None and sea.model == "sinusoid" and (sea.swell is not None or sea.from_wind):
        key = "ship.sea.swell" if sea.swell is not None else "ship.sea.from_wind"
        raise ConfigError(f"{key}: the paper's sinusoidal deck has no spectral sea to add it to "
                          "(ship.sea.model: spectrum)")
    if sc.ship is None:
        return
    air = sc.air
    if air.enabled and air.model == "dryden" and air.sea_level >= sc.ship.deck_height:
        raise ConfigError(f"wind.sea_level [m]: the sea lies below the deck (ship.deck_height "
                          f"{sc.ship.deck_height!r} m; the frigate's deck is 6.3 m above its "
                          f"waterline), got {air.sea_level!r}")
    if sc.ship.response is not None and not sc.spectral:
        raise ConfigError("ship.response: a hull's database moves a deck only in a spectral "
                          "sea (ship.sea or weather)")
    if sc.ship.stabilisers is not None and not sc.spectral:
        raise ConfigError("ship.stabilisers: fins need a ship in a spectral sea (ship.sea or "
                          "weather; a recording holds its own fins' effect; the paper's "
                          "sinusoidal deck does not roll)")


def _check_ranges(obj: Randomize, prefix: str) -> None:
    """Both ends of each randomize range pass the checks of the key it draws."""
    sections = {"ship": Ship, "wind": Wind}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if value is None:
            continue
        sec, name = f.metadata["key"].split(".")
        target = next(t for t in dataclasses.fields(sections[sec]) if t.name == name)
        for end in value:
            for check in target.metadata.get("checks", ()):
                msg = check(end)
                if msg:
                    raise ConfigError(f"{prefix}{f.name} [{f.metadata['unit']}]: each end is a "
                                      f"{f.metadata['key']}, which {msg}, got {list(value)!r}")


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
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise ConfigError(f"{path}: cannot read scenario ({e.strerror})") from None
    except UnicodeDecodeError as e:
        raise ConfigError(f"{path}: not a UTF-8 text file (byte {e.start}: "
                          f"{e.object[e.start:e.start + 1]!r})") from None
    data = yaml_load(text, str(path))
    if data is None and not seen:
        raise ConfigError(f"{path}: empty scenario (no keys); a scenario needs at least a name "
                          "and the sections it changes")
    vehicle = data.get("vehicle") if isinstance(data, dict) else None
    if isinstance(vehicle, dict) and isinstance(vehicle.get("mjcf"), str):
        # a vehicle file beside its scenario: found from the scenario's folder too
        name = vehicle["mjcf"]
        beside = path.parent / name
        found = Path(name) if Path(name).is_file() else beside if beside.is_file() else None
        if found is not None:   # written into a run's config.yaml as the file it was
            data["vehicle"] = dict(vehicle, mjcf=str(found.resolve()))
    if isinstance(data, dict) and "include" in data:
        inc = data.pop("include")
        inc = [inc] if isinstance(inc, str) else inc
        if not isinstance(inc, list) or not all(isinstance(i, str) for i in inc):
            raise ConfigError(f"{path}: include: expected a file name or a list of them, "
                              f"got {inc!r}")
        base: dict = {}
        for name in inc:
            p = (path.parent / name).resolve()
            shipped = shipped_scenarios().get(Path(name).stem if Path(name).suffix in
                                              (".yaml", ".yml") else name)
            if not p.is_file() and Path(name).parent == Path(".") and shipped is not None:
                p = Path(shipped).resolve()   # a shipped scenario by name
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


def data_file(name: str, key: str) -> Path:
    """A data file a scenario names at key (ship.motion, wind.airwake.field): the path as given
    (from the working folder), else a file shipped with the package's models; otherwise a
    ConfigError naming key."""
    p = Path(name)
    if p.is_file():
        return p
    shipped = models_dir() / name
    if shipped.is_file():
        return shipped
    raise ConfigError(f"{key}: no such file: {name} (a path, or one shipped in {models_dir()})")


def dump_yaml(obj: Any) -> str:
    return yaml.safe_dump(to_dict(obj), sort_keys=False)


def override(obj: Any, dotted: str, value: Any) -> Any:
    """Return obj with one dotted key replaced and revalidated (for sweeps and the CLI).

    A key of an optional section the scenario leaves out (ship, landing, randomize) starts that
    section from its defaults.
    """
    data = to_dict(obj)
    node, cls = data, type(obj)
    parts = dotted.split(".")
    if not dotted or any(not p for p in parts):
        raise ConfigError(f"{dotted!r}: empty key (expected SECTION.KEY, e.g. "
                          "wind.max)")
    for i, p in enumerate(parts):
        fields = {f.name: f for f in dataclasses.fields(cls)}
        where = ".".join(parts[:i + 1])
        if p not in fields:
            raise ConfigError(f"{where}: unknown key; known keys"
                              f"{' of ' + '.'.join(parts[:i]) if i else ''}: {', '.join(fields)}")
        if i == len(parts) - 1:
            break
        f = fields[p]
        sub = f.metadata.get("section") or typing.get_type_hints(cls)[p]
        if not dataclasses.is_dataclass(sub):
            raise ConfigError(f"{where}: not a section (it holds a value, not keys)")
        if node[p] is None:    # an optional section the scenario leaves out: its defaults
            node[p] = to_dict(sub())
        node, cls = node[p], sub
    node[parts[-1]] = value
    return from_dict(type(obj), data)
