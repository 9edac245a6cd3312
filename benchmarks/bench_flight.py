"""Benchmark (not a test): real-time factor of one lissajous_wind run, the cost per control step,
and the cost of stepping the same model with no controller (fixed controls).

  .venv/bin/python benchmarks/bench_flight.py [--duration 60] [--repeat 3]

Prints medians over the repeats; timings on a shared machine are noisy, compare the ratios.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np
from mujoco import batch as mjbatch

from mjlander import config
from mjlander.tasks.path import run_flight
from mjlander.vehicle import model

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    sc = config.load_scenario(ROOT / "scenarios" / "lissajous_wind.yaml")
    sc = sc.replace(simulation=config.Simulation(duration=args.duration))
    nctrl = int(round(args.duration / sc.simulation.control_period))
    loop, raw = [], []
    for _ in range(args.repeat):
        res = run_flight(sc, [0], nthread=1)
        assert res.status[0].ok, res.reason[0]
        loop.append(res.wall_time)
        plant = model.load(sc.vehicle, with_deck=False)
        b = mjbatch.Batch(plant.model, 1, 1)
        b.reset(keyframe=np.zeros(1, np.int32))
        t0 = time.perf_counter()
        for _ in range(nctrl):
            b.step(nstep=sc.simulation.substeps)
        raw.append(time.perf_counter() - t0)
    w, r = statistics.median(loop), statistics.median(raw)
    print(f"lissajous_wind, {args.duration:g} s simulated, control at "
          f"{1 / sc.simulation.control_period:g} Hz, physics {1 / sc.simulation.timestep:g} Hz")
    print(f"  closed loop: {w:.3f} s wall -> {args.duration / w:.1f}x real time, "
          f"{1e6 * w / nctrl:.0f} us per control step")
    print(f"  physics only (Batch.step, fixed controls): {r:.3f} s wall -> "
          f"{args.duration / r:.1f}x real time, {1e6 * r / nctrl:.0f} us per control step")
    print(f"  Python share of the closed loop: {100 * (w - r) / w:.0f} %")


if __name__ == "__main__":
    main()
