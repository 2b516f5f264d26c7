"""Claims of chapters 2, 3, 5, 6 and appendices A, C, D: each check passes under the quick
profile, and the helper pieces (CFN estimator, knownness, printed Eq. D.3) behave as defined."""

import numpy as np
import pytest

from proofs_check.claims import c06_4_d1_distributional as c06_d1
from proofs_check.ledger import PROFILES, REGISTRY, Status, run_check
from tabular import cfn
from tabular import knownness as kn
from tabular.backups import mbie_backup

IDS = [
    "eq-2.2", "eq-2.3", "eq-2.4",
    "sec-3.1.1", "sec-A.1.2", "eq-A.1", "sec-A.1.3", "sec-A.1.4", "sec-3.1.3", "sec-A.2",
    "eq-5.1", "eq-5.6", "alg-2", "eq-5.10", "sec-5.1.1",
    "eq-6.1", "eq-6.2", "sec-6.1.3", "sec-6.2.1", "eq-6.3", "eq-6.4", "eq-6.5", "sec-6.1.2",
    "sec-6.2.2", "sec-6.2.2-vmi", "eq-D.1", "eq-D.3",
    "sec-2.1.3", "sec-3.1.5-prior", "sec-C.4.9", "sec-6.2.1-optimistic", "sec-6.1.3-vmax",
]


@pytest.mark.parametrize("claim_id", [pytest.param(i, marks=pytest.mark.claim(i)) for i in IDS])
def test_every_check_passes_quick(claim_id):
    c = REGISTRY[claim_id]
    assert c.checks
    for name, _ in c.checks:
        ev = run_check(claim_id, name, PROFILES["quick"])
        assert ev["passed"], f"{claim_id}/{name}: {ev['summary']}"


@pytest.mark.claim("sec-A.1.3")
def test_coin_flip_variance_is_the_formula_at_m4_one():
    for n in (1, 2, 7):
        assert cfn.var_z2(n, 1.0) == pytest.approx(2 / n**2 - 2 / n**3)
    _, m4 = cfn.two_point(0.5)
    assert m4 == pytest.approx(1.0)


@pytest.mark.claim("sec-A.2")
def test_linear_cfn_one_hot_weights_are_label_means():
    S = np.eye(2)[[0, 0, 1, 0]]
    c = np.array([1.0, -1.0, 1.0, 1.0])
    np.testing.assert_allclose(cfn.linear_cfn(S, c), [1 / 3, 1.0])
    np.testing.assert_allclose(cfn.linear_cfn_expected_square(S, np.eye(2)), [1 / 3, 1.0])


@pytest.mark.claim("eq-5.10")
def test_covering_knownness_is_an_upper_bound_on_a_line():
    X = np.linspace(0, 1, 11)[:, None]
    Xh = X[kn.covering_set(X, 0.25)]
    q = np.linspace(-1, 2, 31)[:, None]
    assert np.all(kn.approx_knownness(q, Xh, 0.25, 0.5) >= kn.knownness(q, X, 0.5))


@pytest.mark.claim("sec-5.1.1")
def test_full_covering_gives_knownness_one_not_zero():
    Xh = np.array([[0.25], [0.75]])
    q = np.linspace(0, 1, 21)[:, None]
    np.testing.assert_array_equal(kn.approx_knownness(q, Xh, 0.25, 1.0), 1.0)


@pytest.mark.claim("eq-D.3")
def test_printed_d3_differs_from_mbie_and_corrected_agrees():
    p, v = np.array([0.5, 0.5]), np.array([8.0, 9.0])
    r, gamma, eps, v_max = 0.5, 0.9, 0.5, 10.0
    mb = float(mbie_backup(r, p, v, gamma, eps, v_max=v_max))
    printed = c06_d1._construction(r, p, v, gamma, eps, v_max, cut=eps, outer=True)
    assert c06_d1._construction(r, p, v, gamma, eps, v_max) == pytest.approx(mb)
    assert abs(printed - mb) > 0.1


def test_statuses_of_errata():
    for i in ("eq-5.1", "sec-5.1.1", "eq-D.3", "sec-2.1.3", "sec-3.1.5-prior", "sec-C.4.9"):
        assert REGISTRY[i].status is Status.FALSE
    for i in ("eq-2.4", "sec-A.2", "eq-5.10", "sec-6.1.3", "eq-5.2", "eq-6.2"):
        assert REGISTRY[i].status is Status.TEXT_ERROR
    assert REGISTRY["sec-6.2.1-optimistic"].status is Status.HOLDS


@pytest.mark.claim("eq-D.3")
def test_printed_d3_function_is_the_literal_display():
    p, v = np.array([0.5, 0.5]), np.array([8.0, 9.0])
    r, gamma, eps, v_max = 0.5, 0.9, 0.5, 10.0
    # Q_D: targets 7.7 and 8.6, each with mass 1/2; eps_T = 0.5 of the mass cut below V_eps
    assert c06_d1.printed_eq_D_2(r, p, gamma, v) == {r + gamma * 8.0: 0.5, r + gamma * 9.0: 0.5}
    literal = r + gamma * (eps / 2 * v_max + 0.5 * (r + gamma * 9.0))
    assert c06_d1.printed_eq_D_3(r, p, v, gamma, eps, v_max) == pytest.approx(literal)
    corrected = eps / 2 * (r + gamma * v_max) + 0.25 * (r + gamma * 8.0) + 0.5 * (r + gamma * 9.0)
    assert c06_d1.corrected_eq_D_3(r, p, v, gamma, eps, v_max) == pytest.approx(corrected)
    assert float(mbie_backup(r, p, v, gamma, eps, v_max=v_max)) == pytest.approx(corrected)
