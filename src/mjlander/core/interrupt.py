"""Ctrl-C (SIGINT) and SIGTERM, handled the same way in every command and worker.

Outside a batch study a signal raises :class:`Interrupted` (a KeyboardInterrupt) at once: the
atomic writes of mjlander.app.outputs remove their temporary files and the command exits with
128 + the signal's number (130 for SIGINT, 143 for SIGTERM).

Inside ``graceful()`` (the parent of a Monte Carlo or sweep) and in every worker process
(``worker_init``), the first signal only sets a flag: the simulation loop polls
``requested()`` once per control step, stops, and the chunk returns the runs that had already
ended; the parent forwards the signal to its workers (``children``), collects what they return,
writes it and exits with the same code. A second signal in the parent stops the workers at once
(SIGKILL) and raises.

A worker also watches its parent (``worker_init``): when the parent dies without a signal to
forward (the OOM killer, ``kill -9``, a power cut of its session), the worker exits within
PARENT_POLL seconds instead of running on as an orphan.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time
from collections.abc import Callable, Iterator

SIGNALS = (signal.SIGINT, signal.SIGTERM)
PARENT_POLL = 0.25   # s between a worker's checks that its parent is alive
ORPHANED = 70        # a worker's exit status when its parent died (EX_SOFTWARE)

_signum = 0                  # the first signal received, 0: none
_graceful = False
children: set[int] = set()   # worker process ids a graceful parent forwards signals to


class Interrupted(KeyboardInterrupt):
    """Raised by a signal outside graceful mode (or by a second one inside it)."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def exit_code(signum: int | None = None) -> int:
    """128 + the signal's number: 130 for SIGINT, 143 for SIGTERM."""
    return 128 + int(signum or _signum or signal.SIGINT)


REMOTE_POLL = 0.5   # s of wall time between looks at a remote stop (remote_stop)
_remote = None      # () -> bool: whether this process's study asked it to stop (remote_stop)
_remote_next = 0.0


def requested() -> bool:
    """Whether a signal (or, inside ``remote_stop``, the study's parent) asked this process to
    stop."""
    global _signum, _remote_next
    if _signum == 0 and _remote is not None and time.monotonic() >= _remote_next:
        _remote_next = time.monotonic() + REMOTE_POLL
        if _remote():
            _signum = signal.SIGINT
    return _signum != 0


@contextlib.contextmanager
def remote_stop(asked: Callable[[], bool]) -> Iterator[None]:
    """Within the block, requested() also asks asked() (at most every REMOTE_POLL s, from the
    polling thread itself): a chunk on a cluster whose parent, far away, was interrupted stops
    as a local worker does on a signal. The flag it raises is cleared when the block ends (the
    next chunk on this worker may be another study's)."""
    global _remote, _remote_next, _signum
    before, _remote, _remote_next = _remote, asked, 0.0
    raised = _signum == 0
    try:
        yield
    finally:
        _remote = before
        if raised:
            _signum = 0


def received() -> int:
    """The first signal's number (0: none)."""
    return _signum


def _forward(signum: int) -> None:
    for pid in list(children):
        with contextlib.suppress(OSError):
            os.kill(pid, signum)


def _handler(signum: int, frame) -> None:
    global _signum
    first = _signum == 0
    if first:
        _signum = signum
    if _graceful and first:
        _forward(signal.SIGTERM)
        return
    if _graceful:
        _forward(signal.SIGKILL)
    raise Interrupted(signum)


def install() -> None:
    """Handle SIGINT and SIGTERM in this (the command's) process."""
    for s in SIGNALS:
        signal.signal(s, _handler)


def reset() -> None:
    """Forget a received signal (tests that run several commands in one process)."""
    global _signum
    _signum = 0


@contextlib.contextmanager
def graceful() -> Iterator[None]:
    """Within the block, the first signal sets the flag (and reaches the workers) instead of
    raising."""
    global _graceful
    before = _graceful
    _graceful = True
    try:
        yield
    finally:
        _graceful = before


def _worker_handler(signum: int, frame) -> None:
    global _signum
    _signum = _signum or signum


def worker_init() -> None:
    """Initializer of a worker process: a signal only sets the flag (no traceback), and the
    worker exits (status ORPHANED) within PARENT_POLL s of its parent's death."""
    for s in SIGNALS:
        signal.signal(s, _worker_handler)
    watch_parent(os.getppid())


def watch_parent(parent: int) -> threading.Thread:
    """A daemon thread that ends this process at once (os._exit: no cleanup is owed to a parent
    that is gone, and the records it would have taken died with it) when its parent process
    parent is no longer its parent: it died and the process was handed to another."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL)
        os._exit(ORPHANED)

    t = threading.Thread(target=watch, name="mjlander-parent-watch", daemon=True)
    t.start()
    return t
