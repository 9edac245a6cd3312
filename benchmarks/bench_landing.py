"""Benchmark (not a test): one full Table 5 landing and a batch of 256, for comparing two
versions of the code side by side.

  .venv/bin/python benchmarks/bench_landing.py [LABEL]

prints LABEL, the wall time of one full landing (seed 3; its BatchResult.wall_time, after a
warm-up landing that loads the compiled kernels) and the sim-s per wall s of 256 landings' first
20 s in one batch (lean recording, as a Monte Carlo chunk). To compare with another commit, check
it out beside this one (``git worktree add /tmp/old COMMIT``; link its models/ and scenarios/
into its src/mjlander/ if it predates the packages) and alternate
``PYTHONPATH=/tmp/old/src .venv/bin/python benchmarks/bench_landing.py old`` with this one;
quote medians.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("MUJOCO_GL", "osmesa")

try:
    from mjlander.tasks.landing import run_landing
except ImportError:   # the code before the packages (issue 26)
    from mjlander.landing import run_landing

from mjlander import config


def main() -> None:
    label = sys.argv[1] if len(sys.argv) > 1 else "this"
    sc = config.load_scenario("ship_landing")
    run_landing(sc, [3])   # warm-up
    res, _ = run_landing(sc, [3])
    one = res.wall_time
    short = config.override(sc, "simulation.duration", 20.0)
    res, _ = run_landing(short, list(range(256)), lean=True)
    print(f"{label}: one landing {one:.3f} s wall; 256 in one batch "
          f"{256 * 20.0 / res.wall_time:.1f} sim-s per wall s")


if __name__ == "__main__":
    main()
