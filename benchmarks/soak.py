"""Benchmark (not a test): a long Monte Carlo on the local workers, watched from outside.

  .venv/bin/python benchmarks/soak.py [--n 100000] [--workers 2] [--scenario ship_landing]
      [--out out/soak] [--every 1.0]

--scenario near: the Table 5 landing started 30 m aft of the spot, 120 s, ship speed and wave
phase randomised (the landings take 30-70 s: about three times cheaper than Table 5's).

Runs ``mjlander montecarlo SCENARIO --n N --workers W --out OUT --force`` and samples, every
--every s, the resident memory (RSS, from /proc) of the parent and of each worker, the size of
runs.csv and its row count, until the study ends. Prints the peak RSS of the parent and of each
worker, how runs.csv grew (rows and bytes against wall time), the manifest's size and the wall
time; writes the samples to OUT/soak.csv. A study whose memory stays bounded has a flat RSS
after its first chunks, and a runs.csv that grows by whole chunks.
"""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NEAR = """include: {base}
name: near_ship
simulation: {{duration: 120.0}}
ship: {{start: [30.0, 10.0]}}
randomize: {{ship_speed: [4.0, 15.0], wave_phase: [0.0, 6.28]}}
"""


def rss(pid: int) -> int:
    """Resident memory of pid, bytes (0 once it has gone)."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) * 1024
    except (FileNotFoundError, ProcessLookupError):
        pass
    return 0


def children(pid: int) -> list[int]:
    out = []
    try:
        for task in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{task}/children") as f:
                out += [int(x) for x in f.read().split()]
    except FileNotFoundError:
        pass
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scenario", default="ship_landing")
    ap.add_argument("--out", default="out/soak")
    ap.add_argument("--every", type=float, default=1.0)
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    scenario = a.scenario
    if scenario == "near":
        from mjlander.resources import scenario_path

        scenario = str(out / "near.yaml")
        Path(scenario).write_text(NEAR.format(base=scenario_path("ship_landing")))
    cmd = [sys.executable, "-m", "mjlander.app.cli", "montecarlo", scenario, "--n", str(a.n),
           "--workers", str(a.workers), "--out", str(out / "study"), "--force"]
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "osmesa"))
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL)
    samples, peak = [], {}
    runs = out / "study" / "runs.csv"
    while p.poll() is None:
        t = time.monotonic() - t0
        procs = {"parent": p.pid, **{f"worker {k}": k for k in children(p.pid)}}
        mem = {name: rss(pid) for name, pid in procs.items()}
        for name, m in mem.items():
            peak[name] = max(peak.get(name, 0), m)
        size = runs.stat().st_size if runs.exists() else 0
        rows = max(0, runs.read_text().count("\n") - 1) if size else 0
        samples.append({"t": round(t, 2), "parent_rss": mem.get("parent", 0),
                        "workers_rss": sum(v for k, v in mem.items() if k != "parent"),
                        "runs_csv_bytes": size, "rows": rows})
        time.sleep(a.every)
    wall = time.monotonic() - t0
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "soak.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(samples[0]) if samples else ["t"])
        w.writeheader()
        w.writerows(samples)
    manifest = out / "study" / "mjlander.json"
    print(f"{a.n} runs of {a.scenario} on {a.workers} workers: exit {p.returncode}, "
          f"{wall:.0f} s wall")
    for name, m in sorted(peak.items()):
        print(f"  peak RSS {name}: {m / 2**20:.0f} MiB")
    if samples:
        half = samples[len(samples) // 2]
        print(f"  parent RSS at half-time {half['parent_rss'] / 2**20:.0f} MiB, at the end "
              f"{samples[-1]['parent_rss'] / 2**20:.0f} MiB")
    if runs.exists():
        print(f"  runs.csv {runs.stat().st_size / 2**20:.1f} MiB; manifest "
              f"{manifest.stat().st_size if manifest.exists() else 0} bytes")


if __name__ == "__main__":
    main()
