"""Tests written for the survivors of the mutation harness (``benchmarks/mutation.py``): each
one fails for a one-node change of a formula that every other test and the ledger let
through. Expected values are computed from the thesis's formulas, never copied."""

from __future__ import annotations

import numpy as np
import pytest

from simlemma import bounds


def test_vmi_lambda_uses_the_scalar_discount_even_at_terminal_transitions():
    """Eq. 6.5: ``lambda = kappa / (gamma V_MAX)`` with the scalar ``gamma``, not the per-sample
    ``gamma (1 - terminated)``: at a terminal transition the weight stays finite, and with a
    zero bonus (or ``kappa = 0``) the target is the reward exactly, in both terminal variants
    (Eq. 6.3's ``r + gamma w V_MAX``, and ``r`` without terminal optimism)."""
    torch = pytest.importorskip("torch")
    from deep import targets

    r = torch.tensor([0.5, 0.25, 1.0, 0.0])
    term = torch.tensor([1.0, 1.0, 0.0, 1.0])
    q_next = torch.tensor([[1.0, 3.0], [2.0, 0.5], [4.0, 1.0], [0.0, 0.0]])
    bonus = torch.tensor([0.0, 0.3, 0.2, 0.0])
    alive = 1 - term.numpy()
    for kappa in (0.0, 0.7):
        w = np.clip(kappa / (0.9 * 10.0) * bonus.numpy(), 0.0, 1.0)
        v = q_next.max(1).values.numpy()
        for variant, expected in (
            ("eq-6.3", r.numpy() + 0.9 * (w * 10.0 + (1 - w) * alive * v)),
            ("no-optimism", r.numpy() + 0.9 * alive * (w * 10.0 + (1 - w) * v)),
        ):
            y = targets.target("vmi", r, term, q_next, 0.9, bonus=bonus, scale=kappa,
                               v_max=10.0, vmi_terminal=variant)  # fmt: skip
            assert torch.isfinite(y).all()
            np.testing.assert_allclose(y.numpy(), expected, rtol=1e-6)


# ---------------------------------------------------------------- tabular fixed points


def _mdp(seed: int, S: int = 5, A: int = 3, gamma: float = 0.9):
    import tabular

    rng = np.random.default_rng(seed)
    return tabular.MDP(rng.dirichlet(np.full(S, 0.5), (S, A)), rng.random((S, A)), gamma)


def _fixed_point(backup, S: int, sweeps: int = 2000) -> np.ndarray:
    """``Q`` after iterating ``V <- max_a backup(V)`` from 0 (a gamma-contraction)."""
    v = np.zeros(S)
    for _ in range(sweeps):
        q = backup(v)
        v = q.max(axis=1)
    return q


def test_vmi_without_a_weight_uses_eq_6_3s_weight_eps_t_over_two():
    """Eq. 6.3: without an explicit weight, VMI interpolates towards V_MAX with weight
    ``eps_t / 2`` (the total-variation radius)."""
    from tabular.backups import optimistic_value_iteration, vmi_backup

    m = _mdp(0)
    v_max, eps_t = 1.0 / (1.0 - m.gamma), np.linspace(0.1, 0.6, m.R.size).reshape(m.R.shape)
    got = optimistic_value_iteration(m, method="vmi", eps_t=eps_t, v_max=v_max)
    want = _fixed_point(lambda v: vmi_backup(m.R, m.P, v, m.gamma, eps_t / 2, v_max), 5)
    np.testing.assert_allclose(got.q, want, rtol=0, atol=1e-8)
    empirical = optimistic_value_iteration(m, method="empirical")
    assert np.abs(got.q - empirical.q).max() > 0.1  # the weight matters here


def test_distributional_mbie_adds_the_reward_radius():
    """App. D.1 with MBIE's reward optimism: the targets are shifted by ``eps_r`` (Eq. 6.1's
    ``R + eps_r``) before the lowest ``eps_t / 2`` of their mass moves to V_MAX."""
    from tabular.backups import distributional_mbie_backup, optimistic_value_iteration

    m = _mdp(1)
    v_max, eps_t, eps_r = 1.0 / (1.0 - m.gamma), 0.3, np.full(m.R.shape, 0.05)
    eps_r[0, 0] = 0.2
    got = optimistic_value_iteration(m, method="distributional-mbie", eps_t=eps_t, eps_r=eps_r,
                                     v_max=v_max)  # fmt: skip
    want = _fixed_point(
        lambda v: distributional_mbie_backup(m.R + eps_r, m.P, v, m.gamma, eps_t, v_max), 5
    )
    np.testing.assert_allclose(got.q, want, rtol=0, atol=1e-8)


def test_clipped_distributional_mbie_caps_each_backup_at_v_max():
    """Chapter 6, footnote 3: with ``clip=True`` every bootstrapped value is ``min(Q, V_MAX)``;
    here ``V_MAX`` is below the unclipped values, so the clip binds."""
    from tabular.backups import distributional_mbie_backup, optimistic_value_iteration

    m = _mdp(2)
    v_max, eps_t = 4.0, 0.2
    got = optimistic_value_iteration(m, method="distributional-mbie", eps_t=eps_t, v_max=v_max,
                                     clip=True)  # fmt: skip
    want = _fixed_point(lambda v: np.minimum(
        distributional_mbie_backup(m.R, m.P, v, m.gamma, eps_t, v_max), v_max), 5)  # fmt: skip
    np.testing.assert_allclose(got.q, want, rtol=0, atol=1e-8)
    unclipped = optimistic_value_iteration(m, method="distributional-mbie", eps_t=eps_t,
                                           v_max=v_max)  # fmt: skip
    assert unclipped.q.max() > v_max >= got.q.max()


# ---------------------------------------------------------------- tabular.rules: array in, out


def test_expected_value_is_row_by_row_for_per_row_values_of_any_shape():
    """Eq. 6.2's ``sum_s' p(s') V(s')`` per row, also when the per-row values happen to form a
    square matrix (a matrix product would mix the rows)."""
    from tabular import rules

    rng = np.random.default_rng(0)
    for shape in ((3, 3), (4, 3), (2, 3, 3)):
        p = rng.dirichlet(np.ones(shape[-1]), shape[:-1])
        v = rng.random(shape)
        np.testing.assert_allclose(rules.expected_value(p, v), (p * v).sum(-1), rtol=1e-12)


def test_vmi_weight_returns_the_array_type_of_kappa():
    """Eq. 6.5's weight ``clip(kappa B / (gamma V_MAX), 0, 1)`` with an array of bonus scales
    and a scalar bonus: the result is an array of kappa's namespace."""
    from tabular import rules

    torch = pytest.importorskip("torch")
    kappa = np.array([0.1, 2.0, 50.0])
    want = np.clip(kappa * 0.5 / (0.9 * 10.0), 0.0, 1.0)
    for make, kind in ((np.asarray, np.ndarray), (torch.asarray, torch.Tensor)):
        w = rules.vmi_weight(make(kappa), 0.5, 0.9, 10.0)
        assert isinstance(w, kind), type(w)
        np.testing.assert_allclose(np.asarray(w), want, rtol=1e-12)


def test_mbie_expectation_keeps_float32_numpy_input_in_float32():
    """Array type (and dtype) in equals array type out: float32 numpy input takes the array-API
    path and returns float32 with Eq. 6.1's value; float64 input takes the compiled path."""
    from tabular import optimistic, rules

    rng = np.random.default_rng(1)
    p = rng.dirichlet(np.ones(6), 4)
    v = rng.random(6) * 3
    want = optimistic.optimistic_expectation(p, v, 0.4)
    for eps in (0.4, np.float32(0.4), np.asarray(0.4, np.float32)):  # a Python float too
        out32 = rules.mbie_expectation(p.astype(np.float32), v.astype(np.float32), eps)
        assert isinstance(out32, np.ndarray) and out32.dtype == np.float32, type(eps)
        np.testing.assert_allclose(out32, want, rtol=1e-5)
    out64 = rules.mbie_expectation(p, v, 0.4)
    assert out64.dtype == np.float64
    np.testing.assert_allclose(out64, want, rtol=1e-12)


def test_the_residual_and_the_certified_bound_are_reported_in_their_places():
    """The result's ``residual`` is ``||T V - V||_inf`` of the returned ``V`` (``T V`` read off
    the returned ``Q``), and ``error_bound`` the certified bound on ``||V - V*||_inf``, at most
    ``residual / (1 - gamma)`` (the contraction bound) and at most ``tol``."""
    from tabular.backups import optimistic_value_iteration

    m = _mdp(3, gamma=0.9)
    for method, kw in (("empirical", {}), ("mbie-eb", {"bonus": 0.1})):
        res = optimistic_value_iteration(m, method=method, tol=1e-6, **kw)
        residual = float(np.abs(res.q.max(axis=1) - res.v).max())
        assert res.residual == pytest.approx(residual, rel=1e-9, abs=1e-15)
        assert 0 < res.error_bound <= res.residual / (1 - m.gamma) * (1 + 1e-12)
        assert res.error_bound <= 1e-6


def test_trusted_sparse_rows_take_the_halved_radius_as_given():
    """``expectation_rows`` (the package's trusted loop entry) receives ``half = eps_t / 2``
    and gives Eq. 6.1's optimistic expectation on sparse rows as on dense ones."""
    import scipy.sparse as sp

    from tabular import optimistic

    rng = np.random.default_rng(4)
    p = rng.dirichlet(np.full(7, 0.4), 6)
    p[p < 0.08] = 0.0
    p /= p.sum(-1, keepdims=True)
    v = rng.random(7) * 5
    eps = rng.uniform(0.05, 1.5, 6)
    want = optimistic.optimistic_expectation(p, v, eps)
    for use_numba in (True, False):
        got = optimistic.expectation_rows(sp.csr_matrix(p), v, eps / 2, use_numba=use_numba)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
        dense = optimistic.expectation_rows(p, v, eps / 2, use_numba=use_numba)
        np.testing.assert_allclose(dense, want, rtol=1e-12, atol=1e-12)


def test_any_scipy_sparse_format_is_accepted_and_checked_as_csr():
    """A COO (or CSC) ``p_hat`` is converted to CSR before its rows are checked; the result
    is Eq. 6.1's, as for the dense rows."""
    import scipy.sparse as sp

    from tabular import optimistic

    rng = np.random.default_rng(5)
    p = rng.dirichlet(np.full(5, 0.4), 4)
    p[p < 0.1] = 0.0
    p /= p.sum(-1, keepdims=True)
    v = rng.random(5)
    want = optimistic.optimistic_expectation(p, v, 0.5)
    for fmt in (sp.coo_matrix, sp.csc_matrix, sp.coo_array):
        for method in ("sort", "sort-numpy", "highs"):  # the compiled path checks rows later
            got = optimistic.optimistic_expectation(fmt(p), v, 0.5, method=method)
            np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)
        t = optimistic.optimistic_transition(fmt(p), v, 0.5)
        np.testing.assert_allclose(t.toarray() @ v, want, rtol=1e-12, atol=1e-12)
        bad = np.array([[0.5, 0.5, 0.0], [1.2, -0.2, 0.0]])  # refused by name, as CSR rows
        for method in ("sort", "sort-numpy"):
            with pytest.raises(ValueError, match=r"p_hat\[1, 1\] = -0.2 is negative"):
                optimistic.optimistic_expectation(fmt(bad), np.arange(3.0), 0.1, method=method)


@pytest.mark.parametrize("v_min", [None, -1.0])
def test_pessimistic_sparse_rows_equal_the_dense_ones(v_min):
    """The pessimistic expectation is ``-max_q q @ (-v)`` (Eq. 6.1 with the sign flipped, a
    ``v_min`` state in place of V_MAX's): on CSR rows, through the compiled sparse kernel, it
    equals the dense rows' value."""
    import scipy.sparse as sp

    from tabular import optimistic

    rng = np.random.default_rng(6)
    p = rng.dirichlet(np.full(6, 0.4), 5)
    p[p < 0.08] = 0.0
    p /= p.sum(-1, keepdims=True)
    v = rng.random(6) * 4
    eps = rng.uniform(0.1, 1.5, 5)
    want = optimistic.pessimistic_expectation(p, v, eps, v_min=v_min, method="sort-numpy")
    for method in ("sort", "sort-numpy"):
        got = optimistic.pessimistic_expectation(sp.csr_matrix(p), v, eps, v_min=v_min,
                                                 method=method)  # fmt: skip
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    assert np.all(want <= p @ v + 1e-12)  # pessimism lowers the value


def test_a_v_max_tied_with_the_best_value_takes_the_mass_for_per_row_values_too():
    """With ``v_max`` equal to a row's best value the moved mass goes to the absorbing V_MAX
    state (the column after the last), for per-row values as for shared ones."""
    from tabular import optimistic

    rng = np.random.default_rng(7)
    p = rng.dirichlet(np.ones(4), 3)
    v = np.array([0.5, 2.0, 1.0, 1.5])
    shared = optimistic.optimistic_transition(p, v, 0.6, v_max=2.0)
    rows = optimistic.optimistic_transition(p, np.tile(v, (3, 1)), 0.6, v_max=2.0)
    np.testing.assert_allclose(rows, shared, rtol=0, atol=1e-15)
    np.testing.assert_allclose(shared[:, -1], 0.3, rtol=0, atol=1e-15)  # eps_t / 2 moved


def test_values_with_more_leading_axes_than_p_hat_broadcast_against_it():
    """``p_hat (S,)`` against per-row values ``v (N, S)``: the leading shape is the broadcast
    of both (and of ``eps_t``), each row's Eq. 6.1 value."""
    from tabular import optimistic

    p = np.array([0.2, 0.3, 0.5])
    v = np.array([[1.0, 2.0, 3.0], [3.0, 1.0, 0.0], [0.5, 0.5, 2.0]])
    got = optimistic.optimistic_expectation(p, v, 0.4)
    want = [optimistic.optimistic_expectation(p, row, 0.4) for row in v]
    assert got.shape == (3,)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    t = optimistic.optimistic_transition(p, v, 0.4)
    assert t.shape == (3, 3)
    np.testing.assert_allclose((t * v).sum(-1), want, rtol=1e-12)


# ---------------------------------------------------------------- simlemma.bounds: broadcasting

#: Two valid values of each positional argument, by family (rewards in [0, r_max]).
_FAMILY_ARGS = {
    "discounted": [(0.9, 0.5), (0.2, 0.6), (0.1, 0.3), (1.0, 2.0)],
    "v_max": [(0.9, 0.5), (0.2, 0.6), (0.1, 0.3), (10.0, 4.0)],
    "finite-horizon": [(7, 3), (0.2, 0.6), (0.1, 0.3), (1.0, 2.0)],
    "options": [(0.9, 0.8), (0.05, 0.1), (0.1, 0.3), (3, 5), (1.0, 2.0)],
    "policy-loss": [(0.9, 0.5), (0.02, 0.05), (0.01, 0.03), (1.0, 2.0)],
    "drift": [(0.2, 0.6), (3, 5)],
}


@pytest.mark.parametrize("name", [info.name for info in bounds.BOUND_INFO])
def test_every_bound_broadcasts_each_argument_alone(name):
    """Every bound of the registry returns a float for scalar arguments and, when any single
    argument is an array, an array of its shape holding the scalar values (the module's
    broadcasting contract): no argument is left out of the "all scalars?" test or swapped
    with another."""
    info = next(i for i in bounds.BOUND_INFO if i.name == name)
    pairs = _FAMILY_ARGS[info.family]
    base = [a for a, _ in pairs]
    assert isinstance(info.func(*base), float)
    for i, (a, b) in enumerate(pairs):
        args = list(base)
        args[i] = np.array([a, b])
        out = info.func(*args)
        assert isinstance(out, np.ndarray) and out.shape == (2,), (name, i)
        want = [info.func(*base[:i], x, *base[i + 1:]) for x in (a, b)]
        np.testing.assert_allclose(out, want, rtol=1e-12, err_msg=f"{name} argument {i}")
        assert want[0] != want[1], (name, i)  # each argument matters here


@pytest.mark.parametrize("name", ["tight_vmax", "classic_vmax", "tight", "classic"])
def test_optimal_policy_loss_doubles_the_bound_it_names(name):
    """Sec. 4.1.5: the estimate's optimal policy loses at most twice the simulation-lemma bound
    (``V* - V^pi_hat <= 2 B``), for each bound it can be given, V_MAX ones included."""
    gamma, eps_t, eps_r = 0.9, 0.3, 0.05
    f = getattr(bounds, name)
    if name.endswith("_vmax"):
        got = bounds.optimal_policy_loss(gamma, eps_t, eps_r, bound=name, v_max=8.0)
        want = 2 * f(gamma, eps_t, eps_r, 8.0)
    else:
        got = bounds.optimal_policy_loss(gamma, eps_t, eps_r, 2.0, bound=name)
        want = 2 * f(gamma, eps_t, eps_r, 2.0)
    assert got == pytest.approx(want, rel=1e-15)


def test_overlap_names_each_distribution_with_its_own_shape():
    """A pair that does not broadcast is refused with each argument's own shape."""
    p = np.full((2, 3), 1 / 3)
    q = np.full((4, 3), 1 / 3)
    with pytest.raises(ValueError, match=r"p \(2, 3\), p_hat \(4, 3\)"):
        bounds.overlap(p, q)
