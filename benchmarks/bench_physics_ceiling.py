"""Benchmark (not a test): how fast MuJoCo itself steps the Table 5 vehicle in flight, the
ceiling of any closed loop built on it (issue 18).

  .venv/bin/python benchmarks/bench_physics_ceiling.py [--nsim 1024] [--repeats 2]

For the scene as flown (vehicle, legs, deck, visual geoms), a flight model (no deck, the legs
rigid: their joints removed, their bodies welded on, so the mass and inertia are the same;
visual geoms kept: nv 6, what issue 31's flight model for rows far from the deck would step),
the scene without the deck and the visual geoms, and the bare vehicle (its free body and 8 site
actuators, no legs, no geoms): one
mj_step at the 10 ms flight step (us), and mujoco.batch.Batch.step of nsim worlds on every core
in the loop's flight physics (contacts and limits off), as simulated seconds per wall second.
Alternates the three, repeats times, and prints every measurement.
"""

from __future__ import annotations

import argparse
import os
import time

import mujoco
import numpy as np
from mujoco import batch as mjbatch

from mjlander import config
from mjlander.resources import scenarios_dir
from mjlander.sim.stepping import FLIGHT_PHYSICS
from mjlander.vehicle import model

STEP = 0.01   # s, the flight step: one physics step per control period


def variants(vehicle) -> dict[str, mujoco.MjModel]:
    def compiled(with_deck: bool, visual: bool, legs: bool,
                 leg_joints: bool = True) -> mujoco.MjModel:
        spec = model.build_spec(vehicle, with_deck=with_deck, timestep=STEP)
        if not leg_joints:
            for i in range(1, 5):
                spec.delete(spec.joint(f"leg{i}"))
            key = spec.key("hover")
            key.qpos = list(key.qpos)[:7]
        if not visual:
            for g in list(spec.geoms):
                if g.group == 2:
                    spec.delete(g)
        if not legs:
            for i in range(1, 5):
                spec.delete(spec.body(f"leg{i}"))
            key = spec.key("hover")
            key.qpos = list(key.qpos)[:7]   # the free joint's: the legs' are gone
        m = spec.compile()
        m.opt.disableflags |= FLIGHT_PHYSICS["full"]
        return m

    return {"as flown (legs, deck, visual geoms)": compiled(True, True, True),
            "flight model (no deck, legs rigid)": compiled(False, True, True, False),
            "no deck, no visual geoms": compiled(False, False, True),
            "bare vehicle (free body, actuators)": compiled(False, False, False)}


def one_step_us(m: mujoco.MjModel, n: int = 20000) -> float:
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)   # hover: the motors at 245 rad/s
    for _ in range(200):
        mujoco.mj_step(m, d)
    t0 = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(m, d)
    return 1e6 * (time.perf_counter() - t0) / n


def batch_rate(m: mujoco.MjModel, nsim: int, steps: int = 100) -> float:
    b = mjbatch.Batch(m, nsim, min(nsim, os.cpu_count() or 1))
    b.reset(keyframe=np.zeros(nsim, np.int32))   # hover
    b.step(nstep=1)
    t0 = time.perf_counter()
    for _ in range(steps):
        b.step(nstep=1)
    return nsim * steps * STEP / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--nsim", type=int, default=1024)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args()
    sc = config.load_scenario(scenarios_dir() / "ship_landing.yaml")
    ms = variants(sc.vehicle)
    print(f"MuJoCo {mujoco.__version__}, {os.cpu_count()} cores, {1e3 * STEP:g} ms step, "
          f"flight physics; Batch.step of {args.nsim} worlds on every core")
    for _ in range(args.repeats):
        for name, m in ms.items():
            print(f"  {name:38s} nv {m.nv:2d} ngeom {m.ngeom:2d}: mj_step "
                  f"{one_step_us(m):5.2f} us, Batch.step {batch_rate(m, args.nsim):6.0f} "
                  f"sim-s/s")


if __name__ == "__main__":
    main()
