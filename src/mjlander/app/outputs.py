"""Where a command writes: every output path checked before work starts, the refuse-unless-
``--force`` policy and the ``mjlander.json`` manifest of each output folder (the atomic writes
and the progress bar are mjlander.core.files')."""

from __future__ import annotations

import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path

from mjlander.config import ConfigError
from mjlander.core.files import MANIFEST, atomic_write

# --- where a command writes: checked before any work, never overwritten by accident --------------

VIDEO_SUFFIXES = (".mp4",)


def _probe(folder: Path) -> str | None:
    """Why a folder cannot be made inside folder (None: it can); leaves nothing behind."""
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".mjlander-probe-", dir=folder))
    except OSError as e:
        return e.strerror or str(e)
    return None


def _writable_parent(path: Path, what: str) -> None:
    """The first existing folder above path is a folder that can take new entries."""
    anc = path.parent
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if not anc.is_dir():
        raise ConfigError(f"{what} {path}: {anc} is a file, not a folder")
    why = _probe(anc)
    if why:
        raise ConfigError(f"{what} {path}: cannot write in {anc} ({why})")


class Outputs:
    """The folders and files one command writes.

    Policy: each is checked when named (before any simulation starts). A folder that exists and
    is not empty is refused unless force (then the files an earlier mjlander command wrote there,
    as its manifest lists them, and any leftover temporary files are removed before the new
    ones are written; other files stay) or resume (a Monte Carlo or sweep that continues the
    one whose manifest is there). An existing file is refused unless force. ``open()`` makes
    the folders and writes each one's manifest (MANIFEST); ``close()`` lists the files written.
    """

    def __init__(self, command: str, *, force: bool = False):
        self.command = command
        self.force = force
        self.folders: dict[Path, dict] = {}
        self.started = time.time()

    def folder(self, path: str | Path, what: str, *, resume: bool = False) -> Path:
        p = Path(path)
        key = p.resolve()
        if key in self.folders:
            return p
        if p.exists():
            if not p.is_dir():
                raise ConfigError(f"{what} {p}: is a file, not a folder")
            why = _probe(p)
            if why:
                raise ConfigError(f"{what} {p}: cannot write in it ({why})")
            entries = sorted(e.name for e in p.iterdir())
            if entries and not (self.force or resume):
                extra = " or --resume to continue it" if what == "--out" and \
                    self.command in ("montecarlo", "sweep") else ""
                raise ConfigError(f"{what} {p}: folder is not empty ({len(entries)} entries, "
                                  f"e.g. {entries[0]}); pass --force to replace mjlander's "
                                  f"outputs there{extra}, or name a new folder")
        else:
            _writable_parent(p, what)
        self.folders[key] = {"path": p, "resume": resume}
        return p

    def file(self, path: str | Path, what: str, suffixes: tuple[str, ...] = ()) -> Path:
        p = Path(path)
        if p.is_dir():
            raise ConfigError(f"{what} {p}: is a folder; expected a file name"
                              + (f" ending {' or '.join(suffixes)}" if suffixes else ""))
        if suffixes and p.suffix.lower() not in suffixes:
            raise ConfigError(f"{what} {p}: expected a file name ending {' or '.join(suffixes)}")
        if p.exists() and not self.force:
            raise ConfigError(f"{what} {p}: exists; pass --force to replace it")
        if p.parent.is_dir():
            why = _probe(p.parent)
            if why:
                raise ConfigError(f"{what} {p}: cannot write in {p.parent} ({why})")
        else:
            _writable_parent(p, what)
        return p

    def manifest(self, path: str | Path) -> dict | None:
        """The manifest an earlier command left in folder path (None: none readable)."""
        try:
            return json.loads((Path(path) / MANIFEST).read_text())
        except (OSError, ValueError):
            return None

    def open(self, request: dict | None = None) -> None:
        """Make the folders, clear what force replaces, write the manifests."""
        for f in self.folders.values():
            p = f["path"]
            p.mkdir(parents=True, exist_ok=True)
            if self.force and not f["resume"]:
                _clear(p, self.manifest(p))
            for tmp in p.glob("*.tmp*"):   # an earlier run's, killed mid-write
                tmp.unlink(missing_ok=True)
            f["before"] = {e.name: e.stat().st_mtime_ns for e in p.iterdir() if e.is_file()}
            old = self.manifest(p) if f["resume"] else None
            f["doc"] = {"command": self.command, "argv": sys.argv[1:],
                        "started": _iso(self.started), "complete": False,
                        "files": (old or {}).get("files", [])}
            if request is not None:
                f["doc"]["request"] = request
            atomic_write(p / MANIFEST, json.dumps(f["doc"], indent=2))

    def close(self, complete: bool = True) -> None:
        """Record in each manifest the files this command wrote (and whether it finished)."""
        for f in self.folders.values():
            if "doc" not in f:
                continue
            p, before = f["path"], f["before"]
            new = {e.name for e in p.iterdir() if e.is_file() and e.name != MANIFEST
                   and before.get(e.name) != e.stat().st_mtime_ns}
            doc = dict(f["doc"], complete=complete,
                       files=sorted(set(f["doc"]["files"]) | new))
            atomic_write(p / MANIFEST, json.dumps(doc, indent=2))


def _clear(folder: Path, manifest: dict | None) -> None:
    """Remove an earlier mjlander command's outputs from folder (its manifest's files; for a
    command that never closed its manifest, every file written since it started)."""
    if manifest is None:
        return
    names = set(manifest.get("files", []))
    if not manifest.get("complete", True):
        try:
            start = time.mktime(time.strptime(manifest["started"], "%Y-%m-%dT%H:%M:%S")) - 1
        except (KeyError, ValueError, TypeError):
            start = math.inf
        names |= {e.name for e in folder.iterdir() if e.is_file() and e.stat().st_mtime >= start}
    for name in names | {MANIFEST}:
        if "/" not in name and name not in ("", ".", ".."):
            (folder / name).unlink(missing_ok=True)


def _iso(t: float) -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%S", time.localtime(t))
