"""Claims eq-5.11 (value shaping), sec-4.2-goal (V_MAX of a goal task), sec-C.2 (adaptive
filtering), sec-A.1.3-argument (the printed coin-flip argument), and the entries of the
"every formula as printed" pass: sec-2.1.3 (value iteration's display), sec-3.1.5-prior (the
prior's normalisation), eq-5.2 (DOIE's bootstrap at s'), eq-6.2 (MBIE's indices), sec-C.4.9
(reward shaping) and sec-6.2.1-optimistic (VMI's optimism, which holds under the premises).
Every check passes under the quick profile, and each erratum's counterexample is real,
recomputed here from scratch."""

import numpy as np
import pytest

import tabular
from proofs_check.claims import _value_shaping as vs
from proofs_check.ledger import PROFILES, REGISTRY, Status, run_check
from tabular import cfn
from tabular import knownness as kn

IDS = ["sec-A.1.3-argument", "sec-4.2-goal", "eq-5.11", "sec-C.2", "sec-2.1.3",
       "sec-3.1.5-prior", "eq-5.2", "eq-6.2", "sec-C.4.9", "sec-6.2.1-optimistic"]


@pytest.mark.parametrize("claim_id", [pytest.param(i, marks=pytest.mark.claim(i)) for i in IDS])
def test_every_check_passes_quick(claim_id):
    c = REGISTRY[claim_id]
    assert c.checks
    for name, _ in c.checks:
        ev = run_check(claim_id, name, PROFILES["quick"])
        assert ev["passed"], f"{claim_id}/{name}: {ev['summary']}"


def test_statuses_and_registry_order():
    for i in ("eq-5.11", "sec-2.1.3", "sec-3.1.5-prior", "sec-C.4.9"):
        assert REGISTRY[i].status is Status.FALSE
    for i in ("sec-4.2-goal", "sec-C.2", "sec-A.1.3-argument", "eq-5.2", "eq-6.2"):
        assert REGISTRY[i].status is Status.TEXT_ERROR
    assert REGISTRY["sec-6.2.1-optimistic"].status is Status.HOLDS
    assert REGISTRY["sec-6.2.1-optimistic"].erratum is None
    order = list(REGISTRY)
    assert order.index("sec-A.1.3") < order.index("sec-A.1.3-argument") < order.index("sec-A.1.4")
    assert order.index("sec-4.2-goal") < order.index("eq-4.12")
    assert order.index("sec-5.1.1") < order.index("eq-5.11") < order.index("sec-C.2")
    assert order.index("sec-C.2") < order.index("sec-C.4.9") < order.index("eq-6.1")
    assert order.index("sec-2.1.3") < order.index("eq-2.2")
    assert order.index("eq-3.5") < order.index("sec-3.1.5-prior") < order.index("eq-4.1")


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


# --------------------------------------------------------------------------------------------
# The "every formula as printed" entries
# --------------------------------------------------------------------------------------------


@pytest.mark.claim("sec-2.1.3")
def test_value_iterate_is_not_the_value_of_its_greedy_policy():
    # one state, one action, reward 1, gamma 0.9: V_1 = 1, but the policy is worth 10
    one = tabular.MDP(np.ones((1, 1, 1)), np.ones((1, 1)), 0.9)
    v1 = tabular.bellman_optimality_backup(one, np.zeros(1))
    assert v1[0] == 1.0 and tabular.evaluate(one, [0])[0] == pytest.approx(10.0)
    # a random MDP: the step is the backup along pi^{V_k}, not V^{pi^{V_{k+1}}}
    rng = np.random.default_rng(3)
    P, R = rng.dirichlet(np.ones(3), (3, 2)), rng.uniform(0, 1, (3, 2))
    m = tabular.MDP(P, R, 0.9)
    v = rng.uniform(0, 5, 3)
    nxt = tabular.bellman_optimality_backup(m, v)
    pi_k = tabular.greedy_policy(tabular.q_from_v(m, v))
    along = R[np.arange(3), pi_k] + 0.9 * P[np.arange(3), pi_k] @ v
    np.testing.assert_allclose(nxt, along, atol=1e-14)
    pi_next = tabular.greedy_policy(tabular.q_from_v(m, nxt))
    assert np.max(np.abs(tabular.evaluate(m, pi_next) - nxt)) > 0.1


@pytest.mark.claim("sec-3.1.5-prior")
def test_normalised_prior_has_squared_norm_d_and_bonus_one():
    from tabular import rules

    rng = np.random.default_rng(5)
    raw = np.tanh(rng.normal(0, 1, (500, 4)) @ rng.normal(0, 1, (4, 20)))
    f = (raw - raw.mean(0)) / raw.std(0)  # E_D[f_i^2] = 1 for each of the d = 20 outputs
    assert np.mean(np.sum(f**2, axis=1)) == pytest.approx(20.0)  # printed: 1
    assert np.mean(rules.cfn_bonus(f) ** 2) == pytest.approx(1.0)  # corrected: ||f||^2 / d


@pytest.mark.claim("eq-5.2")
def test_doie_target_bootstraps_from_the_next_state():
    from tabular import rules

    # current state: all known, Q = 0; next state: all known, Q = (1, 2)
    r, gamma = 0.0, 0.9
    q_s, q_next, known, q_max = np.zeros(2), np.array([1.0, 2.0]), np.ones(2), np.full(2, 5.0)
    printed = r + max(gamma * rules.q_plus(q_s, known, q_max))  # Q^+(s, a'), as printed
    y = float(rules.doie_target(r, q_next, known, q_max, gamma))
    assert printed == 0.0 and y == pytest.approx(1.8)


@pytest.mark.claim("eq-6.2")
def test_mbie_backup_chooses_the_transition_for_the_values_it_backs_up():
    from tabular.backups import mbie_backup
    from tabular.optimistic import optimistic_transition

    p, v_prev, v_new, eps, gamma = np.array([0.5, 0.5]), np.array([0.0, 10.0]), \
        np.array([10.0, 0.0]), 1.0, 0.9
    # corrected (the code): T_hat chosen against V_hat_{i-1} moves the mass to state 1
    assert float(mbie_backup(0.0, p, v_prev, gamma, eps)) == pytest.approx(9.0)
    # printed: T_hat chosen against V_hat_i, applied to V_hat_{i-1}
    t_hat = optimistic_transition(p, v_new, eps)
    np.testing.assert_allclose(t_hat, [1.0, 0.0], atol=1e-12)
    assert gamma * float(t_hat @ v_prev) == pytest.approx(0.0)


@pytest.mark.claim("sec-C.4.9")
def test_potential_shaping_moves_the_fixed_point_not_the_policy():
    # positions 0, 1, 2 with the goal (absorbing, reward 0) at 3; step right or stay
    gamma, alpha, r_g = 0.9, 10.0, 1.0
    P = np.zeros((4, 2, 4))
    R = np.zeros((4, 2))
    for i in range(3):
        P[i, 0, i] = P[i, 1, i + 1] = 1.0
    P[3, :, 3] = 1.0
    R[2, 1] = r_g
    phi = np.array([3.0, 2.0, 1.0, 0.0])  # |s - s_g|, as printed
    dense = gamma * P @ phi - phi[:, None]
    q = tabular.solve(tabular.MDP(P, R, gamma), tol=1e-12).q
    q_sh = tabular.solve(tabular.MDP(P, R + alpha * dense, gamma), tol=1e-12).q
    np.testing.assert_allclose(q_sh, q - alpha * phi[:, None], atol=1e-9)
    assert np.array_equal(q_sh[:3].argmax(1), q[:3].argmax(1))
    assert np.all(dense[:3, 1] < 0)  # a step toward the goal is penalised


@pytest.mark.claim("sec-6.2.1-optimistic")
def test_vmi_is_optimistic_within_the_premises_and_the_old_example_is_outside():
    from tabular.backups import optimistic_value_iteration

    def fixed(P, R, gamma, method, **kw):
        return optimistic_value_iteration((P, R, np.ones(R.shape, bool)), gamma, method=method,
                                          tol=1e-11, **kw).v

    rng = np.random.default_rng(11)
    gamma, r_max = 0.9, 1.0
    P, R = rng.dirichlet(np.ones(4), (4, 2)), rng.uniform(0, r_max, (4, 2))
    v_max = r_max / (1 - gamma)
    v_emp = fixed(P, R, gamma, "empirical")
    assert v_emp.max() <= v_max
    for w in (0.0, 0.3, 1.0):
        assert np.all(fixed(P, R, gamma, "vmi", weight=w, v_max=v_max) >= v_emp - 1e-9)
    # the former counterexample: empirical reward 2 > r_max = (1 - gamma) V_MAX = 1
    one = np.ones((1, 1, 1)), np.array([[2.0]])
    assert one[1][0, 0] > (1 - gamma) * 10.0
    assert fixed(*one, gamma, "empirical")[0] == pytest.approx(20.0)  # > V_MAX = 10
    assert fixed(*one, gamma, "vmi", weight=0.5, v_max=10.0)[0] == pytest.approx(130 / 11)
