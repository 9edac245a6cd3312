"""Landing success per sea state, for the three ways the descent meets the deck
(landing.predictor): the table of the README, from nine `mjlander montecarlo` studies.

  bash scripts/sea_states.sh [N] [OUT]     # runs the nine studies, then this table
  mjlander sea-states OUT     # the table from OUT/{predictor}_ss{S}/runs.csv

Each study lands the Table 5 mission in sea state S (ship_landing_ss4/5/6; each seed its own
sea, wind and noise) with one predictor. The table gives the success rate with its 95 % Wilson
interval and, over the landings that touched the deck, the touchdown error, the sink rate along
the deck's normal, the deck's roll at contact and the largest single-leg force (median and 95th
percentile), the time to land of the successful ones, the go-arounds, and what the failures
were.
"""

from __future__ import annotations

import collections
import re
from pathlib import Path

import numpy as np

from mjlander.studies.records import read_csv
from mjlander.studies.stats import distribution, wilson

STUDIED_SEA_STATES = (4, 5, 6)
PREDICTORS = (("ar", "predictor (ar)"), ("sinusoid", "sinusoid crest timing"),
              ("none", "land when aligned"))


def study_dir(out: Path, predictor: str, sea_state: int) -> Path:
    return Path(out) / f"{predictor}_ss{sea_state}"


def _median_p95(rows, key, absolute=False) -> tuple[float, float]:
    """The median and 95th percentile of a column over rows (NaN where there is none)."""
    v = [r.get(key) for r in rows]
    d = distribution([abs(x) for x in v if x is not None] if absolute else v)
    return (d["median"], d["p95"]) if d else (float("nan"), float("nan"))


def _failures(rows) -> str:
    """The failures' kinds, most common first: "7 deck roll, 2 hard"."""
    kinds = collections.Counter()
    for r in rows:
        if r["success"]:
            continue
        why = r["reason"]
        for pat, name in ((r"deck rolled", "deck roll"), (r"deck pitched", "deck pitch"),
                          (r"too hard", "hard"), (r"position error", "off the spot"),
                          (r"settle", "no settle"), (r"tipped", "tipped"),
                          (r"slid", "slid off"), (r"go-arounds|cannot close", "gave up"),
                          (r"never landed", "timed out")):
            if re.search(pat, why):
                kinds[name] += 1
    return ", ".join(f"{n} {k}" for k, n in kinds.most_common()) or "-"


def summary(rows: list[dict]) -> dict:
    """One study's figures for the table."""
    n = len(rows)
    k = sum(bool(r["success"]) for r in rows)
    lo, hi = wilson(k, n)
    touched = [r for r in rows if r.get("first_contact_time") is not None]
    ok = [r for r in rows if r["success"]]
    return {
        "n": n, "success": k, "rate": k / n if n else float("nan"), "ci": (lo, hi),
        "error": _median_p95(touched, "position_error"),
        "sink": _median_p95(touched, "sink_rate_deck_normal"),
        "roll": _median_p95(touched, "deck_roll_at_contact_deg", absolute=True),
        "leg": _median_p95(touched, "peak_leg_force"),
        "time": _median_p95(ok, "time_to_land"),
        "go_arounds": float(np.mean([r["go_arounds"] or 0 for r in rows])) if n else 0.0,
        "failures": _failures(rows),
    }


def table(out: Path) -> str:
    """The markdown table of every study found under out."""
    lines = ["| sea state | descent | landed | 95 % interval | error, m (median / p95) | "
             "sink along the normal, m/s | deck roll at contact, deg | peak leg force, N | "
             "time to land, s | go-arounds per run | failures |",
             "|---" * 11 + "|"]
    for ss in STUDIED_SEA_STATES:
        for key, name in PREDICTORS:
            path = study_dir(out, key, ss) / "runs.csv"
            if not path.exists():
                continue
            s = summary(read_csv(path))

            def pair(v, f=".2f"):
                return f"{v[0]:{f}} / {v[1]:{f}}"
            lines.append(
                f"| {ss} | {name} | {s['success']}/{s['n']} ({100 * s['rate']:.1f} %) | "
                f"{100 * s['ci'][0]:.1f}-{100 * s['ci'][1]:.1f} % | {pair(s['error'], '.3f')} | "
                f"{pair(s['sink'])} | {pair(s['roll'], '.1f')} | {pair(s['leg'], '.0f')} | "
                f"{pair(s['time'], '.0f')} | {s['go_arounds']:.2f} | {s['failures']} |")
    return "\n".join(lines)
