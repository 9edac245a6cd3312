"""Seeded randomness, one independent stream per simulation and purpose.

Simulation i of a batch draws from ``numpy.random.Generator`` objects made from its own seed only,
in blocks of a fixed size, so it gives the same numbers whether it runs alone or among 10 000
others, and the same seed gives the same run bit for bit.
"""

from __future__ import annotations

import numpy as np

# purposes, each its own child of the simulation's SeedSequence
# (a SeedSequence's child i does not depend on how many are spawned: appending a purpose leaves
# every earlier stream as it was)
STREAMS = ("wind", "gust", "position_noise", "angle_noise", "deck_noise", "scenario", "sea",
           "mru_noise", "turbulence", "swell", "surface layer", "fault")


def generators(seed: int, purpose: str) -> np.random.Generator:
    """The generator of one simulation (seed) for one purpose."""
    # SeedSequence(seed).spawn(n)[i] is SeedSequence(seed, spawn_key=(i,)): made directly, a
    # quarter of the cost (1024 simulations' streams took 1.1 s of a 4 s benchmark)
    return np.random.default_rng(np.random.SeedSequence(int(seed),
                                                        spawn_key=(STREAMS.index(purpose),)))


class BlockStream:
    """Per-simulation random draws served in time order, ``(nsim, dim)`` at a time.

    Each simulation's generator fills a block of ``block`` draws at once; ``next()`` returns the
    next row of every simulation. The sequence seen by a simulation depends only on its seed.

    Args:
      seeds: one seed per simulation, shape (nsim,).
      purpose: one of STREAMS.
      dim: numbers per draw.
      kind: "normal" (standard normal) or "uniform" (in [-1, 1)).
      block: draws per refill.
      scale: every draw multiplied by it (a standard deviation: the same numbers as
        ``scale * next()``, made once per block).
    """

    def __init__(self, seeds, purpose: str, dim: int, *, kind: str = "normal", block: int = 256,
                 scale: float | None = None):
        self._gens = [generators(s, purpose) for s in np.asarray(seeds).ravel()]
        self._dim, self._kind, self._block = dim, kind, block
        self._scale = scale
        self._buf = np.empty((block, len(self._gens), dim))
        self._i = block

    def _refill(self) -> None:
        for j, g in enumerate(self._gens):
            if self._kind == "normal":
                self._buf[:, j, :] = g.standard_normal((self._block, self._dim))
            else:
                self._buf[:, j, :] = g.uniform(-1.0, 1.0, (self._block, self._dim))
        if self._scale is not None:
            np.multiply(self._scale, self._buf, out=self._buf)
        self._i = 0

    def next(self) -> np.ndarray:
        """The next draw of every simulation, shape (nsim, dim) (a view of the block: valid
        until the draw that refills it)."""
        if self._i >= self._block:
            self._refill()
        row = self._buf[self._i]
        self._i += 1
        return row
