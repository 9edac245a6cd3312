"""Benchmark (not a test): batched closed-loop throughput of the Table 5 landing.

  .venv/bin/python benchmarks/bench_batch.py [--seconds 5] [--sizes 1 64 1024] [--full]
      [--timestep 0.001] [--flight-timestep 0.001] [--locked-timestep 0.001] [--flight-model]
      [--workers 2] [--landings 256]

For each nsim, simulated seconds per wall second of the closed loop (sensing, landing logic,
controller, mixer, wind in compiled kernels between Batch.step calls; recording lean, as a
Monte Carlo or sweep chunk does) beside Batch.step alone on the same
model with fixed controls and the loop's flight physics (the physics limit), their ratio, and
Batch.step with full contact and limit handling. --full also times one complete
landing (real-time factor, median of 3, in a process of its own as `mjlander land` flies it)
beside Batch.step alone for as many control steps, and
the time the landing itself spends in Batch.step (the ceiling of one run: its physics with no
other work). --workers N also runs each batch split over N processes of one MuJoCo thread each,
as the studies run their chunks: one process's Python and kernels then overlap the other's
physics (the single-process loop leaves a core idle while it computes between steps).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import numpy as np
from mujoco import batch as mjbatch

from mjlander import config
from mjlander.sim.stepping import FLIGHT_PHYSICS
from mjlander.tasks import landing
from mjlander.vehicle import model

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=5.0, help="simulated seconds per batch")
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 64, 1024])
    ap.add_argument("--full", action="store_true", help="also time one full landing")
    ap.add_argument("--timestep", type=float, default=None,
                    help="physics step, s (default: the scenario's, 0.001)")
    ap.add_argument("--flight-timestep", type=float, default=None,
                    help="physics step in flight, s (simulation.flight_timestep; default the "
                         "scenario's)")
    ap.add_argument("--locked-timestep", type=float, default=None,
                    help="physics step once locked to the deck, s (simulation.locked_timestep; "
                         "default the scenario's)")
    ap.add_argument("--flight-model", action="store_true",
                    help="simulation.flight_model: the rows far from the deck on the vehicle "
                         "alone (the physics limit then times the vehicle alone)")
    ap.add_argument("--workers", type=int, default=0,
                    help="also run each batch as the studies do: split over this many worker "
                         "processes of one MuJoCo thread each, started together")
    ap.add_argument("--landings", type=int, default=0,
                    help="also fly this many whole landings in one batch (a Monte Carlo chunk): "
                         "simulated s per wall s and the time inside Batch.step")
    args = ap.parse_args()
    sc = config.load_scenario(ROOT / "scenarios" / "ship_landing.yaml")
    if args.timestep is not None:
        sc = config.override(sc, "simulation.timestep", args.timestep)
    if args.flight_timestep is not None:
        sc = config.override(sc, "simulation.flight_timestep", args.flight_timestep)
    if args.locked_timestep is not None:
        sc = config.override(sc, "simulation.locked_timestep", args.locked_timestep)
    if args.flight_model:
        sc = config.override(sc, "simulation.flight_model", True)
    short = config.override(sc, "simulation.duration", args.seconds)
    cores = os.cpu_count()
    sim = sc.simulation
    # the physics step in flight, where the first seconds are flown (and the physics limit's)
    flight_dt = sim.flight_step if sim.flight_substeps else sim.timestep
    flight_n = int(round(sim.control_period / flight_dt))
    print(f"Table 5 landing, first {args.seconds:g} s, {cores} cores, physics step "
          f"{1e3 * sim.timestep:g} ms ({1e3 * flight_dt:g} ms in flight), control "
          f"{1e3 * sim.control_period:g} ms")
    # the first seconds are flown high above the deck, where the loop steps every simulation
    # in flight physics (stepping.FLIGHT_PHYSICS["full"]); the physics limit uses the same,
    # and the last column the full contact and limit handling for comparison
    print(f"{'nsim':>6s} {'closed loop sim-s/s':>20s} {'Batch.step sim-s/s':>20s} {'ratio':>7s}"
          f" {'Batch.step, no culling':>23s}")
    plant = model.load(sc.vehicle, with_deck=True, timestep=flight_dt)
    physics_model = (model.flight_model(sc, model.for_scenario(sc)) if args.flight_model
                     else plant.model)
    nctrl = int(round(args.seconds / sc.simulation.control_period))

    def physics(n, cull):
        return _physics(physics_model, n, cull, nctrl, flight_n)

    landing.run_landing(config.override(short, "simulation.duration", 0.1), [0])  # load kernels
    for n in args.sizes:
        seeds = np.arange(n)
        # the physics limit is timed just before and just after the closed loop, and averaged:
        # the speed of a shared machine drifts within seconds
        before = physics(n, "full")
        res, _ = landing.run_landing(short, seeds, lean=True)
        after = physics(n, "full")
        loop = n * args.seconds / res.wall_time
        raw = n * args.seconds / (0.5 * (before + after))
        off = n * args.seconds / physics(n, "off")
        print(f"{n:6d} {loop:20.1f} {raw:20.1f} {loop / raw:7.2f} {off:23.1f}")
        if args.workers > 1 and n >= args.workers:
            wall = _in_workers(args.workers, short, seeds)
            print(f"{'':6s} {n * args.seconds / wall:20.1f} {'':20s} "
                  f"{n * args.seconds / wall / raw:7.2f}   <- the same {n} in {args.workers} "
                  f"worker processes of one thread each (as studies run chunks)")
    if args.landings:
        seeds = np.arange(args.landings)
        res, _ = landing.run_landing(sc, seeds, lean=True)
        flown = float(res.recording.t[res.end_step].sum())
        spent, calls = _batch_steps(lambda: landing.run_landing(sc, seeds, lean=True))
        print(f"{args.landings} whole landings in one batch: {flown:.0f} s simulated in "
              f"{res.wall_time:.1f} s = {flown / res.wall_time:.0f} sim-s/s "
              f"({sum(s.name == 'LANDED' for s in res.status)} landed); an instrumented rerun "
              f"spent {spent:.1f} s in {len(calls)} Batch.step calls")
    if args.full:
        # in a process of its own, as `mjlander land` flies it: after the batches above its
        # kernels would have a second compiled version each (a batch's record views are laid
        # out otherwise than one simulation's), and the loop would call them through numba's
        # dispatch instead of their entry points (mjlander.core.jit.entry)
        import concurrent.futures as cf
        import multiprocessing as mp

        with cf.ProcessPoolExecutor(1, mp_context=mp.get_context("spawn")) as pool:
            for line in pool.submit(_full_landing, sc, flight_dt, flight_n).result():
                print(line)


def _full_landing(sc, flight_dt: float, flight_n: int) -> list[str]:
    """--full's figures: one whole Table 5 landing (seed 3), three times, beside Batch.step
    alone and its own Batch.step calls replayed."""
    plant = model.load(sc.vehicle, with_deck=True, timestep=flight_dt)
    physics_model = (model.flight_model(sc, model.for_scenario(sc))
                     if sc.simulation.flight_model else plant.model)

    landing.run_landing(config.override(sc, "simulation.duration", 0.1), [0])  # load kernels
    walls, raws, inside, replays = [], [], [], []
    for _ in range(3):
        res, task = landing.run_landing(sc, [3])
        t = res.recording.t[res.end_step[0]]
        walls.append(res.wall_time)
        raws.append(_physics(physics_model, 1, "full",
                             int(round(t / sc.simulation.control_period)), flight_n))
        spent, calls = _batch_steps(lambda: landing.run_landing(sc, [3]))
        inside.append(spent)
        replays.append(_replay(plant.model, calls))
    w, r, s, p = (statistics.median(x) for x in (walls, raws, inside, replays))
    return [f"one full landing (seed 3, median of 3, a process of its own): {t:.1f} s simulated "
            f"in {w:.2f} s = {t / w:.1f}x real time ({res.status[0].name.lower()}); Batch.step "
            f"alone for as many control steps in flight physics: {t / r:.1f}x",
            f"  the landing's own {len(calls)} Batch.step calls ({sum(c[0] for c in calls)} "
            f"physics steps, its 1 ms steps near the deck included): {s:.2f} s inside the "
            f"loop = {t / s:.1f}x; replayed alone in a tight loop: {p:.2f} s = {t / p:.1f}x"]


def _physics(m, n: int, cull: str, nctrl: int, nstep: int) -> float:
    """Wall seconds of Batch.step alone for n simulations of model m (min(n, cores) threads),
    fixed controls from the hover keyframe, flight physics cull: nctrl control steps of nstep
    physics steps."""
    b = mjbatch.Batch(m, n, min(n, os.cpu_count()))
    b.reset(keyframe=np.zeros(n, np.int32))
    b.expand("opt.disableflags")[:] |= FLIGHT_PHYSICS[cull]
    t0 = time.perf_counter()
    for _ in range(nctrl):
        b.step(nstep=nstep)
    return time.perf_counter() - t0


def _in_workers(workers: int, sc, seeds) -> float:
    """Wall seconds for the closed loop of seeds split into workers chunks, each in its own
    process with one MuJoCo thread (mjlander.studies.executor's way), started together once
    all are warmed up: the longest of their runs' wall times (as the single batch's, from
    the loop's start: building the batch is not in it)."""
    import concurrent.futures as cf
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    chunks = np.array_split(np.asarray(seeds), workers)
    with ctx.Manager() as manager, cf.ProcessPoolExecutor(workers, mp_context=ctx) as pool:
        barrier = manager.Barrier(workers + 1)
        futures = [pool.submit(_worker, sc, c.tolist(), barrier) for c in chunks]
        barrier.wait(timeout=600)   # every worker warmed up
        return max(f.result() for f in futures)


def _worker(sc, seeds, barrier) -> float:
    # two simulations: the kernels' versions for a batch (their record views' layout), which a
    # batch of one does not load
    landing.run_landing(config.override(sc, "simulation.duration", 0.1), seeds[:2], nthread=1)
    barrier.wait(timeout=600)
    res, _ = landing.run_landing(sc, seeds, nthread=1, lean=True)
    return res.wall_time


def _batch_steps(run) -> tuple[float, list]:
    """Wall seconds that run() spends inside Batch.step, and its calls (nstep, the physics
    step and the disable flags of the first simulation stepped): a separate, instrumented run,
    so the timer is not in the real-time figure."""
    spent, calls = [0.0], []
    step = mjbatch.Batch.step

    def timed(self, ids=None, nstep=1, **kw):
        i = 0 if ids is None else int(ids[0])
        ts, flags = self.expanded("opt.timestep"), self.expanded("opt.disableflags")
        calls.append((nstep, self.model.opt.timestep if ts is None else float(ts[i]),
                      self.model.opt.disableflags if flags is None else int(flags[i])))
        t0 = time.perf_counter()
        try:
            return step(self, ids, nstep, **kw)
        finally:
            spent[0] += time.perf_counter() - t0

    mjbatch.Batch.step = timed
    try:
        run()
    finally:
        mjbatch.Batch.step = step
    return spent[0], calls


def _replay(m, calls) -> float:
    """Wall seconds of Batch.step alone for one simulation making those calls (hover controls):
    the physics of the landing with nothing between the steps."""
    b = mjbatch.Batch(m, 1, 1)
    b.reset(keyframe=np.zeros(1, np.int32))
    ts, flags = b.expand("opt.timestep"), b.expand("opt.disableflags")
    spent = 0.0
    for nstep, h, f in calls:
        ts[0], flags[0] = h, f
        t0 = time.perf_counter()
        b.step(nstep=nstep)
        spent += time.perf_counter() - t0
    return spent


if __name__ == "__main__":
    main()
