"""The ``mjlander`` subcommands: each takes its parsed arguments and returns an exit code
(mjlander.app.cli builds the parser and turns bad input into one line)."""

from __future__ import annotations

import contextlib
import json
import math
import time
from pathlib import Path

from mjlander.app.outputs import VIDEO_SUFFIXES, Outputs
from mjlander.config import ConfigError, dump_yaml, load_scenario, override, yaml_load
from mjlander.core import interrupt
from mjlander.core.files import Progress, atomic_write, save_npz
from mjlander.core.limits import run_count, seed_range
from mjlander.resources import scenarios_dir, shipped_scenarios
from mjlander.sim.recording import load_series
from mjlander.tasks import is_landing

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


def _as_flown(sc):
    """The scenario as flown, for its config.yaml: a user's vehicle file's mass and inertia in
    place of the defaults (mjlander.vehicle.model.resolve; the file reads back the same)."""
    from mjlander.vehicle.model import resolve

    return sc.replace(vehicle=resolve(sc.vehicle))


def _parse_set(items: list[str]) -> list[tuple[str, object]]:
    out = []
    for item in items or []:
        if "=" not in item:
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE")
        k, v = item.split("=", 1)
        out.append((k.strip(), yaml_load(v, f"--set {item}")))
    return out


# sections an override may start in a scenario that lacks them; only a landing uses them
LANDING_SECTIONS = ("ship", "landing")


def _load(path: str, sets: list[str], mixer: str | None = None):
    base = sc = load_scenario(path)
    pairs = _parse_set(sets)
    for k, v in pairs:
        sc = override(sc, k, v)
    if mixer:
        sc = override(sc, "controller.mixer", mixer)
    _check_used(base, sc, [k for k, _ in pairs])
    if sc.ship is not None:
        from mjlander.sim.deck import check_ship_inputs

        check_ship_inputs(sc)
    return sc


def _check_used(base, sc, keys: list[str]) -> None:
    """An override that starts a ship or landing section the scenario lacks, when the result
    still flies a reference path (it needs both to land): the task would never read it."""
    if is_landing(sc):
        return
    for key in keys:
        section = key.split(".")[0]
        if section in LANDING_SECTIONS and getattr(base, section) is None:
            raise ConfigError(f"--set {key}: {base.name} has no {section} section and flies its "
                              f"reference path, which uses no {section}; a landing needs both "
                              f"ship and landing sections (start from a landing scenario, e.g. "
                              f"ship_landing)")


MAX_PIXELS = 3840    # a video side, px


def _check_video_options(args) -> None:
    """The video options, before any work (render_video needs width % 16 and height % 8)."""
    for name, v, mult in (("--width", args.width, 16), ("--height", args.height, 8)):
        if not 0 < v <= MAX_PIXELS or v % mult:
            raise ConfigError(f"{name} [px]: must be a multiple of {mult} in [{mult}, "
                              f"{MAX_PIXELS}], got {v}")
    for name, v in (("--fps", args.fps), ("--speedup", args.speedup)):
        if not (math.isfinite(v) and v > 0):
            raise ConfigError(f"{name}: must be a finite number > 0, got {v}")
    if args.fps > 240:
        raise ConfigError(f"--fps: must be <= 240, got {args.fps:g}")
    for name, v in (("--start", args.start), ("--end", args.end)):
        if v is not None and not math.isfinite(v):
            raise ConfigError(f"{name} [s]: must be finite, got {v}")


def _outputs(args, command: str) -> Outputs:
    """Every path the command will write, checked now (before any simulation)."""
    outs = Outputs(command, force=getattr(args, "force", False))
    if getattr(args, "out", None):
        outs.folder(args.out, "--out", resume=getattr(args, "resume", False))
    if getattr(args, "plots", None):
        outs.folder(args.plots, "--plots")
    if getattr(args, "video", None):
        outs.file(args.video, "--video", VIDEO_SUFFIXES)
        _check_video_options(args)
    return outs


@contextlib.contextmanager
def _writing(outs: Outputs, request: dict | None = None):
    """Open the outputs for the block; their manifests say whether it finished."""
    outs.open(request)
    complete = False
    try:
        yield
        complete = not interrupt.requested()
    finally:
        outs.close(complete)


def _write_video(args, sc, series: dict, seed: int = 0) -> None:
    from mjlander.vehicle import model as model_mod
    from mjlander.viz.render import render_video

    t = series["t"]
    lo = t[0] if args.start is None else args.start
    hi = t[-1] if args.end is None else args.end
    keep = (t >= lo - 1e-9) & (t <= hi + 1e-9)
    if keep.sum() < 2:
        raise ConfigError(f"--start/--end: no recorded time in [{lo}, {hi}] s")
    clip = {k: v[keep] for k, v in series.items()}
    plant = model_mod.for_scenario(sc)
    sea = None
    if sc.ship is not None and "deck_pos" in clip:
        from mjlander.viz.sea_surface import SeaSurface

        sea = SeaSurface(sc, seed)
    t0 = time.perf_counter()
    n = render_video(plant, clip, args.video, width=args.width, height=args.height,
                     fps=args.fps, speedup=args.speedup, camera=args.camera,
                     progress=Progress(f"render {Path(args.video).name}"), sea=sea)
    ms = 1e3 * (time.perf_counter() - t0) / max(n, 1)
    print(f"  video: {args.video} ({n} frames, {args.width}x{args.height}, {args.fps:g} fps, "
          f"{ms:.1f} ms per frame)")


def cmd_run(args) -> int:
    sc = _load(args.scenario, args.set, args.mixer)
    outs = _outputs(args, "run")
    with _writing(outs):
        return _run(args, sc)


def _run(args, sc) -> int:
    from mjlander.studies.metrics import tracking_metrics
    from mjlander.tasks.path import run_flight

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
        atomic_write(d / "config.yaml", dump_yaml(_as_flown(sc)))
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
        from mjlander.viz.plots import write_flight_plots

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
    print(f"  deck frame: deck roll {g('deck_roll_at_contact_deg', '+.2f', ' deg')}, pitch "
          f"{g('deck_pitch_at_contact_deg', '+.2f', ' deg')} at contact; sink along the normal "
          f"{g('sink_rate_deck_normal', '.3f', ' m/s')}, in the plane "
          f"{g('speed_in_deck_plane', '.3f', ' m/s')}; first foot {rep['first_foot']} (order "
          f"{rep['foot_order']}), peak leg force {g('peak_leg_force', '.0f', ' N')}; slide "
          f"{g('slide_on_deck', '.3f', ' m')}, tilt from the normal up to "
          f"{g('max_tilt_from_deck_normal_deg', '.1f', ' deg')}")
    print(f"  wind over deck at contact {g('wind_over_deck_speed', '.1f', ' m/s')} from "
          f"{g('wind_over_deck_from_deg', '+.0f', ' deg')} off the bow (+ starboard)")
    if rep["commits"]:
        print(f"  predictor: {rep['commits']} commit(s) into a predicted quiet window, "
              f"{rep['refusals']} refused at the decision checks")


def cmd_land(args) -> int:
    sc = _load(args.scenario, args.set, args.mixer)
    if not is_landing(sc):
        raise ConfigError(f"{args.scenario}: a landing scenario needs 'ship' and 'landing' "
                          "sections")
    outs = _outputs(args, "land")
    with _writing(outs):
        return _land(args, sc)


def _land(args, sc) -> int:
    from mjlander.tasks.landing import run_landing

    res, task = run_landing(sc, [args.seed], progress=Progress(f"land {sc.name}"))
    rep = task.report(0, res.status[0], res.reason[0])
    rep.update(scenario=sc.name, seed=args.seed, wall_time=res.wall_time,
               sim_time=float(res.recording.t[res.end_step[0]]))
    if args.out:
        d = Path(args.out)
        atomic_write(d / "config.yaml", dump_yaml(_as_flown(sc)))
        atomic_write(d / "touchdown.json", json.dumps(rep, indent=2))
        save_npz(d / "timeseries.npz", res.recording.select(0, int(res.end_step[0])))
    print_landing_report(sc.name, args.seed, rep)
    series = res.recording.select(0, int(res.end_step[0]))
    if args.plots:
        from mjlander.viz.plots import write_landing_plots

        for p in write_landing_plots(Path(args.plots), series, sc.name, rep,
                                     task.monitor.weight):
            print(f"  plot: {p}")
    if args.video:
        _write_video(args, sc, series, args.seed)
    return EXIT_OK if rep["success"] else EXIT_FAILED


def cmd_render(args) -> int:
    from mjlander.vehicle import model as model_mod

    d = Path(args.run_dir)
    if not d.is_dir():
        raise ConfigError(f"{d}: not a folder (give the --out folder of a run or landing)")
    sc = load_scenario(d / "config.yaml")
    outs = _outputs(args, "render")
    plant = model_mod.for_scenario(sc)
    series = load_series(d / "timeseries.npz", plant.model.nq, sc.ship is not None)
    report = d / "touchdown.json"   # a landing's: its seed draws the sea
    seed = json.loads(report.read_text()).get("seed", 0) if report.is_file() else 0
    with _writing(outs):
        _write_video(args, sc, series, seed)
    return EXIT_OK


def cmd_view(args) -> int:
    """Fly a scenario live in MuJoCo's viewer, or replay a finished run's folder."""
    from mjlander.vehicle import model as model_mod
    from mjlander.viz.viewer import check_display, view_live, view_replay

    if not (math.isfinite(args.speed) and 0.01 <= args.speed <= 1000):
        raise ConfigError(f"--speed: must be 0.01 to 1000 (times real time), got {args.speed}")
    if args.seconds is not None and not (math.isfinite(args.seconds) and args.seconds > 0):
        raise ConfigError(f"--seconds: must be > 0 (wall-clock s), got {args.seconds}")
    target = Path(args.target)
    if target.is_dir():
        sc = load_scenario(target / "config.yaml")
        plant = model_mod.for_scenario(sc)
        series = load_series(target / "timeseries.npz", plant.model.nq, sc.ship is not None)
        check_display()
        n = view_replay(plant, series, args.speed, args.seconds)
        print(f"{sc.name}: replayed {n} of {len(series['t'])} recorded steps")
        return EXIT_OK
    sc = _load(args.target, args.set)
    check_display()
    print(f"{sc.name}, seed {args.seed}: flying live at {args.speed:g}x real time", flush=True)
    r = view_live(sc, args.seed, args.speed, args.seconds)
    print(f"{sc.name}, seed {args.seed}: {r['status']} - {r['reason']}")
    return EXIT_OK


def _scenario_dir(args) -> Path:
    return Path(args.scenarios) if args.scenarios else scenarios_dir()


def cmd_scenarios(args) -> int:
    """The shipped scenarios, by name, with their descriptions."""
    for name, path in shipped_scenarios().items():
        print(f"{name:24s} {load_scenario(path).description}")
    return EXIT_OK


def cmd_reproduce(args) -> int:
    from mjlander.studies.paper.figure12 import figure12_markdown
    from mjlander.studies.paper.reproduce import reproduce

    run_count(args.seeds, "--seeds")
    seed_range(args.landing_seed, 1, "--landing-seed")
    if args.figure12:
        try:
            figure12_markdown(Path(args.figure12))
        except (ValueError, OSError) as e:   # read_csv's ConfigError is a ValueError
            raise ConfigError(f"--figure12 {args.figure12}: {e}") from None
    outs = _outputs(args, "reproduce")
    with _writing(outs):
        reproduce(Path(args.out), seeds=range(args.seeds), landing_seed=args.landing_seed,
                  scenario_dir=_scenario_dir(args), video=not args.no_video,
                  figure12=Path(args.figure12) if args.figure12 else None)
    print(f"report: {Path(args.out) / 'README.md'}")
    return EXIT_OK


def _check_table_out(args, command: str) -> None:
    """A table command's --out (a Markdown or text file; none: print only), checked before
    any work."""
    if args.out:
        Outputs(command, force=args.force).file(args.out, "--out", (".md", ".txt"))


def _print_table(args, text: str) -> None:
    """The table on stdout, and into --out when given (checked by _check_table_out)."""
    print(text)
    if args.out:
        atomic_write(Path(args.out), text + "\n")


def cmd_table4(args) -> int:
    from mjlander.studies.paper.table4 import table4_markdown

    run_count(args.seeds, "--seeds")
    _check_table_out(args, "table4")
    _print_table(args, table4_markdown(seeds=range(args.seeds), scenario_dir=_scenario_dir(args),
                                       progress=Progress("table 4")))
    return EXIT_OK
