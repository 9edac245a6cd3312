"""The machinery of the config's fields: each carries its unit and its checks, and a bad value
raises a ConfigError that names the key, the unit and the value."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any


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
