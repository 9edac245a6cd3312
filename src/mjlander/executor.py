"""Chunks of simulations, each chunk one batch, run by local processes or a Dask cluster.

A chunk is plain data (the resolved scenario as a dict, seeds, per-simulation overrides), so it
travels to another process or machine; ``run_chunk`` returns one summary record per simulation.
Results do not depend on how the work is split: simulation i of any batch equals the same seed
run alone.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import multiprocessing as mp
import os
import time
from collections.abc import Callable, Iterable

import numpy as np

from mjlander.config import Scenario, from_dict, to_dict

MAX_CHUNK = 256   # simulations per batch: past this the numpy work per step is amortised


def auto_chunk(nruns: int, workers: int) -> int:
    """Chunk size for nruns runs on workers: about four chunks per worker (so that a slow
    chunk does not leave the others idle at the end), at most MAX_CHUNK simulations."""
    return int(min(MAX_CHUNK, max(1, math.ceil(nruns / (4 * max(workers, 1))))))


def chunk_payloads(sc: Scenario, seeds, overrides: dict | None, size: int) -> list[dict]:
    """Split seeds (and per-simulation overrides) into chunks of at most size simulations."""
    seeds = np.asarray(seeds, dtype=np.int64)
    data = to_dict(sc)
    out = []
    for a in range(0, len(seeds), size):
        ov = {k: np.asarray(v, dtype=float)[a:a + size].tolist()
              for k, v in (overrides or {}).items()}
        out.append({"scenario": data, "seeds": seeds[a:a + size].tolist(), "overrides": ov,
                    "index": list(range(a, min(a + size, len(seeds))))})
    return out


def _final_error(t, pos, ref, fraction=0.1) -> float:
    w = t >= (1.0 - fraction) * t[-1] - 1e-9
    return float(np.linalg.norm(pos[w] - ref[w], axis=1).mean())


def run_chunk(payload: dict) -> list[dict]:
    """Run one chunk in this process (one thread); one record per simulation."""
    from mjlander.landing import run_landing
    from mjlander.metrics import tracking_metrics
    from mjlander.simulation import run_flight

    sc = from_dict(Scenario, payload["scenario"])
    seeds = payload["seeds"]
    ov = {k: np.asarray(v) for k, v in payload["overrides"].items()} or None
    records = []
    t0 = time.perf_counter()
    # a lean recording: a record needs only the path and its reference over time
    if sc.ship is not None and sc.landing is not None:
        res, task = run_landing(sc, seeds, nthread=1, overrides=ov, lean=True)
    else:
        res, task = run_flight(sc, seeds, nthread=1, overrides=ov, lean=True), None
    wall = time.perf_counter() - t0
    rec = res.recording
    for j, seed in enumerate(seeds):
        end = int(res.end_step[j])
        r = {"index": payload["index"][j], "seed": int(seed), "status": res.status[j].name.lower(),
             "reason": str(res.reason[j]), "sim_time": float(rec.t[end])}
        r.update({f"param.{k}": float(v[j]) for k, v in res.params.items()})
        r["mean_error_final10"] = _final_error(rec.t[:end + 1], rec.pos[:end + 1, j],
                                               rec.pos_ref[:end + 1, j])
        if task is not None:
            rep = task.report(j, res.status[j], res.reason[j])
            r["success"] = rep["success"]
            for key in ("position_error", "relative_vertical_speed", "relative_horizontal_speed",
                        "deck_vertical_speed", "peak_normal_force", "load_factor",
                        "first_contact_time", "bounces", "go_arounds", "creep_before_lock"):
                r[key] = rep[key]
            r["time_to_land"] = rep["first_contact_time"] if rep["success"] else None
        else:
            r["success"] = bool(res.status[j].ok)
            if r["success"]:
                m = tracking_metrics(rec.t[:end + 1], rec.pos[:end + 1, j],
                                     rec.pos_ref[:end + 1, j], sc.metrics)
                r["mean_error"] = m["mean_error"]
        r["chunk_wall_time"] = wall
        records.append(r)
    return records


class LocalExecutor:
    """Chunks on local worker processes (default: one per core)."""

    def __init__(self, workers: int | None = None):
        self.workers = workers or os.cpu_count() or 1

    def map(self, fn: Callable, payloads: Iterable[dict]):
        payloads = list(payloads)
        if self.workers == 1 or len(payloads) == 1:
            for p in payloads:
                yield fn(p)
            return
        ctx = mp.get_context("spawn")
        with cf.ProcessPoolExecutor(self.workers, mp_context=ctx) as pool:
            futs = [pool.submit(fn, p) for p in payloads]
            try:
                for f in cf.as_completed(futs):
                    yield f.result()
            except BaseException:
                for f in futs:
                    f.cancel()
                raise


class DaskExecutor:
    """Chunks on a Dask distributed cluster (``pip install mjlander[cluster]``)."""

    def __init__(self, address):
        try:
            from dask.distributed import Client
        except ImportError:  # pragma: no cover - depends on the optional extra
            from mjlander.config import ConfigError

            raise ConfigError("--scheduler needs dask.distributed: pip install "
                              "'mjlander[cluster]'") from None
        self.client = address if hasattr(address, "submit") else Client(address)

    @property
    def workers(self) -> int:
        """Worker threads on the cluster now."""
        return max(1, sum(self.client.nthreads().values()))

    def map(self, fn: Callable, payloads: Iterable[dict]):
        from dask.distributed import as_completed

        futs = [self.client.submit(fn, p, pure=False) for p in payloads]
        try:
            for f in as_completed(futs):
                yield f.result()
        except BaseException:
            for f in futs:
                f.cancel()
            raise
