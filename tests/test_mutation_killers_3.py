"""Tests written for the survivors of the third mutation runs (``benchmarks/mutation.py`` over
the rest of ``tabular/optimistic.py``, the reruns of ``simlemma/_bound_kernels.py`` and the
sites changed by the merge of issue 18): each fails for a one-node change that every other
test and the ledger let through. Expected values come from the formulas, never from copied
numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simlemma import bounds
from simlemma.sharp import l1_drift_sharp

# ---------------------------------------------------------------- no negative zero


@pytest.mark.parametrize("func", [bounds.l1_drift_from_overlap, l1_drift_sharp])
def test_the_l1_drift_after_zero_steps_is_a_positive_zero(func):
    """After ``t = 0`` steps the two chains have not drifted: the bound ``2 (1 - (1 -
    eps_t/2)^0)`` is ``0.0``, and it prints as ``0.0``, never ``-0.0`` (``-expm1(0)`` is
    ``-0.0``; the clip at ``t eps_t = +0.0`` must give the positive zero), for scalars and
    arrays alike."""
    for eps_t in (0.0, 0.3, 2.0):
        got = func(eps_t, 0)
        assert got == 0.0 and math.copysign(1.0, got) == 1.0, eps_t
        assert repr(got) == "0.0"
    eps_t = np.linspace(0.0, 2.0, 40)
    got = func(eps_t, np.zeros(40, dtype=np.int64))
    assert np.all(got == 0.0) and not np.any(np.signbit(got))
    # and for t > 0 the same array call gives the formula's value
    t = np.arange(40)
    want = np.array([2.0 * (1.0 - (1.0 - e / 2.0) ** k) for e, k in zip(eps_t, t, strict=True)])
    np.testing.assert_allclose(func(eps_t, t), want, rtol=1e-12, atol=1e-15)
    assert not np.any(np.signbit(func(eps_t, t)))


# ---------------------------------------------------------------- the optimistic walk's entries


def _greedy(p, v, eps_t, extra=None, *, pessimistic=False):
    """Eq. 6.1's greedy maximiser (or its pessimistic twin) of one row, written out: the
    receiving state is the extra state when its value is at least as good as every state's,
    else the best (worst) state of the highest index; the others give up to ``eps_t / 2``,
    worst (best) value first, lowest index first among equal values. Returns ``(q, q @ v)``."""
    p, v = np.asarray(p, float), np.asarray(v, float)
    s = -1.0 if pessimistic else 1.0
    vals = list(s * v)
    q = list(p)
    if extra is not None:
        vals.append(s * extra)
        q.append(0.0)
    best_inner = max(range(len(v)), key=lambda i: (vals[i], i))
    b = len(v) if extra is not None and vals[-1] >= vals[best_inner] else best_inner
    rem = eps_t / 2.0
    moved = 0.0
    for i in sorted(range(len(vals)), key=lambda i: (vals[i], i)):
        if i == b or rem <= 0.0:
            continue
        take = min(q[i], rem)
        q[i] -= take
        rem -= take
        moved += take
    q[b] += moved
    full = list(v) + ([extra] if extra is not None else [])
    return np.array(q), float(np.dot(q, full))


#: (v, v_min) with v_min <= min(v): the absorbing low state receives the mass; the second case
#: has min(v) < 0 (a v_min of 0 would not receive it), the first min(v) / 2 < v_min.
_V_MIN_CASES = [([1.0, 2.0, 3.0], 0.8), ([-1.0, 2.0, 3.0], -2.0), ([0.5, -0.25, 2.0], 4.0)]


@pytest.mark.parametrize("v, v_min", _V_MIN_CASES)
def test_pessimistic_transition_and_expectation_with_a_v_min_state(v, v_min):
    """``pessimistic_*(..., v_min=...)``: the absorbing state of value ``v_min`` receives the
    mass exactly when ``v_min <= min(v)`` (last case: it does not), and the value is the
    minimiser's ``q @ [v, v_min]``."""
    from tabular.optimistic import pessimistic_expectation, pessimistic_transition

    rng = np.random.default_rng(3)
    p_hat = rng.dirichlet(np.ones(3), 4)
    for eps_t in (0.2, 0.9, 2.0):
        want = [_greedy(row, v, eps_t, v_min, pessimistic=True) for row in p_hat]
        q = pessimistic_transition(p_hat, v, eps_t, v_min=v_min)
        np.testing.assert_allclose(q, [w[0] for w in want], atol=1e-12)
        val = pessimistic_expectation(p_hat, v, eps_t, v_min=v_min)
        np.testing.assert_allclose(val, [w[1] for w in want], rtol=1e-12, atol=1e-12)
    gets_mass = v_min <= min(v)
    assert (q[:, -1] > 0).all() == gets_mass and (q[:, -1] == 0).all() != gets_mass


@pytest.mark.parametrize("use_numba", [True, False])
@pytest.mark.parametrize("sign, extra", [(1.0, None), (1.0, 3.0), (1.0, 0.5), (-1.0, None),
                                         (-1.0, -2.0), (-1.0, 0.25)])  # fmt: skip
def test_the_trusted_row_functions_equal_the_public_ones(sign, extra, use_numba):
    """``expectation_rows`` and ``transition_rows`` (the fixed-point loops' unchecked entries)
    equal the public functions on the same rows: ``sign = -1`` is the pessimistic twin, and
    ``v_extra`` is then ``v_min`` itself (the functions negate it with ``v``), for dense and
    CSR rows and both implementations. The extra values are chosen on both sides of the row
    values, so a negated, inverted or dropped ``v_extra`` moves the mass elsewhere."""
    import scipy.sparse as sp

    from tabular import optimistic as O

    rng = np.random.default_rng(11)
    p = rng.dirichlet(np.full(5, 0.7), 6)
    p[0, 1:3] = 0.0
    p[0] /= p[0].sum()
    v = rng.random(5)
    half = np.array([0.0, 0.05, 0.2, 0.4, 0.7, 1.0])
    if sign == 1.0:
        e_pub = O.optimistic_expectation(p, v, 2.0 * half, v_max=extra)
        t_pub = O.optimistic_transition(p, v, 2.0 * half, v_max=extra)
    else:
        e_pub = O.pessimistic_expectation(p, v, 2.0 * half, v_min=extra)
        t_pub = O.pessimistic_transition(p, v, 2.0 * half, v_min=extra)
    want = [_greedy(p[n], v, 2.0 * half[n], extra, pessimistic=sign < 0) for n in range(6)]
    np.testing.assert_allclose(t_pub, [w[0] for w in want], atol=1e-12)
    np.testing.assert_allclose(e_pub, [w[1] for w in want], rtol=1e-12, atol=1e-12)
    for rows in (p, sp.csr_matrix(p)):
        got = O.expectation_rows(rows, v, half, extra, sign=sign, use_numba=use_numba)
        np.testing.assert_allclose(got, e_pub, rtol=1e-12, atol=1e-12)
    got_t = O.transition_rows(p, v, half, extra, sign=sign, use_numba=use_numba)
    np.testing.assert_allclose(got_t, t_pub, atol=1e-12)


def test_mbie_expectation_broadcasts_values_with_more_leading_axes_than_p():
    """Eq. 6.1 with ``p (S,)`` and one value vector per row, ``v (2, S)``: a ``(2,)`` result,
    row ``k`` the optimistic expectation of ``p`` under ``v[k]``, on the compiled path as on the
    array-API one (and likewise with a per-row radius)."""
    from tabular import rules

    rng = np.random.default_rng(5)
    p = rng.dirichlet(np.ones(4))
    v = rng.random((2, 4))
    for eps_t in (0.3, np.array([0.3, 1.1])):
        e = np.broadcast_to(eps_t, (2,))
        want = [_greedy(p, v[k], float(e[k]))[1] for k in range(2)]
        got = rules.mbie_expectation(p, v, eps_t)
        assert np.shape(got) == (2,)
        np.testing.assert_allclose(got, want, rtol=1e-12)
        got_w = rules.mbie_expectation(p, v, eps_t, v_max=2.0)
        want_w = [_greedy(p, v[k], float(e[k]), 2.0)[1] for k in range(2)]
        np.testing.assert_allclose(got_w, want_w, rtol=1e-12)


# ---------------------------------------------------------------- the LP oracles by name


@pytest.mark.parametrize("method, other", [("highs", "solve_cvxpy"), ("cvxpy", "solve_highs")])
def test_each_lp_method_solves_with_the_solver_it_names(method, other, monkeypatch):
    """``method="highs"`` solves with HiGHS and ``method="cvxpy"`` with cvxpy (the two are
    independent oracles of the greedy rule), for the transition and the expectation: with the
    other solver made to fail, each still returns the greedy rule's answer."""
    from tabular import optimistic as O

    def fail(*args, **kwargs):
        raise AssertionError(f"{other} called for method={method!r}")

    monkeypatch.setattr(O, other, fail)
    p_hat = np.array([[0.5, 0.3, 0.2], [0.1, 0.1, 0.8]])
    v = np.array([0.0, 1.0, 2.0])
    want = [_greedy(row, v, 0.4) for row in p_hat]
    q = O.optimistic_transition(p_hat, v, 0.4, method=method)
    np.testing.assert_allclose(q, [w[0] for w in want], atol=1e-6)
    val = O.optimistic_expectation(p_hat, v, 0.4, method=method)
    np.testing.assert_allclose(val, [w[1] for w in want], atol=1e-6)


# ---------------------------------------------------------------- the public docstrings


@pytest.mark.parametrize(
    "name",
    [
        "optimistic_transition",
        "pessimistic_transition",
        "optimistic_expectation",
        "pessimistic_expectation",
    ],
)
def test_the_public_docstrings_carry_the_shared_parameters_section(name):
    """The four public functions share one ``Parameters`` section (``p_hat``, ``v``, ``eps_t``,
    ``method``), spliced into each docstring; numpydoc needs a blank line before the section
    header and the function's own parameter right after the shared ones. The docstring's
    example runs and prints what it shows."""
    import doctest
    import inspect

    from tabular import optimistic as O

    func = getattr(O, name)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    for test in doctest.DocTestFinder().find(func, name, globs=vars(O).copy()):
        runner.run(test)
    assert runner.summarize(verbose=False) == doctest.TestResults(0, 1)
    doc = inspect.cleandoc(func.__doc__)
    assert "{shapes}" not in doc
    assert "\n\nParameters\n----------\np_hat : " in doc
    params = doc.split("\n\nParameters\n----------\n", 1)[1].split("\n\nReturns\n", 1)[0]
    names = [line.split(" : ")[0] for line in params.splitlines()
             if line and not line.startswith(" ")]  # fmt: skip
    extra = "v_max" if name.startswith("optimistic") else "v_min"
    assert names == ["p_hat", "v", "eps_t", "method", extra]


def test_mbie_expectation_without_numba_uses_the_numpy_walk(monkeypatch):
    """With the compiled kernels unavailable (numba missing, or ``SIMLEMMA_NO_NUMBA=1``),
    ``mbie_expectation`` of float64 numpy input takes the numpy walk of the same rule: Eq. 6.1's
    value, row by row, with and without ``v_max``."""
    from tabular import optimistic as O
    from tabular import rules

    monkeypatch.setattr(O, "_KERNELS_TRIED", True)
    monkeypatch.setattr(O, "_KERNELS", None)
    rng = np.random.default_rng(8)
    p = rng.dirichlet(np.ones(5), 3)
    v = rng.random(5)
    eps_t = np.array([0.1, 0.6, 2.0])
    for v_max in (None, 1.5):
        want = [_greedy(p[n], v, float(eps_t[n]), v_max)[1] for n in range(3)]
        np.testing.assert_allclose(rules.mbie_expectation(p, v, eps_t, v_max), want,
                                   rtol=1e-12)  # fmt: skip


# ---------------------------------------------------------------- rules: mixed precisions


@pytest.mark.parametrize("backend", ["numpy", "torch"])
def test_expected_value_promotes_mixed_precisions_for_a_shared_value_vector(backend):
    """Eq. 6.2's ``p @ v`` with ``p`` in float32 and ``v (S,)`` in float64 (or the other way
    round): the product of the promoted arrays, float64, as numpy's type promotion gives it,
    on every backend (torch's matrix product does not promote by itself)."""
    from tabular import rules

    rng = np.random.default_rng(2)
    p32 = rng.dirichlet(np.ones(4), 3).astype(np.float32)
    v64 = rng.random(4)
    want = p32.astype(np.float64) @ v64
    if backend == "torch":
        torch = pytest.importorskip("torch")
        conv = torch.from_numpy
    else:

        def conv(a):
            return a

    for p, v in ((p32, v64), (p32.astype(np.float64), v64.astype(np.float32))):
        got = rules.expected_value(conv(p), conv(v))
        got = np.asarray(got)
        assert got.dtype == np.float64
        exact = np.asarray(p, np.float64) @ np.asarray(v, np.float64)
        np.testing.assert_allclose(got, exact, rtol=1e-12)
    np.testing.assert_allclose(np.asarray(rules.expected_value(conv(p32), conv(v64))), want,
                               rtol=1e-12)  # fmt: skip


def test_vmi_weight_of_python_numbers_is_clipped_to_the_unit_interval():
    """Eq. 6.5's ``lambda = clip(kappa / (gamma V_MAX) * B, 0, 1)`` for Python numbers (the
    scalar path): inside the interval the weight itself, below it 0, above it 1, each a float
    equal to the numpy evaluation of the same formula."""
    from tabular import rules

    gamma, v_max = 0.9, 10.0
    for kappa, bonus in ((0.5, 0.3), (2.0, 0.01), (-1.0, 0.5), (9.0, 2.0), (0.0, 0.7)):
        raw = kappa / (gamma * v_max) * bonus
        want = min(max(raw, 0.0), 1.0)
        got = rules.vmi_weight(kappa, bonus, gamma, v_max)
        assert isinstance(got, float) and got == pytest.approx(want, rel=1e-15, abs=0.0)
        arr = rules.vmi_weight(np.float64(kappa), np.array([bonus]), gamma, v_max)
        assert float(arr[0]) == pytest.approx(want, rel=1e-15, abs=0.0)
    assert 0.0 < rules.vmi_weight(0.5, 0.3, gamma, v_max) < 1.0


# ---------------------------------------------------------------- deep targets: the domain


def test_an_undiscounted_target_is_accepted_and_is_the_plain_sum():
    """``gamma`` in ``[0, 1]`` includes its upper end: with ``gamma = 1`` the plain target is
    ``r + (1 - terminated) max_a' Q(s', a')`` (Eq. 2.5 undiscounted), and BBE adds the bonus."""
    torch = pytest.importorskip("torch")
    from deep import targets

    r = torch.tensor([1.0, 0.0, 0.5], dtype=torch.float64)
    term = torch.tensor([0.0, 1.0, 0.0], dtype=torch.float64)
    q = torch.tensor([[1.0, 2.0], [3.0, 0.5], [0.25, 0.75]], dtype=torch.float64)
    want = r.numpy() + (1.0 - term.numpy()) * q.numpy().max(axis=1)
    y = targets.target("plain", r, term, q, 1.0)
    np.testing.assert_allclose(y.numpy(), want, rtol=1e-15)
    bonus = torch.tensor([0.5, 1.0, 0.0], dtype=torch.float64)
    y = targets.target("bbe", r, term, q, 1.0, bonus=bonus, scale=0.5)
    np.testing.assert_allclose(y.numpy(), want + 0.5 * bonus.numpy(), rtol=1e-15)


class _Walk:
    """A one-hot walk of 4 states and 2 actions (``s' = min(s + a, 3)``), rewards by pair,
    termination at the last state, truncation after 6 steps."""

    S, A = 4, 2

    def __init__(self):
        import gymnasium

        self.action_space = gymnasium.spaces.Discrete(self.A)
        self.observation_space = gymnasium.spaces.Box(0.0, 1.0, (self.S,), np.float32)
        self.s = self.t = 0

    def reset(self, seed=None, options=None):
        self.s = self.t = 0
        return np.eye(self.S, dtype=np.float32)[self.s], {}

    def step(self, action):
        reward = 0.2 * (self.s + 1) * (int(action) + 1)
        self.s, self.t = min(self.s + int(action), self.S - 1), self.t + 1
        obs = np.eye(self.S, dtype=np.float32)[self.s]
        return obs, reward, self.s == self.S - 1, self.t >= 6, {}


def test_prioritized_replay_gets_the_sampled_slots_and_their_td_errors(monkeypatch):
    """With prioritized replay, after each training step the loop gives the replay buffer the
    slots of the batch it sampled and, for each, the absolute TD error ``|Q(s, a) - y|`` of the
    loss it just took (Schaul et al. 2016's proportional priorities)."""
    torch = pytest.importorskip("torch")
    from deep import dqn, envs
    from deep.dqn import DQNConfig

    monkeypatch.setitem(envs.ENVIRONMENTS, "walk-4", _Walk)
    seen = {"batch": None, "pair": None, "updates": 0}

    class Replay(dqn.Replay):
        def sample(self, batch_size):
            seen["batch"] = super().sample(batch_size)
            return seen["batch"]

        def update_priorities(self, indices, priorities):
            np.testing.assert_array_equal(indices, seen["batch"].indices)
            q_sa, y = seen["pair"]
            np.testing.assert_allclose(priorities, (q_sa - y).abs().numpy(), rtol=1e-6)
            seen["updates"] += 1
            return super().update_priorities(indices, priorities)

    class Loss(torch.nn.SmoothL1Loss):
        def forward(self, a, b):
            seen["pair"] = (a.detach().clone(), b.detach().clone())
            return super().forward(a, b)

    monkeypatch.setattr(dqn, "Replay", Replay)
    monkeypatch.setattr(torch.nn, "SmoothL1Loss", Loss)
    c = DQNConfig(env="walk-4", env_kwargs={}, rule="plain", novelty=None, gamma=0.9,
                  v_max=5.0, steps=30, learning_starts=10, batch_size=8, hidden=(8,),
                  train_every=1, target_every=10, eps_start=1.0, eps_end=0.1, eps_decay=20,
                  lr=1e-2, seed=4, prioritized=True)  # fmt: skip
    dqn.train(c)
    assert seen["updates"] == c.steps - c.learning_starts


# ---------------------------------------------------------------- the fitted-Q experiment


def _fq_config():
    return {"id": "k3-doie", "env": "combolock", "env_kwargs": {"n": 3}, "rule": "doie",
            "kappa": 0.0, "m": 1.5, "seed": 1, "gamma": 0.9, "n_max": 3, "hidden": [8],
            "iterations": 2, "steps": 2, "lr": 3e-3}  # fmt: skip


def test_the_fitted_q_dataset_is_the_environments_transitions_from_each_pair(monkeypatch):
    """``collect`` puts the environment in state ``s[i]``, takes ``a[i]`` and stores what the
    environment returned: the next state ``s_next[i]`` and the reward divided by ``r_max``;
    a pure function of the config, so it reads no entry of its output arrays before writing
    it (their allocations are filled with a valid but wrong state, and NaN, here)."""
    pytest.importorskip("torch")
    from deep import envs
    from deep.validate import fitted_q as fq

    class Poisoned:  # numpy, with np.empty returning filled arrays
        def __getattr__(self, name):
            return getattr(np, name)

        @staticmethod
        def empty(shape, dtype=float):
            fill = np.nan if np.issubdtype(np.dtype(dtype), np.floating) else 2
            return np.full(shape, fill, dtype=dtype)

    monkeypatch.setattr(fq, "np", Poisoned())
    calls = []
    real = envs.make_env

    class Spy:
        def __init__(self, env):
            self.env, self.state = env, None

        def __getattr__(self, name):
            return getattr(self.env, name)

        def reset(self, *, seed=None, options=None):
            if options is not None:
                self.state = options["state"]
            return self.env.reset(seed=seed, options=options)

        def step(self, action):
            out = self.env.step(action)
            calls.append((self.state, int(action), float(out[1]), out[4]["state"]))
            return out

    monkeypatch.setattr(envs, "make_env", lambda name, **kw: Spy(real(name, **kw)))
    data = fq.collect(_fq_config())
    assert len(calls) == len(data.s) > 0
    s, a, r, s2 = (np.array(x) for x in zip(*calls, strict=True))
    np.testing.assert_array_equal(s, data.s)
    np.testing.assert_array_equal(a, data.a)
    np.testing.assert_array_equal(s2, data.s_next)
    np.testing.assert_allclose(r / data.r_max, data.r, rtol=1e-15)


def test_the_fitted_q_novelty_tables_count_the_sampled_pairs():
    """The frozen counts module of the fitted-Q experiment has observed each pair ``(s, a)``
    ``n(s, a)`` times: bonus ``1 / sqrt(n)`` and knownness ``1 - (n + 1)^-m`` (Eq. 5.5)."""
    pytest.importorskip("torch")
    from deep.validate import fitted_q as fq

    c = _fq_config()
    data = fq.collect(c)
    assert not np.all(data.n == data.n.flat[0])  # counts that differ by pair
    B, K = fq._tables(fq._novelty(data, c["m"]), data.n_states, data.n_actions)
    np.testing.assert_allclose(B, 1.0 / np.sqrt(data.n), rtol=1e-6)
    np.testing.assert_allclose(K, 1.0 - (data.n + 1.0) ** (-c["m"]), rtol=1e-6)


def test_fitted_q_trains_the_online_net_and_measures_the_regression_per_pair():
    """One FQI round (module docstring of ``deep.validate.fitted_q``): with no gradient step the
    network is its seeded initialisation, and the round's regression error is ``max_(s, a)
    |Q(s, a) - mean of the targets of (s, a)| / V_MAX`` with the plain target ``r + gamma
    max_a' Q(s', a')`` averaged over each pair's own samples; with steps, Adam moves the
    online network (the one whose table is returned)."""
    torch = pytest.importorskip("torch")
    from deep.nets import q_network
    from deep.validate import fitted_q as fq

    c = dict(_fq_config(), rule="plain", iterations=1, steps=0)
    data = fq.collect(c)
    S, A, gamma = data.n_states, data.n_actions, c["gamma"]
    v_max = 1.0 / (1.0 - gamma)
    nov = fq._novelty(data, 2.0)
    torch.manual_seed(fq._seeds(c["seed"])[1])
    net = fq.ScaledQ(q_network((S,), A, tuple(c["hidden"])), v_max)
    with torch.no_grad():
        table0 = net(torch.eye(S)).double().numpy()
    fit = fq.fitted_q_iteration(c, data, nov, np.zeros((S, A)), v_max)
    np.testing.assert_allclose(fit["q"], table0, rtol=1e-6)
    y = data.r + gamma * table0.max(axis=1)[data.s_next]
    pair = data.s * A + data.a
    y_mean = (np.bincount(pair, weights=y, minlength=S * A) / data.n.ravel()).reshape(S, A)
    want = float(np.max(np.abs(table0 - y_mean))) / v_max
    assert fit["regression"][0] == pytest.approx(want, rel=1e-5)
    trained = fq.fitted_q_iteration(dict(c, steps=5), data, nov, np.zeros((S, A)), v_max)
    assert np.max(np.abs(trained["q"] - table0)) > 1e-4
