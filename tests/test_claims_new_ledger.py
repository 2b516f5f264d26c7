"""Claims eq-5.11 (value shaping), sec-4.2-goal (V_MAX of a goal task), sec-C.2 (adaptive
filtering) and sec-A.1.3-argument (the printed coin-flip argument): every check passes under
the quick profile, and each erratum's counterexample is real, recomputed here from scratch."""

import numpy as np
import pytest

import tabular
from proofs_check.claims import _value_shaping as vs
from proofs_check.ledger import PROFILES, REGISTRY, Status, run_check
from tabular import cfn
from tabular import knownness as kn

IDS = ["sec-A.1.3-argument", "sec-4.2-goal", "eq-5.11", "sec-C.2"]


@pytest.mark.parametrize("claim_id", [pytest.param(i, marks=pytest.mark.claim(i)) for i in IDS])
def test_every_check_passes_quick(claim_id):
    c = REGISTRY[claim_id]
    assert c.checks
    for name, _ in c.checks:
        ev = run_check(claim_id, name, PROFILES["quick"])
        assert ev["passed"], f"{claim_id}/{name}: {ev['summary']}"


def test_statuses_and_registry_order():
    assert REGISTRY["eq-5.11"].status is Status.FALSE
    for i in ("sec-4.2-goal", "sec-C.2", "sec-A.1.3-argument"):
        assert REGISTRY[i].status is Status.TEXT_ERROR
    order = list(REGISTRY)
    assert order.index("sec-A.1.3") < order.index("sec-A.1.3-argument") < order.index("sec-A.1.4")
    assert order.index("sec-4.2-goal") < order.index("eq-4.12")
    assert order.index("sec-5.1.1") < order.index("eq-5.11") < order.index("sec-C.2")


def _line_task(gamma, r_g, delayed):
    """Positions 0, 1, 2, goal at 3, speed limit one cell; actions: stay, step right."""
    S = 5 if delayed else 4  # the delayed convention adds a post-goal absorbing state
    P = np.zeros((S, 2, S))
    R = np.zeros((S, 2))
    for i in range(3):
        P[i, 0, i] = 1.0
        P[i, 1, i + 1] = 1.0
    P[3, :, 4 if delayed else 3] = 1.0
    if delayed:
        P[4, :, 4] = 1.0
        R[3] = r_g  # the goal pays on the step taken from it
    else:
        R[2, 1] = r_g  # paid on the transition that enters the goal
    return tabular.MDP(P, R, gamma)


@pytest.mark.claim("eq-5.11")
def test_eq_5_11_counterexample_one_step_from_goal():
    gamma, r_g = 0.9, 2.0
    q = tabular.solve(_line_task(gamma, r_g, delayed=False), tol=1e-12).q
    distance = np.array([3, 2, 1])
    printed = r_g * gamma ** (distance / 1.0)
    # one full-speed step away: Q* = r_g, Eq. 5.11 gives r_g gamma
    assert q[2, 1] == pytest.approx(r_g, abs=1e-10)
    assert printed[2] == pytest.approx(r_g * gamma)
    assert np.all(q[:3].max(axis=1) > printed + 1e-6)
    # the corrected bound r_g gamma^(ceil(d / v_max) - 1) is attained
    np.testing.assert_allclose(q[:3].max(axis=1), r_g * gamma ** (distance - 1.0), atol=1e-10)


@pytest.mark.claim("eq-5.11")
def test_eq_5_11_holds_when_reward_is_counted_one_step_late():
    gamma, r_g = 0.9, 2.0
    q = tabular.solve(_line_task(gamma, r_g, delayed=True), tol=1e-12).q
    distance = np.array([3, 2, 1, 0])
    np.testing.assert_allclose(q[:4].max(axis=1), r_g * gamma**distance, atol=1e-10)


@pytest.mark.claim("eq-5.11")
def test_min_steps_is_an_integer_ceiling():
    d = np.arange(0, 13)
    np.testing.assert_array_equal(vs.min_steps(d, 4), np.ceil(d / 4).astype(int))
    assert vs.tight_q_max(np.array([4]), 4, 1.0, 0.5)[0] == 1.0
    assert vs.smooth_q_max(np.array([8]), 4, 1.0, 0.5)[0] == pytest.approx(0.5)


@pytest.mark.claim("sec-4.2-goal")
def test_goal_that_keeps_paying_is_worth_one_over_one_minus_gamma():
    gamma = 0.9
    # state 0 the goal, state 1 one step before it; one action
    P = np.zeros((2, 1, 2))
    P[0, 0, 0] = P[1, 0, 0] = 1.0
    forever = tabular.MDP(P, np.array([[1.0], [0.0]]), gamma)
    once = tabular.MDP(P, np.array([[0.0], [1.0]]), gamma)
    v_forever = tabular.evaluate(forever, [0, 0])
    v_once = tabular.evaluate(once, [0, 0])
    assert v_forever[0] == pytest.approx(1 / (1 - gamma))
    assert v_forever.max() > 1.0
    np.testing.assert_allclose(v_once, [0.0, 1.0])
    # the estimate where state 1 loops on itself: same rewards, eps_T = 2, eps_R = 0
    Ph = P.copy()
    Ph[1, 0] = [0.0, 1.0]
    gap = abs(v_forever - tabular.evaluate(forever.replace(P=Ph), [0, 0])).max()
    bound_at_v_max_one = gamma * 1.0 * 1.0 / (1 - gamma + gamma * 1.0)  # Eq. 4.13
    assert gap == pytest.approx(gamma / (1 - gamma))
    assert gap > bound_at_v_max_one


@pytest.mark.claim("sec-C.2")
def test_shrinking_range_breaks_a_covering_growing_one_does_not():
    X = np.array([[0.0], [0.5], [1.0], [10.0]])
    eps = 0.1

    def A(H):
        return np.diag(1.0 / (H.max(0) - H.min(0) + 1e-6))

    kept = kn.covering_set(X, eps, A(X))
    assert X[kept, 0].tolist() == [0.0, 10.0]
    assert kn.is_covering(X[kept], X, eps, A(X))
    # forgetting 10 shrinks the range to 1: A grows tenfold and 0.5 is left uncovered
    assert not kn.is_covering(X[kept], X[:3], eps, A(X[:3]))
    # a growing history (20 added) widens the range: the old covering still covers X
    grown = np.concatenate([X, [[20.0]]])
    assert kn.is_covering(X[kept], X, eps, A(grown))


@pytest.mark.claim("sec-A.1.3-argument")
def test_coin_variance_at_n_one_is_zero_not_positive():
    coin = np.array([-1.0, 1.0])
    z1_sq = coin**2  # z_1 = x_1
    assert float(np.mean((z1_sq - z1_sq.mean()) ** 2)) == 0.0
    assert cfn.var_z2(1, 1.0) == 0.0


@pytest.mark.claim("sec-A.1.3-argument")
def test_var_z1_squared_is_fourth_moment_minus_one():
    # three-point law {-sqrt 3, 0, sqrt 3} with weights 1/6, 2/3, 1/6: mean 0, variance 1
    a = np.array([-np.sqrt(3.0), 0.0, np.sqrt(3.0)])
    w = np.array([1 / 6, 2 / 3, 1 / 6])
    assert w @ a == pytest.approx(0.0) and w @ a**2 == pytest.approx(1.0)
    m4 = float(w @ a**4)
    var_x2 = float(w @ (a**2 - w @ a**2) ** 2)
    assert m4 == pytest.approx(3.0)
    assert var_x2 == pytest.approx(m4 - 1.0)
    assert cfn.var_z2(1, m4) == pytest.approx(var_x2)
