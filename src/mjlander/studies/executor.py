"""Chunks of simulations, each chunk one batch, run by local processes or a Dask cluster.

A chunk is plain data (the resolved scenario as a dict, seeds, per-simulation overrides), so it
travels to another process or machine; ``run_chunk`` returns one summary record per simulation.
Results do not depend on how the work is split: simulation i of any batch equals the same seed
run alone.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import logging
import math
import multiprocessing as mp
import os
import time
import uuid
from collections.abc import Callable, Iterable

import numpy as np

from mjlander.config import ConfigError, Scenario, from_dict, to_dict
from mjlander.core import interrupt

MAX_CHUNK = 256   # simulations per batch: past this the numpy work per step is amortised
# a chunk's work is bounded so that a parent killed at any instant loses at most about this much
# of each worker's (the chunks still running: the finished ones are in runs.csv)
CHUNK_WORK = 60.0   # s of wall time
# wall time per simulated second per simulation in a chunk on one worker thread, an upper bound
# of our measurement (Table 5 landings in a chunk of 64: 0.0010 s; of 128: 0.0008 s; 2 cores,
# 18 Dec 2026); the bound takes the scenario's whole duration, which a landing rarely flies
SIM_COST = 1.0e-3   # s per simulated s


def auto_chunk(nruns: int, workers: int, duration: float | None = None) -> int:
    """Chunk size for nruns runs on workers: about four chunks per worker (so that a slow
    chunk does not leave the others idle at the end), at most MAX_CHUNK simulations, and with a
    duration (s, the scenario's) at most CHUNK_WORK s of work by SIM_COST."""
    size = min(MAX_CHUNK, max(1, math.ceil(nruns / (4 * max(workers, 1)))))
    if duration is not None and duration > 0:
        size = min(size, max(1, math.floor(CHUNK_WORK / (duration * SIM_COST))))
    return int(size)


def chunk_payloads(sc: Scenario, seeds, overrides: dict | None, size: int,
                   index=None) -> list[dict]:
    """Split seeds (and per-simulation overrides) into chunks of at most size simulations.

    index: each simulation's run index (default 0, 1, ...): what its record is filed under.
    """
    seeds = np.asarray(seeds, dtype=np.int64)
    index = np.arange(len(seeds)) if index is None else np.asarray(index, dtype=np.int64)
    data = to_dict(sc)
    out = []
    for a in range(0, len(seeds), size):
        ov = {k: np.asarray(v, dtype=float)[a:a + size].tolist()
              for k, v in (overrides or {}).items()}
        out.append({"scenario": data, "seeds": seeds[a:a + size].tolist(), "overrides": ov,
                    "index": index[a:a + size].tolist()})
    return out


def run_chunk(payload: dict) -> list[dict]:
    """Run one chunk in this process (one thread); one record per simulation that ended.

    After a graceful interrupt (mjlander.core.interrupt) the batch stops at the next control step
    and only the simulations that had already ended have records (each the same as in a full run).
    """
    with _remote_stop(payload.get("stop")):
        if interrupt.requested():
            return []
        return _run_chunk(payload)


def _remote_stop(name: str | None):
    """On a Dask worker: the study's stop event (a distributed.Event its parent sets when it is
    interrupted) as a stop request of this chunk (interrupt.remote_stop); elsewhere nothing."""
    if name:
        try:
            from distributed import Event, get_worker

            get_worker()
            return interrupt.remote_stop(Event(name).is_set)
        except (ImportError, ValueError):   # not on a Dask worker
            pass
    return contextlib.nullcontext()


def _run_chunk(payload: dict) -> list[dict]:
    from mjlander.core.contract import ExitStatus
    from mjlander.studies.metrics import final_error, tracking_metrics
    from mjlander.tasks import is_landing, run

    sc = from_dict(Scenario, payload["scenario"])
    seeds = payload["seeds"]
    ov = {k: np.asarray(v) for k, v in payload["overrides"].items()} or None
    records = []
    t0 = time.perf_counter()
    # a lean recording: a record needs only the path and its reference over time
    res, task = run(sc, seeds, nthread=1, overrides=ov, lean=True)
    if not is_landing(sc):
        task = None   # a path's record is its tracking metrics
    wall = time.perf_counter() - t0
    rec = res.recording
    for j, seed in enumerate(seeds):
        if res.status[j] == ExitStatus.INTERRUPTED:
            continue
        end = int(res.end_step[j])
        r = {"index": payload["index"][j], "seed": int(seed), "status": res.status[j].name.lower(),
             "reason": str(res.reason[j]), "sim_time": float(rec.t[end])}
        r.update({f"param.{k}": float(v[j]) for k, v in res.variation.items()})
        t, pos = rec.t[:end + 1], rec.pos[:end + 1, j]
        # the controller's own (filtered, lagged) reference: kept for comparison
        r["mean_error_final10_ref"] = final_error(t, pos, rec.pos_ref[:end + 1, j])
        if task is not None:
            rep = task.report(j, res.status[j], res.reason[j])
            # Figure 12: against the true spot and planned height, up to first contact
            contact = rep["first_contact_time"]
            r["mean_error_final10"] = final_error(t, pos, rec.extra["target"][:end + 1, j],
                                                  contact)
            r["success"] = rep["success"]
            for key in ("position_error", "relative_vertical_speed", "relative_horizontal_speed",
                        "deck_vertical_speed", "peak_normal_force", "load_factor",
                        "first_contact_time", "bounces", "go_arounds", "creep_before_lock",
                        "sink_rate_deck_normal", "deck_roll_at_contact_deg",
                        "deck_pitch_at_contact_deg", "peak_leg_force", "slide_on_deck",
                        "commits", "refusals"):
                r[key] = rep[key]
            r["time_to_land"] = rep["first_contact_time"] if rep["success"] else None
        else:
            r["mean_error_final10"] = r["mean_error_final10_ref"]   # a path: its reference
            r["success"] = bool(res.status[j].ok)
            if r["success"]:
                m = tracking_metrics(rec.t[:end + 1], rec.pos[:end + 1, j],
                                     rec.pos_ref[:end + 1, j], sc.metrics)
                r["mean_error"] = m["mean_error"]
        r["chunk_wall_time"] = wall
        records.append(r)
    return records


def max_workers() -> int:
    """At most four worker processes per core."""
    return 4 * (os.cpu_count() or 1)


class LocalExecutor:
    """Chunks on local worker processes (default: one per core).

    The workers take signals as mjlander.core.interrupt says (a flag, no traceback); after a
    graceful interrupt the chunks not started are cancelled, the running ones return what had
    ended, and every worker has exited when map() returns.
    """

    def __init__(self, workers: int | None = None):
        if workers is not None and not 1 <= workers <= max_workers():
            raise ConfigError(f"--workers: must be 1 to {max_workers()} (four per core), "
                              f"got {workers}")
        self.workers = workers or os.cpu_count() or 1

    def map(self, fn: Callable, payloads: Iterable[dict]):
        payloads = list(payloads)
        if self.workers == 1 or len(payloads) == 1:
            for p in payloads:
                yield fn(p)
            return
        ctx = mp.get_context("spawn")
        with cf.ProcessPoolExecutor(min(self.workers, len(payloads)), mp_context=ctx,
                                    initializer=interrupt.worker_init) as pool:
            futs = [pool.submit(fn, p) for p in payloads]
            # the worker processes exist once submitted (spawn starts them on demand)
            interrupt.children.update(pool._processes or {})
            try:
                for f in cf.as_completed(futs):
                    if interrupt.requested():
                        for g in futs:
                            g.cancel()
                    if not f.cancelled():
                        yield f.result()
            except BaseException:
                for f in futs:
                    f.cancel()
                raise
            finally:
                interrupt.children.clear()


CONNECT_TIMEOUT = 10   # s, for --scheduler to answer
STOP_POLL = 0.2        # s between the parent's looks at an interrupt while chunks run remotely
STOP_WAIT = 60.0       # s an interrupted study waits for its remote chunks' ended runs
TLS_KEYS = ("distributed.comm.tls.ca-file", "distributed.comm.tls.client.cert",
            "distributed.comm.tls.client.key")


def open_cluster_warning(address: str) -> str | None:
    """A one-line warning for a scheduler address that is neither encrypted nor on this
    machine (None for tls:// and for loopback): whoever can reach a plain tcp:// scheduler can
    run code on every worker."""
    import ipaddress
    from urllib.parse import urlsplit

    parts = urlsplit(address if "://" in address else f"tcp://{address}")
    if parts.scheme != "tcp":
        return None
    host = parts.hostname or ""
    try:
        loopback = host == "localhost" or ipaddress.ip_address(host).is_loopback
    except ValueError:
        loopback = False
    if loopback:
        return None
    return (f"--scheduler {address}: not encrypted and not on this machine: anyone who can "
            "reach it can run code on every worker; use a tls:// cluster (docs/montecarlo.md, "
            "On a cluster)")


class DaskExecutor:
    """Chunks on a Dask distributed cluster (``pip install mjlander[cluster]``).

    An interrupt sets the study's stop event on the cluster: each running chunk stops at its
    next control step and returns the runs that had ended (as a local worker does on a signal),
    the chunks not started return nothing; what has not come back within STOP_WAIT s is
    cancelled. A scheduler lost mid-study (killed,
    or its machine gone) is a one-line error naming it (ConfigError: exit code 2); the chunks
    that had finished are in runs.csv already, and ``--resume`` continues the study.
    """

    def __init__(self, address):
        try:
            from dask.distributed import Client
        except ImportError:  # pragma: no cover - depends on the optional extra
            raise ConfigError("--scheduler needs dask.distributed: pip install "
                              "'mjlander[cluster]'") from None
        self._own = not hasattr(address, "submit")
        if not self._own:
            self.client = address
            self.address = address.scheduler.address
            return
        self.address = str(address)
        if self.address.startswith("tls://"):
            import dask

            missing = [k for k in TLS_KEYS if not dask.config.get(k, None)]
            if missing:
                raise ConfigError(f"--scheduler {address}: TLS needs the cluster's CA and this "
                                  f"client's certificate and key in the Dask config ("
                                  f"{', '.join(missing)}; e.g. DASK_DISTRIBUTED__COMM__TLS__"
                                  "CA_FILE, ...__CLIENT__CERT, ...__CLIENT__KEY)")
        # a lost scheduler is reported in one line (map); the client's own traceback of its
        # reconnection attempts is not shown while this executor holds the client
        self._log = logging.getLogger("distributed.client")
        self._level = self._log.level
        self._log.setLevel(logging.CRITICAL)
        try:
            self.client = Client(address, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as e:
            self._log.setLevel(self._level)
            raise ConfigError(f"--scheduler {address}: no Dask scheduler answered within "
                              f"{CONNECT_TIMEOUT} s ({' '.join(str(e).split())[:160]})") from None

    def close(self) -> None:
        """Disconnect from the cluster (a client this executor opened; one passed in is the
        caller's)."""
        if self._own:
            self.client.close()
            self._log.setLevel(self._level)

    @property
    def workers(self) -> int:
        """Worker threads on the cluster now."""
        return max(1, sum(self.client.nthreads().values()))

    def map(self, fn: Callable, payloads: Iterable[dict]):
        from dask.distributed import Event, wait

        stop = f"mjlander-stop-{uuid.uuid4().hex}"
        futs = [self.client.submit(fn, dict(p, stop=stop), pure=False) for p in payloads]
        pending, stopping = set(futs), None   # stopping: when the stop event was set, s
        try:
            while pending:
                try:   # in short waits, so that an interrupt is seen while chunks run
                    done, pending = wait(pending, timeout=STOP_POLL,
                                         return_when="FIRST_COMPLETED")
                except TimeoutError:
                    done = set()
                except Exception as e:
                    self._lost(e)
                    raise
                if interrupt.requested() and stopping is None:
                    Event(stop, client=self.client).set()
                    stopping = time.monotonic()
                for f in done:
                    if not f.cancelled():
                        yield self._result(f)
                if stopping is not None and time.monotonic() - stopping > STOP_WAIT:
                    break
        finally:   # after an interrupt (or an error): nothing left running on the cluster
            for f in futs:
                f.cancel()

    def _result(self, future):
        """A finished chunk's records; a lost scheduler as one line (ConfigError)."""
        try:
            return future.result()
        except Exception as e:
            self._lost(e)
            raise   # the chunk's own error: a bug, with its traceback

    def _lost(self, e: Exception) -> None:
        """Raise the one-line error of a lost scheduler if e is one."""
        if _connection_lost(e):
            raise ConfigError(
                f"--scheduler {self.address}: lost the cluster's scheduler mid-study "
                f"({type(e).__name__}); the chunks that had finished are in runs.csv: "
                "continue with --resume (on a cluster or local workers)") from None


def _connection_lost(e: BaseException) -> bool:
    """Whether a chunk's future failed because the client lost its scheduler (not because the
    chunk raised)."""
    import asyncio
    import concurrent.futures

    try:
        from distributed.comm.core import CommClosedError
    except ImportError:  # pragma: no cover - depends on the optional extra
        CommClosedError = OSError
    if isinstance(e, (CommClosedError, ConnectionError, TimeoutError)):
        return True
    if isinstance(e, (asyncio.CancelledError, concurrent.futures.CancelledError)):
        return "connection" in str(e).lower() or "lost" in str(e).lower()
    return False
