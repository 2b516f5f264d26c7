"""Adversarial gap search and the beyond-the-thesis suprema (proofs_check.adversarial,
proofs_check.claims.c04_9_beyond)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tabular
from proofs_check import adversarial as adv
from proofs_check.claims import c04_9_beyond as beyond
from simlemma import bounds, premises, witnesses

_fin = {"allow_nan": False, "allow_infinity": False}
_ROUND = 1e-9


def _search(*args, **kw):
    kw.setdefault("restarts", 2)
    kw.setdefault("iters", 60)
    kw.setdefault("seed", 7)
    return adv.worst_gap_search(*args, **kw)


@pytest.mark.claim("adv-thm-1")
@pytest.mark.parametrize(
    "gamma, eps_t, eps_r, n_states, n_actions",
    [(0.9, 0.2, 0.1, 2, 1), (0.5, 1.0, 0.3, 3, 1), (0.8, 0.4, 0.0, 2, 2), (0.0, 0.5, 0.5, 2, 1)],
)
def test_search_never_exceeds_theorem_1(gamma, eps_t, eps_r, n_states, n_actions):
    r = _search(gamma, eps_t, eps_r, n_states, n_actions)
    assert r.ratios["tight"] <= 1.0 + _ROUND
    assert r.ratios["classic"] <= 1.0 + _ROUND


@pytest.mark.claim("adv-thm-1")
def test_search_reaches_theorem_1_with_two_and_three_states():
    for S in (2, 3):
        r = _search(0.9, 0.2, 0.1, S, restarts=2, iters=150)
        assert r.ratios["tight"] >= 0.999


@pytest.mark.claim("adv-thm-1")
def test_reported_gap_is_attained_by_the_returned_pair():
    r = _search(0.8, 0.3, 0.2, 3, 2)
    gap = tabular.value_gap(r.mdp, r.mdp_hat, r.policy)[r.start]
    gap = gap if r.side == "lower" else -gap
    np.testing.assert_allclose(gap, r.gap, rtol=1e-9, atol=1e-12)
    assert premises.transition_error(r.mdp, r.mdp_hat) <= 0.3 + 1e-12
    assert premises.reward_error(r.mdp, r.mdp_hat) <= 0.2 + 1e-12
    assert r.mdp_hat.R.min() >= 0 and r.mdp_hat.R.max() <= 1.0


@pytest.mark.claim("adv-thm-1")
def test_search_is_deterministic_given_its_seed():
    a, b = _search(0.9, 0.2, 0.1, 2, seed=3), _search(0.9, 0.2, 0.1, 2, seed=3)
    assert a.gap == b.gap and np.array_equal(a.mdp.P, b.mdp.P) and a.to_dict() == b.to_dict()


@pytest.mark.claim("adv-classic")
def test_search_is_far_below_classic_at_large_misspecification():
    r = _search(0.9, 1.0, 0.5, 2, iters=150)
    assert r.ratios["classic"] <= 0.2
    # ... because the search reaches Theorem 1, and Theorem 1 / classic is that small there.
    np.testing.assert_allclose(
        r.ratios["classic"], bounds.tight(0.9, 1.0, 0.5) / bounds.classic(0.9, 1.0, 0.5),
        rtol=1e-3,
    )


@pytest.mark.claim("beyond-thm-2")
@settings(max_examples=40)
@given(
    st.floats(0.0, 0.99, **_fin), st.floats(0.0, 2.0, **_fin), st.floats(0.01, 50.0, **_fin),
    st.floats(0.0, 1.0, **_fin),
)
def test_vmax_witness_attains_v_max_when_eq_4_13_exceeds_it(gamma, eps_t, v_max, u):
    low = (1.0 - gamma) * v_max
    eps_r = low + u * (v_max - low)
    w = witnesses.sharp_vmax(gamma, eps_t, eps_r, v_max)
    m, mh = w.mdp, w.mdp_hat
    gap = float(tabular.value_gap(m, mh, w.policy)[0])
    np.testing.assert_allclose(gap, bounds.sharp_vmax(gamma, eps_t, eps_r, v_max), rtol=1e-12)
    assert bounds.tight_vmax(gamma, eps_t, eps_r, v_max) >= v_max * (1 - 1e-12)
    assert premises.reward_error(m, mh) <= eps_r * (1 + 1e-12)
    assert premises.transition_error(m, mh) <= eps_t + 1e-15


@pytest.mark.claim("beyond-thm-2")
@pytest.mark.parametrize("eps_r", [0.05, 0.5])
def test_vmax_search_respects_premises_and_closed_form(eps_r):
    gamma, eps_t, v_max = 0.9, 0.2, 1.0
    r = adv.worst_gap_search_vmax(gamma, eps_t, eps_r, 2, v_max=v_max, restarts=2, iters=100,
                                  seed=1)
    for m in (r.mdp, r.mdp_hat):
        v = tabular.evaluate(m, [0, 0])
        assert v.max() <= v_max * (1 + 1e-9) and m.R.min() >= 0
    assert premises.transition_error(r.mdp, r.mdp_hat) <= eps_t + 1e-12
    assert premises.reward_error(r.mdp, r.mdp_hat) <= eps_r + 1e-12
    closed = bounds.sharp_vmax(gamma, eps_t, eps_r, v_max)
    assert 0.999 * closed <= r.gap <= closed * (1 + _ROUND)


@pytest.mark.claim("beyond-options")
@settings(max_examples=60)
@given(st.floats(0.01, 0.99, **_fin), st.floats(0.0, 1.0, **_fin), st.floats(0.0, 1.0, **_fin),
       st.integers(2, 8))
def test_options_witness_attains_the_corrected_supremum(gamma, u, eps_r, n):
    eps_t = u * gamma
    w = witnesses.options_sharp(gamma, eps_t, eps_r, n)
    om, om_hat = w.mdp, w.mdp_hat
    gap = tabular.option_value_gap(om, om_hat, np.zeros(n, dtype=np.int64))
    closed = beyond.sup_options(gamma, eps_t, eps_r, n)
    # the gap equals the supremum at the errors the float models realise (module docstring)
    np.testing.assert_allclose(gap, bounds.options_sharp(**w.params), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(gap, closed, rtol=1e-9, atol=1e-15)
    assert premises.option_transition_error(om, om_hat) <= eps_t + 1e-15
    assert closed <= bounds.options_tight(gamma, eps_t, eps_r, n) * (1 + 1e-12)
    if (n - 1) * eps_t <= gamma:
        np.testing.assert_allclose(closed, bounds.options_tight(gamma, eps_t, eps_r, n),
                                   rtol=1e-9, atol=1e-15)


@pytest.mark.claim("beyond-options")
def test_options_search_reaches_the_corrected_supremum_past_the_witness_range():
    r = adv.options_gap_search(0.6, 0.5, 0.2, 4, restarts=2, iters=600, seed=2)
    closed = beyond.sup_options(0.6, 0.5, 0.2, 4)
    assert (4 - 1) * 0.5 > 0.6
    assert 0.999 * closed <= r.gap <= closed * (1 + _ROUND)
    assert r.ratios["options_tight"] < 0.9  # the printed bound is loose here


@pytest.mark.claim("beyond-options")
def test_one_state_options_gap_is_eps_r():
    r = adv.options_gap_search(0.9, 0.3, 0.1, 1, restarts=1, iters=20, seed=0)
    np.testing.assert_allclose(r.gap, 0.1, rtol=1e-12)


@pytest.mark.claim("beyond-small-S")
@pytest.mark.parametrize("n_actions", [1, 2])
def test_single_state_supremum_is_eps_r_over_one_minus_gamma(n_actions):
    r = _search(0.9, 0.5, 0.2, 1, n_actions, iters=40)
    np.testing.assert_allclose(r.gap, bounds.sharp(0.9, 0.5, 0.2, n_states=1), rtol=1e-9)
    assert r.gap < bounds.tight(0.9, 0.5, 0.2)


@pytest.mark.claim("beyond-sec-4.1.5")
@settings(max_examples=60)
@given(st.floats(0.0, 0.99, **_fin), st.floats(0.0, 2.0, **_fin), st.floats(0.0, 1.0, **_fin))
def test_policy_loss_witness_attains_min_of_two_tight_and_v_max(gamma, eps_t, eps_r):
    w = witnesses.optimal_policy_loss_sharp(gamma, eps_t, eps_r)
    m, mh = w.mdp, w.mdp_hat
    q_hat = tabular.evaluate_q(mh, [1, 0, 0])
    assert q_hat[0, 0] <= q_hat[0, 1] + 1e-12 * (1 + abs(q_hat[0, 1]))  # b optimal in M_hat
    loss = tabular.policy_iteration(m).v[0] - tabular.evaluate(m, [1, 0, 0])[0]
    sharp = bounds.optimal_policy_loss_sharp(gamma, eps_t, eps_r)
    np.testing.assert_allclose(loss, sharp, rtol=1e-9, atol=1e-12)
    assert premises.transition_error(m, mh) <= eps_t + 1e-15
    assert premises.reward_error(m, mh) <= eps_r + 1e-15
    assert min(m.R.min(), mh.R.min()) >= 0 and max(m.R.max(), mh.R.max()) <= 1.0


@pytest.mark.claim("beyond-sec-4.1.5")
def test_policy_loss_search_never_exceeds_two_tight():
    r = adv.policy_loss_search(0.5, 0.2, 0.1, 2, 2, restarts=1, iters=30, seed=4)
    assert r.ratios["two_tight"] <= 1.0 + _ROUND
    assert premises.transition_error(r.mdp, r.mdp_hat) <= 0.2 + 1e-12


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: adv.worst_gap_search(1.0, 0.1, 0.1, 2), "gamma"),
        (lambda: adv.worst_gap_search(0.9, 2.5, 0.1, 2), "eps_t"),
        (lambda: adv.worst_gap_search(0.9, 0.1, 1.5, 2), "eps_r"),
        (lambda: adv.worst_gap_search(0.9, 0.1, 0.1, 0), "n_states"),
        (lambda: adv.worst_gap_search(0.9, 0.1, 0.1, 2, restarts=0), "restarts"),
        (lambda: adv.worst_gap_search_vmax(0.9, 0.1, 0.1, 2, v_max=0.0), "v_max"),
        (lambda: adv.options_gap_search(0.5, 0.6, 0.1, 2), "eps_t"),
    ],
)
def test_bad_parameters_are_refused_by_name(call, name):
    with pytest.raises(ValueError, match=name):
        call()
