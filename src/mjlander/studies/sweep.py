"""Parameter sweeps (the filter sweep of Figure 12): one or two scenario keys over a grid, some
seeds per cell, split into chunks for an executor as a Monte Carlo is; runs.csv, sweep.json
(per cell: success, the Figure 12 metric, touchdown figures) and sweep.png (heatmaps)."""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import numpy as np

from mjlander.config import ConfigError, Scenario, override, to_dict
from mjlander.core.files import atomic_write
from mjlander.core.limits import MAX_RUNS
from mjlander.sim.variation import VECTOR_KEYS
from mjlander.studies.executor import LocalExecutor, auto_chunk, chunk_payloads
from mjlander.studies.records import write_csv
from mjlander.studies.runner import collect
from mjlander.viz.study_plots import heatmaps


def parse_grid(spec: str) -> tuple[str, np.ndarray]:
    """'key=lo:hi:step' (inclusive of hi when it falls on the grid) or 'key=a,b,c'."""
    if "=" not in spec:
        raise ConfigError(f"--grid {spec!r}: expected KEY=LO:HI:STEP or KEY=A,B,C")
    key, rng = spec.split("=", 1)
    try:
        if ":" in rng:
            lo, hi, step = (float(x) for x in rng.split(":"))
            if not (math.isfinite(lo) and math.isfinite(hi) and math.isfinite(step)) \
                    or step <= 0 or hi < lo:
                raise ValueError
            count = math.floor((hi - lo) / step + 1e-9) + 1
            values = None if count > MAX_RUNS else lo + step * np.arange(count)
        else:
            values = np.array([float(x) for x in rng.split(",")])
            if not np.all(np.isfinite(values)):
                raise ValueError
    except ValueError:
        raise ConfigError(f"--grid {spec!r}: bad range (LO:HI:STEP with finite numbers, "
                          "STEP > 0, HI >= LO, or A,B,C)") from None
    if values is None:
        raise ConfigError(f"--grid {spec!r}: {count:.3g} values; at most {MAX_RUNS:,} runs in "
                          "a sweep")
    if not key.strip():
        raise ConfigError(f"--grid {spec!r}: empty key")
    return key.strip(), values


def check_grids(sc: Scenario, grids: list[tuple[str, np.ndarray]]) -> None:
    """One or two keys, each known to the scenario and taking its grid's first value."""
    if not 1 <= len(grids) <= 2:
        raise ConfigError("--grid: give one or two keys")
    for k, v in grids:
        override(sc, k, float(v[0]))


def grid_cells(grids: list[tuple[str, np.ndarray]]) -> np.ndarray:
    """Every cell of a 1D or 2D grid, (ncells, nkeys), the last key varying fastest."""
    axes = [v for _, v in grids]
    return np.array(np.meshgrid(*axes, indexing="ij")).reshape(len(grids), -1).T


def sweep_request(sc: Scenario, grids: list[tuple[str, np.ndarray]], seeds: int,
                  seed: int) -> dict:
    """What a sweep asks for (its manifest keeps it; --resume must ask for the same). Each
    axis is kept by its count, ends and a SHA-256 of its values (float64 bytes): exact, and
    small whatever the axis's length."""
    return {"study": "sweep", "scenario": to_dict(sc), "seeds": seeds, "seed": seed,
            "grid": {k: axis_digest(v) for k, v in grids}}


def axis_digest(values) -> dict:
    """A grid axis as a resume manifest keeps it: {count, first, last, sha256}."""
    v = np.ascontiguousarray(values, dtype=np.float64)
    return {"count": int(len(v)), "first": float(v[0]), "last": float(v[-1]),
            "sha256": hashlib.sha256(v.tobytes()).hexdigest()}


def sweep(sc: Scenario, grids: list[tuple[str, np.ndarray]], seeds: int, seed: int, out: Path,
          *, executor=None, chunk: int | None = None, progress: bool = True, done=()) -> dict:
    """Every cell of a 1D or 2D grid, `seeds` runs each; runs.csv, heatmaps, best cell.

    done: records of runs already finished (a resumed sweep): not flown again.
    """
    check_grids(sc, grids)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "sweep.json").unlink(missing_ok=True)
    executor = executor or LocalExecutor()
    cells = grid_cells(grids)
    run_seeds = np.tile(np.arange(seed, seed + seeds), len(cells))
    cell_of = np.repeat(np.arange(len(cells)), seeds)
    finished = {r["index"] for r in done}
    todo = np.array([i for i in range(len(run_seeds)) if i not in finished], dtype=np.int64)
    keys = [k for k, _ in grids]
    chunk = chunk or auto_chunk(max(len(todo), 1), executor.workers,
                                sc.simulation.duration)
    if all(k in VECTOR_KEYS for k in keys):
        ov = {k: cells[cell_of[todo], j] for j, k in enumerate(keys)}
        payloads = chunk_payloads(sc, run_seeds[todo], ov, chunk, index=todo)
    else:   # keys that cannot vary within a batch: one batch per cell
        payloads = []
        for c, values in enumerate(cells):
            s = sc
            for k, v in zip(keys, values):
                s = override(s, k, float(v))
            idx = todo[cell_of[todo] == c]
            payloads += chunk_payloads(s, run_seeds[idx], None, chunk, index=idx)
    records, interrupted = collect(executor, payloads, done, len(run_seeds), out,
                                    f"sweep {sc.name}", progress)
    for r in records:
        for j, k in enumerate(keys):
            r[k] = float(cells[cell_of[r["index"]], j])
    write_csv(out / "runs.csv", records) if records else None
    return summarize_sweep(records, grids, seeds, sc.simulation.duration, out, sc.name,
                           interrupted)


def summarize_sweep(records: list[dict], grids: list[tuple[str, np.ndarray]], seeds: int,
                    duration: float, out: Path, name: str, interrupted: bool = False) -> dict:
    """Per-cell scores of a sweep's run records (each run's "index" is cell-major: runs
    c * seeds .. (c + 1) * seeds - 1 fly cell c); writes sweep.json and the heatmaps
    (sweep.png) into out, returns the summary.

    Scores: the paper's Figure 12 pair (mean 3D error over the final 10 %, m; time to land, s,
    `duration` for a run that did not land), and for landings the touchdown position error, m,
    in the cells where every run succeeded. Best cells: the lowest final-10 % error (the
    paper's choice) and, for landings, the lowest touchdown error.
    """
    out = Path(out)
    keys = [k for k, _ in grids]
    cells = grid_cells(grids)
    by_cell = [[] for _ in range(len(cells))]
    for r in records:
        by_cell[int(r["index"]) // seeds].append(r)
    err = np.full(len(cells), np.nan)
    ttl = np.full(len(cells), np.nan)
    landing = any("position_error" in r for r in records)
    td = np.full(len(cells), np.nan) if landing else None
    for c, rs in enumerate(by_cell):
        if not rs:
            continue
        err[c] = np.mean([r["mean_error_final10"] for r in rs])
        ttl[c] = np.mean([r["time_to_land"] if r.get("time_to_land") is not None else duration
                          for r in rs])
        if landing and all(r["success"] for r in rs):
            td[c] = np.mean([r["position_error"] for r in rs])

    def cell(c: int) -> dict:
        return {k: float(cells[c, j]) for j, k in enumerate(keys)}

    best = int(np.argmin(np.where(np.isfinite(err), err, np.inf)))
    result = {"keys": keys, "cells": len(cells), "runs": len(records),
              "interrupted": interrupted,
              "best": {**cell(best), "mean_error_final10": float(err[best]),
                       "time_to_land": float(ttl[best])}}
    if landing:
        result["landed_cells"] = int(np.isfinite(td).sum())
        if np.isfinite(td).any():
            bt = int(np.nanargmin(td))
            result["best_touchdown"] = {**cell(bt), "position_error": float(td[bt]),
                                        "mean_error_final10": float(err[bt]),
                                        "time_to_land": float(ttl[bt])}
    heatmaps(grids, err, ttl, out / "sweep.png", name, touchdown=td)
    atomic_write(out / "sweep.json", json.dumps(result, indent=2))
    return result
