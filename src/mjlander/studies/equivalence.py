"""Are two Monte Carlo studies of the same scenario and seeds the same result? The check of a
faster setting against the reference (docs/speed.md: simulation.flight_timestep).

  mjlander compare REF_DIR NEW_DIR [--out FILE.md]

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
