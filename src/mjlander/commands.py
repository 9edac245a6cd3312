"""The ``mjlander`` subcommands: each takes its parsed arguments and returns an exit code
(mjlander.cli builds the parser and turns bad input into one line)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from mjlander.config import ConfigError, dump_yaml, load_scenario, override
from mjlander.outputs import Progress, atomic_write, save_npz
from mjlander.resources import scenarios_dir, shipped_scenarios

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


def _parse_set(items: list[str]) -> list[tuple[str, object]]:
    import yaml

    out = []
    for item in items or []:
        if "=" not in item:
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE")
        k, v = item.split("=", 1)
        out.append((k.strip(), yaml.safe_load(v)))
    return out


def _load(path: str, sets: list[str], mixer: str | None = None):
    sc = load_scenario(path)
    for k, v in _parse_set(sets):
        sc = override(sc, k, v)
    if mixer:
        sc = override(sc, "controller.mixer", mixer)
    return sc


def _write_video(args, sc, series: dict) -> None:
    from mjlander import model as model_mod
    from mjlander.render import render_video

    if args.width <= 0 or args.height <= 0 or args.fps <= 0 or args.speedup <= 0:
        raise ConfigError("--width, --height, --fps and --speedup must be > 0")
    t = series["t"]
    lo = t[0] if args.start is None else args.start
    hi = t[-1] if args.end is None else args.end
    keep = (t >= lo - 1e-9) & (t <= hi + 1e-9)
    if keep.sum() < 2:
        raise ConfigError(f"--start/--end: no recorded time in [{lo}, {hi}] s")
    clip = {k: v[keep] for k, v in series.items()}
    plant = model_mod.load(sc.vehicle, with_deck=sc.ship is not None,
                           timestep=sc.simulation.timestep)
    n = render_video(plant, clip, args.video, width=args.width, height=args.height,
                     fps=args.fps, speedup=args.speedup, camera=args.camera,
                     progress=Progress(f"render {Path(args.video).name}"))
    print(f"  video: {args.video} ({n} frames, {args.width}x{args.height}, {args.fps:g} fps)")


def cmd_run(args) -> int:
    from mjlander.metrics import tracking_metrics
    from mjlander.simulation import run_flight

    sc = _load(args.scenario, args.set, args.mixer)
    res = run_flight(sc, [args.seed], progress=Progress(f"run {sc.name}"))
    status, reason = res.status[0], res.reason[0]
    rec = res.recording
    end = int(res.end_step[0])
    series = rec.select(0, end)
    out = {"scenario": sc.name, "seed": args.seed, "status": status.name.lower(),
           "reason": reason, "sim_time": float(rec.t[end]), "wall_time": res.wall_time,
           "real_time_factor": float(rec.t[end] / max(res.wall_time, 1e-9))}
    if status.ok:
        out["metrics"] = tracking_metrics(series["t"], series["pos"], series["pos_ref"], sc.metrics)
    if args.out:
        d = Path(args.out)
        d.mkdir(parents=True, exist_ok=True)
        atomic_write(d / "config.yaml", dump_yaml(sc))
        atomic_write(d / "results.json", json.dumps(out, indent=2))
        save_npz(d / "timeseries.npz", series)
    print(f"{sc.name}: {status.name.lower()} ({reason}) after {out['sim_time']:.2f} s, "
          f"seed {args.seed}, {out['real_time_factor']:.0f}x real time")
    if status.ok:
        m = out["metrics"]
        settle = "never" if m["settle_time"] is None else f"{m['settle_time']:.2f} s"
        print(f"  mean 3D error (t >= {m['window_start']:.0f} s): {m['mean_error']:.4f} m")
        print(f"  max error: {m['max_error']:.4f} m   RMS error: {m['rms_error']:.4f} m")
        print(f"  settled within {sc.metrics.settle_tolerance:g} m: {settle}")
    if args.plots:
        from mjlander.plots import write_flight_plots

        ws = out.get("metrics", {}).get("window_start")
        for p in write_flight_plots(Path(args.plots), series, sc.name, ws):
            print(f"  plot: {p}")
    if args.video:
        _write_video(args, sc, series)
    return EXIT_OK if status.ok else EXIT_FAILED


def print_landing_report(name: str, seed: int, rep: dict) -> None:
    def g(key, fmt, unit=""):
        v = rep.get(key)
        return "n/a" if v is None else f"{v:{fmt}}{unit}"

    print(f"{name}, seed {seed}: {'SUCCESS' if rep['success'] else 'FAILED'} - {rep['reason']}")
    print("  phases: " + ", ".join(f"{p['phase']} {p['t']:.2f} s" for p in rep["phases"]))
    if rep["first_contact_time"] is None:
        return
    print(f"  first contact {g('first_contact_time', '.3f', ' s')} "
          f"(planned crest {g('planned_contact_time', '.3f', ' s')}), "
          f"go-arounds {rep['go_arounds']}")
    ex, ey = rep["position_error_deck_xy"]
    print(f"  position error to the spot {g('position_error', '.3f', ' m')} "
          f"(deck frame x {ex:+.3f}, y {ey:+.3f} m)")
    print(f"  relative velocity: vertical {g('relative_vertical_speed', '.3f', ' m/s')}, "
          f"horizontal {g('relative_horizontal_speed', '.3f', ' m/s')}; "
          f"deck vertical speed {g('deck_vertical_speed', '+.3f', ' m/s')}")
    print(f"  peak normal force {g('peak_normal_force', '.0f', ' N')} "
          f"(load factor {g('load_factor', '.2f', ' g')}), first impact impulse "
          f"{g('first_impact_impulse', '.1f', ' N s')}")
    print(f"  bounces {rep['bounces']} (max rise {g('bounce_height', '.3f', ' m')}), tilt at "
          f"touchdown {g('tilt_at_touchdown_deg', '.1f', ' deg')}, tipped over "
          f"{rep['tipped_over']}, slid off {rep['slid_off']}")
    print(f"  settled {rep['settled']} after {g('settle_time_after_contact', '.2f', ' s')}, "
          f"creep before lock {g('creep_before_lock', '.4f', ' m/s')}, "
          f"locked at {g('lock_time', '.2f', ' s')}")


def cmd_land(args) -> int:
    from mjlander.landing import run_landing

    sc = _load(args.scenario, args.set, args.mixer)
    if sc.ship is None or sc.landing is None:
        raise ConfigError(f"{args.scenario}: a landing scenario needs 'ship' and 'landing' "
                          "sections")
    res, task = run_landing(sc, [args.seed], progress=Progress(f"land {sc.name}"))
    rep = task.report(0, res.status[0], res.reason[0])
    rep.update(scenario=sc.name, seed=args.seed, wall_time=res.wall_time,
               sim_time=float(res.recording.t[res.end_step[0]]))
    if args.out:
        d = Path(args.out)
        d.mkdir(parents=True, exist_ok=True)
        atomic_write(d / "config.yaml", dump_yaml(sc))
        atomic_write(d / "touchdown.json", json.dumps(rep, indent=2))
        save_npz(d / "timeseries.npz", res.recording.select(0, int(res.end_step[0])))
    print_landing_report(sc.name, args.seed, rep)
    series = res.recording.select(0, int(res.end_step[0]))
    if args.plots:
        from mjlander.plots import write_landing_plots

        for p in write_landing_plots(Path(args.plots), series, sc.name, rep,
                                     task.monitor.weight):
            print(f"  plot: {p}")
    if args.video:
        _write_video(args, sc, series)
    return EXIT_OK if rep["success"] else EXIT_FAILED


def cmd_render(args) -> int:
    d = Path(args.run_dir)
    try:
        sc = load_scenario(d / "config.yaml")
        series = dict(np.load(d / "timeseries.npz"))
    except OSError as e:
        raise ConfigError(f"{d}: not a finished run directory ({e})") from None
    _write_video(args, sc, series)
    return EXIT_OK


def _scenario_dir(args) -> Path:
    return Path(args.scenarios) if args.scenarios else scenarios_dir()


def cmd_scenarios(args) -> int:
    """The shipped scenarios, by name, with their descriptions."""
    for name, path in shipped_scenarios().items():
        print(f"{name:24s} {load_scenario(path).description}")
    return EXIT_OK


def cmd_reproduce(args) -> int:
    from mjlander.reproduce import reproduce

    reproduce(Path(args.out), seeds=range(args.seeds), landing_seed=args.landing_seed,
              scenario_dir=_scenario_dir(args), video=not args.no_video)
    print(f"report: {Path(args.out) / 'README.md'}")
    return EXIT_OK


def _executor(args):
    from mjlander.executor import DaskExecutor, LocalExecutor

    if args.scheduler:
        return DaskExecutor(args.scheduler)
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers: must be >= 1, got {args.workers}")
    return LocalExecutor(args.workers)


def cmd_montecarlo(args) -> int:
    from mjlander.montecarlo import MC_FIELDS, monte_carlo

    sc = _load(args.scenario, args.set, args.mixer)
    if args.n < 1 or (args.chunk is not None and args.chunk < 1):
        raise ConfigError("--n and --chunk must be >= 1")
    out = Path(args.out or f"out/montecarlo_{sc.name}")
    s = monte_carlo(sc, args.n, args.seed, out, executor=_executor(args), chunk=args.chunk)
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
    for f in s["failures"]:
        print(f"  failed seed {f['seed']}: {f['status']} - {f['reason']}\n"
              f"    rerun: mjlander land {args.scenario} --seed {f['seed']} "
              f"--video out/seed{f['seed']}.mp4")
    print(f"  wrote {out}/runs.csv, summary.json, histograms.png")
    return 130 if s["interrupted"] else EXIT_OK


def cmd_sweep(args) -> int:
    from mjlander.montecarlo import parse_grid, sweep

    sc = _load(args.scenario, args.set, args.mixer)
    grids = [parse_grid(g) for g in args.grid]
    if args.seeds < 1 or (args.chunk is not None and args.chunk < 1):
        raise ConfigError("--seeds and --chunk must be >= 1")
    out = Path(args.out or f"out/sweep_{sc.name}")
    r = sweep(sc, grids, args.seeds, args.seed, out, executor=_executor(args), chunk=args.chunk)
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
    print(f"  wrote {out}/runs.csv, sweep.json, sweep.png")
    return 130 if r["interrupted"] else EXIT_OK


def cmd_tune(args) -> int:
    from mjlander.config import MJLANDER_PROFILE
    from mjlander.tune import gains_yaml, tune

    base = _load(args.scenario, args.set)
    sc = base
    if args.profile == "mjlander":
        for k, v in MJLANDER_PROFILE.items():
            sc = override(sc, f"controller.{k}", v)
    if min(args.candidates, args.rounds, args.seeds, args.cycles) < 1 or args.duration <= 0 \
            or args.refine_spread < 0:
        raise ConfigError("--candidates, --rounds, --seeds, --cycles must be >= 1, "
                          "--duration > 0 and --refine-spread >= 0")
    bw = {}
    for item in args.bandwidth or []:
        k, _, v = item.partition("=")
        if k not in ("z", "theta", "phi", "psi"):
            raise ConfigError(f"--bandwidth {item!r}: loop must be z, theta, phi or psi")
        try:
            bw[k] = float(v)
        except ValueError:
            raise ConfigError(f"--bandwidth {item!r}: expected LOOP=RAD_PER_S") from None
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
              + "".join(f" --set {kv}" for kv in args.set or []) + "\n"
              f"cost (geometric mean 3D error, {' and '.join(args.references)}, calm and windy): "
              f"own gains "
              f"{r['cost_before']:.4f} m -> tuned {r['cost_after']:.4f} m")
    if args.out:
        p = Path(args.out)
        p.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(p, gains_yaml(r["gains"], header))
        print(f"wrote {p} (a scenario can `include:` it)")
    return EXIT_OK


def cmd_table4(args) -> int:
    from mjlander.table4 import table4_markdown

    text = table4_markdown(seeds=range(args.seeds), scenario_dir=_scenario_dir(args),
                           progress=Progress("table 4"))
    print(text)
    if args.out:
        p = Path(args.out)
        p.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(p, text + "\n")
    return EXIT_OK
