"""Writes that never leave a half-written file (a temporary name, then a rename), the one
progress bar of long work, and the name of the manifest every output folder holds.
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np


@contextlib.contextmanager
def atomic(path: str | Path) -> Iterator[Path]:
    """A temporary path beside path (``name.tmp.ext``: writers that go by the extension keep
    it) to write into; renamed onto path when the block ends without error, removed if not."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.stem}.tmp{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def atomic_write(path: str | Path, data: str | bytes) -> None:
    """Write text or bytes to path atomically."""
    with atomic(path) as tmp:
        if isinstance(data, str):
            tmp.write_text(data)
        else:
            tmp.write_bytes(data)


def save_npz(path: str | Path, arrays: dict) -> None:
    """Write arrays as a compressed .npz atomically."""
    with atomic(path) as tmp:
        np.savez_compressed(tmp, **arrays)


class Progress:
    """A one-line progress bar on stderr, with an ETA and an optional note (only when stderr
    is a terminal, unless enabled says otherwise). Call it with (done, total[, note])."""

    def __init__(self, label: str, enabled: bool | None = None):
        self.label = label
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self._last = -1
        self._t0 = time.perf_counter()

    def __call__(self, done: int, total: int, note: str = "") -> None:
        if not self.enabled:
            return
        pct = int(100 * done / max(total, 1))
        if pct == self._last and done < total:
            return
        self._last = pct
        eta = (time.perf_counter() - self._t0) / max(done, 1) * (total - done)
        bar = "#" * (pct // 4) + "-" * (25 - pct // 4)
        note = f" {note}," if note else ""
        sys.stderr.write(f"\r{self.label} [{bar}] {pct:3d}%{note} ETA {eta:5.0f} s ")
        if done >= total:
            sys.stderr.write("\n")
        sys.stderr.flush()


MANIFEST = "mjlander.json"   # in every output folder: the command, and the files it wrote
