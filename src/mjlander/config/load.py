"""From YAML to a validated Scenario and back: includes, the `mjlander` profile, overrides."""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from mjlander.config.fields import ConfigError
from mjlander.config.schema import Scenario, Ship, Simulation, Wind
from mjlander.resources import gains_dir, scenario_path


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
