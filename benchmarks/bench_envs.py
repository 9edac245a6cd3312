"""Benchmark (not a test): environment steps per wall second of mjlander's Gymnasium
environments, the vector environment on one batch against gymnasium's SyncVectorEnv of single
environments.

  .venv/bin/python benchmarks/bench_envs.py [--envs 64] [--steps 300] [--repeats 3]
                                            [--env mjlander/ShipLanding-v0] [--policy autopilot]

Both run the same sub-environments (seeds 0 .. envs - 1) with the same policy: the cascade's own
position loops as a thrust_attitude action (autopilot: every episode flies on, as a trained
policy's would) or uniform random actions (random: episodes end within seconds and autoreset,
so the vector environment runs several cohorts). Steps counted per sub-environment; after a
warm-up of one step each (numba's cache and MuJoCo's compile); median over the repeats,
alternating the two.

With the random policy it also times the vector environment's episode starts (issue 31's reset
figure): the wall time inside MjlanderVectorEnv._start (a batch of the episodes that start in
one step: its simulations, task, random streams and first control period) over --reset-steps
steps after reset(), divided by the episodes started, and the median start of a batch of one.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

os.environ.setdefault("MUJOCO_GL", "osmesa")

import gymnasium  # noqa: E402
import numpy as np  # noqa: E402

import mjlander.envs  # noqa: E402,F401


def policy_of(envs, name: str, rng: np.random.Generator):
    if name == "autopilot":
        if isinstance(envs, gymnasium.vector.SyncVectorEnv):
            return lambda: np.stack([e.unwrapped.autopilot_action() for e in envs.envs])
        return lambda: envs.unwrapped.autopilot_action() if hasattr(envs, "unwrapped") \
            else envs.autopilot_action()
    return lambda: rng.uniform(-1.0, 1.0, envs.action_space.shape)


def rate(envs, steps: int, policy: str) -> float:
    rng = np.random.default_rng(0)
    envs.reset(seed=0)
    act = policy_of(envs, policy, rng)
    envs.step(act())
    t0 = time.perf_counter()
    for _ in range(steps):
        envs.step(act())
    return steps * envs.num_envs / (time.perf_counter() - t0)


def starts(env: str, envs: int, steps: int) -> tuple[float, float, int, float]:
    """Episode starts of the vector environment under a random policy: (ms per episode started,
    ms per start of a batch of one (median), episodes started, share of the wall time)."""
    from mjlander.envs.vector import MjlanderVectorEnv

    spent: list[tuple[float, int]] = []
    start = MjlanderVectorEnv._start

    def timed(self, rows):
        t0 = time.perf_counter()
        try:
            return start(self, rows)
        finally:
            spent.append((time.perf_counter() - t0, len(rows)))

    vec = gymnasium.make_vec(env, num_envs=envs, vectorization_mode="vector_entry_point")
    rng = np.random.default_rng(0)
    MjlanderVectorEnv._start = timed
    try:
        vec.reset(seed=0)
        spent.clear()   # the first batch of all envs
        t0 = time.perf_counter()
        for _ in range(steps):
            vec.step(rng.uniform(-1.0, 1.0, vec.action_space.shape))
        wall = time.perf_counter() - t0
    finally:
        MjlanderVectorEnv._start = start
        vec.close()
    total, started = sum(s for s, _ in spent), sum(n for _, n in spent)
    ones = [s for s, n in spent if n == 1]
    return (1e3 * total / max(started, 1), 1e3 * statistics.median(ones) if ones else math.nan,
            started, total / wall)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--envs", type=int, default=64)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--env", default="mjlander/ShipLanding-v0")
    ap.add_argument("--policy", choices=("autopilot", "random"), default="autopilot")
    ap.add_argument("--reset-steps", type=int, default=1500,
                    help="steps of the episode-start timing (random policy only)")
    args = ap.parse_args()
    vec = gymnasium.make_vec(args.env, num_envs=args.envs,
                             vectorization_mode="vector_entry_point")
    sync = gymnasium.make_vec(args.env, num_envs=args.envs, vectorization_mode="sync")
    r_vec, r_sync = [], []
    for _ in range(args.repeats):
        r_vec.append(rate(vec, args.steps, args.policy))
        r_sync.append(rate(sync, args.steps, args.policy))
    mv, ms = statistics.median(r_vec), statistics.median(r_sync)
    print(f"{args.env}, {args.envs} environments, {args.policy} policy, {args.steps} steps x "
          f"{args.repeats} (env steps per wall s, median):")
    print(f"  vector (one batch)  {mv:10.0f}   {', '.join(f'{r:.0f}' for r in r_vec)}")
    print(f"  SyncVectorEnv       {ms:10.0f}   {', '.join(f'{r:.0f}' for r in r_sync)}")
    print(f"  ratio               {mv / ms:10.2f}")
    vec.close()
    sync.close()
    if args.policy == "random":
        each, one, started, share = starts(args.env, args.envs, args.reset_steps)
        print(f"  episode starts over {args.reset_steps} steps: {started}, {each:.2f} ms per "
              f"episode started ({one:.2f} ms median for a batch of one; {100 * share:.0f} % "
              f"of the wall time)")


if __name__ == "__main__":
    main()
