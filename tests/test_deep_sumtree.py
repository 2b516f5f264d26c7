"""The sum-tree of :mod:`deep.sumtree`: proportional sampling, updates, edge cases."""

from __future__ import annotations

import numpy as np
import pytest

from deep.sumtree import SumTree


def _frequencies(tree: SumTree, draws: int) -> np.ndarray:
    idx = tree.sample(draws)
    return np.bincount(idx, minlength=tree.capacity) / draws


@pytest.mark.parametrize("fanout", [2, 3, 32])
def test_sampling_frequencies_match_priorities(fanout):
    # 37 items (not a power of the fan-out), some of priority 0; 400k draws. Each frequency is
    # a binomial proportion: within 5 standard deviations of p_i / total.
    rng = np.random.default_rng(1)
    p = rng.random(37) * (rng.random(37) > 0.2)
    tree = SumTree(37, seed=2, fanout=fanout)
    tree.update(np.arange(37), p)
    draws = 400_000
    prob = p / p.sum()
    sd = np.sqrt(prob * (1 - prob) / draws)
    assert np.all(np.abs(_frequencies(tree, draws) - prob) <= 5 * sd + 1e-12)


def test_zero_priority_items_are_never_sampled():
    tree = SumTree(100, seed=0)
    p = np.zeros(100)
    p[[3, 50, 99]] = [1e-12, 1.0, 1e12]  # extreme ratios invite rounding at the boundaries
    tree.update(np.arange(100), p)
    drawn = np.unique(tree.sample(100_000))
    assert set(drawn.tolist()) <= {3, 50, 99}


def test_rounding_past_the_last_child_takes_the_last_positive_item():
    # A draw u at the very top of [0, total): even if rounding puts it past every cumulative
    # sum, the descent must end on an item of positive priority (here the last positive one).
    class Top:
        def random(self, n):
            return np.full(n, np.nextafter(1.0, 0.0))

    tree = SumTree(64, seed=0, fanout=4)
    p = np.zeros(64)
    p[:10] = 0.1  # 0.1 is inexact: the sums carry rounding
    tree.update(np.arange(64), p)
    tree.rng = Top()
    assert np.all(tree.sample(5) == 9)


def test_update_sets_leaves_and_total():
    tree = SumTree(10, seed=0, fanout=2)
    tree.update([1, 4, 7], [0.5, 2.0, 1.5])
    np.testing.assert_array_equal(tree.get([1, 4, 7, 0]), [0.5, 2.0, 1.5, 0.0])
    assert tree.total == 4.0
    tree.update([4], [0.0])
    assert tree.total == 2.0
    np.testing.assert_allclose(tree.probabilities([1, 7]), [0.25, 0.75])


def test_sums_do_not_drift_under_many_updates():
    rng = np.random.default_rng(3)
    tree = SumTree(1000, seed=0)
    for _ in range(2000):
        idx = rng.integers(0, 1000, size=16)
        tree.update(idx, rng.random(16) * 10.0 ** rng.integers(-6, 6))
    leaves = tree.get(np.arange(1000))
    np.testing.assert_allclose(tree.total, leaves.sum(), rtol=1e-12)


def test_repeated_index_takes_its_last_value():
    tree = SumTree(8, seed=0)
    tree.update([2, 2, 2], [1.0, 5.0, 3.0])
    assert tree.get([2])[0] == 3.0
    assert tree.total == 3.0


def test_capacity_one_always_returns_item_zero():
    tree = SumTree(1, seed=0)
    tree.update([0], [2.5])
    np.testing.assert_array_equal(tree.sample(7), np.zeros(7, dtype=np.int64))


def test_sampling_with_zero_total_raises():
    tree = SumTree(4, seed=0)
    with pytest.raises(ValueError, match="total priority is 0"):
        tree.sample(3)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: SumTree(0), "capacity = 0"),
        (lambda: SumTree(-3), "capacity = -3"),
        (lambda: SumTree(4, fanout=1), "fanout = 1"),
        (lambda: SumTree(4, seed=0).update([4], [1.0]), r"indices\[0\] = 4 is outside \[0, 4\)"),
        (lambda: SumTree(4, seed=0).update([-1], [1.0]), r"indices\[0\] = -1"),
        (lambda: SumTree(4, seed=0).update([0, 1], [1.0, -2.0]), r"priorities\[1\] = -2.0"),
        (lambda: SumTree(4, seed=0).update([0], [np.nan]), r"priorities\[0\] = nan"),
        (lambda: SumTree(4, seed=0).update([0], [np.inf]), r"priorities\[0\] = inf"),
        (lambda: SumTree(4, seed=0).sample(0), "batch_size = 0"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_same_seed_gives_the_same_samples():
    def draws(seed):
        tree = SumTree(50, seed=seed)
        tree.update(np.arange(50), np.arange(50) + 1.0)
        return tree.sample(1000)

    np.testing.assert_array_equal(draws(7), draws(7))
    assert not np.array_equal(draws(7), draws(8))


def test_state_dict_round_trip_continues_identically():
    tree = SumTree(50, seed=11)
    tree.update(np.arange(50), np.linspace(0.1, 5.0, 50))
    tree.sample(10)
    state = tree.state_dict()
    clone = SumTree(50, seed=0)
    clone.load_state_dict(state)
    np.testing.assert_array_equal(tree.sample(100), clone.sample(100))
    assert clone.total == tree.total
    with pytest.raises(ValueError, match="capacity"):
        SumTree(49).load_state_dict(state)


@pytest.mark.parametrize("fanout", [2, 3, 32])
def test_compiled_and_numpy_paths_agree_bit_for_bit(fanout):
    """The numba kernels and the numpy fallback add children in the same order, so priorities,
    sums and samples are identical."""
    compiled = SumTree(1000, 7, fanout=fanout)
    if compiled._k is None:
        pytest.skip("numba disabled")
    plain = SumTree(1000, 7, fanout=fanout)
    plain._k = None
    gen = np.random.default_rng(3)
    for _ in range(20):
        idx = gen.integers(0, 1000, size=int(gen.integers(1, 80)))
        p = gen.random(idx.size) * gen.choice([1e-9, 1.0, 1e6], size=idx.size)
        compiled.update(idx, p)
        plain.update(idx, p)
        assert np.array_equal(compiled._tree, plain._tree)
        assert np.array_equal(compiled.sample(64), plain.sample(64))
