"""Reproduce the paper's Table 4: mean 3D error over the final 75 % of each scenario."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mjlander.config import load_scenario, override
from mjlander.studies.metrics import tracking_metrics
from mjlander.tasks.path import run_flight

# Table 4 of the paper, m: (wind, no wind)
PAPER = {"lissajous": (0.077, 0.022), "spiral": (0.055, 0.053), "hover": (0.048, 0.013)}


def case_errors(scenario_path: Path, seeds, mixer: str, on_result=None,
                profile: str = "paper") -> list[float | str]:
    """Mean 3D error per seed (m), or the exit status name of a run that failed.

    on_result(scenario, result), if given, sees every batch result (for plots).
    """
    sc = override(load_scenario(scenario_path, profile=profile), "controller.mixer", mixer)
    res = run_flight(sc, list(seeds))
    if on_result is not None:
        on_result(sc, res)
    out: list[float | str] = []
    for i in range(len(res.seeds)):
        if res.status[i].ok:
            r = res.recording
            m = tracking_metrics(r.t, r.pos[:, i], r.pos_ref[:, i], sc.metrics)
            out.append(m["mean_error"])
        else:
            out.append(res.status[i].name.lower())
    return out


def _fmt(values: list[float | str]) -> str:
    nums = [v for v in values if not isinstance(v, str)]
    fails = [v for v in values if isinstance(v, str)]
    if not nums:
        return f"{fails[0]} ({len(fails)}/{len(values)})"
    s = f"{np.mean(nums):.3f}"
    if len(nums) > 1:
        s += f" ({min(nums):.3f}-{max(nums):.3f})"
    if fails:
        s += f", {len(fails)}/{len(values)} {fails[0]}"
    return s


def table4_markdown(seeds=range(3), scenario_dir: Path = Path("scenarios"), progress=None,
                    on_result=None) -> str:
    seeds = list(seeds)
    rows = []
    cases = [(name, wind) for name in PAPER for wind in (True, False)]
    for n, (name, wind) in enumerate(cases):
        path = scenario_dir / f"{name}{'_wind' if wind else ''}.yaml"
        paper = PAPER[name][0 if wind else 1]
        ours = case_errors(path, seeds, "desaturate", on_result)
        ideal = case_errors(path, seeds, "ideal")
        clip = case_errors(path, seeds, "clip")
        tuned = case_errors(path, seeds, "desaturate", on_result, profile="mjlander")
        rows.append((name, "10-20 m/s" if wind else "none", paper, _fmt(ideal), _fmt(ours),
                     _fmt(clip), _fmt(tuned)))
        if progress:
            progress(n + 1, len(cases))
    lines = [
        f"Mean 3D position error over the final 75 % of 120 s, m; mean over seeds "
        f"{seeds[0]}..{seeds[-1]} (range in brackets), sensor noise on. `paper` profile: the "
        f"paper's controller and Table 3 gains; `mjlander` profile: its improvements and tuned "
        f"gains. Actuators: `ideal` the paper's (motor speeds as the inverse mixer gives them, "
        f"no limit, negative thrust allowed: the paper saturates only u, Table 2), "
        f"`desaturate` our default, `clip` each motor clipped to [0, omega_max] as a real ESC "
        f"does (not in the paper).",
        "",
        "| scenario | wind | paper (Table 4) | ours, `paper` profile, `ideal` actuator (the "
        "paper's) | ours, `paper` profile, `desaturate` | ours, `paper` profile, per-motor "
        "`clip` to [0, omega_max] | ours, `mjlander` profile |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, wind, paper, ideal, ours, clip, tuned in rows:
        lines.append(f"| {name} | {wind} | {paper:.3f} | {ideal} | {ours} | {clip} | {tuned} |")
    return "\n".join(lines)
