"""Benchmark (not a test): does running a kernel's rows in parallel (numba prange) pay beside
MuJoCo's own threads?

  .venv/bin/python benchmarks/bench_parallel_rows.py [--nsim 1024] [--rounds 2]

The landing's biggest kernel at nsim 1024 (guidance_step, ~0.14 ms a control step on one core)
is run in turn with Batch.step, as the loop runs them, once as compiled (serial) and once split
into 8 chunks of rows over numba's threads (prange over chunks, each chunk the serial kernel on
its rows' slices: numba 0.68 does not compile a prange over the landing's record rows itself).
Each variant runs in a fresh process for each numba threading layer (workqueue; OpenMP as it
spins by default, and with OMP_WAIT_POLICY=PASSIVE), alternating, so that a layer's idle threads
are measured for what they take from MuJoCo's step. Medians per control step of each part.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

VARIANTS = (
    ("serial", {}),
    ("prange, workqueue", {"NUMBA_THREADING_LAYER": "workqueue"}),
    ("prange, omp", {"NUMBA_THREADING_LAYER": "omp"}),
    ("prange, omp passive", {"NUMBA_THREADING_LAYER": "omp", "OMP_WAIT_POLICY": "PASSIVE"}),
)


def child(nsim: int, parallel: bool, iters: int) -> dict:
    import numba
    import numpy as np

    from mjlander import config
    from mjlander.sim.loop import BatchSim
    from mjlander.tasks import task_for
    from mjlander.tasks.landing.guidance import guidance_step

    @numba.njit(parallel=True, nogil=True, error_model="numpy")
    def chunked(t, pos, euler, meas, started, params, state, phase, active, log, sp, pred):
        n, nch = pos.shape[0], 8
        size = (n + nch - 1) // nch
        total = 0
        for c in numba.prange(nch):
            lo, hi = c * size, min(n, (c + 1) * size)
            if lo < hi:
                total += guidance_step(t, pos[lo:hi], euler[lo:hi], meas[lo:hi], started,
                                       params, state[lo:hi], phase[lo:hi], active[lo:hi],
                                       log[lo:hi], sp[lo:hi], pred[lo:hi])
        return total

    sc = config.override(config.load_scenario("ship_landing"), "simulation.duration", 2.0)
    sim = BatchSim(sc, np.arange(nsim))
    task = task_for(sc, sim)
    sim.run(task, lean=True)   # a batch in flight, its landing state live
    kernel = chunked if parallel else guidance_step
    pos, euler = sim.pos.copy(), np.zeros((nsim, 3))
    active = np.ones(nsim, bool)   # (the run above ended every row)
    args = (2.0, pos, euler, task.mru.rows, True, task.prm, task.state, task.phase.copy(),
            active, task._log_rows, task._sp.rows, task.pred)
    kernel(*args)
    # the rows fly at the flight step (the plan of the last control step left it set): a
    # control period's worth of it, as the loop steps them
    nstep = sim._flight_substeps or sim.substeps
    step, guide = [], []
    for _ in range(iters):
        t0 = time.perf_counter()
        sim.batch.step(nstep=nstep)
        t1 = time.perf_counter()
        kernel(*args)
        t2 = time.perf_counter()
        step.append(t1 - t0)
        guide.append(t2 - t1)
    layer = numba.threading_layer() if parallel else "-"
    return {"step_ms": 1e3 * float(np.median(step)), "kernel_ms": 1e3 * float(np.median(guide)),
            "layer": layer}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--nsim", type=int, default=1024)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--iters", type=int, default=300)
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child is not None:
        print(json.dumps(child(args.nsim, args.child != "serial", args.iters)))
        return
    print(f"nsim {args.nsim}, {os.cpu_count()} cores, {args.iters} control steps each, "
          f"medians per control step")
    print(f"{'variant':24s} {'Batch.step ms':>14s} {'guidance ms':>12s} {'sum ms':>8s}")
    for _ in range(args.rounds):
        for name, env in VARIANTS:
            out = subprocess.run(
                [sys.executable, __file__, "--nsim", str(args.nsim), "--iters", str(args.iters),
                 "--child", "serial" if not env else "parallel"],
                env=dict(os.environ, MUJOCO_GL="osmesa", **env), capture_output=True, text=True)
            if out.returncode:
                print(f"{name:24s} failed: {out.stderr.strip().splitlines()[-1:]}")
                continue
            r = json.loads(out.stdout.strip().splitlines()[-1])
            print(f"{name:24s} {r['step_ms']:14.3f} {r['kernel_ms']:12.3f} "
                  f"{r['step_ms'] + r['kernel_ms']:8.3f}")


if __name__ == "__main__":
    main()
