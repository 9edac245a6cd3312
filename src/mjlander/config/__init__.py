"""Scenario configuration: frozen dataclasses loaded from YAML.

Every value is SI (m, s, kg, rad, N) unless its name says otherwise (``*_deg``: degrees). Loading
rejects unknown keys, wrong types, non-finite numbers and values out of range with a
:class:`ConfigError` whose message names the key, its unit and the value.

The defaults are the paper's: Table 1 (vehicle), Table 2 (limits), Table 3 (gains), Table 5
(sensors, ship, landing).

  fields   the field machinery: param (unit and checks), the checks, ConfigError
  schema   the sections, from Vehicle to Scenario
  landing  the landing's sections: the controller, its deck-motion prediction, success
  load     YAML in and out, includes, the mjlander profile, overrides
"""

from mjlander.config.fields import ConfigError, param
from mjlander.config.landing import ArModel, Landing, Quiescence, Success
from mjlander.config.load import (
                                  MJLANDER_PROFILE,
                                  apply_profile,
                                  data_file,
                                  dump_yaml,
                                  from_dict,
                                  load_scenario,
                                  override,
                                  to_dict,
                                  yaml_load,
)
from mjlander.config.schema import (
                                  PID,
                                  SEA_STATE_WIND,
                                  SEA_STATES,
                                  Controller,
                                  DeckNoise,
                                  Divergence,
                                  Faults,
                                  Frame,
                                  Gains,
                                  Gear,
                                  Metrics,
                                  Randomize,
                                  Reference,
                                  Rudder,
                                  Scenario,
                                  Sea,
                                  Sensors,
                                  Ship,
                                  Simulation,
                                  Stabilisers,
                                  Swell,
                                  Vehicle,
                                  Weather,
                                  Wind,
)

__all__ = ["MJLANDER_PROFILE", "PID", "ArModel", "ConfigError", "Controller", "DeckNoise", "Divergence",
           "Faults", "Frame",
           "Gains", "Gear", "Landing", "Metrics", "Quiescence", "Randomize", "Reference", "Rudder",
           "SEA_STATES", "SEA_STATE_WIND", "Scenario", "Sea", "Sensors", "Ship", "Simulation",
           "Stabilisers", "Success", "Swell", "Vehicle", "Weather", "Wind", "apply_profile",
           "data_file", "dump_yaml", "from_dict", "load_scenario", "override", "param", "to_dict",
           "yaml_load"]
