"""``python -m mjlander.equivalence [options]``: ``mjlander equivalence`` (mjlander.app.cli):
each speed-critical scenario's Monte Carlo at the reference physics and as configured, judged
by mjlander.studies.equivalence's criteria. Exit 0: equivalent; 1: not; 2: bad input."""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:
    from mjlander.app import cli

    return cli.main(["equivalence", *(sys.argv[1:] if argv is None else argv)])
