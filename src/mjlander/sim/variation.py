"""Per-simulation parameters: the scenario's value, a Monte Carlo draw, or a sweep value.

A batch runs one scenario, but these keys may differ between its simulations, given as arrays
with a leading nsim axis. Randomised values come from each simulation's own seed (stream
"scenario"), drawn in a fixed order, so a run gives the same scenario alone or in a batch.
"""

from __future__ import annotations

import numpy as np

from mjlander.config import ConfigError, Scenario
from mjlander.core.rng import generators

# key -> (section, field) in the scenario
VECTOR_KEYS = {
    "ship.speed": ("ship", "speed"),
    "ship.heading_deg": ("ship", "heading_deg"),
    "ship.turn_rate_deg": ("ship", "turn_rate_deg"),
    "ship.wave_amplitude": ("ship", "wave_amplitude"),
    "ship.wave_frequency": ("ship", "wave_frequency"),
    "ship.wave_phase": ("ship", "wave_phase"),
    "wind.min": ("wind", "min"),
    "wind.max": ("wind", "max"),
    "wind.speed": ("wind", "speed"),
    "wind.direction_deg": ("wind", "direction_deg"),
    "sensors.translation_cutoff": ("sensors", "translation_cutoff"),
    "sensors.rotation_cutoff": ("sensors", "rotation_cutoff"),
}
# randomize field -> key, in draw order
RANDOMIZE = (("ship_speed", "ship.speed"), ("ship_heading_deg", "ship.heading_deg"),
             ("ship_turn_rate_deg", "ship.turn_rate_deg"), ("wave_amplitude", "ship.wave_amplitude"),
             ("wave_frequency", "ship.wave_frequency"), ("wave_phase", "ship.wave_phase"),
             ("wind_min", "wind.min"), ("wind_max", "wind.max"))
POSITIVE = {"ship.wave_frequency", "sensors.translation_cutoff", "sensors.rotation_cutoff"}


def parameters(sc: Scenario, seeds, overrides: dict | None = None) -> dict[str, np.ndarray]:
    """Every vectorised key's per-simulation value, (nsim,) each.

    Args:
      sc: the scenario (its values are the defaults).
      seeds: per-simulation seeds, (nsim,).
      overrides: {key: (nsim,) array} set explicitly (a sweep); must be VECTOR_KEYS.
    """
    seeds = np.atleast_1d(seeds)
    n = len(seeds)
    out: dict[str, np.ndarray] = {}
    for key, (sec, name) in VECTOR_KEYS.items():
        section = getattr(sc, sec)
        if section is not None:
            out[key] = np.full(n, float(getattr(section, name)))
    if sc.randomize is not None:
        draws = np.array([generators(s, "scenario").uniform(0.0, 1.0, len(RANDOMIZE))
                          for s in seeds])
        for j, (field, key) in enumerate(RANDOMIZE):
            rng = getattr(sc.randomize, field)
            if rng is not None and key in out:
                out[key] = rng[0] + (rng[1] - rng[0]) * draws[:, j]
    for key, value in (overrides or {}).items():
        if key not in VECTOR_KEYS:
            raise ConfigError(f"{key}: cannot vary per simulation (supported: "
                              f"{', '.join(VECTOR_KEYS)})")
        value = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()
        if key in POSITIVE and np.any(value <= 0):
            raise ConfigError(f"{key}: must be > 0, got {value[value <= 0][0]!r}")
        out[key] = value
    if "wind.min" in out:
        out["wind.min"] = np.minimum(out["wind.min"], out["wind.max"])
    return out
