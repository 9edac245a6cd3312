"""Monte Carlo landings: n runs of one scenario, seed after seed, split into chunks (batches)
for an executor (local processes, or a Dask cluster, mjlander.studies.executor); records come
back per simulation and are written atomically as they arrive (mjlander.studies.runner), so an
interrupted study leaves a valid runs.csv of what finished; then summary.json and the
histograms. Sweeps are mjlander.studies.sweep's.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from mjlander.config import Scenario, to_dict
from mjlander.core.files import atomic_write
from mjlander.studies.executor import LocalExecutor, auto_chunk, chunk_payloads
from mjlander.studies.records import write_csv
from mjlander.studies.runner import collect
from mjlander.studies.stats import distribution, wilson
from mjlander.viz.study_plots import histograms

MC_FIELDS = (("position_error", "touchdown position error, m"),
             ("relative_vertical_speed", "relative vertical speed, m/s"),
             ("peak_normal_force", "peak normal force, N"),
             ("time_to_land", "time to land, s"))


def mc_request(sc: Scenario, n: int, seed: int) -> dict:
    """What a Monte Carlo asks for (its manifest keeps it; --resume must ask for the same)."""
    return {"study": "montecarlo", "scenario": to_dict(sc), "n": n, "seed": seed}


def monte_carlo(sc: Scenario, n: int, seed: int, out: Path, *, executor=None,
                chunk: int | None = None, progress: bool = True, done=()) -> dict:
    """n landings with seeds seed .. seed + n - 1; writes runs.csv, summary.json, histograms.

    done: records of runs already finished (a resumed study): those runs are not flown again.
    summary.json is written last, so while it exists it describes runs.csv.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "summary.json").unlink(missing_ok=True)
    executor = executor or LocalExecutor()
    finished = {r["index"] for r in done}
    todo = np.array([i for i in range(n) if i not in finished], dtype=np.int64)
    chunk = chunk or auto_chunk(max(len(todo), 1), executor.workers,
                                sc.simulation.duration)
    payloads = chunk_payloads(sc, seed + todo, None, chunk, index=todo)
    records, interrupted = collect(executor, payloads, done, n, out, f"montecarlo {sc.name}",
                                    progress)
    if records:   # again: a second signal may have cut the last write inside _collect
        write_csv(out / "runs.csv", records)
    ok = sum(bool(r["success"]) for r in records)
    lo, hi = wilson(ok, len(records))
    summary = {
        "scenario": sc.name, "runs": len(records), "requested": n, "interrupted": interrupted,
        "successes": ok, "success_rate": ok / max(len(records), 1), "ci95": [lo, hi],
        "distributions": {k: distribution(r.get(k) for r in records) for k, _ in MC_FIELDS},
        "failures": [{"seed": r["seed"], "status": r["status"], "reason": r["reason"]}
                     for r in sorted(records, key=lambda r: r["seed"]) if not r["success"]],
    }
    if records:
        histograms(records, out / "histograms.png", sc.name, MC_FIELDS)
    atomic_write(out / "summary.json", json.dumps(summary, indent=2))
    return summary


