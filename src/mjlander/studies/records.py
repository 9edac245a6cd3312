"""A study's records on disk: runs.csv and the check that a resumed study asks for the same runs
as the one it continues (its manifest's request).

While a study runs, runs.csv grows as its chunks finish (RunsLog: each chunk's rows appended,
flushed and fsynced), so a parent killed at any instant (SIGKILL, the OOM killer, a power cut)
loses only the chunks still running; a row torn by the kill (no line end) is dropped when the
file is read. When the study ends, the file is rewritten once, in run order (write_csv): the
same bytes as a study never interrupted.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

from mjlander.config import ConfigError
from mjlander.core.files import MANIFEST, atomic


def columns(records: list[dict]) -> list[str]:
    """runs.csv's columns for records: every key of them, in the order first met."""
    keys: list[str] = []
    for r in records:
        keys += [k for k in r if k not in keys]
    return keys


def write_csv(path: Path, records: list[dict]) -> list[str]:
    """records as runs.csv, atomically, in run order (their "index"); returns its columns."""
    keys = columns(records)
    with atomic(path) as tmp, open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in sorted(records, key=lambda r: r["index"]):
            w.writerow(r)
    return keys


class RunsLog:
    """runs.csv while a study runs: the records so far (records, the ones it started with: a
    resumed study's), each chunk's rows appended as it arrives.

    A chunk whose rows bring a column the file lacks (a path's mean_error comes only with a
    success) rewrites the file once with the wider header; every other chunk is one append,
    flushed and fsynced before the next chunk is taken, so the file's cost grows with the study,
    not with its square."""

    def __init__(self, path: Path, records: list[dict]):
        self.path = Path(path)
        self.records = list(records)
        self.keys = columns(self.records)   # the file's header
        if self.records:   # a resumed study: its rows again, a torn last one gone
            write_csv(self.path, self.records)

    def append(self, rows: list[dict]) -> None:
        self.records += rows
        if not self.path.exists() or any(k not in self.keys for r in rows for k in r):
            self.keys = write_csv(self.path, self.records)
            return
        with open(self.path, "a", newline="") as f:
            w = csv.DictWriter(f, fieldnames=self.keys)
            w.writerows(rows)
            f.flush()
            os.fsync(f.fileno())


TEXT_COLUMNS = ("status", "reason")


def read_csv(path: Path) -> list[dict]:
    """The records of a runs.csv that write_csv or RunsLog wrote, with their types back:
    True/False, integers, floats (written as repr, so exact), empty cells as None, status and
    reason as text. A last row without its line end (torn by a kill while it was written) is
    dropped."""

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
            text = f.read()
        if text and not text.endswith("\n"):   # torn: keep the complete rows only
            text = text[:text.rfind("\n") + 1]
        rows = csv.DictReader(text.splitlines(keepends=True))
        return [{k: value(k, v) for k, v in row.items()} for row in rows]
    except (OSError, ValueError, csv.Error) as e:
        raise ConfigError(f"--resume: cannot read {path} ({e})") from None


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
