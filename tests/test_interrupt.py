"""Interruptions: a stopped batch keeps every run that had ended, bit for bit; a Monte Carlo
stopped by SIGINT or SIGTERM (real processes) writes consistent files, leaves no process and no
temporary file, exits 130 or 143, and --resume finishes it equal, row for row, to a run never
interrupted."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from mjlander import config
from mjlander.core import interrupt
from mjlander.studies import montecarlo, records
from mjlander.studies.executor import LocalExecutor, chunk_payloads, run_chunk
from tests.conftest import ROOT, SCENARIOS

NEAR = f"""include: {SCENARIOS / 'ship_landing.yaml'}
name: near_ship
simulation: {{duration: 120.0}}
ship: {{start: [30.0, 10.0]}}
randomize: {{ship_speed: [4.0, 15.0], wave_phase: [0.0, 6.28]}}
"""


@pytest.fixture
def near(tmp_path):
    """Landings that take 30-70 s of simulated time, different for each seed."""
    p = tmp_path / "near.yaml"
    p.write_text(NEAR)
    return p


def _stop_after(monkeypatch, calls: int) -> None:
    """interrupt.requested() is True from its calls-th call on (the loop polls once a step)."""
    n = [0]

    def requested():
        n[0] += 1
        return n[0] >= calls

    monkeypatch.setattr(interrupt, "requested", requested)


def _rows(records):
    return [{k: v for k, v in r.items() if k != "chunk_wall_time"} for r in records]


def test_an_interrupted_chunk_returns_exactly_the_runs_that_had_ended(near, monkeypatch):
    sc = config.load_scenario(near)
    payload = chunk_payloads(sc, range(6), None, 6)[0]
    full = run_chunk(payload)
    ends = sorted(r["sim_time"] for r in full)
    assert ends[1] < ends[2] < ends[-1]
    stop = 0.5 * (ends[1] + ends[2])          # two runs have ended, four are still flying
    _stop_after(monkeypatch, 1 + round(stop / sc.simulation.control_period))
    part = run_chunk(payload)
    assert [r["index"] for r in part] == [r["index"] for r in full if r["sim_time"] < stop]
    assert _rows(part) == [r for r in _rows(full) if r["sim_time"] < stop]


def test_a_resumed_monte_carlo_equals_one_never_interrupted(near, tmp_path, monkeypatch):
    sc = config.load_scenario(near)
    whole = montecarlo.monte_carlo(sc, 6, 10, tmp_path / "whole", executor=LocalExecutor(1),
                                   chunk=3, progress=False)
    with monkeypatch.context() as m:
        _stop_after(m, 8000)   # inside the second chunk of three runs
        part = montecarlo.monte_carlo(sc, 6, 10, tmp_path / "part", executor=LocalExecutor(1),
                                      chunk=3, progress=False)
    assert part["interrupted"] and 0 < part["runs"] < 6
    done = records.read_csv(tmp_path / "part" / "runs.csv")
    assert len(done) == part["runs"]
    resumed = montecarlo.monte_carlo(sc, 6, 10, tmp_path / "part", executor=LocalExecutor(1),
                                     chunk=2, progress=False, done=done)
    a = records.read_csv(tmp_path / "whole" / "runs.csv")
    b = records.read_csv(tmp_path / "part" / "runs.csv")
    assert _rows(a) == _rows(b)
    assert resumed == whole


def _children(pid: int) -> set[int]:
    out = set()
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as f:
            out |= {int(x) for x in f.read().split()}
    return out


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def _mjlander(*args):
    return [sys.executable, "-m", "mjlander.app.cli", *map(str, args)]


def _monte_carlo(near, out, *more) -> list[str]:
    """The command line of the interrupted studies: 24 runs near the ship on two workers."""
    return _mjlander("montecarlo", near, "--n", 24, "--chunk", 6, "--workers", 2, "--out", out,
                     *more)


def _start_monte_carlo(near, out) -> tuple[subprocess.Popen, set[int]]:
    """A Monte Carlo on two workers, once its first runs are written (the workers are flying
    their chunks): the process and its children."""
    p = subprocess.Popen(_monte_carlo(near, out), cwd=ROOT, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 120
    while not (out / "runs.csv").exists():
        assert p.poll() is None and time.monotonic() < deadline, p.stderr.read()
        time.sleep(0.05)
    return p, _children(p.pid)


def _resume_and_whole(near, out, whole, chunk: int) -> tuple[list[dict], list[dict]]:
    """--resume the study in out, fly it whole in chunks of chunk into whole: their records."""
    again = subprocess.run(_monte_carlo(near, out, "--resume"), cwd=ROOT, capture_output=True,
                           text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    argv = _mjlander("montecarlo", near, "--n", 24, "--chunk", chunk, "--workers", 2, "--out",
                     whole)
    done = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return records.read_csv(out / "runs.csv"), records.read_csv(whole / "runs.csv")


def _interrupt_monte_carlo(near, out, sig) -> tuple[subprocess.CompletedProcess, set[int]]:
    """Start a Monte Carlo on two workers, signal it once the first runs are written."""
    p, kids = _start_monte_carlo(near, out)
    if sig == signal.SIGINT:   # Ctrl-C: the terminal signals the whole process group
        os.killpg(p.pid, signal.SIGINT)
    else:                      # kill PID: the parent only
        os.kill(p.pid, signal.SIGTERM)
    stdout, stderr = p.communicate(timeout=120)
    return subprocess.CompletedProcess(p.args, p.returncode, stdout, stderr), kids


def _check_consistent(out, res, code):
    assert res.returncode == code, res.stderr
    assert "Traceback" not in res.stdout + res.stderr
    rows = records.read_csv(out / "runs.csv")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] and summary["runs"] == len(rows) < 24
    assert len({r["index"] for r in rows}) == len(rows)
    assert not [p.name for p in out.iterdir() if ".tmp" in p.name]
    assert not json.loads((out / "mjlander.json").read_text())["complete"]
    return rows


def _gone(kids):
    deadline = time.monotonic() + 10
    while any(_alive(k) for k in kids) and time.monotonic() < deadline:
        time.sleep(0.1)
    return [k for k in kids if _alive(k)]


@pytest.mark.slow
def test_sigterm_stops_a_monte_carlo_cleanly_and_resume_finishes_it(near, tmp_path):
    out = tmp_path / "mc"
    res, kids = _interrupt_monte_carlo(near, out, signal.SIGTERM)
    rows = _check_consistent(out, res, 143)
    assert len(kids) >= 2 and not _gone(kids)
    assert "--resume" in res.stdout
    a, b = _resume_and_whole(near, out, tmp_path / "whole", chunk=5)
    assert len(a) == 24 and _rows(a) == _rows(b)
    final = {r["index"]: r for r in _rows(a)}
    assert all(final[r["index"]] == r for r in _rows(rows))   # the kept runs, as they were
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (out, tmp_path / "whole"))
    assert sa == sb


@pytest.mark.slow
def test_workers_end_within_two_seconds_of_a_parent_killed_without_a_signal(near, tmp_path):
    # kill -9 (as the OOM killer): no handler runs in the parent, nothing is forwarded; the
    # workers find their parent gone (interrupt.watch_parent) and exit, and with them the
    # resource tracker
    out = tmp_path / "mc"
    p, kids = _start_monte_carlo(near, out)
    assert len(kids) >= 2 and all(_alive(k) for k in kids)
    os.kill(p.pid, signal.SIGKILL)
    p.wait(timeout=10)
    t0 = time.monotonic()
    while any(_alive(k) for k in kids) and time.monotonic() - t0 < 10:
        time.sleep(0.02)
    took = time.monotonic() - t0
    assert not [k for k in kids if _alive(k)], f"orphans after {took:.1f} s"
    print(f"workers gone {took:.2f} s after the kill")
    assert took < 2.0, took
    # what the finished chunks wrote is kept, and --resume finishes the study as if never killed
    kept = records.read_csv(out / "runs.csv")
    assert len(kept) >= 6 and len({r["index"] for r in kept}) == len(kept)
    a, b = _resume_and_whole(near, out, tmp_path / "whole", chunk=8)
    assert _rows(a) == _rows(b)


@pytest.mark.slow
def test_ctrl_c_stops_a_monte_carlo_cleanly(near, tmp_path):
    out = tmp_path / "mc"
    res, kids = _interrupt_monte_carlo(near, out, signal.SIGINT)
    _check_consistent(out, res, 130)
    assert not _gone(kids)


@pytest.mark.slow
def test_an_interrupted_render_leaves_no_temporary_file(near, tmp_path):
    run = tmp_path / "run"
    subprocess.run(_mjlander("land", near, "--seed", 1, "--out", run), cwd=ROOT, check=True,
                   capture_output=True, timeout=300)
    p = subprocess.Popen(_mjlander("render", run, "--video", tmp_path / "v.mp4"), cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob("v.tmp*")):   # writing frames
        assert p.poll() is None and time.monotonic() < deadline, p.stderr.read()
        time.sleep(0.05)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 143, err
    assert "Traceback" not in err
    assert sorted(x.name for x in tmp_path.iterdir()) == ["near.yaml", "run"]


def test_a_remote_stop_is_a_stop_request_inside_its_block_only(monkeypatch):
    asked = []

    def parent_says():
        asked.append(1)
        return len(asked) >= 2          # the parent was interrupted after the first look

    monkeypatch.setattr(interrupt, "REMOTE_POLL", 0.0)
    assert not interrupt.requested()
    with interrupt.remote_stop(parent_says):
        assert not interrupt.requested()   # first look: not yet
        assert interrupt.requested()       # second: stop
        assert interrupt.requested() and len(asked) == 2   # raised: not asked again
    assert not interrupt.requested() and len(asked) == 2   # cleared for the next chunk
