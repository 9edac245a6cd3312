"""Monte Carlo landing envelopes and parameter sweeps (the filter sweep of Figure 12).

Both split their simulations into chunks (batches) and hand them to an executor (local
processes, or a Dask cluster); records come back per simulation and are written atomically as
they arrive, so an interrupted run leaves a valid CSV of what finished.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from mjlander.config import ConfigError, Scenario, override, to_dict
from mjlander.core import interrupt
from mjlander.core.files import MANIFEST, Progress, atomic, atomic_write
from mjlander.core.limits import MAX_RUNS
from mjlander.sim.variation import VECTOR_KEYS
from mjlander.studies.executor import LocalExecutor, auto_chunk, chunk_payloads, run_chunk


def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate k / n."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def write_csv(path: Path, records: list[dict]) -> None:
    keys: list[str] = []
    for r in records:
        keys += [k for k in r if k not in keys]
    with atomic(path) as tmp, open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in sorted(records, key=lambda r: r["index"]):
            w.writerow(r)


TEXT_COLUMNS = ("status", "reason")


def read_csv(path: Path) -> list[dict]:
    """The records of a runs.csv that write_csv wrote, with their types back: True/False,
    integers, floats (written as repr, so exact), empty cells as None, status and reason as
    text."""

    def value(key: str, text: str):
        if key in TEXT_COLUMNS:
            return text
        if text == "":
            return None
        if text in ("True", "False"):
            return text == "True"
        try:
            return int(text)
        except ValueError:
            return float(text)

    try:
        with open(path, newline="") as f:
            return [{k: value(k, v) for k, v in row.items()} for row in csv.DictReader(f)]
    except (OSError, ValueError, csv.Error) as e:
        raise ConfigError(f"--resume: cannot read {path} ({e})") from None


def _collect(executor, payloads, records: list[dict], total, out: Path, label: str,
             progress=True) -> tuple[list, bool]:
    """Run the payloads, adding their records to records (runs.csv rewritten atomically after
    each chunk); a signal (mjlander.core.interrupt) stops it with every run that had ended kept."""
    records = list(records)
    bar = Progress(label, None if progress else False)
    interrupted = False
    with interrupt.graceful():
        try:
            for recs in executor.map(run_chunk, payloads):
                if not recs:
                    continue
                records += recs
                write_csv(out / "runs.csv", records)
                ok = sum(bool(r["success"]) for r in records)
                bar(len(records), total,
                    f"{len(records)}/{total} runs, success {ok}/{len(records)}")
        except KeyboardInterrupt:   # a second signal: the workers were stopped at once
            interrupted = True
    # in run order: summaries do not depend on the order chunks finished in
    records.sort(key=lambda r: r["index"])
    return records, interrupted or interrupt.requested()


def resumed(out: Path, request: dict, resume: bool) -> list[dict]:
    """The records an interrupted study left in out (resume), after checking that it asked for
    the same runs; [] when not resuming."""
    if not resume:
        return []
    try:
        old = json.loads((out / MANIFEST).read_text()).get("request")
    except (OSError, ValueError):
        old = None
    if old is None:
        raise ConfigError(f"--resume {out}: no {MANIFEST} of a Monte Carlo or sweep there")
    if old != json.loads(json.dumps(request)):
        diff = sorted(k for k in set(old) | set(request) if old.get(k) != request.get(k))
        raise ConfigError(f"--resume {out}: that study asked for other runs (differs in "
                          f"{', '.join(diff)}); resume it with the same scenario and options")
    return read_csv(out / "runs.csv") if (out / "runs.csv").exists() else []


def distribution(values) -> dict | None:
    v = np.array([x for x in values if x is not None and np.isfinite(x)], dtype=float)
    if len(v) == 0:
        return None
    return {"n": int(len(v)), "mean": float(v.mean()), "median": float(np.median(v)),
            "p5": float(np.percentile(v, 5)), "p95": float(np.percentile(v, 95)),
            "min": float(v.min()), "max": float(v.max())}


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
    chunk = chunk or auto_chunk(max(len(todo), 1), executor.workers)
    payloads = chunk_payloads(sc, seed + todo, None, chunk, index=todo)
    records, interrupted = _collect(executor, payloads, done, n, out, f"montecarlo {sc.name}",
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
        histograms(records, out / "histograms.png", sc.name)
    atomic_write(out / "summary.json", json.dumps(summary, indent=2))
    return summary


def histograms(records: list[dict], path: Path, name: str) -> None:
    import matplotlib.pyplot as plt  # noqa: I001

    from mjlander.viz.plots import save_figure  # sets the Agg backend first

    fig, axes = plt.subplots(1, len(MC_FIELDS), figsize=(4 * len(MC_FIELDS), 3.2))
    for ax, (key, label) in zip(axes, MC_FIELDS):
        v = [r.get(key) for r in records if r.get(key) is not None]
        ax.hist(v, bins=30)
        ax.set_xlabel(label)
    axes[0].set_ylabel("runs")
    fig.suptitle(f"{name}: {len(records)} runs")
    save_figure(fig, path, dpi=100)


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
    """What a sweep asks for (its manifest keeps it; --resume must ask for the same)."""
    return {"study": "sweep", "scenario": to_dict(sc), "seeds": seeds, "seed": seed,
            "grid": {k: [float(x) for x in v] for k, v in grids}}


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
    chunk = chunk or auto_chunk(max(len(todo), 1), executor.workers)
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
    records, interrupted = _collect(executor, payloads, done, len(run_seeds), out,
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


def heatmaps(grids, err, ttl, path: Path, name: str, touchdown=None) -> None:
    """Figure 12: final-10 % error and time to land per cell (and touchdown error, if given)."""
    import matplotlib.pyplot as plt  # noqa: I001

    from mjlander.viz.plots import save_figure  # sets the Agg backend first

    panels = [(np.minimum(err, 3.0), "mean 3D error, final 10 %, m (cap 3)"),
              (ttl, "time to land, s")]
    if touchdown is not None:
        panels.append((touchdown, "touchdown position error, m (blank: failed)"))
    fig, axs = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4.2))
    for ax, (v, label) in zip(axs, panels):
        if len(grids) == 1:
            ax.plot(grids[0][1], v, "o-")
            ax.set_xlabel(grids[0][0])
            ax.set_ylabel(label)
        else:
            (k0, v0), (k1, v1) = grids
            im = ax.pcolormesh(v1, v0, v.reshape(len(v0), len(v1)), shading="nearest")
            fig.colorbar(im, ax=ax, label=label)
            ax.set_xlabel(k1)
            ax.set_ylabel(k0)
    fig.suptitle(f"{name}: sweep")
    save_figure(fig, path, dpi=100)
