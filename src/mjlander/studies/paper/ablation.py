"""What is the paper's and what is ours in the Table 5 landing: the landing with each of our
additions switched off (where a key does it), over a batch of seeds, beside the default.

Every row is a scenario override; every number comes from the batch it ran (mjlander
reproduce writes the table).
"""

from __future__ import annotations

from mjlander.config import Scenario, override
from mjlander.studies.stats import distribution
from mjlander.tasks.landing import run_landing

# (part, whose, the override that switches it off or None, note)
PARTS = (
    ("lag compensation: the deck measurement through the vehicle's position filter, the height "
     "profile 1/omega_c late", "ours", {"landing.compensation": "none"}, ""),
    ("hold over the spot before descending (2 s within 1 m)", "ours: the paper holds, no time "
     "given", {"landing.hold_time": 0.0}, ""),
    ("go-arounds (up to 3)", "ours", {"landing.max_go_arounds": 0}, "a first abort gives up"),
    ("decision height: below 3 m, more than 2.5 m off the spot goes around", "ours",
     {"landing.decision_error": 1000.0}, ""),
    ("deck lock once settled (a harpoon grid)", "ours", {"landing.lock": False},
     "creep is measured before the lock"),
    ("the ship's acceleration fed forward into tilt (ship_landing.yaml)", "ours",
     {"controller.feedforward": False}, ""),
    ("descent timed onto a wave crest", "the paper's (its cubic and final segment: ours)", None,
     "no key: the planner always aims at a crest"),
    ("missed-crest abort", "ours", None, "no key"),
    ("yaw following the ship's heading", "the paper's", None, "no key"),
    ("tilt-compensation floor (cos theta cos phi >= 0.1 in eq. 25)", "ours", None,
     "acts only past 84 deg of tilt: no effect on a landing"),
)


def landing_batch(sc: Scenario, seeds) -> dict:
    """One batch of landings: how many landed, median and worst touchdown error (m) and
    sink rate (m/s), median creep before the lock (m/s)."""
    res, task = run_landing(sc, list(seeds), lean=True)
    reps = [task.report(i, res.status[i], res.reason[i]) for i in range(len(res.seeds))]

    def stat(key, which):
        d = distribution(r.get(key) for r in reps)
        return None if d is None else d[which]

    return {"runs": len(reps), "landed": sum(bool(r["success"]) for r in reps),
            "error_median": stat("position_error", "median"),
            "error_max": stat("position_error", "max"),
            "sink_median": stat("relative_vertical_speed", "median"),
            "sink_max": stat("relative_vertical_speed", "max"),
            "creep_median": stat("creep_before_lock", "median")}


def _cell(b: dict) -> str:
    def f(x, fmt="{:.3f}"):
        return "n/a" if x is None else fmt.format(x)

    return (f"{b['landed']}/{b['runs']}; error {f(b['error_median'])} ({f(b['error_max'])}) m; "
            f"sink {f(b['sink_median'])} ({f(b['sink_max'])}) m/s")


def ablation_markdown(sc: Scenario, seeds) -> str:
    """The table: each part, whose it is, and the landing with it switched off."""
    seeds = list(seeds)
    base = landing_batch(sc, seeds)
    lines = [f"Landings of `{sc.name}`, seeds {seeds[0]}..{seeds[-1]}: landed; touchdown error "
             "median (worst); sink rate median (worst).", "",
             "| part | whose | switched off by | with it off | note |", "|---|---|---|---|---|",
             f"| (everything on: the default) | | | {_cell(base)} | creep median "
             f"{base['creep_median']:.3f} m/s |"]
    for part, whose, off, note in PARTS:
        if off is None:
            lines.append(f"| {part} | {whose} | - | - | {note} |")
            continue
        s = sc
        for k, v in off.items():
            s = override(s, k, v)
        b = landing_batch(s, seeds)
        if "lock" in " ".join(off):
            note = f"{note}; creep median {b['creep_median']:.3f} m/s" if b["creep_median"] \
                is not None else note
        keys = ", ".join(f"`{k}: {v}`" for k, v in off.items())
        lines.append(f"| {part} | {whose} | {keys} | {_cell(b)} | {note} |")
    return "\n".join(lines)
