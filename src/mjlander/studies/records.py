"""A study's records on disk: runs.csv (one row per run, in run order, written atomically) and
the check that a resumed study asks for the same runs as the one it continues (its manifest's
request)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from mjlander.config import ConfigError
from mjlander.core.files import MANIFEST, atomic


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
