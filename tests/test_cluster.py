"""A real Dask cluster on this machine: a `dask scheduler` and two `dask worker` processes on
127.0.0.1, as a user's cluster is (separate processes, TCP), running `mjlander montecarlo
--scheduler`; its runs equal a local run's row for row, and nothing is left running."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mjlander.app.cli import main
from mjlander.studies import records

BIN = Path(sys.executable).parent
SETS = ["ship.start=[30.0, 10.0]", "simulation.duration=120"]


def _start(args, log):
    """A process in its own group (killed with every child it starts)."""
    return subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})


def _stop(procs, timeout=20.0):
    for p in procs:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGTERM)
    end = time.monotonic() + timeout
    for p in procs:
        try:
            p.wait(max(0.1, end - time.monotonic()))
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait(5)


@pytest.mark.slow
def test_montecarlo_on_a_scheduler_and_two_worker_processes_equals_the_local_run(tmp_path):
    sched_file = tmp_path / "scheduler.json"
    log = open(tmp_path / "cluster.log", "w")
    procs = [_start([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", "0",
                     "--no-dashboard", "--scheduler-file", str(sched_file)], log)]
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        assert sched_file.exists(), (tmp_path / "cluster.log").read_text()
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for _ in range(2):
            procs.append(_start([str(BIN / "dask"), "worker", address, "--nworkers", "1",
                                 "--nthreads", "1", "--no-dashboard"], log))
        from dask.distributed import Client

        with Client(address, timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
            assert len(client.scheduler_info()["workers"]) == 2
        argv = ["montecarlo", "ship_landing", "--n", "8", "--seed", "5", "--chunk", "2"]
        for kv in SETS:
            argv += ["--set", kv]
        assert main(argv + ["--scheduler", address, "--out", str(tmp_path / "remote")]) == 0
        assert main(argv + ["--workers", "1", "--out", str(tmp_path / "local")]) == 0
    finally:
        _stop(procs)
        log.close()
    remote = records.read_csv(tmp_path / "remote" / "runs.csv")
    local = records.read_csv(tmp_path / "local" / "runs.csv")
    assert len(remote) == len(local) == 8
    for a, b in zip(remote, local):
        a.pop("chunk_wall_time"), b.pop("chunk_wall_time")
        assert a == b
    # every process of the cluster has gone
    assert all(p.poll() is not None for p in procs)


def _cluster(tmp_path, workers: int):
    """A scheduler and workers processes on 127.0.0.1: (its address, the processes, the log)."""
    sched_file = tmp_path / "scheduler.json"
    log = open(tmp_path / "cluster.log", "w")
    procs = [_start([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", "0",
                     "--no-dashboard", "--scheduler-file", str(sched_file)], log)]
    deadline = time.monotonic() + 60
    while not sched_file.exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    assert sched_file.exists(), (tmp_path / "cluster.log").read_text()
    address = json.loads(sched_file.read_text())["address"]
    for _ in range(workers):
        procs.append(_start([str(BIN / "dask"), "worker", address, "--nworkers", "1",
                             "--nthreads", "1", "--no-dashboard"], log))
    from dask.distributed import Client

    with Client(address, timeout=60) as client:
        client.wait_for_workers(workers, timeout=60)
    return address, procs, log


@pytest.mark.slow
def test_a_scheduler_killed_mid_study_is_one_line_and_resume_finishes_the_study(tmp_path):
    address, procs, log = _cluster(tmp_path, 1)
    argv = ["montecarlo", "ship_landing", "--n", "8", "--seed", "5", "--chunk", "2"]
    for kv in SETS:
        argv += ["--set", kv]
    out = tmp_path / "remote"
    try:
        p = subprocess.Popen([sys.executable, "-m", "mjlander.app.cli", *argv, "--scheduler",
                              address, "--out", str(out)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 120
        while not (out / "runs.csv").exists():   # a chunk has finished
            assert p.poll() is None and time.monotonic() < deadline, p.communicate()
            time.sleep(0.05)
        os.killpg(procs[0].pid, signal.SIGKILL)   # the scheduler, as a machine lost
        stdout, stderr = p.communicate(timeout=120)
    finally:
        _stop(procs)
        log.close()
    assert p.returncode == 2, stderr
    assert stderr.strip().count("\n") == 0 and f"--scheduler {address}" in stderr, stderr
    assert "--resume" in stderr and "Traceback" not in stdout + stderr
    kept = records.read_csv(out / "runs.csv")
    assert 1 <= len(kept) < 8
    # resumed on local workers, the study equals one run locally at once
    assert main(argv + ["--workers", "1", "--out", str(out), "--resume"]) == 0
    assert main(argv + ["--workers", "1", "--out", str(tmp_path / "local")]) == 0
    a = records.read_csv(out / "runs.csv")
    b = records.read_csv(tmp_path / "local" / "runs.csv")
    strip = [{k: v for k, v in r.items() if k != "chunk_wall_time"} for r in a]
    assert strip == [{k: v for k, v in r.items() if k != "chunk_wall_time"} for r in b]
