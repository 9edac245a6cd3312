"""Seeded streams (mjlander.core.rng): each simulation's stream of each purpose is the child of its
seed's SeedSequence, and a batch serves every simulation the draws it would get alone."""

import numpy as np

from mjlander.core.rng import STREAMS, BlockStream, generators


def test_streams_are_the_children_of_the_seed_sequence():
    for seed in (0, 3, 12345, 2 ** 63 - 1):
        children = np.random.SeedSequence(seed).spawn(len(STREAMS))
        for i, purpose in enumerate(STREAMS):
            want = np.random.default_rng(children[i]).standard_normal(7)
            assert np.array_equal(generators(seed, purpose).standard_normal(7), want)


def test_a_block_stream_gives_each_simulation_its_own_draws_alone_or_in_a_batch():
    batch = BlockStream([5, 9, 11], "gust", 2, kind="uniform", block=4)
    alone = BlockStream([9], "gust", 2, kind="uniform", block=3)
    rows = np.array([batch.next()[1].copy() for _ in range(10)])
    mine = np.array([alone.next()[0].copy() for _ in range(10)])
    assert np.array_equal(rows, mine)
    assert np.all((rows >= -1) & (rows < 1))


def test_a_block_stream_draws_numpys_numbers_from_each_generator():
    """Block after block, each simulation's column is numpy's draws from its own generator in
    numpy's order (the paper's runs keep their draws whatever serves them)."""
    seeds, dim, block = [0, 3, 77], 3, 5
    for kind in ("normal", "uniform"):
        stream = BlockStream(seeds, "position_noise", dim, kind=kind, block=block)
        got = np.array([stream.next().copy() for _ in range(3 * block + 2)])   # 4 refills
        for j, s in enumerate(seeds):
            g = generators(s, "position_noise")
            want = (g.standard_normal((4 * block, dim)) if kind == "normal"
                    else g.uniform(-1.0, 1.0, (4 * block, dim)))
            assert np.array_equal(got[:, j], want[:3 * block + 2]), (kind, s)
