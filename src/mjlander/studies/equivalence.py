"""Are two Monte Carlo studies of the same scenario and seeds the same result? The check of a
faster setting against the reference (docs/speed.md: simulation.flight_timestep).

  mjlander compare REF_DIR NEW_DIR [--out FILE.md]
  mjlander equivalence [--n 200] [--set KEY=VALUE]   (or python -m mjlander.equivalence)

The second flies the studies too: each of SCENARIOS at the reference physics (REFERENCE: 1 ms
physics steps everywhere, the paper's path) and as configured (the defaults, or --set), over
the same seeds, and judges each pair by CRITERIA (issue 31's).

From the two studies' runs.csv (the same seeds): the successes (in total and seed by seed), each
touchdown figure's median and p95 in both and their difference, and the two-sample
Kolmogorov-Smirnov test of its distributions (scipy.stats.ks_2samp; ``pip install
mjlander[stats]``): p > 0.05 says the test cannot tell them apart.
"""

from __future__ import annotations

import numpy as np

FIGURES = (("position_error", "touchdown error, m", 4),
           ("relative_vertical_speed", "sink rate, m/s", 4),
           ("relative_horizontal_speed", "horizontal speed at contact, m/s", 4),
           ("peak_normal_force", "peak normal force, N", 1),
           ("peak_leg_force", "peak leg force, N", 1),
           ("time_to_land", "time to land, s", 3),
           ("mean_error_final10", "Figure 12 metric, m", 4))


# the scenarios a speed change must leave statistically unchanged (issue 31): Table 5, the heavy
# vehicle, sea state 5 (rolling deck, predictor) and the envelope's (wind over deck, airwake)
SCENARIOS = ("ship_landing", "ship_landing_heavy", "ship_landing_ss5", "ship_landing_envelope")
# the reference physics: MuJoCo's 1 ms step everywhere (no multi-rate), as the paper flies
REFERENCE = (("simulation.flight_timestep", 0.001), ("simulation.locked_timestep", 0.001))
# what equivalent means (issue 31): the same outcome on every seed, no touchdown distribution
# the two-sample KS test tells apart at the 5 % level, and the medians of the touchdown error
# and the sink rate within these (m, m/s)
KS_MIN = 0.05
MEDIAN_TOLERANCE = {"position_error": 0.002, "relative_vertical_speed": 0.005}


def verdict(c: dict) -> list[str]:
    """What fails CRITERIA in a comparison (compare's): one line each; empty if equivalent."""
    out = []
    if c["same_outcome"] != c["runs"]:
        out.append(f"outcome differs on {c['runs'] - c['same_outcome']} of {c['runs']} seeds "
                   f"(landed: reference {c['success'][0]}, new {c['success'][1]})")
    for f in c["figures"]:
        if f["ks_p"] <= KS_MIN:
            out.append(f"{f['label']}: KS p {f['ks_p']:.3f} <= {KS_MIN}")
        tol = MEDIAN_TOLERANCE.get(f["key"])
        a, b = f["median"]
        if tol is not None and not abs(b - a) <= tol:
            out.append(f"{f['label']}: median moved {b - a:+.4f}, more than {tol:g}")
    return out


def compare(ref: list[dict], new: list[dict]) -> dict:
    """The comparison of two studies' rows (runs.csv, read_csv) of the same seeds."""
    import warnings

    from scipy.stats import ks_2samp

    if [r["seed"] for r in ref] != [r["seed"] for r in new]:
        raise ValueError("the two studies flew different seeds")
    out = {"runs": len(ref), "success": [sum(bool(r["success"]) for r in x) for x in (ref, new)],
           "same_outcome": sum(bool(a["success"]) == bool(b["success"]) for a, b in zip(ref, new)),
           "figures": []}
    for key, label, digits in FIGURES:
        a, b = (np.array([r[key] for r in x if r.get(key) is not None and np.isfinite(r[key])])
                for x in (ref, new))
        if len(a) == 0 or len(b) == 0:
            continue
        out["figures"].append({
            "key": key, "label": label, "digits": digits,
            "median": (float(np.median(a)), float(np.median(b))),
            "p95": (float(np.percentile(a, 95)), float(np.percentile(b, 95))),
            "ks_p": _ks_p(ks_2samp, a, b, warnings)})
    return out


def _ks_p(ks_2samp, a, b, warnings) -> float:
    with warnings.catch_warnings():   # ties: scipy falls back from the exact p to the asymptotic
        warnings.simplefilter("ignore", RuntimeWarning)
        return float(ks_2samp(a, b).pvalue)


def report(results: dict, reference: list[str], new: list[str]) -> str:
    """The equivalence check as Markdown: {scenario: comparison} with the settings of each
    side (KEY=VALUE lines)."""
    lines = ["# Equivalence to the reference physics", "",
             f"Reference: {', '.join(reference) or 'the scenario as shipped'}; new: "
             f"{', '.join(new) or 'the scenario as shipped (the defaults)'}. Criteria: the same "
             f"outcome on every seed, every touchdown distribution's two-sample KS p above "
             f"{KS_MIN}, the medians of the touchdown error within "
             f"{1e3 * MEDIAN_TOLERANCE['position_error']:g} mm and of the sink rate within "
             f"{MEDIAN_TOLERANCE['relative_vertical_speed']:g} m/s.", ""]
    for name, c in results.items():
        fails = verdict(c)
        lines += [f"## {name}: {'equivalent' if not fails else 'NOT equivalent'}", "",
                  table(c), ""]
        lines += [f"* {f}" for f in fails] + ([""] if fails else [])
    return "\n".join(lines)


def table(c: dict) -> str:
    """The comparison as Markdown."""
    lines = [f"{c['runs']} runs: reference {c['success'][0]} landed, new {c['success'][1]}; "
             f"the same outcome on {c['same_outcome']} of {c['runs']} seeds.", "",
             "| figure | median: reference / new (difference) | p95: reference / new | KS p |",
             "|---|---|---|---|"]
    for f in c["figures"]:
        d = f["digits"]
        (ma, mb), (pa, pb) = f["median"], f["p95"]
        lines.append(f"| {f['label']} | {ma:.{d}f} / {mb:.{d}f} ({mb - ma:+.{d}f}) | "
                     f"{pa:.{d}f} / {pb:.{d}f} | {f['ks_p']:.3f} |")
    return "\n".join(lines)
