"""Sharp bounds (simlemma.bounds.sharp*): never above the printed bounds, attained by their
witnesses (gap computed from the models), and never exceeded by the adversarial search."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import tabular
from proofs_check import adversarial as adv
from simlemma import bounds as b
from simlemma import witnesses as w

_fin = {"allow_nan": False, "allow_infinity": False}
unit = st.floats(0.0, 1.0, **_fin)
gammas = st.floats(0.0, 0.99, **_fin)
eps_ts = st.floats(0.0, 2.0, **_fin)
v_maxes = st.floats(0.1, 50.0, **_fin)
ULPS = 8 * np.finfo(float).eps
ROUND = 1e-9

#: (printed bound, its family's sharp bound) for every bound whose sharp is another function.
PAIRS = [(i.name, i.sharp) for i in b.BOUND_INFO if i.kind != "sharp" and i.sharp != i.name]


def test_every_family_has_a_sharp_bound_and_a_witness():
    families = {i.family for i in b.BOUND_INFO}
    sharp = {i.family: i.name for i in b.BOUND_INFO if i.kind == "sharp"}
    assert set(sharp) == families
    for name in sharp.values():
        assert name in w.WITNESSES
        assert b.BOUNDS[name].__doc__ and "supremum" in b.BOUNDS[name].__doc__


# ---------------------------------------------------------------------------------------------
# sharp <= printed.
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("printed, sharp", [p for p in PAIRS if p[0] in ("classic", "tight")])
@given(gamma=gammas, eps_t=eps_ts, eps_r=unit, r_max=st.floats(0.1, 10.0, **_fin),
       n=st.sampled_from([None, 1, 2, 5]))
def test_sharp_is_at_most_the_printed_discounted_bound(printed, sharp, gamma, eps_t, eps_r, r_max,
                                                        n):
    value = b.sharp(gamma, eps_t, eps_r * r_max, r_max, n_states=n)
    assert value <= b.BOUNDS[printed](gamma, eps_t, eps_r * r_max, r_max) * (1 + ULPS)
    assert value <= r_max / (1 - gamma) * (1 + ULPS)


@pytest.mark.parametrize("printed", ["classic_vmax", "tight_vmax"])
@given(gamma=gammas, eps_t=eps_ts, u=unit, v_max=v_maxes, n=st.sampled_from([None, 1, 3]))
@example(gamma=0.9, eps_t=0.2, u=0.25, v_max=2.0, n=None)  # eps_r > (1 - gamma) v_max
def test_sharp_vmax_is_at_most_the_printed_bounds_and_v_max(printed, gamma, eps_t, u, v_max, n):
    eps_r = u * v_max
    value = b.sharp_vmax(gamma, eps_t, eps_r, v_max, n_states=n)
    assert value <= b.BOUNDS[printed](gamma, eps_t, eps_r, v_max) * (1 + ULPS)
    assert value <= v_max


@pytest.mark.parametrize("printed", ["classic_finite", "tight_finite"])
@given(horizon=st.integers(1, 300), eps_t=eps_ts, eps_r=unit, n=st.sampled_from([None, 1, 2]))
def test_sharp_finite_is_at_most_the_printed_bounds(printed, horizon, eps_t, eps_r, n):
    value = b.sharp_finite(horizon, eps_t, eps_r, n_states=n)
    assert value <= b.BOUNDS[printed](horizon, eps_t, eps_r) * (1 + ULPS)
    assert value <= horizon * (1 + ULPS)


@pytest.mark.parametrize("printed", ["options_classic", "options_tight"])
@given(gamma=st.floats(0.01, 0.99, **_fin), u=unit, eps_r=unit, n=st.integers(2, 9))
def test_options_sharp_is_at_most_the_printed_bounds(printed, gamma, u, eps_r, n):
    value = b.options_sharp(gamma, u * gamma, eps_r, n)
    assert value <= b.BOUNDS[printed](gamma, u * gamma, eps_r, n) * (1 + ULPS)


@given(gamma=gammas, eps_t=eps_ts, eps_r=unit)
def test_sharp_policy_loss_is_at_most_twice_either_bound_and_v_max(gamma, eps_t, eps_r):
    value = b.optimal_policy_loss_sharp(gamma, eps_t, eps_r)
    for bound in ("tight", "classic"):
        assert value <= b.optimal_policy_loss(gamma, eps_t, eps_r, bound=bound) * (1 + ULPS)
    assert value <= 1 / (1 - gamma) * (1 + ULPS)


@given(gamma=gammas, eps_t=eps_ts, u=unit, v_max=v_maxes)
def test_sharp_policy_loss_under_theorem_2_is_at_most_twice_eq_4_13(gamma, eps_t, u, v_max):
    value = b.optimal_policy_loss_sharp(gamma, eps_t, u * v_max, v_max=v_max)
    assert value <= 2 * b.tight_vmax(gamma, eps_t, u * v_max, v_max) * (1 + ULPS)
    assert value <= v_max


@given(eps_t=eps_ts, t=st.integers(0, 500))
def test_sharp_drift_is_at_most_the_l1_recursion_and_two(eps_t, t):
    value = b.l1_drift_sharp(eps_t, t)
    assert value <= b.l1_drift(eps_t, t)
    assert value <= 2.0


def test_the_examples_of_the_issue_are_capped():
    """Two values a user meets: the printed bounds exceed V_MAX or the supremum."""
    assert b.optimal_policy_loss(0.9, 1.0, 0.5) > 18
    np.testing.assert_allclose(b.optimal_policy_loss_sharp(0.9, 1.0, 0.5), 10.0, rtol=1e-14)
    assert b.options_tight(0.5, 0.4, 0, 3) > 1.2
    np.testing.assert_allclose(b.options_sharp(0.5, 0.4, 0, 3), 1.0, rtol=1e-14)
    # Eq. 4.13 is vacuous above (1 - gamma) v_max: min(., v_max) there
    assert b.tight_vmax(0.9, 0.2, 0.5, 2.0) > 2.0
    assert b.sharp_vmax(0.9, 0.2, 0.5, 2.0) == 2.0


def test_sharp_equals_the_printed_bound_where_the_printed_bound_is_exact():
    g = np.linspace(0, 0.99, 9)[:, None, None]
    et = np.linspace(0, 2, 7)[None, :, None]
    er = np.linspace(0, 1, 5)[None, None, :]
    np.testing.assert_array_equal(b.sharp(g, et, er), b.tight(g, et, er))
    np.testing.assert_array_equal(b.sharp_finite(7, et, er), b.tight_finite(7, et, er))
    low = er * (1 - g) * 3.0  # eps_r <= (1 - gamma) v_max
    np.testing.assert_allclose(b.sharp_vmax(g, et, low, 3.0), b.tight_vmax(g, et, low, 3.0),
                               rtol=1e-15)
    small = 0.9 / 4 * np.linspace(0, 1, 6)  # (n - 1) eps_t <= gamma
    np.testing.assert_allclose(b.options_sharp(0.9, small, 0.2, 5),
                               b.options_tight(0.9, small, 0.2, 5), rtol=1e-15)


def test_sharp_bounds_broadcast_n_states():
    out = b.sharp(np.array([0.5, 0.9]), 0.2, 0.1, n_states=[[1], [2]])
    assert out.shape == (2, 2)
    np.testing.assert_allclose(out[0], 0.1 / (1 - np.array([0.5, 0.9])))
    np.testing.assert_array_equal(out[1], b.tight(np.array([0.5, 0.9]), 0.2, 0.1))


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: b.sharp(0.9, 0.1, 0.1, n_states=0), "n_states"),
        (lambda: b.sharp(0.9, 0.1, 0.1, n_states=2.5), "n_states"),
        (lambda: b.sharp_vmax(0.9, 0.1, 0.1, 1.0, n_states=np.nan), "n_states"),
        (lambda: b.sharp_finite(0, 0.1, 0.1), "horizon"),
        (lambda: b.options_sharp(0.9, 0.95, 0.1, 3), "eps_t"),
        (lambda: b.optimal_policy_loss_sharp(0.9, 0.1, 0.1, 2.0, v_max=5.0), "r_max"),
        (lambda: b.optimal_policy_loss_sharp(0.9, 0.1, 6.0, v_max=5.0), "eps_r"),
        (lambda: b.l1_drift_sharp(2.5, 3), "eps_t"),
        (lambda: w.sharp(0.9, 0.1, 0.1, n_states=0), "n_states"),
        (lambda: w.optimal_policy_loss_sharp(0.9, 0.1, 0.1, slack=-1.0), "slack"),
        (lambda: w.l1_drift_sharp(0.1, -1), "t"),
    ],
)
def test_sharp_bad_input_names_the_argument(call, match):
    with pytest.raises((ValueError, TypeError), match=match):
        call()


# ---------------------------------------------------------------------------------------------
# Witnesses attain the sharp bound, in every regime (gap computed from the models).
# ---------------------------------------------------------------------------------------------


def _attains(wit, requested_value, hi):
    c = wit.check()
    # exact at the errors the float models realise; at the requested ones up to their rounding
    np.testing.assert_allclose(c.gap, c.bound, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(c.gap, requested_value, rtol=1e-9, atol=1e-12)
    assert c.eps_t <= wit.requested["eps_t"] + 4 * np.finfo(float).eps
    assert c.eps_r <= wit.requested["eps_r"] * (1 + 1e-12) + 1e-15
    assert c.reward_min >= 0.0 and c.reward_max <= hi * (1 + 1e-12)
    return c


@given(gamma=gammas, eps_t=eps_ts, eps_r=unit, n=st.sampled_from([None, 1, 2, 4]))
@example(gamma=0.9, eps_t=0.2, eps_r=0.1, n=1)
def test_sharp_witness_attains_it(gamma, eps_t, eps_r, n):
    wit = w.sharp(gamma, eps_t, eps_r, n_states=n)
    _attains(wit, b.sharp(gamma, eps_t, eps_r, n_states=n), 1.0)
    assert wit.mdp.n_states == (2 if n is None else n)


@given(gamma=gammas, eps_t=eps_ts, u=unit, v_max=v_maxes, n=st.sampled_from([None, 1, 2, 3]))
@example(gamma=0.9, eps_t=0.2, u=0.25, v_max=2.0, n=None)
@example(gamma=0.5, eps_t=1.0, u=0.5, v_max=1.0, n=None)  # the boundary eps_r = (1-g) v_max
def test_sharp_vmax_witness_attains_it_on_both_sides_of_the_switch(gamma, eps_t, u, v_max, n):
    eps_r = u * v_max
    wit = w.sharp_vmax(gamma, eps_t, eps_r, v_max, n_states=n)
    c = _attains(wit, b.sharp_vmax(gamma, eps_t, eps_r, v_max, n_states=n), v_max)
    assert c.value_max <= v_max * (1 + 1e-12)


@given(horizon=st.integers(1, 200), eps_t=eps_ts, eps_r=unit, n=st.sampled_from([None, 1, 3]))
def test_sharp_finite_witness_attains_it(horizon, eps_t, eps_r, n):
    wit = w.sharp_finite(horizon, eps_t, eps_r, n_states=n)
    _attains(wit, b.sharp_finite(horizon, eps_t, eps_r, n_states=n), 1.0)


@given(gamma=st.floats(0.01, 0.99, **_fin), u=unit, eps_r=unit, n=st.integers(2, 8))
@example(gamma=0.5, u=0.8, eps_r=0.0, n=3)  # (n - 1) eps_t > gamma: the printed bound is loose
def test_options_sharp_witness_attains_it_past_the_printed_witness_range(gamma, u, eps_r, n):
    wit = w.options_sharp(gamma, u * gamma, eps_r, n)
    _attains(wit, b.options_sharp(gamma, u * gamma, eps_r, n), 1.0)


@given(gamma=gammas, eps_t=eps_ts, eps_r=unit)
@example(gamma=0.9, eps_t=1.0, eps_r=0.5)  # 2 Eq. 4.11 > V_MAX: the cap is attained
@example(gamma=0.9, eps_t=0.02, eps_r=0.01)  # the factor 2 is attained
def test_policy_loss_witness_attains_the_sharp_loss(gamma, eps_t, eps_r):
    wit = w.optimal_policy_loss_sharp(gamma, eps_t, eps_r)
    c = _attains(wit, b.optimal_policy_loss_sharp(gamma, eps_t, eps_r), 1.0)
    scale = 1 / (1 - gamma)
    assert c.optimality_gap <= 1e-10 * scale  # policy optimal in M, policy_hat in M_hat


@given(gamma=gammas, eps_t=eps_ts, u=unit, v_max=v_maxes)
def test_policy_loss_witness_attains_the_sharp_loss_under_theorem_2(gamma, eps_t, u, v_max):
    wit = w.optimal_policy_loss_sharp(gamma, eps_t, u * v_max, v_max=v_max)
    c = _attains(wit, b.optimal_policy_loss_sharp(gamma, eps_t, u * v_max, v_max=v_max), v_max)
    assert c.value_max <= v_max * (1 + 1e-12)
    assert c.optimality_gap <= 1e-10 * v_max


@settings(max_examples=20)
@given(gamma=st.floats(0.0, 0.95, **_fin), eps_t=st.floats(0.01, 2.0, **_fin), eps_r=unit,
       slack=st.floats(1e-6, 1e-2, **_fin))
def test_policy_loss_witnesses_with_slack_approach_the_supremum_strictly(gamma, eps_t, eps_r,
                                                                         slack):
    """With slack > 0 the estimate's optimal policy is unique and the loss falls short of the
    supremum by exactly slack / (1 - gamma + gamma eps_t / 2)."""
    wit = w.optimal_policy_loss_sharp(gamma, eps_t, eps_r, slack=slack)
    assert tabular.policy_iteration(wit.mdp_hat).policy[0] == 1
    short = b.optimal_policy_loss_sharp(gamma, eps_t, eps_r) - wit.gap
    np.testing.assert_allclose(short, slack / (1 - gamma + gamma * eps_t / 2), rtol=1e-6,
                               atol=1e-12)


@given(eps_t=eps_ts, t=st.integers(0, 400))
def test_drift_witness_attains_the_sharp_drift_and_eq_4_10(eps_t, t):
    c = w.l1_drift_sharp(eps_t, t).check()
    # an L1 distance of two distributions cancels: absolute error about t ulps
    atol = 1e-15 * (t + 1)
    np.testing.assert_allclose(c.distance, b.l1_drift_sharp(eps_t, t), rtol=1e-9, atol=atol)
    np.testing.assert_allclose(c.overlap, b.overlap_drift(eps_t, t), rtol=1e-9, atol=atol)
    assert c.eps_t <= eps_t + 4 * np.finfo(float).eps


def test_witnesses_of_sharp_bounds_serialise():
    for name, make in (
        ("sharp_vmax", lambda: w.sharp_vmax(0.9, 0.2, 0.5, 2.0)),
        ("optimal_policy_loss_sharp", lambda: w.optimal_policy_loss_sharp(0.9, 1.0, 0.5)),
        ("l1_drift_sharp", lambda: w.l1_drift_sharp(0.3, 4)),
    ):
        d = make().to_dict()
        assert d["witness"] == name
        assert d["bound"] == pytest.approx(b.BOUNDS[name](**d["params"]), rel=1e-15)


# ---------------------------------------------------------------------------------------------
# The adversarial search never exceeds the sharp bound (and reaches it where it can).
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "gamma, eps_t, eps_r, n_states, n_actions",
    [(0.9, 0.2, 0.1, 2, 1), (0.5, 1.5, 0.3, 3, 2), (0.7, 0.4, 0.2, 1, 2)],
)
def test_search_never_exceeds_sharp(gamma, eps_t, eps_r, n_states, n_actions):
    r = adv.worst_gap_search(gamma, eps_t, eps_r, n_states, n_actions, restarts=2, iters=80,
                             seed=11)
    assert r.gap <= b.sharp(gamma, eps_t, eps_r, n_states=n_states) * (1 + ROUND)


@pytest.mark.parametrize("eps_r", [0.05, 0.3, 0.9])
def test_vmax_search_never_exceeds_sharp_vmax(eps_r):
    gamma, eps_t, v_max = 0.9, 0.3, 1.0
    r = adv.worst_gap_search_vmax(gamma, eps_t, eps_r, 2, v_max=v_max, restarts=2, iters=80,
                                  seed=12)
    sharp = b.sharp_vmax(gamma, eps_t, eps_r, v_max)
    assert r.gap <= sharp * (1 + ROUND)
    assert r.gap >= 0.99 * sharp


@pytest.mark.parametrize("gamma, eps_t, eps_r, n", [(0.6, 0.5, 0.2, 4), (0.9, 0.05, 0.1, 3)])
def test_options_search_never_exceeds_options_sharp(gamma, eps_t, eps_r, n):
    r = adv.options_gap_search(gamma, eps_t, eps_r, n, restarts=2, iters=300, seed=13)
    assert r.gap <= b.options_sharp(gamma, eps_t, eps_r, n) * (1 + ROUND)


def test_policy_loss_search_never_exceeds_the_sharp_loss():
    for gamma, eps_t, eps_r in ((0.5, 1.0, 0.4), (0.9, 0.2, 0.1)):
        r = adv.policy_loss_search(gamma, eps_t, eps_r, 2, 2, restarts=1, iters=30, seed=14)
        assert r.gap <= b.optimal_policy_loss_sharp(gamma, eps_t, eps_r) * (1 + ROUND)


# --- options with a nonzero diagonal (appendix B.3 assumes a zero one) ---------------------


@pytest.mark.parametrize("eps_t", [0.0, 0.05, 0.2, 0.5, 0.9])
@pytest.mark.parametrize("n", [2, 3, 5])
def test_options_sharp_with_a_diagonal_is_attained(eps_t, n):
    wit = w.options_sharp(0.9, eps_t, 0.1, n, zero_diagonal=False)
    assert np.any(np.diagonal(wit.mdp.P[:, 0, :]) > 0)
    c = wit.check()
    assert c.relative_error <= 1e-12 and c.eps_t <= eps_t + 1e-15
    assert c.bound == pytest.approx(b.options_sharp(0.9, eps_t, 0.1, n, zero_diagonal=False),
                                    rel=1e-12, abs=1e-15)


def test_options_sharp_with_a_diagonal_uses_n_entries():
    zero = b.options_sharp(0.9, 0.05, 0.1, 3)
    diag = b.options_sharp(0.9, 0.05, 0.1, 3, zero_diagonal=False)
    assert diag > zero
    # the diagonal case counts |S| entries per row: the zero-diagonal form with |S| + 1 states
    assert diag == pytest.approx(b.options_sharp(0.9, 0.05, 0.1, 4), rel=1e-14)
    # and a diagonal witness exceeds the zero-diagonal supremum
    wit = w.options_sharp(0.9, 0.05, 0.1, 3, zero_diagonal=False)
    assert wit.check().gap > zero * (1 + 1e-3)


def test_options_sharp_refuses_a_non_boolean_diagonal_flag():
    with pytest.raises(TypeError, match="zero_diagonal"):
        b.options_sharp(0.9, 0.05, 0.1, 3, zero_diagonal="no")
    with pytest.raises(TypeError, match="zero_diagonal"):
        w.options_sharp(0.9, 0.05, 0.1, 3, zero_diagonal=1)


def test_compare_uses_the_diagonal_supremum():
    from simlemma import compare
    from tabular import OptionModel

    wit = w.options_sharp(0.9, 0.05, 0.1, 3, zero_diagonal=False)
    res = compare(wit.mdp, wit.mdp_hat)
    sharp = {c.sharp for c in res.checks if c.premises == "uniform"}
    assert sharp == {b.options_sharp(0.9, res.eps_t, res.eps_r, 3, zero_diagonal=False)}
    assert isinstance(wit.mdp, OptionModel)
