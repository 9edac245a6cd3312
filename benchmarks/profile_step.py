"""Benchmark (not a test): where a control step's wall time goes, part by part of the loop.

  .venv/bin/python benchmarks/profile_step.py [--nsim 1] [--seconds 0] [--scenario ship_landing]

Flies the scenario (one whole Table 5 landing by default, seed 3; --nsim 1024 --seconds 5 for a
batch's first seconds, lean recording as a Monte Carlo chunk) with every part of the loop's
control step timed: the hooks of the task, the loop's sensing, controller, allocation, wind and
recording, MuJoCo's Batch.step, and what is left, the loop's own Python. Each part's time is its
own (what it calls that is timed too is charged to that); the timers' own cost, measured on an
empty call, is taken off the calls' owner and shown apart. The loop's state check, allocation
and actuation, wrapped by a timer, go through numba's dispatch (their entry points,
core.jit.entry, are not made for a wrapper): a few tenths of a microsecond dearer each than
in the real loop. An untimed run before gives the real
wall time per control step beside the sum.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("MUJOCO_GL", "osmesa")

import numpy as np  # noqa: E402
from mujoco import batch as mjbatch  # noqa: E402

from mjlander import config  # noqa: E402
from mjlander.sim import deck as deck_mod  # noqa: E402
from mjlander.sim import loop, recording  # noqa: E402
from mjlander.sim.loop import BatchSim  # noqa: E402
from mjlander.tasks import task_for  # noqa: E402
from mjlander.vehicle import controller, sensors  # noqa: E402


class Timers:
    """Exclusive wall time and calls per name; nested timed calls charged to their own name."""

    def __init__(self):
        self.own: dict[str, float] = {}
        self.calls: dict[str, int] = {}
        self._stack: list[float] = []   # the children's time of each open call

    def wrap(self, name: str, fn):
        clock = time.perf_counter

        def timed(*args, **kwargs):
            self._stack.append(0.0)
            t0 = clock()
            try:
                return fn(*args, **kwargs)
            finally:
                dt = clock() - t0
                children = self._stack.pop()
                self.own[name] = self.own.get(name, 0.0) + dt - children
                self.calls[name] = self.calls.get(name, 0) + 1
                if self._stack:
                    self._stack[-1] += dt
        return timed


def patch(timers: Timers, sim: BatchSim, task) -> list:
    """Time the parts of sim's loop and task's hooks; returns what to restore."""
    saved = []

    def on(owner, attr, name):
        own = vars(owner)   # a class's own attribute, or a module's
        saved.append((owner, attr, attr in own, own.get(attr)))
        setattr(owner, attr, timers.wrap(name, getattr(owner, attr)))

    for attr, name in (("check_state", "loop: state checks"),
                       ("allocate_rows", "loop: allocation"),
                       ("actuate", "loop: actuation and wind drag writes")):
        on(loop, attr, name)
    on(sensors.SensorSuite, "measure", "loop: sensing")
    on(controller.CascadePID, "outer", "loop: position loops")
    on(controller.CascadePID, "inner", "loop: attitude loops")
    on(type(sim.wind), "velocity", "loop: wind")
    on(recording.Recording, "write", "loop: recording")
    on(recording.Recording, "write_step", "loop: recording")
    on(deck_mod.Deck, "drive", "loop: deck drive")
    on(deck_mod.Deck, "advance", "loop: ship advance")
    on(BatchSim, "_advance", "loop: stepping glue")
    on(mjbatch.Batch, "step", "MuJoCo Batch.step")
    for hook in ("setpoint", "shape_command", "before_step", "plan_step", "observe_contact",
                 "after_step"):
        on(type(task), hook, f"task: {hook}")
    return saved


def restore(saved) -> None:
    for owner, attr, had, value in reversed(saved):
        if had:
            setattr(owner, attr, value)
        else:   # it was inherited
            delattr(owner, attr)


def calibrate(timers: Timers) -> float:
    """Seconds one timed empty call costs beyond the call itself."""
    def empty():
        return None
    wrapped = Timers().wrap("x", empty)
    n = 200_000
    t0 = time.perf_counter()
    for _ in range(n):
        empty()
    bare = time.perf_counter() - t0
    t0 = time.perf_counter()
    for _ in range(n):
        wrapped()
    return max(0.0, (time.perf_counter() - t0 - bare) / n)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="ship_landing")
    ap.add_argument("--nsim", type=int, default=1)
    ap.add_argument("--seconds", type=float, default=0.0,
                    help="simulated seconds (0: the scenario's duration)")
    ap.add_argument("--seed", type=int, default=3, help="the first seed")
    args = ap.parse_args()
    sc = config.load_scenario(args.scenario)
    if args.seconds:
        sc = config.override(sc, "simulation.duration", args.seconds)
    seeds = args.seed + np.arange(args.nsim)
    lean = args.nsim > 1

    def fly(timers=None):
        sim = BatchSim(sc, seeds)
        task = task_for(sc, sim)
        saved = patch(timers, sim, task) if timers is not None else []
        try:
            res = sim.run(task, lean=lean)
        finally:
            restore(saved)
        return res

    fly()   # numba's cache, MuJoCo's first compile
    res = fly()
    steps = int(res.end_step.max()) + 1
    wall = res.wall_time
    timers = Timers()
    timed = fly(timers)
    cost = calibrate(timers)
    ncalls = sum(timers.calls.values())
    rows = sorted(timers.own.items(), key=lambda kv: -kv[1])
    total = timed.wall_time
    rest = total - sum(timers.own.values()) - ncalls * cost
    sim_t = steps * sc.simulation.control_period
    print(f"{args.scenario}, nsim {args.nsim}, {sim_t:.1f} s simulated ({steps} control steps), "
          f"{os.cpu_count()} cores")
    print(f"untimed: {1e6 * wall / steps:.1f} us per control step, "
          f"{args.nsim * sim_t / wall:.1f} sim-s per wall s; timed: {1e6 * total / steps:.1f} us")
    print(f"{'part':40s} {'us/step':>9s} {'calls/step':>11s} {'share':>7s}")
    for name, own in rows:
        print(f"{name:40s} {1e6 * own / steps:9.1f} {timers.calls[name] / steps:11.2f} "
              f"{100 * own / total:6.1f}%")
    print(f"{'the loop own Python (the rest)':40s} {1e6 * rest / steps:9.1f} {'':11s} "
          f"{100 * rest / total:6.1f}%")
    print(f"{'the timers themselves':40s} {1e6 * ncalls * cost / steps:9.1f} "
          f"{ncalls / steps:11.2f} {100 * ncalls * cost / total:6.1f}%")


if __name__ == "__main__":
    main()
