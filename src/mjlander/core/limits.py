"""The bounds on what a command may ask for: seeds, numbers of runs, memory.

Each is checked before any work starts and, when broken, reported as one line that says the
limit (a ConfigError, exit code 2).
"""

from __future__ import annotations

import os

from mjlander.config import ConfigError

MAX_SEED = 2**63 - 1        # seeds travel as int64 (numpy's SeedSequence takes any int >= 0)
MAX_RUNS = 1_000_000        # simulations in one Monte Carlo or sweep (their records stay in memory)
MEMORY_FRACTION = 0.5       # of the machine's memory one allocation of records may take


def seed_range(first: int, count: int, what: str = "--seed") -> None:
    """Seeds first .. first + count - 1 must lie in [0, MAX_SEED]."""
    if first < 0 or first + max(count, 1) - 1 > MAX_SEED:
        raise ConfigError(f"{what}: seeds must be in [0, 2**63 - 1] (run i uses seed + i), "
                          f"got {first}" + (f" for {count} runs" if count > 1 else ""))


def run_count(n: int, what: str) -> None:
    if not 1 <= n <= MAX_RUNS:
        raise ConfigError(f"{what}: must be 1 to {MAX_RUNS:,} runs, got {n:,}")


def memory_limit() -> int:
    """Bytes one allocation may take: MJLANDER_MAX_MEMORY (bytes) if set, else half of the
    machine's physical memory."""
    env = os.environ.get("MJLANDER_MAX_MEMORY")
    if env:
        try:
            return int(float(env))
        except ValueError:
            raise ConfigError(f"MJLANDER_MAX_MEMORY [bytes]: expected a number, got {env!r}") \
                from None
    try:
        return int(MEMORY_FRACTION * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError):   # pragma: no cover - not POSIX
        return 8 << 30


def check_memory(nbytes: int, what: str) -> None:
    """One line naming what asked for nbytes when that is past memory_limit()."""
    limit = memory_limit()
    if nbytes > limit:
        raise ConfigError(f"{what} need {nbytes / 2**30:,.1f} GiB of records; the limit is "
                          f"{limit / 2**30:.1f} GiB (half the memory, or MJLANDER_MAX_MEMORY): "
                          "shorten the run or split the batch")
