"""The novelty modules of :mod:`deep.novelty`: one property per test, every one seeded."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from torch import nn

from deep.novelty import (
    CFN,
    MODULES,
    RND,
    DiscretizedCounts,
    ExactCounts,
    Knownness,
    make_novelty,
)
from tabular import cfn as tabular_cfn
from tabular import confidence, rules
from tabular import knownness as tk

torch.set_num_threads(1)


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------


def _assert_same(a, b, path="state"):
    """Recursive exact equality of two state dicts (tensors, arrays, dicts, lists, scalars)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), path
        for k in a:
            _assert_same(a[k], b[k], f"{path}[{k!r}]")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _assert_same(x, y, f"{path}[{i}]")
    elif isinstance(a, torch.Tensor):
        assert torch.equal(a, b), path
    elif isinstance(a, np.ndarray):
        np.testing.assert_array_equal(a, b, err_msg=path)
    else:
        assert a == b, path


def _one_hot_visits(counts_per_state, n_states, seed=0):
    """One-hot observations visiting state ``s`` ``counts_per_state[s]`` times, shuffled."""
    s = np.repeat(np.arange(n_states), counts_per_state)
    np.random.default_rng(seed).shuffle(s)
    return torch.eye(n_states)[torch.from_numpy(s)], s


def _linear_cfn(n_states, n_visits, d, lr):
    """A linear CFN without bias or prior, trained by full-batch SGD (appendix A.2's model)."""
    return CFN(
        (n_states,),
        1,
        0,
        d=d,
        network=lambda shape, out: nn.Linear(shape[0], out, bias=False),
        optimizer=lambda p: torch.optim.SGD(p, lr=lr),
        prior=False,
        prioritized=False,
    )


def _fit_full_batch(cfn, steps):
    every = np.arange(len(cfn))
    for _ in range(steps):
        cfn.update(indices=every)


def _modules(obs_shape=(3,), n_actions=4, seed=0):
    """One small instance of every module."""
    return {
        "cfn": CFN(obs_shape, n_actions, seed, hidden=(32,), batch_size=16),
        "rnd": RND(obs_shape, n_actions, seed, hidden=(32,), out_dim=8, batch_size=16),
        "counts": DiscretizedCounts(obs_shape, n_actions, d0=0.5),
        "knownness": Knownness(obs_shape, n_actions, d0=0.5, eps=0.1),
    }


def _batch(n, obs_shape=(3,), n_actions=4, seed=0):
    g = torch.Generator().manual_seed(seed)
    obs = torch.randn((n, *obs_shape), generator=g)
    actions = torch.randint(0, n_actions, (n,), generator=g)
    return obs, actions


# --------------------------------------------------------------------------------------------
# the common interface
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["cfn", "rnd", "counts", "knownness"])
def test_bonus_is_a_float32_vector_of_the_batch(name):
    module = _modules()[name]
    obs, actions = _batch(20)
    module.observe(obs, actions)
    b = module.bonus(obs, actions)
    assert b.shape == (20,) and b.dtype == torch.float32 and not b.requires_grad
    assert bool(torch.isfinite(b).all()) and bool((b >= 0).all())


@pytest.mark.parametrize("name", ["cfn", "rnd", "counts", "knownness"])
def test_update_returns_stats_only_for_learning_modules(name):
    module = _modules()[name]
    obs, actions = _batch(20)
    module.observe(obs, actions)
    stats = module.update()
    if name in ("cfn", "rnd"):
        assert set(stats) == {"loss", "bonus_mean"} and math.isfinite(stats["loss"])
    else:
        assert stats is None


@pytest.mark.parametrize("name", ["cfn", "rnd"])
def test_bonus_is_never_stale(name):
    # The bonus reflects the current state: after a training step it changes at once.
    module = _modules()[name]
    obs, actions = _batch(20)
    module.observe(obs, actions)
    before = module.bonus(obs)
    for _ in range(5):
        module.update()
    assert not torch.equal(before, module.bonus(obs))


@pytest.mark.parametrize("name", ["cfn", "rnd", "counts", "knownness"])
def test_same_seed_same_bonuses_and_state_dicts(name):
    def run(seed):
        module = _modules(seed=seed)[name]
        for i in range(3):
            obs, actions = _batch(10, seed=i)
            module.observe(obs, actions)
            module.update()
        return module.bonus(*_batch(7, seed=9)), module.state_dict()

    (b1, s1), (b2, s2) = run(5), run(5)
    assert torch.equal(b1, b2)
    _assert_same(s1, s2)


@pytest.mark.parametrize("name", ["cfn", "rnd"])
def test_different_seeds_give_different_learned_modules(name):
    b = [
        _modules(seed=seed)[name].bonus(_batch(5)[0]) for seed in (1, 2)
    ]  # different priors / targets
    assert not torch.equal(b[0], b[1])


@pytest.mark.parametrize("name", ["cfn", "rnd", "counts", "knownness"])
def test_state_dict_round_trip_continues_identically(name):
    a = _modules(seed=3)[name]
    for i in range(3):
        a.observe(*_batch(10, seed=i))
        a.update()
    b = _modules(seed=4)[name]  # other seed: everything must come from the state dict
    b.load_state_dict(a.state_dict())
    for m in (a, b):
        m.observe(*_batch(10, seed=7))
        m.update()
    q = _batch(6, seed=8)
    assert torch.equal(a.bonus(*q), b.bonus(*q))


def test_a_torch_generator_seed_is_deterministic():
    def bonus():
        cfn = CFN((3,), 2, torch.Generator().manual_seed(42), hidden=(16,))
        cfn.observe(_batch(10)[0])
        cfn.update()
        return cfn.bonus(_batch(4, seed=1)[0])

    assert torch.equal(bonus(), bonus())


def test_modules_leave_the_global_torch_rng_alone():
    state = torch.get_rng_state()
    module = CFN((3,), 2, 0, hidden=(16,))
    module.observe(_batch(10)[0])
    module.update()
    rnd = RND((3,), 2, 0, hidden=(16,))
    rnd.observe(_batch(10)[0])
    rnd.update()
    assert torch.equal(state, torch.get_rng_state())


def test_make_novelty_builds_by_name():
    assert isinstance(make_novelty("counts", (2,), 3, 0, d0=0.1), DiscretizedCounts)
    assert set(MODULES) == {"cfn", "rnd", "counts", "exact-counts", "knownness"}
    with pytest.raises(ValueError, match="'nope'"):
        make_novelty("nope", (2,), 3, 0)


# --------------------------------------------------------------------------------------------
# bad arguments
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "build, match",
    [
        (lambda: CFN((3,), 2, 0, d=0), "d = 0"),
        (lambda: CFN((3,), 2, 0, batch_size=0), "batch_size = 0"),
        (lambda: CFN((3,), 2, 0, capacity=-1), "capacity = -1"),
        (lambda: CFN((3,), 2, 0, lr=0.0), "lr = 0.0"),
        (lambda: CFN((3,), 2, 0, alpha=1.5), "alpha = 1.5"),
        (lambda: CFN((0,), 2, 0), r"obs_shape\[0\] = 0"),
        (lambda: CFN((3,), 0, 0), "n_actions = 0"),
        (lambda: CFN((3,), 2, -1), "seed = -1"),
        (lambda: RND((3,), 2, 0, out_dim=0), "out_dim = 0"),
        (lambda: RND((3,), 2, 0, obs_clip=-1.0), "obs_clip = -1.0"),
        (lambda: DiscretizedCounts((3,), 2, d0=0.0), "d0 = 0.0"),
        (lambda: DiscretizedCounts((3,), 2, d0=-0.5), "d0 = -0.5"),
        (lambda: DiscretizedCounts((3,), 2, d0=0.1, action_scale=0.0), "action_scale = 0.0"),
        (lambda: DiscretizedCounts((2,), 2, d0=0.1, low=[0, 1], high=[1, 1]), "high - low"),
        (lambda: DiscretizedCounts((2,), 2, d0=0.1, low=0.0), "low and high"),
        (lambda: DiscretizedCounts((2,), 2, d0=0.1, low=[0, 0, 0], high=1.0), "2 entries"),
        (lambda: DiscretizedCounts((2,), 2, d0=0.1, low=0, high=1, adaptive=True), "adaptive"),
        (lambda: Knownness((3,), 2, d0=0.0), "d0 = 0.0"),
        (lambda: Knownness((3,), 2, d0=1.0, eps=-0.1), "eps = -0.1"),
        (lambda: Knownness((3,), 2, d0=1.0, method="ball"), "'ball'"),
        (lambda: Knownness((3,), 2, d0=1.0, action_encoding="gray"), "'gray'"),
        (lambda: ExactCounts((3, 3), 2), r"\(S,\)"),
        (lambda: ExactCounts((3,), 2, m=0.0), "m = 0.0"),
    ],
)
def test_bad_constructor_arguments_raise_value_error_naming_them(build, match):
    with pytest.raises(ValueError, match=match):
        build()


@pytest.mark.parametrize("name", ["cfn", "rnd", "counts", "knownness"])
def test_wrong_observation_shape_is_rejected(name):
    module = _modules()[name]
    with pytest.raises(ValueError, match=r"obs must have shape \(B, 3\), got \(5, 4\)"):
        module.observe(torch.zeros(5, 4), torch.zeros(5, dtype=torch.int64))
    with pytest.raises(ValueError, match=r"obs must have shape \(B, 3\), got \(3,\)"):
        module.bonus(torch.zeros(3), torch.zeros(3, dtype=torch.int64))


@pytest.mark.parametrize("name", ["cfn", "rnd", "counts", "knownness"])
@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_non_finite_observations_are_rejected(name, bad):
    module = _modules()[name]
    obs = torch.zeros(4, 3)
    obs[2, 1] = bad
    with pytest.raises(ValueError, match=rf"obs\[2, 1\] = {bad} is not finite"):
        module.observe(obs, torch.zeros(4, dtype=torch.int64))


@pytest.mark.parametrize("name", ["counts", "knownness"])
def test_bad_actions_are_rejected(name):
    module = _modules()[name]
    obs = torch.zeros(3, 3)
    with pytest.raises(ValueError, match=r"actions\[1\] = 4 is outside \[0, 4\)"):
        module.observe(obs, torch.tensor([0, 4, 1]))
    with pytest.raises(ValueError, match=r"actions must have shape \(3,\)"):
        module.observe(obs, torch.tensor([0, 1]))
    with pytest.raises(ValueError, match="actions are required"):
        module.observe(obs, None)
    with pytest.raises(TypeError, match="integer"):
        module.observe(obs, torch.zeros(3))


def test_state_modules_have_no_knownness():
    with pytest.raises(NotImplementedError, match="CFN has no knownness"):
        _modules()["cfn"].knownness(*_batch(2))


# --------------------------------------------------------------------------------------------
# CFN (thesis chapter 3, appendix A)
# --------------------------------------------------------------------------------------------


def test_coins_are_fresh_rademacher_draws_per_visit():
    cfn = CFN((2,), 1, 0, d=20, hidden=(8,))
    same = torch.ones(500, 2)  # the same state 500 times: 500 independent coin vectors
    cfn.observe(same)
    c = cfn.coins
    assert set(c.unique().tolist()) == {-1.0, 1.0}
    assert len({tuple(row) for row in c.tolist()}) > 490  # 2^20 outcomes: repeats are rare
    assert abs(float(c.mean())) < 4 / math.sqrt(c.numel())  # zero mean, 4 standard errors


def test_linear_cfn_on_one_hot_fits_the_mean_coin_vector_of_each_state():
    # Appendix A.2 / Sec. 3.1.3: the least-squares minimiser of Eq. 3.3 on one-hot states is,
    # for each visited state, the mean of its coin vectors. Full-batch SGD on the MSE
    # (gradient (2 N_s / (n d)) (W_s - z_s)) with lr = n d / (2 N_max) contracts each W_s by
    # 1 - N_s / N_max per step: 400 steps leave (7/8)^400 < 1e-20 of the initial error.
    counts = np.tile([1, 2, 4, 8], 10)
    obs, s = _one_hot_visits(counts, 40)
    d = 20
    cfn = _linear_cfn(40, len(s), d, lr=len(s) * d / (2 * 8))
    cfn.observe(obs)
    _fit_full_batch(cfn, 400)
    coins = cfn.coins.numpy()
    stored_states = cfn.states.argmax(dim=1).numpy()
    mean_coins = np.stack([coins[stored_states == i].mean(axis=0) for i in range(40)])
    # the same minimiser from appendix A.2's closed form (pseudo-inverse), tabular.cfn
    phi = tabular_cfn.linear_cfn(cfn.states.double().numpy(), coins.astype(np.float64))
    np.testing.assert_allclose(phi, mean_coins, atol=1e-12)
    f = cfn.f(torch.eye(40)).numpy()
    np.testing.assert_allclose(f, mean_coins, atol=1e-6)


def test_linear_cfn_bonus_squared_is_the_inverse_count_estimate():
    # Eq. 3.4 at the minimiser: B(s)^2 = ||z_s||^2 / d, tabular.cfn.inverse_count_estimate of
    # the state's own coin vectors (exact up to float32 training error).
    counts = np.tile([1, 2, 4, 8], 10)
    obs, s = _one_hot_visits(counts, 40, seed=1)
    cfn = _linear_cfn(40, len(s), 20, lr=len(s) * 20 / 16)
    cfn.observe(obs)
    _fit_full_batch(cfn, 400)
    coins = cfn.coins.numpy().astype(np.float64)
    stored = cfn.states.argmax(dim=1).numpy()
    estimate = np.array([tabular_cfn.inverse_count_estimate(coins[stored == i]) for i in range(40)])
    b2 = cfn.bonus(torch.eye(40)).double().numpy() ** 2
    np.testing.assert_allclose(b2, estimate, atol=1e-5)
    # a state visited once has ||c||^2 / d = 1 exactly: bonus 1 = 1 / sqrt(1)
    np.testing.assert_allclose(b2[counts == 1], 1.0, atol=1e-5)


def test_linear_cfn_recovers_inverse_counts_on_average():
    # E[B^2] = 1/N (Eq. 3.2) with variance Var[z_N^2] / d (appendix A.1, Eq. A.1 with
    # E[X^4] = 1 for coin flips; A.1.4). Averaged over 50 states per count, the mean must lie
    # within 4 standard errors of 1/N.
    n_per, levels, d = 50, np.array([1, 2, 4, 8]), 20
    counts = np.repeat(levels, n_per)
    obs, s = _one_hot_visits(counts, len(counts), seed=2)
    cfn = _linear_cfn(len(counts), len(s), d, lr=len(s) * d / 16)
    cfn.observe(obs)
    _fit_full_batch(cfn, 400)
    b2 = cfn.bonus(torch.eye(len(counts))).double().numpy() ** 2
    for n in levels:
        se = math.sqrt(tabular_cfn.var_z2(float(n), 1.0) / d / n_per)
        assert abs(b2[counts == n].mean() - 1.0 / n) <= 4 * se + 1e-6, n


def test_linear_cfn_without_prior_gives_unvisited_states_zero_bonus():
    # Appendix A.2: a direction absent from the data gets no weight (the minimum-norm
    # solution), so without the prior a never-seen one-hot state has bonus 0, not 1.
    obs, s = _one_hot_visits([3, 3, 0, 0], 4)
    cfn = _linear_cfn(4, len(s), 20, lr=len(s) * 20 / 6)
    cfn.observe(obs)
    _fit_full_batch(cfn, 50)
    b = cfn.bonus(torch.eye(4))
    assert bool((b[:2] > 0).all())
    np.testing.assert_array_equal(b[2:].numpy(), [0.0, 0.0])


def test_prior_gives_every_observed_state_mean_square_bonus_one_initially():
    # Sec. 3.1.5: f_hat starts at 0 and the prior is normalised by the exact moments of the
    # observed states, so the mean over D of (1/d)||f||^2 is 1 (up to float32 rounding).
    cfn = CFN((8,), 2, 0)
    obs = torch.randn(2000, 8, generator=torch.Generator().manual_seed(0))
    cfn.observe(obs)
    np.testing.assert_allclose(float((cfn.bonus(obs).double() ** 2).mean()), 1.0, rtol=1e-4)


def test_prior_gives_unseen_states_bonus_about_one_initially():
    # Fresh states from the same distribution: pseudocount about 1 (mean square bonus 1 within
    # sampling error: (1/d)||f||^2 of d = 20 roughly standard outputs has sd about 0.3 per
    # state, so 2000 states pin the mean to a few percent; 10% tolerance).
    cfn = CFN((8,), 2, 0)
    g = torch.Generator().manual_seed(1)
    cfn.observe(torch.randn(2000, 8, generator=g))
    unseen = torch.randn(2000, 8, generator=g)
    assert abs(float((cfn.bonus(unseen).double() ** 2).mean()) - 1.0) < 0.1


def test_without_prior_the_untrained_bonus_is_zero():
    cfn = CFN((8,), 2, 0, prior=False)
    obs = torch.randn(50, 8)
    cfn.observe(obs)
    np.testing.assert_array_equal(cfn.bonus(obs).numpy(), np.zeros(50, dtype=np.float32))


def test_zero_coins_learn_only_the_decay_of_the_prior():
    # Appendix A.5.2: with labels {0}^d the network learns f = 0 on the states it trains on,
    # whatever their count: their bonus falls towards 0 while it starts near 1.
    cfn = CFN((4,), 2, 0, zero_coins=True, lr=1e-3, hidden=(64, 64), batch_size=32)
    obs = torch.randn(32, 4, generator=torch.Generator().manual_seed(0))
    cfn.observe(obs)
    assert bool((cfn.coins == 0).all())
    start = float(cfn.bonus(obs).mean())
    for _ in range(500):
        cfn.update()
    assert start > 0.7 and float(cfn.bonus(obs).mean()) < 0.25 * start


def test_priorities_follow_eq_3_5():
    # Eq. 3.5 through tabular.rules.cfn_priority: a new item enters with n_updates taken as 1;
    # after an update its priority uses the incremented n_updates (SGD with lr 0 keeps f fixed,
    # so the outputs before and after the step coincide).
    cfn = CFN((3,), 2, 0, hidden=(16,), optimizer=lambda p: torch.optim.SGD(p, lr=0.0))
    obs = torch.randn(10, 3)
    cfn.observe(obs)
    f = cfn.f(obs)
    expected = rules.cfn_priority(torch.ones(10), f, 0.5).double().numpy()
    np.testing.assert_allclose(cfn.priorities(), expected, rtol=1e-6)
    cfn.update(indices=[2, 2, 5])
    np.testing.assert_array_equal(cfn.n_updates, [0, 0, 2, 0, 0, 1, 0, 0, 0, 0])
    n = torch.tensor([1.0, 1.0, 2.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    expected = rules.cfn_priority(n, f, 0.5).double().numpy()
    np.testing.assert_allclose(cfn.priorities(), expected, rtol=1e-6)


def test_prioritized_sampling_draws_in_proportion_to_the_priorities():
    cfn = CFN((3,), 2, 0, hidden=(16,))
    cfn.observe(torch.randn(20, 3))
    p = cfn.priorities()
    draws = 200_000
    freq = np.bincount(cfn.sample_indices(draws), minlength=20) / draws
    prob = p / p.sum()
    assert np.all(np.abs(freq - prob) <= 5 * np.sqrt(prob * (1 - prob) / draws))


def test_unprioritized_sampling_is_uniform():
    cfn = CFN((3,), 2, 0, hidden=(16,), prioritized=False)
    cfn.observe(torch.randn(20, 3))
    assert cfn.tree is None
    draws = 200_000
    freq = np.bincount(cfn.sample_indices(draws), minlength=20) / draws
    assert np.all(np.abs(freq - 0.05) <= 5 * math.sqrt(0.05 * 0.95 / draws))


def test_cfn_buffer_is_fifo():
    cfn = CFN((1,), 1, 0, hidden=(4,), capacity=5)
    cfn.observe(torch.arange(3.0)[:, None])
    cfn.observe(torch.arange(3.0, 8.0)[:, None])  # wraps around: 0, 1, 2 are overwritten
    assert len(cfn) == 5
    assert sorted(cfn.states[:, 0].tolist()) == [3.0, 4.0, 5.0, 6.0, 7.0]
    cfn.observe(torch.arange(10.0, 17.0)[:, None])  # a batch larger than the buffer
    assert sorted(cfn.states[:, 0].tolist()) == [12.0, 13.0, 14.0, 15.0, 16.0]


def test_cfn_uses_a_small_cnn_for_images_when_asked():
    assert not any(isinstance(m, nn.Conv2d) for m in CFN((3, 12, 12), 2, 0).f_hat.modules())
    cfn = CFN((3, 12, 12), 2, 0, conv=True)
    assert any(isinstance(m, nn.Conv2d) for m in cfn.f_hat.modules())
    obs = torch.rand(6, 3, 12, 12)
    cfn.observe(obs)
    assert cfn.bonus(obs).shape == (6,)
    assert math.isfinite(cfn.update()["loss"])


def test_update_on_an_empty_buffer_returns_none():
    assert CFN((3,), 2, 0, hidden=(4,)).update() is None
    assert RND((3,), 2, 0, hidden=(4,)).update() is None


def test_cfn_update_rejects_indices_outside_the_buffer():
    cfn = CFN((3,), 2, 0, hidden=(4,))
    cfn.observe(torch.zeros(4, 3))
    with pytest.raises(ValueError, match=r"\[0, 4\)"):
        cfn.update(indices=[0, 4])


# --------------------------------------------------------------------------------------------
# RND
# --------------------------------------------------------------------------------------------


def test_rnd_bonus_is_lower_on_trained_states_than_on_novel_ones():
    rnd = RND((2,), 1, 0, lr=1e-3, hidden=(64, 64))
    g = torch.Generator().manual_seed(0)
    seen = 0.1 * torch.randn(256, 2, generator=g)
    rnd.observe(seen)
    for _ in range(300):
        rnd.update()
    novel = 0.1 * torch.randn(256, 2, generator=g) + 3.0
    assert float(rnd.bonus(novel).mean()) > 5 * float(rnd.bonus(seen).mean())


def test_rnd_normalises_and_clips_observations():
    rnd = RND((2,), 1, 0, hidden=(4,), obs_clip=5.0)
    obs = torch.tensor([[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]])
    rnd.observe(obs)
    z = rnd.normalize(obs)
    # the running moments carry baselines' pseudo-observation (weight 1e-4 at mean 0, var 1):
    # within 1e-3 of the sample moments here
    mean, std = obs.mean(0), obs.std(0, unbiased=False)
    np.testing.assert_allclose(z.numpy(), ((obs - mean) / std).numpy(), atol=1e-3)
    far = rnd.normalize(torch.tensor([[1e6, -1e6]]))
    np.testing.assert_array_equal(far.numpy(), [[5.0, -5.0]])


def test_rnd_squared_error_is_the_l2_bonus_squared_over_outputs():
    kw = {"hidden": (16,), "out_dim": 8}
    mse, l2 = RND((3,), 1, 0, squared=True, **kw), RND((3,), 1, 0, squared=False, **kw)
    obs = torch.randn(10, 3)
    for m in (mse, l2):
        m.observe(obs)
    np.testing.assert_allclose(mse.bonus(obs).numpy(), l2.bonus(obs).numpy() ** 2 / 8, rtol=1e-5)


def test_rnd_bonus_normalisation_divides_by_the_running_std():
    kw = {"hidden": (16,), "out_dim": 8}
    raw, norm = RND((3,), 1, 0, **kw), RND((3,), 1, 0, normalize_bonus=True, **kw)
    obs = torch.randn(30, 3)
    for m in (raw, norm):
        m.observe(obs)
        for _ in range(3):
            m.update()
    std = float(norm.bonus_stats.std())
    np.testing.assert_allclose(norm.bonus(obs).numpy(), raw.bonus(obs).numpy() / std, rtol=1e-5)


# --------------------------------------------------------------------------------------------
# counts
# --------------------------------------------------------------------------------------------


def test_exact_counts_equal_the_true_counts():
    rng = np.random.default_rng(0)
    s, a = rng.integers(0, 6, 300), rng.integers(0, 3, 300)
    module = ExactCounts((6,), 3)
    for lo in range(0, 300, 37):  # uneven batches
        module.observe(torch.eye(6)[s[lo : lo + 37]], torch.from_numpy(a[lo : lo + 37]))
    truth = np.zeros((6, 3), dtype=np.int64)
    np.add.at(truth, (s, a), 1)
    np.testing.assert_array_equal(module.counts.numpy(), truth)


def test_exact_count_bonus_is_inverse_sqrt_with_one_for_unvisited():
    module = ExactCounts((3,), 2)
    module.observe(torch.eye(3)[[0, 0, 0, 0, 1]], torch.tensor([0, 0, 0, 0, 1]))
    obs, acts = torch.eye(3)[[0, 1, 2, 0]], torch.tensor([0, 1, 0, 1])
    np.testing.assert_allclose(module.bonus(obs, acts).numpy(), [0.5, 1.0, 1.0, 1.0])
    # without actions: the state count N(s) = sum_a N(s, a)
    np.testing.assert_allclose(module.bonus(torch.eye(3)).numpy(), [0.5, 1.0, 1.0])


def test_count_bonus_reduces_to_mbie_eb_bonus_where_visited():
    module = ExactCounts((20,), 1)
    n = np.arange(1, 21)
    module.observe(torch.eye(20)[np.repeat(np.arange(20), n)], torch.zeros(n.sum(), dtype=int))
    np.testing.assert_allclose(
        module.bonus(torch.eye(20), torch.zeros(20, dtype=torch.int64)).double().numpy(),
        confidence.mbie_eb_bonus(n, 1.0),
        rtol=1e-6,
    )


def test_count_knownness_is_one_minus_opiq_optimism():
    # 1 - kappa = 1 / (N + 1)^M, OPIQ's C / (N + 1)^M with C = 1 (appendix C.4.5), M = 2.
    module = ExactCounts((4,), 1)
    n = np.array([0, 1, 2, 5])
    module.observe(torch.eye(4)[np.repeat(np.arange(4), n)], torch.zeros(n.sum(), dtype=int))
    kappa = module.knownness(torch.eye(4), torch.zeros(4, dtype=torch.int64)).double().numpy()
    np.testing.assert_allclose(1.0 - kappa, 1.0 / (n + 1.0) ** 2, rtol=1e-6)


def test_exact_counts_reject_observations_that_are_not_one_hot():
    module = ExactCounts((3,), 1)
    with pytest.raises(ValueError, match=r"obs\[1\] = \[0.5, 0.5, 0.0\] is not a one-hot"):
        module.observe(torch.tensor([[1.0, 0, 0], [0.5, 0.5, 0]]), torch.zeros(2, dtype=int))


def test_discretized_cells_are_floor_of_normalised_state_over_d0():
    module = DiscretizedCounts((2,), 3, d0=0.25, low=[-1.0, 0.0], high=[1.0, 4.0])
    obs = torch.tensor([[-1.0, 0.0], [-0.01, 1.99], [0.99, 3.99], [1.5, -1.0]])
    # normalised: (0, 0), (0.495, 0.4975), (0.995, 0.9975), (1.25, -0.25)
    expected = [[0, 0, 2], [1, 1, 0], [3, 3, 1], [5, -1, 2]]
    cells = module.cells(obs, torch.tensor([2, 0, 1, 2]))
    np.testing.assert_array_equal(cells.numpy(), expected)


def test_discretized_counts_are_collision_free_on_a_grid():
    # One point at the centre of every cell of a 3-d grid of 10^3 cells, every action: each
    # (cell, action) gets its own key with count 1.
    d0, n_a = 0.1, 3
    centres = np.stack(np.meshgrid(*[np.arange(10)] * 3, indexing="ij"), -1).reshape(-1, 3) + 0.5
    obs = torch.from_numpy(np.repeat(centres * d0, n_a, axis=0))
    acts = torch.arange(n_a).repeat(len(centres))
    module = DiscretizedCounts((3,), n_a, d0=d0, low=0.0, high=1.0)
    module.observe(obs, acts)
    assert len(module) == 1000 * n_a
    np.testing.assert_array_equal(module.count(obs, acts).numpy(), np.ones(3000))
    np.testing.assert_array_equal(module.count(obs).numpy(), np.full(3000, n_a))


def test_discretized_counts_pool_the_points_of_a_cell():
    module = DiscretizedCounts((2,), 2, d0=0.5, low=0.0, high=1.0)
    rng = np.random.default_rng(0)
    pts = rng.uniform(0.0, 0.5, (12, 2))  # all in cell (0, 0)
    module.observe(torch.from_numpy(pts), torch.zeros(12, dtype=torch.int64))
    q = torch.tensor([[0.1, 0.1], [0.7, 0.1]], dtype=torch.float64)
    np.testing.assert_array_equal(module.count(q, torch.zeros(2, dtype=int)).numpy(), [12, 0])
    np.testing.assert_allclose(module.bonus(q, torch.zeros(2, dtype=int)).numpy(), [12**-0.5, 1])


def test_discretized_action_scale_merges_close_actions_and_none_keeps_them_apart():
    obs = torch.zeros(4, 1)
    acts = torch.tensor([0, 1, 2, 3])
    exact = DiscretizedCounts((1,), 4, d0=0.5)
    # coordinate alpha * a / 3 with alpha = 1: 0, 1/3, 2/3, 1 -> cells 0, 0, 1, 2
    scaled = DiscretizedCounts((1,), 4, d0=0.5, action_scale=1.0)
    for m in (exact, scaled):
        m.observe(obs, acts)
    np.testing.assert_array_equal(exact.count(obs, acts).numpy(), [1, 1, 1, 1])
    np.testing.assert_array_equal(scaled.count(obs, acts).numpy(), [2, 2, 1, 1])


def test_adaptive_recount_equals_counting_everything_under_the_final_scale():
    rng = np.random.default_rng(4)
    batches = [rng.normal(0, 1 + i, (40, 2)) for i in range(4)]
    acts = [rng.integers(0, 2, 40) for _ in range(4)]
    streamed = DiscretizedCounts((2,), 2, d0=0.2, adaptive=True)
    for x, a in zip(batches, acts, strict=True):
        streamed.observe(torch.from_numpy(x), torch.from_numpy(a))
    streamed.rescale()
    at_once = DiscretizedCounts((2,), 2, d0=0.2, adaptive=True)
    at_once.observe(
        torch.from_numpy(np.concatenate(batches)), torch.from_numpy(np.concatenate(acts))
    )
    np.testing.assert_array_equal(streamed.scale, at_once.scale)
    assert streamed._sa == at_once._sa and streamed._s == at_once._s


def test_knownness_of_all_actions_matches_per_action_queries():
    module = DiscretizedCounts((2,), 3, d0=0.5)
    obs, acts = _batch(30, (2,), 3)
    module.observe(obs, acts)
    all_k = module.knownness_all(obs[:5])
    for a in range(3):
        np.testing.assert_array_equal(
            all_k[:, a].numpy(), module.knownness(obs[:5], torch.full((5,), a)).numpy()
        )


# --------------------------------------------------------------------------------------------
# knownness (thesis chapter 5)
# --------------------------------------------------------------------------------------------


def _stream(seed, n_batches=6, size=50, k=2, n_actions=3):
    rng = np.random.default_rng(seed)
    return [
        (
            torch.from_numpy(rng.uniform(-1, 1, (size, k))),
            torch.from_numpy(rng.integers(0, n_actions, size)),
        )
        for _ in range(n_batches)
    ]


@pytest.mark.parametrize("method", ["kdtree", "cdist"])
def test_knownness_matches_tabular_covering_set_with_fixed_bounds(method):
    module = Knownness((2,), 3, d0=0.3, eps=0.15, low=-1.0, high=[1.0, 3.0], method=method)
    reference = tk.CoveringSet(module.dim, 0.15, 0.3, scale=module.A)
    for obs, acts in _stream(0):
        module.observe(obs, acts)
        reference.observe(module.features(obs, acts))
    np.testing.assert_array_equal(module.points, reference.points)
    q_obs, q_acts = _stream(1, n_batches=1, size=200)[0]
    np.testing.assert_allclose(
        module.knownness(q_obs, q_acts).numpy(),
        reference.knownness(module.features(q_obs, q_acts)),
        rtol=1e-12,
    )


@pytest.mark.parametrize("method", ["kdtree", "cdist"])
def test_knownness_matches_tabular_covering_set_with_adaptive_scaling(method):
    # One action: the action feature is the constant 0, so CoveringSet's adaptive scale on it
    # (1 / delta) multiplies zero differences and both metrics agree on the state features.
    module = Knownness((2,), 1, d0=0.3, eps=0.05, adaptive=True, method=method)
    reference = tk.CoveringSet(module.dim, 0.05, 0.3, scale="adaptive")
    for i, (obs, acts) in enumerate(_stream(2, n_actions=1)):
        obs = obs * (1 + i)  # growing ranges: A shrinks
        module.observe(obs, acts)
        reference.observe(module.features(obs, acts))
        module.rescale()
        reference.rescale()
    np.testing.assert_array_equal(module.points, reference.points)
    np.testing.assert_array_equal(module.A[:2], reference.A[:2])
    q_obs, q_acts = _stream(3, n_batches=1, size=200, n_actions=1)[0]
    np.testing.assert_allclose(
        module.knownness(3 * q_obs, q_acts).numpy(),
        reference.knownness(module.features(3 * q_obs, q_acts)),
        rtol=1e-12,
    )


def test_covering_knownness_upper_bounds_the_exact_knownness():
    # Eq. 5.10: kappa_hat >= kappa (tabular.knownness.knownness on the whole history).
    module = Knownness((2,), 3, d0=0.2, eps=0.1, action_scale=0.5, action_encoding="onehot")
    history = []
    for obs, acts in _stream(4):
        module.observe(obs, acts)
        history.append(module.features(obs, acts))
    X = np.concatenate(history)
    assert len(module) < len(X)  # the covering set is a strict subset here
    q_obs, q_acts = _stream(5, n_batches=1, size=500)[0]
    exact = tk.knownness(module.features(q_obs, q_acts), X, 0.2)
    hat = module.knownness(q_obs, q_acts).numpy()
    assert np.all(hat >= exact - 1e-12)
    assert np.any(hat > exact + 1e-3)  # and the bound is not trivially tight


def test_kdtree_and_cdist_paths_agree_through_rebuilds():
    # Many small batches: the kd-tree is rebuilt several times and queried with a tail.
    a = Knownness((3,), 2, d0=0.2, eps=0.02, method="kdtree")
    b = Knownness((3,), 2, d0=0.2, eps=0.02, method="cdist", chunk=7)
    rng = np.random.default_rng(6)
    for _ in range(120):
        obs = torch.from_numpy(rng.uniform(0, 1, (8, 3)))
        acts = torch.from_numpy(rng.integers(0, 2, 8))
        a.observe(obs, acts)
        b.observe(obs, acts)
        q = torch.from_numpy(rng.uniform(0, 1, (5, 3))), torch.from_numpy(rng.integers(0, 2, 5))
        np.testing.assert_allclose(a.knownness(*q).numpy(), b.knownness(*q).numpy(), rtol=1e-12)
    np.testing.assert_array_equal(a.points, b.points)
    assert len(a) > 300


def test_knownness_is_zero_before_any_observation_and_one_on_observed_pairs():
    module = Knownness((2,), 3, d0=0.5, eps=0.1)
    obs, acts = _batch(10, (2,), 3)
    np.testing.assert_array_equal(module.knownness(obs, acts).numpy(), np.zeros(10))
    module.observe(obs, acts)
    np.testing.assert_array_equal(module.knownness(obs, acts).numpy(), np.ones(10))


def test_knownness_bonus_is_one_minus_knownness_and_needs_actions():
    module = Knownness((2,), 3, d0=0.5, eps=0.1)
    module.observe(*_batch(10, (2,), 3))
    obs, acts = _batch(8, (2,), 3, seed=1)
    np.testing.assert_allclose(
        module.bonus(obs, acts).numpy(), 1.0 - module.knownness(obs, acts).numpy()
    )
    with pytest.raises(ValueError, match="actions are required"):
        module.bonus(obs)


def test_onehot_actions_are_action_scale_apart():
    # Distinct one-hot actions are exactly alpha apart: kappa = 1 / (1 + (alpha / d0)^2).
    module = Knownness((2,), 4, d0=0.5, eps=0.0, action_scale=0.25, action_encoding="onehot")
    obs = torch.zeros(1, 2)
    module.observe(obs, torch.tensor([1]))
    kappa = module.knownness_all(obs)[0].double().numpy()
    np.testing.assert_allclose(kappa, [0.8, 1.0, 0.8, 0.8], rtol=1e-6)


def test_knownness_all_matches_per_action_queries_for_the_covering_set():
    module = Knownness((2,), 3, d0=0.3, eps=0.05)
    module.observe(*_batch(40, (2,), 3))
    obs = _batch(6, (2,), 3, seed=2)[0]
    all_k = module.knownness_all(obs)
    assert all_k.shape == (6, 3)
    for a in range(3):
        np.testing.assert_array_equal(
            all_k[:, a].numpy(), module.knownness(obs, torch.full((6,), a)).numpy()
        )


def test_eps_zero_keeps_every_distinct_point():
    module = Knownness((2,), 2, d0=0.3, eps=0.0)
    obs, acts = _batch(30, (2,), 2)
    module.observe(obs, acts)
    module.observe(obs, acts)  # repeats are within 0 of a stored point
    assert len(module) == 30
