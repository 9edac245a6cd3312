"""A short PPO training end to end through Stable-Baselines3 (issue 33): how many environment
steps per wall second `mjlander train` collects and learns from, on this machine.

Needs the training extra (pip install 'mjlander[train]', a CPU torch first). Usage:

    python benchmarks/bench_train.py [--timesteps 8192] [--num-envs 16] [--action-repeat 5]

Prints the steps per second of three runs (median) and writes nothing but a temporary folder.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from mjlander.config import load_scenario
from mjlander.studies.train import train


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timesteps", type=int, default=8192)
    ap.add_argument("--num-envs", type=int, default=16)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--action-repeat", type=int, default=5,
                    help="control periods per policy step (default 5, as docs/envs.md trains)")
    args = ap.parse_args()
    sc = load_scenario("hover_wind")
    rates = []
    for r in range(args.repeats):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            train(sc, Path(d), timesteps=args.timesteps, num_envs=args.num_envs, seed=r,
                  n_steps=256, batch_size=1024, eval_seeds=1, normalize_obs=False,
                  action_repeat=args.action_repeat, log=lambda *_: None)
            rates.append(args.timesteps / (time.perf_counter() - t0))
    print(f"PPO on hover_wind, {args.num_envs} environments, {args.timesteps} policy steps of "
          f"{args.action_repeat} control periods: {statistics.median(rates):,.0f} policy steps "
          f"per wall second (median of {args.repeats}; each run includes the 120 s "
          "evaluation flights of the policy and of the cascade)")


if __name__ == "__main__":
    main()
