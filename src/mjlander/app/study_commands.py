"""The commands that run many simulations: montecarlo, sweep, tune (each checks sizes, seeds
and outputs before it starts, and a Monte Carlo or sweep stops gracefully on a signal)."""

from __future__ import annotations

import contextlib
import math
import shlex
from pathlib import Path

from mjlander.app.commands import EXIT_OK, _load, _outputs, _writing
from mjlander.app.outputs import Outputs
from mjlander.config import ConfigError, override
from mjlander.core import interrupt
from mjlander.core.files import Progress, atomic_write
from mjlander.core.limits import MAX_RUNS, check_memory, run_count, seed_range


def _executor(args):
    import sys

    from mjlander.studies.executor import DaskExecutor, LocalExecutor, open_cluster_warning

    if args.scheduler:
        warning = open_cluster_warning(args.scheduler)
        if warning:
            print(f"mjlander: warning: {warning}", file=sys.stderr)
        return DaskExecutor(args.scheduler)
    return LocalExecutor(args.workers)


def _study(args, sc, runs: int, default_out: str, request: dict):
    """A Monte Carlo's or sweep's checks before work: sizes, seeds, chunk memory, the output
    folder; then its executor (connecting to a cluster can fail) and, with --resume, the runs
    already done. Returns (out, outputs, executor, done)."""
    from mjlander.sim.recording import Recording
    from mjlander.studies.executor import MAX_CHUNK
    from mjlander.studies.records import resumed
    from mjlander.tasks import record_nbytes

    per_cell = args.command in ("montecarlo", "envelope")
    run_count(runs, {"montecarlo": "--n", "envelope": "cells x --n"}.get(
        args.command, "--grid cells x --seeds"))
    seed_range(args.seed, args.n if per_cell else args.seeds)
    if args.chunk is not None and not 1 <= args.chunk <= MAX_RUNS:
        raise ConfigError(f"--chunk: must be 1 to {MAX_RUNS:,} simulations, got {args.chunk}")
    chunk = min(args.chunk or MAX_CHUNK, runs)
    rows = int(round(sc.simulation.duration / sc.simulation.control_period)) + 1
    check_memory(2 * (Recording.nbytes(rows, chunk, 0, 0, lean=True)
                      + record_nbytes(sc, rows, chunk, lean=True)),
                 f"--chunk {chunk}: {sc.simulation.duration:g} s runs in chunks of {chunk}")
    if args.out is None:
        args.out = default_out
    outs = _outputs(args, args.command)
    executor = _executor(args)
    out = Path(args.out)
    return out, outs, executor, resumed(out, request, args.resume)


@contextlib.contextmanager
def _closing(executor):
    """The study's executor, closed after it (a Dask client disconnects from its cluster)."""
    try:
        yield executor
    finally:
        close = getattr(executor, "close", None)
        if close is not None:
            close()


def _finished(out: Path, files: str, interrupted: bool) -> int:
    """The study's last line and exit code (interrupted: the signal's, with how to go on)."""
    print(f"  wrote {out}/{files}"
          + (f"; continue with --resume --out {out}" if interrupted else ""))
    return interrupt.exit_code() if interrupted else EXIT_OK


def cmd_montecarlo(args) -> int:
    from mjlander.studies.montecarlo import MC_FIELDS, mc_request, monte_carlo

    sc = _load(args.scenario, args.set, args.mixer)
    request = mc_request(sc, args.n, args.seed)
    out, outs, executor, done = _study(args, sc, args.n, f"out/montecarlo_{sc.name}", request)
    with _writing(outs, request), _closing(executor):
        s = monte_carlo(sc, args.n, args.seed, out, executor=executor, chunk=args.chunk,
                        done=done)
    lo, hi = s["ci95"]
    print(f"{sc.name}: {s['successes']}/{s['runs']} succeeded = {100 * s['success_rate']:.1f} % "
          f"(95 % CI {100 * lo:.1f}-{100 * hi:.1f} %)"
          + ("  [interrupted: partial results]" if s["interrupted"] else ""))
    print(f"  {'':34s} {'median':>9s} {'p5':>9s} {'p95':>9s} {'max':>9s}")
    for key, label in MC_FIELDS:
        d = s["distributions"][key]
        if d:
            print(f"  {label:34s} {d['median']:9.3f} {d['p5']:9.3f} {d['p95']:9.3f} "
                  f"{d['max']:9.3f}")
    # the options that made these runs, so that each failure reruns alone as it ran here
    same = "".join(f" --set {shlex.quote(kv)}" for kv in args.set or ()) + \
        (f" --mixer {args.mixer}" if args.mixer else "")
    for f in s["failures"]:
        print(f"  failed seed {f['seed']}: {f['status']} - {f['reason']}\n"
              f"    rerun: mjlander land {shlex.quote(args.scenario)} --seed {f['seed']}{same} "
              f"--video out/seed{f['seed']}.mp4")
    return _finished(out, "runs.csv, summary.json, histograms.png", s["interrupted"])


def cmd_sweep(args) -> int:
    from mjlander.studies.sweep import check_grids, parse_grid, sweep, sweep_request

    sc = _load(args.scenario, args.set, args.mixer)
    grids = [parse_grid(g) for g in args.grid]
    check_grids(sc, grids)
    if not 1 <= args.seeds <= MAX_RUNS:
        raise ConfigError(f"--seeds: must be 1 to {MAX_RUNS:,}, got {args.seeds}")
    runs = math.prod(len(v) for _, v in grids) * args.seeds
    request = sweep_request(sc, grids, args.seeds, args.seed)
    out, outs, executor, done = _study(args, sc, runs, f"out/sweep_{sc.name}", request)
    with _writing(outs, request), _closing(executor):
        r = sweep(sc, grids, args.seeds, args.seed, out, executor=executor, chunk=args.chunk,
                  done=done)
    def where(b: dict) -> str:
        return ", ".join(f"{k} = {b[k]:g}" for k in r["keys"])

    b = r["best"]
    print(f"{sc.name}: {r['runs']} runs over {r['cells']} cells; best cell {where(b)}: mean 3D "
          f"error (final 10 %) {b['mean_error_final10']:.4f} m, time to land "
          f"{b['time_to_land']:.1f} s")
    if "best_touchdown" in r:
        b = r["best_touchdown"]
        print(f"  {r['landed_cells']} cells landed in every run; lowest touchdown error "
              f"{where(b)}: {b['position_error']:.4f} m (final 10 % "
              f"{b['mean_error_final10']:.4f} m)")
    return _finished(out, "runs.csv, sweep.json, sweep.png", r["interrupted"])


def cmd_envelope(args) -> int:
    """One envelope per sea state asked (several: OUT/ss4, OUT/ss5, ...), every one's outputs
    checked before the first lands."""
    from mjlander.studies.envelope import DIRECTION, SPEED, envelope, envelope_scenario, grid_values
    from mjlander.studies.sweep import sweep_request

    base = _load(args.scenario, args.set, args.mixer)
    speeds = grid_values(args.speeds, "speeds")
    directions = grid_values(args.directions, "directions")
    states = list(dict.fromkeys(args.sea_state)) if args.sea_state else [None]
    root = args.out or f"out/envelope_{base.name}"
    studies = []
    for state in states:
        sc = envelope_scenario(base, state)
        for key, values in ((SPEED, speeds), (DIRECTION, directions)):
            for v in values:
                override(sc, key, float(v))      # every value passes the key's own checks
        runs = len(speeds) * len(directions) * args.n
        request = sweep_request(sc, [(SPEED, speeds), (DIRECTION, directions)], args.n,
                                args.seed)
        request["study"] = "envelope"
        args.out = root if len(states) == 1 else str(Path(root) / f"ss{state}")
        studies.append((sc, request, _study(args, sc, runs, root, request)))
    code = EXIT_OK
    summaries = []
    for sc, request, (out, outs, executor, done) in studies:
        with _writing(outs, request), _closing(executor):
            r = envelope(sc, speeds, directions, args.n, args.seed, out, executor=executor,
                         chunk=args.chunk, done=done)
        summaries.append(r)
        ok = [c for c in r["cells"]
              if c["success_rate"] is not None and c["success_rate"] >= 0.95]
        print(f"{sc.name}: {r['runs']} landings over {len(r['cells'])} cells of wind over "
              f"deck; {len(ok)} cells at 95 % success or better")
        code = _finished(out, "envelope.csv, envelope.json, envelope.png", r["interrupted"])
        if r["interrupted"]:
            break
    if len(states) > 1 and len(summaries) == len(states):
        from mjlander.studies.envelope import polars

        polars(summaries, Path(root) / "envelopes.png")
        print(f"wrote {Path(root) / 'envelopes.png'} (the sea states side by side)")
    return code


def cmd_tune(args) -> int:
    from mjlander.config import MJLANDER_PROFILE
    from mjlander.studies.tune import gains_yaml, tune

    base = _load(args.scenario, args.set)
    sc = base
    if args.profile == "mjlander":   # the profile's options, but for those --set names
        given = {kv.split("=", 1)[0].strip() for kv in args.set or []}
        for k, v in MJLANDER_PROFILE.items():
            if f"controller.{k}" not in given:
                sc = override(sc, f"controller.{k}", v)
    for name in ("candidates", "rounds", "seeds", "cycles"):
        if not 1 <= getattr(args, name) <= 10_000:
            raise ConfigError(f"--{name}: must be 1 to 10,000, got {getattr(args, name)}")
    seed_range(args.seed, args.seeds)
    if not (math.isfinite(args.duration) and sc.simulation.control_period <= args.duration
            <= 3600):
        raise ConfigError(f"--duration [s]: must be one control period to 3600 s, got "
                          f"{args.duration}")
    if not (math.isfinite(args.refine_spread) and 0 <= args.refine_spread <= 5):
        raise ConfigError(f"--refine-spread: must be in [0, 5], got {args.refine_spread}")
    bw = _bandwidths(args.bandwidth, sc.simulation.control_period)
    outs = Outputs("tune", force=args.force)
    if args.out:
        outs.file(args.out, "--out", (".yaml", ".yml"))
    r = tune(sc, seed=args.seed, seeds_per_candidate=args.seeds, candidates=args.candidates,
             rounds=args.rounds, duration=args.duration, bandwidth=bw, baseline=base,
             references=tuple(args.references), refine_spread=args.refine_spread,
             cycles=args.cycles, progress=Progress("tune"))
    print("inner loops (MuJoCo linearisation about hover, sensor filter and ZOH delay included):")
    for d in r["inner"]:
        print(f"  {d.loop:5s} kp {d.gains.kp:10.4g} ki {d.gains.ki:10.4g} kd {d.gains.kd:10.4g}"
              f"   crossover {d.bandwidth:5.2f} rad/s, phase margin {d.phase_margin:5.1f} deg, "
              f"gain margin {d.gain_margin:5.1f} dB")
    print(f"cost before {r['cost_before']:.4f} m, after {r['cost_after']:.4f} m")
    header = (f"gains from: mjlander tune {args.scenario} --profile {args.profile} "
              f"--seed {args.seed} --seeds {args.seeds} --candidates {args.candidates} "
              f"--rounds {args.rounds} --duration {args.duration:g} "
              f"--references {' '.join(args.references)} --refine-spread {args.refine_spread:g} "
              f"--cycles {args.cycles}"
              + "".join(f" --bandwidth {kv}" for kv in args.bandwidth or [])
              + "".join(f" --set {kv}" for kv in args.set or []) + "\n"
              f"cost (geometric mean 3D error, {' and '.join(args.references)}, calm and windy): "
              f"own gains "
              f"{r['cost_before']:.4f} m -> tuned {r['cost_after']:.4f} m")
    if args.out:
        from mjlander.config import Gains, from_dict, to_dict

        from_dict(Gains, to_dict(r["gains"]), "tuned controller.gains.")  # what a loader takes
        p = Path(args.out)
        atomic_write(p, gains_yaml(r["gains"], header))
        print(f"wrote {p} (a scenario can `include:` it)")
    return EXIT_OK


def _bandwidths(items: list[str] | None, control_period: float) -> dict[str, float]:
    """--bandwidth LOOP=RAD_PER_S items: 0 < w <= a quarter of the control rate's Nyquist."""
    top = math.pi / control_period / 4
    bw = {}
    for item in items or []:
        k, _, v = item.partition("=")
        if k not in ("z", "theta", "phi", "psi"):
            raise ConfigError(f"--bandwidth {item!r}: loop must be z, theta, phi or psi")
        try:
            bw[k] = float(v)
        except ValueError:
            raise ConfigError(f"--bandwidth {item!r}: expected LOOP=RAD_PER_S") from None
        if not (math.isfinite(bw[k]) and 0 < bw[k] <= top):
            raise ConfigError(f"--bandwidth {item!r} [rad/s]: must be > 0 and <= {top:.3g} (a "
                              f"quarter of pi / control_period), got {v}")
    return bw


def cmd_train(args) -> int:
    from mjlander.studies.train import _require, train

    sc = _load(args.scenario, args.set)
    train_sc = _load(args.scenario, (args.set or []) + args.train_set) if args.train_set \
        else None
    for name, low in (("timesteps", 1), ("num_envs", 1), ("n_steps", 2), ("batch_size", 2),
                      ("eval_seeds", 1), ("action_repeat", 1)):
        if not low <= getattr(args, name) <= 10 ** 9:
            raise ConfigError(f"--{name.replace('_', '-')}: must be {low} to 1e9, got "
                              f"{getattr(args, name)}")
    if not -5.0 <= args.log_std_init <= 1.0:
        raise ConfigError(f"--log-std-init: -5 to 1, got {args.log_std_init}")
    if args.minutes is not None and not 0.0 < args.minutes <= 10 ** 6:
        raise ConfigError(f"--minutes: a wall-clock budget, > 0 min, got {args.minutes}")
    if not 0.0 < args.gamma <= 1.0:
        raise ConfigError(f"--gamma: PPO's discount, in (0, 1], got {args.gamma}")
    if args.batch_size > args.n_steps * args.num_envs:
        raise ConfigError(f"--batch-size: at most --n-steps x --num-envs "
                          f"({args.n_steps * args.num_envs}), got {args.batch_size}")
    _require()
    out = Outputs("train", force=args.force).folder(args.out, "--out")
    train(sc, Path(out), timesteps=args.timesteps, num_envs=args.num_envs, seed=args.seed,
          action=args.action, n_steps=args.n_steps, batch_size=args.batch_size,
          eval_seeds=args.eval_seeds, normalize_obs=not args.raw_obs, gamma=args.gamma,
          action_repeat=args.action_repeat, log_std_init=args.log_std_init,
          train_sc=train_sc, minutes=args.minutes)
    print(f"wrote {out}: policy.zip, vecnormalize.pkl, progress.csv, learning_curve.png, "
          "evaluation.json, checkpoints/")
    return EXIT_OK


def cmd_equivalence(args) -> int:
    """Each scenario's Monte Carlo at the reference physics and as configured, judged by
    mjlander.studies.equivalence's criteria: exit 0 if every pair is equivalent, 1 if not."""
    import json

    from mjlander.studies import equivalence as eq
    from mjlander.studies.montecarlo import monte_carlo
    from mjlander.studies.records import read_csv

    try:
        import scipy.stats  # noqa: F401
    except ImportError as e:
        raise ConfigError(f"equivalence needs SciPy's two-sample KS test (pip install "
                          f"'mjlander[stats]'): {e}") from None
    run_count(args.n, "--n")
    seed_range(args.seed, args.n)
    ref_sets = args.reference_set if args.reference_set is not None else \
        [f"{k}={v}" for k, v in eq.REFERENCE]
    pairs = {}
    for name in args.scenarios or eq.SCENARIOS:   # every scenario and override checked first
        pairs[name] = (_load(name, ref_sets), _load(name, args.set))
    out = Path(args.out or "out/equivalence")
    outs = Outputs("equivalence", force=args.force)
    outs.folder(out, "--out")
    for name in pairs:
        for side in ("reference", "new"):
            outs.folder(out / name / side, "--out")
    executor = _executor(args)
    results, verdicts, finished = {}, {}, True
    with _writing(outs), _closing(executor):
        for name, (ref, new) in pairs.items():
            for side, sc in (("reference", ref), ("new", new)):
                s = monte_carlo(sc, args.n, args.seed, out / name / side, executor=executor,
                                chunk=args.chunk)
                if s["interrupted"]:
                    finished = False
                    break
            if not finished:
                break
            results[name] = eq.compare(read_csv(out / name / "reference" / "runs.csv"),
                                       read_csv(out / name / "new" / "runs.csv"))
            fails = verdicts[name] = eq.verdict(results[name])
            print(f"{name}: {'equivalent' if not fails else 'NOT equivalent: ' + '; '.join(fails)}")
        text = eq.report(results, ref_sets, args.set or [])
        atomic_write(out / "equivalence.md", text + "\n")
        atomic_write(out / "equivalence.json", json.dumps(
            {"reference": ref_sets, "new": args.set or [], "n": args.n, "seed": args.seed,
             "results": results, "verdicts": verdicts},
            indent=2))
    if not finished:
        return _finished(out, "equivalence.md (the scenarios finished)", True)
    print(f"  wrote {out}/equivalence.md, equivalence.json")
    return EXIT_OK if not any(verdicts.values()) else 1
