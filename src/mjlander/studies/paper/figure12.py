"""Figure 12 from a finished filter-cut-off sweep (mjlander sweep ... --grid
sensors.translation_cutoff=... --grid sensors.rotation_cutoff=...): where the optimum falls,
scored against the truth (the ship's true spot and the planned height, up to first contact:
mean_error_final10) and, for comparison, against the controller's own lagged reference
(mean_error_final10_ref), and how the cells ended. mjlander reproduce writes it into the
report."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np

from mjlander.studies.records import read_csv

KEYS = ("sensors.translation_cutoff", "sensors.rotation_cutoff")
PAPER_CELL = (13.0, 31.0)   # rad/s, section 4.3


def cells(records: list[dict]) -> dict[tuple[float, float], list[dict]]:
    """The sweep's runs by cell (translation, rotation cut-off, rad/s)."""
    out: dict[tuple[float, float], list[dict]] = {}
    for r in records:
        out.setdefault((float(r[KEYS[0]]), float(r[KEYS[1]])), []).append(r)
    return out


def _mean(rs, key):
    v = [r[key] for r in rs if r.get(key) is not None]
    return float(np.mean(v)) if v else float("nan")


def figure12_markdown(folder: Path) -> str:
    """The Figure 12 section from folder's runs.csv (a 2D cut-off sweep)."""
    records = read_csv(Path(folder) / "runs.csv")
    if not records or not all(k in records[0] for k in KEYS + ("mean_error_final10_ref",)):
        raise ValueError(f"{folder}: not a filter cut-off sweep with both error scores")
    by = cells(records)
    landed = {c for c, rs in by.items() if all(r["success"] for r in rs)}
    true = {c: _mean(rs, "mean_error_final10") for c, rs in by.items()}
    ref = {c: _mean(rs, "mean_error_final10_ref") for c, rs in by.items()}
    touch = {c: _mean(rs, "position_error") for c, rs in by.items() if c in landed}

    def best(score: dict, among) -> tuple[float, float]:
        return min(among, key=lambda c: (score[c], c))

    b_true, b_ref = best(true, by), best(ref, by)
    b_touch = best(touch, landed) if landed else None
    outcomes = Counter(r["status"] for r in records)
    seeds = sorted({r["seed"] for r in records})

    def cell(c):
        return f"{c[0]:g} / {c[1]:g} rad/s"

    def row(label: str, score: dict, b) -> str:
        return (f"| {label} | {cell(b)} | {score[b]:.3f} | "
                f"{score.get(PAPER_CELL, float('nan')):.3f} |")

    def at(c):
        if c not in by:
            return "not in the grid"
        return (f"true {true[c]:.3f} m, against the controller's reference {ref[c]:.3f} m, "
                f"{'landed' if c in landed else by[c][0]['status']}"
                + (f", touchdown error {touch[c]:.3f} m" if c in touch else ""))

    lines = [
        f"{len(by)} cells (translation / rotation cut-off), seed{'s' if len(seeds) > 1 else ''} "
        f"{', '.join(map(str, seeds))}; {len(landed)} cells landed in every run. Outcomes: "
        + ", ".join(f"{k} {v}" for k, v in outcomes.most_common()) + ".",
        "",
        "| score | best cell | its score, m | the paper's 13 / 31 rad/s |",
        "|---|---|---|---|",
        row("Figure 12's metric, against the truth: mean 3D error to the ship's true spot and "
            "the planned height over the final 10 % of the time up to first contact", true,
            b_true),
        row("the old score: mean 3D error to the controller's own filtered reference over the "
            "final 10 % of the whole run (parked time included)", ref, b_ref),
    ]
    if b_touch is not None:
        lines.append(row("touchdown position error, cells that always landed", touch, b_touch))
    lines += ["", f"The paper's cell: {at(PAPER_CELL)}."]
    return "\n".join(lines)
