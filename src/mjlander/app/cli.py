"""The ``mjlander`` command.

Exit codes:
  0    success
  1    a run that failed (diverged, tumbled) or a landing that failed
  2    bad input: one line on stderr naming the key or argument (its unit, the value), never a
       traceback; nothing is written (every output path is checked before any work)
  3    an internal error (a bug: the traceback is printed)
  130  interrupted by Ctrl-C (SIGINT); 143 stopped by SIGTERM. A Monte Carlo or sweep keeps
       every run that had ended and writes its summary first (continue it with --resume).
"""

from __future__ import annotations

import argparse
import signal
import sys

from mjlander.app.analysis_commands import add_analysis_commands
from mjlander.app.commands import (
    EXIT_BAD_INPUT,
    EXIT_INTERNAL,
    EXIT_OK,
    cmd_land,
    cmd_render,
    cmd_reproduce,
    cmd_run,
    cmd_scenarios,
    cmd_table4,
    cmd_view,
)
from mjlander.app.ship_commands import add_ship_commands
from mjlander.app.study_commands import (
    cmd_envelope,
    cmd_equivalence,
    cmd_montecarlo,
    cmd_sweep,
    cmd_train,
    cmd_tune,
)
from mjlander.config import ConfigError
from mjlander.config.schema import MIXERS
from mjlander.core import interrupt
from mjlander.core.limits import MAX_SEED


def _seed(text: str) -> int:
    """A --seed: an integer in [0, 2**63 - 1]."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if not 0 <= v <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"must be in [0, 2**63 - 1], got {text}")
    return v


def _count(text: str) -> int:
    """A count of runs, seeds, workers...: an integer >= 1 (upper bounds: each command)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text}")
    return v


def _force(p: argparse.ArgumentParser) -> None:
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty output folder (replacing the files an earlier "
                   "mjlander command wrote there) or over an existing file")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, exit 2
        self.exit(EXIT_BAD_INPUT, f"mjlander: error: {message}\n")


def _add_output_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--video", metavar="MP4", help="write an H.264 video of the run")
    p.add_argument("--plots", metavar="DIR", help="write the paper's figures (PNG) into DIR")
    _add_video_options(p)


def _add_video_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--width", type=int, default=640, help="video width, px (default 640)")
    p.add_argument("--height", type=int, default=360, help="video height, px (default 360)")
    p.add_argument("--fps", type=float, default=30.0, help="video frame rate (default 30)")
    p.add_argument("--speedup", type=float, default=1.0,
                   help="simulated seconds per video second (default 1)")
    p.add_argument("--camera", choices=["chase", "wide"], default="chase")
    p.add_argument("--start", type=float, help="video start, simulated s (default: run start)")
    p.add_argument("--end", type=float, help="video end, simulated s (default: run end)")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="mjlander", description="MuJoCo heavy-lift quadrotor ship-landing simulator")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    r = sub.add_parser("run", help="fly a scenario's reference path; print Table 4 metrics")
    r.add_argument("scenario", help="scenario YAML, or a shipped scenario's name (mjlander "
                   "scenarios)")
    r.add_argument("--out", help="directory for results.json, config.yaml, timeseries.npz")
    r.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    r.add_argument("--mixer", choices=MIXERS, help="override controller.mixer")
    r.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a config key, e.g. --set wind.max=15")
    _add_output_options(r)
    _force(r)
    r.set_defaults(func=cmd_run)

    ld = sub.add_parser("land", help="land on the ship; print the touchdown report")
    ld.add_argument("scenario", help="landing scenario YAML, or a shipped scenario's name")
    ld.add_argument("--out", help="directory for touchdown.json, config.yaml, timeseries.npz")
    ld.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    ld.add_argument("--mixer", choices=MIXERS, help="override controller.mixer")
    ld.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a config key")
    _add_output_options(ld)
    _force(ld)
    ld.set_defaults(func=cmd_land)

    sc = sub.add_parser("scenarios", help="list the shipped scenarios (run and land take a name)")
    sc.set_defaults(func=cmd_scenarios)

    rd = sub.add_parser("render", help="video of a finished run (its --out directory)")
    rd.add_argument("run_dir", help="directory with config.yaml and timeseries.npz")
    rd.add_argument("--video", metavar="MP4", required=True)
    _add_video_options(rd)
    _force(rd)
    rd.set_defaults(func=cmd_render)

    vw = sub.add_parser("view", help="watch a scenario live in MuJoCo's viewer, or replay a run")
    vw.add_argument("target", help="a scenario (YAML or shipped name), or a finished run's "
                    "folder (config.yaml, timeseries.npz) to replay")
    vw.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    vw.add_argument("--speed", type=float, default=1.0, help="times real time (default 1)")
    vw.add_argument("--seconds", type=float, help="stop after this many wall-clock s")
    vw.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a config key")
    vw.set_defaults(func=cmd_view)

    rp = sub.add_parser("reproduce", help="the paper's scenarios: tables, figures, landing video")
    rp.add_argument("--out", default="out/report",
                    help="output directory (default out/report; the committed report is "
                    "renders/report)")
    rp.add_argument("--seeds", type=_count, default=10,
                    help="seeds per Table 4 case (default 10)")
    rp.add_argument("--landing-seed", type=_seed, default=3)
    rp.add_argument("--no-video", action="store_true")
    rp.add_argument("--figure12", metavar="DIR",
                    help="a finished filter cut-off sweep (renders/sweep_fig12): its Figure 12 "
                    "section in the report")
    rp.add_argument("--scenarios",
                    help="folder of the paper's scenarios (default: the shipped ones)")
    _force(rp)
    rp.set_defaults(func=cmd_reproduce)
    _add_study_commands(sub)
    add_analysis_commands(sub, _force)
    add_ship_commands(sub, _force)
    return p


def _add_study_commands(sub) -> None:
    """montecarlo, sweep, tune, table4: the commands that run many simulations."""

    def batch_options(p):
        p.add_argument("--out",
                       help="output directory (default out/montecarlo_NAME, out/sweep_NAME)")
        p.add_argument("--seed", type=_seed, default=0, help="first seed (default 0)")
        p.add_argument("--chunk", type=_count, help="simulations per batch (default: about "
                       "four chunks per worker, at most 256)")
        p.add_argument("--workers", type=_count, help="local worker processes (default: "
                       "cores; at most four per core)")
        p.add_argument("--scheduler", help="Dask scheduler address: run the chunks there")
        p.add_argument("--mixer", choices=MIXERS)
        p.add_argument("--set", action="append", metavar="KEY=VALUE")
        _force(p)
        p.add_argument("--resume", action="store_true",
                       help="continue the interrupted study in --out: the runs already in its "
                       "runs.csv are kept, the others flown (same scenario and options)")

    mc = sub.add_parser("montecarlo", help="many landings: success rate and distributions")
    mc.add_argument("scenario")
    mc.add_argument("--n", type=_count, default=100, help="runs (default 100)")
    batch_options(mc)
    mc.set_defaults(func=cmd_montecarlo)

    sw = sub.add_parser("sweep", help="sweep one or two config keys (Figure 12)")
    sw.add_argument("scenario")
    sw.add_argument("--grid", action="append", required=True, metavar="KEY=LO:HI:STEP")
    sw.add_argument("--seeds", type=_count, default=1, help="seeds per cell (default 1)")
    batch_options(sw)
    sw.set_defaults(func=cmd_sweep)

    ev = sub.add_parser("envelope", help="landing success over wind over deck (SHOL polar)")
    ev.add_argument("scenario")
    ev.add_argument("--speeds", default="0:40:5",
                    help="wind over deck, m/s: LO:HI:STEP (HI excluded) or A,B,C (default 0:40:5)")
    ev.add_argument("--directions", default="0:360:30",
                    help="deg off the bow, from starboard: LO:HI:STEP or A,B,C (default 0:360:30)")
    ev.add_argument("--n", type=_count, default=20, help="landings per cell (default 20)")
    ev.add_argument("--sea-states", "--sea-state", dest="sea_state", type=int,
                    choices=[3, 4, 5, 6, 7], nargs="+",
                    help="the sea, coming from each cell's true wind (default: the scenario's "
                    "sea); several: one envelope each, in OUT/ssS, and OUT/envelopes.png")
    batch_options(ev)
    ev.set_defaults(func=cmd_envelope)

    tu = sub.add_parser("tune", help="tune the six loops for a scenario's vehicle")
    tu.add_argument("scenario")
    tu.add_argument("--out", help="write the gains as YAML here")
    tu.add_argument("--profile", choices=["paper", "mjlander"], default="mjlander",
                    help="controller options to tune for (default mjlander)")
    tu.add_argument("--seed", type=_seed, default=0)
    tu.add_argument("--seeds", type=_count, default=3, help="seeds per candidate (default 3)")
    tu.add_argument("--candidates", type=_count, default=16, help="candidates per round")
    tu.add_argument("--rounds", type=_count, default=3)
    tu.add_argument("--duration", type=float, default=40.0, help="s per scoring flight")
    tu.add_argument("--bandwidth", action="append", metavar="LOOP=RAD_PER_S",
                    help="inner-loop crossover targets (default z=3 theta=8 phi=8 psi=6)")
    tu.add_argument("--references", nargs="+", choices=["hover", "lissajous", "spiral"],
                    default=["hover", "lissajous"],
                    help="reference paths scored, each calm and windy (default hover lissajous)")
    tu.add_argument("--refine-spread", type=float, default=0.4,
                    help="joint refinement scales the inner loops by up to exp(+-this)")
    tu.add_argument("--cycles", type=_count, default=1,
                    help="outer search + joint refinement cycles (default 1)")
    tu.add_argument("--set", action="append", metavar="KEY=VALUE")
    _force(tu)
    tu.set_defaults(func=cmd_tune)

    tr = sub.add_parser("train", help="PPO on a scenario's environment (Stable-Baselines3; "
                                      "pip install 'mjlander[train]')")
    tr.add_argument("scenario", help="a path scenario (Hover-v0's hover) or a landing")
    tr.add_argument("--out", required=True, help="folder for the policy, log, curve, evaluation")
    tr.add_argument("--timesteps", type=int, default=1_000_000,
                    help="policy steps over all sub-environments (default 1e6)")
    tr.add_argument("--num-envs", type=int, default=16, help="sub-environments (default 16)")
    tr.add_argument("--seed", type=_seed, default=0)
    tr.add_argument("--action", choices=["thrust_attitude", "attitude_offset", "residual",
                                         "motors"],
                    default="attitude_offset")
    tr.add_argument("--n-steps", type=int, default=256,
                    help="PPO's rollout per sub-environment (default 256)")
    tr.add_argument("--batch-size", type=int, default=1024, help="PPO's minibatch (default 1024)")
    tr.add_argument("--raw-obs", action="store_true",
                    help="observations as they are (m, m/s, rad), not VecNormalize's running "
                         "mean and variance")
    tr.add_argument("--minutes", type=float, default=None,
                    help="a wall-clock budget for the learning, minutes (then the evaluation)")
    tr.add_argument("--gamma", type=float, default=0.99,
                    help="PPO's discount per policy step (default 0.99)")
    tr.add_argument("--action-repeat", type=int, default=1,
                    help="control periods each action is held for (default 1: 100 Hz)")
    tr.add_argument("--log-std-init", type=float, default=0.0,
                    help="the Gaussian policy's initial log standard deviation (default 0: "
                         "std 1 in action units)")
    tr.add_argument("--eval-seeds", type=int, default=4,
                    help="held-out seeds the policy is scored on (default 4)")
    tr.add_argument("--set", action="append", metavar="KEY=VALUE")
    tr.add_argument("--train-set", action="append", metavar="KEY=VALUE",
                    help="an override for the training episodes only (the evaluation flies "
                         "the scenario as given), e.g. divergence.max_error=5")
    _force(tr)
    tr.set_defaults(func=cmd_train)

    eq = sub.add_parser("equivalence", help="a speed setting against the reference physics: "
                        "Monte Carlos of both, the same result?")
    eq.add_argument("--scenarios", nargs="+", metavar="SCENARIO",
                    help="default: ship_landing ship_landing_heavy ship_landing_ss5 "
                    "ship_landing_envelope")
    eq.add_argument("--n", type=_count, default=200, help="runs per scenario and side "
                    "(default 200)")
    eq.add_argument("--seed", type=_seed, default=0, help="first seed (default 0)")
    eq.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="the new side's overrides (default: none, the scenario's defaults)")
    eq.add_argument("--reference-set", action="append", metavar="KEY=VALUE",
                    help="the reference side's (default: simulation.flight_timestep=0.001 "
                    "simulation.locked_timestep=0.001, 1 ms physics everywhere)")
    eq.add_argument("--out", help="output directory (default out/equivalence)")
    eq.add_argument("--chunk", type=_count, help="simulations per batch")
    eq.add_argument("--workers", type=_count, help="local worker processes (default: cores)")
    eq.add_argument("--scheduler", help="Dask scheduler address: run the chunks there")
    _force(eq)
    eq.set_defaults(func=cmd_equivalence)

    t = sub.add_parser("table4", help="the paper's Table 4 next to ours, as Markdown")
    t.add_argument("--seeds", type=_count, default=3, help="seeds per case (default 3)")
    t.add_argument("--scenarios",
                   help="folder of the paper's scenarios (default: the shipped ones)")
    t.add_argument("--out", help="also write the table to this file (.md)")
    _force(t)
    t.set_defaults(func=cmd_table4)


def main(argv: list[str] | None = None) -> int:
    from mjlander.viz.render import RenderError, choose_backend

    interrupt.install()
    choose_backend()  # before anything imports mujoco
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ConfigError, RenderError) as e:
        print(f"mjlander: error: {' '.join(str(e).split())}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except MemoryError:
        print("mjlander: error: out of memory: ask for fewer or shorter runs (--chunk, "
              "simulation.duration)", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt as e:   # mjlander.core.interrupt.Interrupted, or Ctrl-C before install
        signum = getattr(e, "signum", None) or interrupt.received() or None
        print(f"mjlander: interrupted ({signal.Signals(signum or signal.SIGINT).name}); "
              "nothing half-written is left", file=sys.stderr)
        return interrupt.exit_code(signum)
    except BrokenPipeError:   # the output's reader went away (| head): nothing more to say
        sys.stderr.close()
        return EXIT_OK
    except Exception:   # a bug: say so, with the traceback, and an exit code of its own
        import traceback

        traceback.print_exc()
        print("mjlander: internal error (a bug; please report it with the command line)",
              file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
