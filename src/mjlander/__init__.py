"""mjlander: a MuJoCo simulator of a multirotor landing on a moving ship in waves and wind.

The few names a script needs (after dm_control's ``suite.load`` and ``gymnasium.make``)::

    import mjlander

    sc = mjlander.load_scenario("ship_landing")            # a shipped scenario, or a YAML path
    sc = mjlander.override(sc, "wind.max", 15.0)            # any key, checked with its unit
    result, task = mjlander.run(sc, seeds=[3])              # one landing (or a batch of seeds)
    print(task.report(0, result.status[0], result.reason[0])["position_error"])

    summary = mjlander.monte_carlo(sc, n=100, seed=0, out="out/mc")   # runs.csv, summary.json

``run`` picks the scenario's task (``task_for``: a landing where the scenario has ship and
landing sections, else its reference path), flies ``len(seeds)`` simulations in one batch and
returns the BatchResult (status, reasons, the recording) and the task (its per-simulation
reports). ``sweep`` and ``envelope`` are the other studies; ``mjlander.envs`` registers the
Gymnasium environments. Everything else lives in its package (docs/architecture.md).

Importing this package imports neither MuJoCo nor numba: each name loads on first use, so that
``MUJOCO_GL`` can still be chosen first.
"""

from __future__ import annotations

import importlib

# public name -> (module, attribute)
_API = {
    "Scenario": ("mjlander.config", "Scenario"),
    "ConfigError": ("mjlander.config", "ConfigError"),
    "load_scenario": ("mjlander.config", "load_scenario"),
    "override": ("mjlander.config", "override"),
    "ExitStatus": ("mjlander.core.contract", "ExitStatus"),
    "Task": ("mjlander.core.contract", "Task"),
    "BatchSim": ("mjlander.sim.loop", "BatchSim"),
    "task_for": ("mjlander.tasks", "task_for"),
    "run": ("mjlander.tasks", "run"),
    "monte_carlo": ("mjlander.studies.montecarlo", "monte_carlo"),
    "sweep": ("mjlander.studies.sweep", "sweep"),
    "envelope": ("mjlander.studies.envelope", "envelope"),
}
__all__ = sorted(_API)


def __getattr__(name: str):
    if name in _API:
        module, attr = _API[name]
        value = getattr(importlib.import_module(module), attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'mjlander' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_API))
