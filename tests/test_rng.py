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
