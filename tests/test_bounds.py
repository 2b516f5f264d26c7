"""Tests of :mod:`simlemma.bounds` (thesis chapter 4 and appendix B).

Golden values are worked out by hand, with :class:`fractions.Fraction` doing the arithmetic of
the derivation in each docstring. Properties use bounded hypothesis strategies; the profile
(derandomized in CI) is registered in ``conftest.py``.

Floating-point tolerances: inequalities that hold exactly in real arithmetic are checked up to
a few ulps (``ULPS``) unless the implementation guarantees them bit for bit. Strategies exclude
subnormal floats, where relative accuracy is not defined; the no-NaN grid test covers them.
"""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
import sympy as sp
from hypothesis import example, given
from hypothesis import strategies as st

from simlemma import bounds as b

ULPS = 8 * np.finfo(np.float64).eps


def floats(lo, hi, **kw):
    """Bounded finite floats without NaN or subnormals."""
    return st.floats(lo, hi, allow_nan=False, allow_subnormal=False, **kw)


gammas = floats(0.0, 1.0, exclude_max=True)
moderate_gammas = floats(0.0, 0.95)
eps_ts = floats(0.0, 2.0)
fractions01 = floats(0.0, 1.0)
r_maxes = floats(0.1, 10.0)
horizons = st.integers(1, 200)
n_states_st = st.integers(2, 50)


def _fl(q: F) -> float:
    return float(q)


# ---------------------------------------------------------------------------------------------
# Golden values.
# ---------------------------------------------------------------------------------------------

G, ET, ER = F(1, 2), F(1, 2), F(1, 4)


def test_classic_golden_value():
    """gamma = 1/2, eps_t = 1/2, eps_r = 1/4, r_max = 1 (Eq. 4.4).

    eps_r / (1 - gamma) = (1/4) / (1/2) = 1/2;
    gamma eps_t / (2 (1 - gamma)^2) = (1/2)(1/2) / (2 * 1/4) = (1/4) / (1/2) = 1/2;
    total 1.
    """
    expected = ER / (1 - G) + G * ET / (2 * (1 - G) ** 2)
    assert expected == 1
    assert b.classic(0.5, 0.5, 0.25) == pytest.approx(_fl(expected), rel=1e-15)


def test_tight_golden_value():
    """gamma = 1/2, eps_t = 1/2, eps_r = 1/4, r_max = 1 (Theorem 1, Eq. 4.11).

    1 / (1 - gamma) = 2; 1 - gamma (1 - eps_t / 2) = 1 - (1/2)(3/4) = 5/8;
    (1 - eps_r) / (5/8) = (3/4)(8/5) = 6/5; bound 2 - 6/5 = 4/5.
    """
    expected = 1 / (1 - G) - (1 - ER) / (1 - G * (1 - ET / 2))
    assert expected == F(4, 5)
    assert b.tight(0.5, 0.5, 0.25) == pytest.approx(_fl(expected), rel=1e-15)


def test_tight_scales_with_r_max_golden_value():
    """Same point with r_max = 2 and eps_r = 1/2: r_max/(1-gamma) = 4,
    (r_max - eps_r) / (5/8) = (3/2)(8/5) = 12/5, bound 4 - 12/5 = 8/5 = 2 * (4/5)."""
    expected = 2 / (1 - G) - (2 - 2 * ER) / (1 - G * (1 - ET / 2))
    assert expected == F(8, 5)
    assert b.tight(0.5, 0.5, 0.5, r_max=2.0) == pytest.approx(_fl(expected), rel=1e-15)


def test_classic_vmax_golden_value():
    """gamma = 1/2, eps_t = 1/2, eps_r = 1/4, v_max = 3.

    gamma eps_t v_max / 2 = (1/2)(1/2)(3)/2 = 3/8; (1/4 + 3/8) / (1/2) = (5/8)(2) = 5/4.
    """
    expected = (ER + G * ET * 3 / 2) / (1 - G)
    assert expected == F(5, 4)
    assert b.classic_vmax(0.5, 0.5, 0.25, 3.0) == pytest.approx(_fl(expected), rel=1e-15)


def test_tight_vmax_golden_value():
    """gamma = 1/2, eps_t = 1/2, eps_r = 1/4, v_max = 3 (Theorem 2, Eq. 4.13).

    numerator 1/4 + (1/2)(1/4)(3) = 1/4 + 3/8 = 5/8; denominator 1 - (1/2)(3/4) = 5/8; bound 1.
    """
    expected = (ER + G * (ET / 2) * 3) / (1 - G * (1 - ET / 2))
    assert expected == 1
    assert b.tight_vmax(0.5, 0.5, 0.25, 3.0) == pytest.approx(_fl(expected), rel=1e-15)


def test_classic_finite_golden_value():
    """H = 3, eps_t = 1/2, eps_r = 1/4 (appendix B.2).

    eps_r H = 3/4; eps_t H (H - 1) / 4 = (1/2)(6)/4 = 3/4; total 3/2.
    """
    expected = ER * 3 + ET * 3 * 2 / 4
    assert expected == F(3, 2)
    assert b.classic_finite(3, 0.5, 0.25) == pytest.approx(_fl(expected), rel=1e-15)


def test_tight_finite_golden_value():
    """H = 3, eps_t = 1/2, eps_r = 1/4 (appendix B.2).

    (2 / eps_t)(1 - (3/4)^3) = 4 (1 - 27/64) = 37/16 (= 1 + 3/4 + 9/16);
    bound 3 - (3/4)(37/16) = 3 - 111/64 = 81/64.
    """
    s = (2 / ET) * (1 - (1 - ET / 2) ** 3)
    assert s == 1 + F(3, 4) + F(9, 16)
    expected = 3 - (1 - ER) * s
    assert expected == F(81, 64)
    assert b.tight_finite(3, 0.5, 0.25) == pytest.approx(_fl(expected), rel=1e-15)


def test_options_classic_golden_value():
    """gamma = 1/2, per-entry eps_t = 1/8, eps_r = 1/4, |S| = 3 (Abel et al. 2020).

    (1/4 + 3 (1/8)) / (1/2)^2 = (5/8)(4) = 5/2.
    """
    expected = (ER + 3 * F(1, 8)) / (1 - G) ** 2
    assert expected == F(5, 2)
    assert b.options_classic(0.5, 0.125, 0.25, 3) == pytest.approx(_fl(expected), rel=1e-15)


def test_options_tight_golden_value():
    """gamma = 1/2, per-entry eps_t = 1/8, eps_r = 1/4, |S| = 3 (appendix B.3).

    1/(1 - gamma) = 2; 1 - gamma + (|S| - 1) eps_t = 1/2 + 1/4 = 3/4; (3/4)/(3/4) = 1;
    bound 2 - 1 = 1.
    """
    expected = 1 / (1 - G) - (1 - ER) / (1 - G + 2 * F(1, 8))
    assert expected == 1
    assert b.options_tight(0.5, 0.125, 0.25, 3) == pytest.approx(_fl(expected), rel=1e-15)


def test_optimal_policy_loss_golden_value():
    """Sec. 4.1.5: twice the bound; at the tight golden point 2 * 4/5 = 8/5, classic 2 * 1."""
    assert b.optimal_policy_loss(0.5, 0.5, 0.25) == pytest.approx(1.6, rel=1e-15)
    assert b.optimal_policy_loss(0.5, 0.5, 0.25, bound="classic") == pytest.approx(2.0)
    assert b.optimal_policy_loss(0.5, 0.5, 0.25, bound="tight_vmax", v_max=3.0) == pytest.approx(
        2.0
    )
    assert b.optimal_policy_loss(0.5, 0.5, 0.25, bound="classic_vmax", v_max=3.0) == pytest.approx(
        2.5
    )


def test_drift_golden_values():
    """eps_t = 1/2, t = 3: overlap (3/4)^3 = 27/64 (Eq. 4.10); L1 recursion 3 (1/2) = 3/2;
    L1 from overlap 2 (1 - 27/64) = 74/64 = 37/32 (Eq. 4.8)."""
    assert b.overlap_drift(0.5, 3) == pytest.approx(27 / 64, rel=1e-15)
    assert b.l1_drift(0.5, 3) == 1.5
    assert b.l1_drift_from_overlap(0.5, 3) == pytest.approx(37 / 32, rel=1e-15)


def test_overlap_golden_value():
    """p = (1/2, 1/2, 0), p_hat = (1/4, 1/4, 1/2): min = (1/4, 1/4, 0), mass 1/2;
    ||p - p_hat||_1 = 1/4 + 1/4 + 1/2 = 1 and 1 - 1/2 = 1/2 (Eq. 4.8)."""
    p, q = [0.5, 0.5, 0.0], [0.25, 0.25, 0.5]
    np.testing.assert_array_equal(b.overlap(p, q), [0.25, 0.25, 0.0])
    assert b.overlap_mass(p, q) == 0.5


# ---------------------------------------------------------------------------------------------
# Tight never exceeds classic.
# ---------------------------------------------------------------------------------------------


@given(gammas, eps_ts, fractions01, r_maxes)
@example(0.0, 0.0, 0.0, 1.0)
@example(0.99, 2.0, 1.0, 1.0)
def test_tight_never_exceeds_classic(gamma, eps_t, frac, r_max):
    """1 - gamma + gamma eps_t/2 >= 1 - gamma, and the implementation keeps this bit for bit."""
    eps_r = frac * r_max
    assert b.tight(gamma, eps_t, eps_r, r_max) <= b.classic(gamma, eps_t, eps_r, r_max)


@given(gammas, eps_ts, fractions01, r_maxes)
def test_tight_vmax_never_exceeds_classic_vmax(gamma, eps_t, frac, v_max):
    eps_r = frac * v_max
    assert b.tight_vmax(gamma, eps_t, eps_r, v_max) <= b.classic_vmax(gamma, eps_t, eps_r, v_max)


@given(horizons, eps_ts, fractions01, r_maxes)
@example(1, 2.0, 1.0, 1.0)
def test_tight_finite_never_exceeds_classic_finite(horizon, eps_t, frac, r_max):
    """S <= H and 1 - (1 - x)^t <= t x (Bernoulli)."""
    eps_r = frac * r_max
    tight = b.tight_finite(horizon, eps_t, eps_r, r_max)
    assert tight <= b.classic_finite(horizon, eps_t, eps_r, r_max) * (1 + ULPS)


@given(gammas, fractions01, fractions01, n_states_st, r_maxes)
def test_options_tight_never_exceeds_options_classic(gamma, eps_frac, frac, n_states, r_max):
    eps_t, eps_r = eps_frac * gamma, frac * r_max
    tight = b.options_tight(gamma, eps_t, eps_r, n_states, r_max)
    assert tight <= b.options_classic(gamma, eps_t, eps_r, n_states, r_max) * (1 + ULPS)


# ---------------------------------------------------------------------------------------------
# Stable forms equal the printed formulas (where the printed ones are themselves accurate).
# ---------------------------------------------------------------------------------------------


@given(moderate_gammas, floats(0.05, 2.0), floats(0.05, 1.0), r_maxes)
def test_tight_stable_form_equals_printed_formula(gamma, eps_t, frac, r_max):
    eps_r = frac * r_max
    printed = r_max / (1 - gamma) - (r_max - eps_r) / (1 - gamma * (1 - eps_t / 2))
    np.testing.assert_allclose(b.tight(gamma, eps_t, eps_r, r_max), printed, rtol=1e-12)


@given(moderate_gammas, floats(0.05, 2.0), floats(0.05, 1.0), r_maxes)
def test_tight_vmax_stable_form_equals_printed_formula(gamma, eps_t, frac, v_max):
    eps_r = frac * v_max
    printed = (eps_r + gamma * (eps_t / 2) * v_max) / (1 - gamma * (1 - eps_t / 2))
    np.testing.assert_allclose(b.tight_vmax(gamma, eps_t, eps_r, v_max), printed, rtol=1e-12)


@given(st.integers(1, 60), floats(0.05, 2.0), floats(0.05, 1.0), r_maxes)
def test_tight_finite_stable_form_equals_printed_formula(horizon, eps_t, frac, r_max):
    eps_r = frac * r_max
    printed = horizon * r_max - (r_max - eps_r) * (2 / eps_t) * (1 - (1 - eps_t / 2) ** horizon)
    np.testing.assert_allclose(b.tight_finite(horizon, eps_t, eps_r, r_max), printed, rtol=1e-12)


@given(floats(0.1, 0.95), floats(0.05, 1.0), floats(0.05, 1.0), n_states_st, r_maxes)
def test_options_tight_stable_form_equals_printed_formula(gamma, eps_frac, frac, n, r_max):
    eps_t, eps_r = eps_frac * gamma, frac * r_max
    printed = r_max / (1 - gamma) - (r_max - eps_r) / (1 - gamma + (n - 1) * eps_t)
    np.testing.assert_allclose(b.options_tight(gamma, eps_t, eps_r, n, r_max), printed, rtol=1e-12)


@given(st.integers(1, 30), floats(1e-300, 1e-3), fractions01)
@example(30, 1e-12, 0.0)
@example(2, 1e-300, 0.0)
def test_tight_finite_is_accurate_for_tiny_eps_t(horizon, eps_t, eps_r):
    """Exact rational reference: H - (1 - eps_r) sum_{t<H} (1 - eps_t/2)^t."""
    x = F(eps_t) / 2
    s = sum((1 - x) ** t for t in range(horizon))
    exact = horizon - (1 - F(eps_r)) * s
    got = b.tight_finite(horizon, eps_t, eps_r)
    if exact == 0:
        assert got == 0.0
    else:
        assert abs(F(got) - exact) <= F(1e-14) * exact


@given(gammas, floats(1e-300, 1e-3), floats(0.0, 1e-3))
@example(1e-300, 1e-300, 0.0)
def test_tight_is_accurate_for_tiny_errors(gamma, eps_t, eps_r):
    """Exact rational reference of Eq. 4.11, where the printed form would cancel. Relative
    accuracy 1e-14 down to 1e-300; values below the float64 range may round to 0."""
    g, x, er = F(gamma), F(eps_t) / 2, F(eps_r)
    exact = 1 / (1 - g) - (1 - er) / (1 - g * (1 - x))
    got = b.tight(gamma, eps_t, eps_r)
    assert abs(F(got) - exact) <= F(1e-14) * exact + F(1e-300)


# ---------------------------------------------------------------------------------------------
# Linearisation (sympy).
# ---------------------------------------------------------------------------------------------


def _first_order(expr, eps_t, eps_r):
    s = sp.Symbol("s", positive=True)
    scaled = expr.subs({eps_t: s * eps_t, eps_r: s * eps_r}, simultaneous=True)
    return sp.series(scaled, s, 0, 2).removeO().subs(s, 1)


def test_classic_is_first_order_taylor_expansion_of_tight():
    g, et, er, r = sp.symbols("gamma eps_t eps_r r_max", positive=True)
    tight = r / (1 - g) - (r - er) / (1 - g * (1 - et / 2))
    classic = er / (1 - g) + g * et * r / (2 * (1 - g) ** 2)
    assert sp.simplify(_first_order(tight, et, er) - classic) == 0


def test_classic_vmax_is_first_order_taylor_expansion_of_tight_vmax():
    g, et, er, v = sp.symbols("gamma eps_t eps_r v_max", positive=True)
    tight = (er + g * (et / 2) * v) / (1 - g * (1 - et / 2))
    classic = (er + g * et * v / 2) / (1 - g)
    assert sp.simplify(_first_order(tight, et, er) - classic) == 0


@pytest.mark.parametrize("horizon", [1, 2, 3, 5, 8, 13])
def test_classic_finite_is_first_order_taylor_expansion_of_tight_finite(horizon):
    et, er, r = sp.symbols("eps_t eps_r r_max", positive=True)
    tight = horizon * r - (r - er) * (2 / et) * (1 - (1 - et / 2) ** horizon)
    classic = er * horizon + et * r * horizon * (horizon - 1) / sp.Integer(4)
    assert sp.simplify(_first_order(tight, et, er) - classic) == 0


def test_options_tight_linearisation_is_below_the_abel_bound():
    """Unlike Eq. 4.4, the Abel et al. bound is not the linearisation of the options bound:
    the expansion is eps_r/(1-gamma) + (|S|-1) eps_t r_max/(1-gamma)^2, smaller termwise."""
    g, et, er, r, n = sp.symbols("gamma eps_t eps_r r_max n", positive=True)
    tight = r / (1 - g) - (r - er) / (1 - g + (n - 1) * et)
    linear = _first_order(tight, et, er)
    assert sp.simplify(linear - (er / (1 - g) + (n - 1) * et * r / (1 - g) ** 2)) == 0
    abel = (er + n * et * r) / (1 - g) ** 2
    gap = sp.simplify(abel - linear)
    assert sp.simplify(gap - (er * g / (1 - g) ** 2 + et * r / (1 - g) ** 2)) == 0


# ---------------------------------------------------------------------------------------------
# Monotonicity.
# ---------------------------------------------------------------------------------------------


def _discounted(name, gamma, eps_t, eps_r):
    if name.endswith("_vmax"):
        return b.BOUNDS[name](gamma, eps_t, eps_r, 2.0)
    return b.BOUNDS[name](gamma, eps_t, eps_r)


def test_tight_vmax_is_monotone_in_eps_t_only_in_its_tightness_range():
    """Documented counterexample: eps_r = 1 > (1 - gamma) v_max = 0.5 (gamma 0.75, v_max 2):
    the bound is 4 at eps_t = 0 but 2.8 at eps_t = 1."""
    assert b.tight_vmax(0.75, 0.0, 1.0, 2.0) == pytest.approx(4.0)
    assert b.tight_vmax(0.75, 1.0, 1.0, 2.0) == pytest.approx(2.8)


@pytest.mark.parametrize("name", ["classic", "tight", "classic_vmax", "tight_vmax"])
@given(gamma=gammas, e1=eps_ts, e2=eps_ts, eps_r=fractions01)
def test_discounted_bounds_are_monotone_in_eps_t(name, gamma, e1, e2, eps_r):
    """For tight_vmax only within its tightness range eps_r <= (1 - gamma) v_max (v_max = 2)."""
    if name == "tight_vmax":
        eps_r = min(eps_r, (1 - gamma) * 2.0)
    lo, hi = sorted((e1, e2))
    assert _discounted(name, gamma, lo, eps_r) <= _discounted(name, gamma, hi, eps_r) * (1 + ULPS)


@pytest.mark.parametrize("name", ["classic", "tight", "classic_vmax", "tight_vmax"])
@given(gamma=gammas, eps_t=eps_ts, r1=fractions01, r2=fractions01)
def test_discounted_bounds_are_monotone_in_eps_r(name, gamma, eps_t, r1, r2):
    lo, hi = sorted((r1, r2))
    assert _discounted(name, gamma, eps_t, lo) <= _discounted(name, gamma, eps_t, hi) * (1 + ULPS)


@pytest.mark.parametrize("name", ["classic_finite", "tight_finite"])
@given(horizon=horizons, e1=eps_ts, e2=eps_ts, r1=fractions01, r2=fractions01)
def test_finite_bounds_are_monotone_in_eps_t_and_eps_r(name, horizon, e1, e2, r1, r2):
    f = b.BOUNDS[name]
    (elo, ehi), (rlo, rhi) = sorted((e1, e2)), sorted((r1, r2))
    assert f(horizon, elo, rlo) <= f(horizon, ehi, rlo) * (1 + ULPS)
    assert f(horizon, elo, rlo) <= f(horizon, elo, rhi) * (1 + ULPS)


@pytest.mark.parametrize("name", ["options_classic", "options_tight"])
@given(gamma=gammas, e1=fractions01, e2=fractions01, r1=fractions01, r2=fractions01, n=n_states_st)
def test_options_bounds_are_monotone_in_eps_t_and_eps_r(name, gamma, e1, e2, r1, r2, n):
    f = b.BOUNDS[name]
    (elo, ehi), (rlo, rhi) = sorted((e1 * gamma, e2 * gamma)), sorted((r1, r2))
    assert f(gamma, elo, rlo, n) <= f(gamma, ehi, rlo, n) * (1 + ULPS)
    assert f(gamma, elo, rlo, n) <= f(gamma, elo, rhi, n) * (1 + ULPS)


@given(horizons, st.integers(0, 10), eps_ts, fractions01)
def test_tight_finite_is_monotone_in_horizon(horizon, extra, eps_t, eps_r):
    lo = b.tight_finite(horizon, eps_t, eps_r)
    assert lo <= b.tight_finite(horizon + extra, eps_t, eps_r) * (1 + ULPS)


# ---------------------------------------------------------------------------------------------
# Reduces-to cases.
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["classic", "tight", "classic_vmax", "tight_vmax"])
@given(eps_t=eps_ts, eps_r=fractions01)
def test_gamma_zero_reduces_to_eps_r(name, eps_t, eps_r):
    """Only the first reward counts when gamma = 0 (first remark after Theorem 1)."""
    assert _discounted(name, 0.0, eps_t, eps_r) == eps_r


@pytest.mark.parametrize(
    "call",
    [
        lambda: b.classic(0.9, 0.0, 0.0),
        lambda: b.tight(0.9, 0.0, 0.0),
        lambda: b.classic_vmax(0.9, 0.0, 0.0, 5.0),
        lambda: b.tight_vmax(0.9, 0.0, 0.0, 5.0),
        lambda: b.classic_finite(50, 0.0, 0.0),
        lambda: b.tight_finite(50, 0.0, 0.0),
        lambda: b.options_classic(0.9, 0.0, 0.0, 7),
        lambda: b.options_tight(0.9, 0.0, 0.0, 7),
        lambda: b.optimal_policy_loss(0.9, 0.0, 0.0),
        lambda: b.l1_drift(0.0, 9),
        lambda: b.l1_drift_from_overlap(0.0, 9),
    ],
)
def test_zero_error_reduces_to_zero(call):
    """Identical models have identical values (third remark after Theorem 1)."""
    assert call() == 0.0


@given(gammas, eps_ts, r_maxes)
def test_tight_with_eps_r_equal_r_max_reduces_to_v_max(gamma, eps_t, r_max):
    """eps_r = r_max: completely different rewards, so the bound is V_MAX (second remark)."""
    np.testing.assert_allclose(b.tight(gamma, eps_t, r_max, r_max), r_max / (1 - gamma), rtol=1e-15)


@given(horizons, eps_ts, r_maxes)
def test_tight_finite_with_eps_r_equal_r_max_reduces_to_h_r_max(horizon, eps_t, r_max):
    assert b.tight_finite(horizon, eps_t, r_max, r_max) == horizon * r_max


@given(gammas, fractions01, n_states_st, r_maxes)
def test_options_tight_with_eps_r_equal_r_max_reduces_to_v_max(gamma, eps_frac, n, r_max):
    value = b.options_tight(gamma, eps_frac * gamma, r_max, n, r_max)
    np.testing.assert_allclose(value, r_max / (1 - gamma), rtol=1e-15)


@given(gammas, eps_ts, fractions01, r_maxes)
def test_tight_vmax_with_v_max_from_r_max_reduces_to_tight(gamma, eps_t, frac, r_max):
    """Theorem 2 with V_MAX = r_max / (1 - gamma) is Theorem 1 (the thesis says "Theorem 2")."""
    eps_r = frac * r_max
    v_max = r_max / (1 - gamma)
    np.testing.assert_allclose(
        b.tight_vmax(gamma, eps_t, eps_r, v_max), b.tight(gamma, eps_t, eps_r, r_max), rtol=1e-12
    )


@given(gammas, eps_ts, r_maxes)
def test_tight_vmax_equals_v_max_at_the_end_of_its_tightness_range(gamma, eps_t, v_max):
    """At eps_r = (1 - gamma) v_max: (eps_r + g x v) / (1 - g + g x) = v for every eps_t."""
    at = (1 - gamma) * v_max
    np.testing.assert_allclose(b.tight_vmax(gamma, eps_t, at, v_max), v_max, rtol=1e-12)


@given(floats(0.34, 0.99), floats(0.0, 2.0), floats(1.01, 1.5), r_maxes)
def test_tight_vmax_is_vacuous_above_its_tightness_range(gamma, eps_t, factor, v_max):
    """eps_r > (1 - gamma) v_max makes the formula exceed v_max, a trivial bound."""
    eps_r = factor * (1 - gamma) * v_max  # <= v_max because gamma >= 1/3
    assert b.tight_vmax(gamma, eps_t, eps_r, v_max) > v_max


@given(gammas, floats(0.0, 2.0), floats(0.0, 2.0), floats(1.0, 3.0), r_maxes)
def test_tight_vmax_decreases_in_eps_t_above_its_tightness_range(gamma, e1, e2, factor, v_max):
    """d/dx (e + g x v)/(1 - g + g x) = g ((1 - g) v - e) / (1 - g + g x)^2: the bound is
    non-increasing in eps_t when eps_r >= (1 - gamma) v_max (it starts at eps_r / (1 - gamma))."""
    eps_r = min(v_max, factor * (1 - gamma) * v_max)
    lo, hi = sorted((e1, e2))
    assert b.tight_vmax(gamma, hi, eps_r, v_max) <= b.tight_vmax(gamma, lo, eps_r, v_max) * (
        1 + ULPS
    )


@given(horizons, fractions01)
def test_tight_finite_at_eps_t_zero_is_eps_r_h(horizon, eps_r):
    """The removable 0/0 of (2/eps_t)(1 - (1 - eps_t/2)^H) at eps_t = 0 has the limit H."""
    assert b.tight_finite(horizon, 0.0, eps_r) == eps_r * horizon


@given(st.integers(1, 10**6), fractions01)
def test_tight_finite_is_continuous_as_eps_t_goes_to_zero(horizon, eps_r):
    """Between eps_t = 1e-9 and 0 the bound moves by at most the classic slope, eps_t H^2/4."""
    near = b.tight_finite(horizon, 1e-9, eps_r)
    at = b.tight_finite(horizon, 0.0, eps_r)
    assert at <= near <= at + 1e-9 * horizon * (horizon - 1) / 4 * (1 + 1e-12) + ULPS * at


# ---------------------------------------------------------------------------------------------
# Tightness witnesses (exact linear solves) and the drift recursion on random chains.
# ---------------------------------------------------------------------------------------------


def _two_state_gap(gamma, eps_t, r_top, r_hat_top):
    """Sec. 4.1.4 / 4.2.1: both states self-loop; the estimate leaks eps_t/2 to state 2."""
    x = eps_t / 2
    P = np.eye(2)
    P_hat = np.array([[1 - x, x], [0.0, 1.0]])
    v = np.linalg.solve(np.eye(2) - gamma * P, [r_top, 0.0])
    v_hat = np.linalg.solve(np.eye(2) - gamma * P_hat, [r_hat_top, 0.0])
    return v[0] - v_hat[0]


@given(floats(0.0, 0.9), floats(0.0, 2.0), floats(0.0, 1.0), r_maxes)
def test_tight_is_attained_by_the_two_state_witness(gamma, eps_t, frac, r_max):
    eps_r = frac * r_max
    gap = _two_state_gap(gamma, eps_t, r_max, r_max - eps_r)
    np.testing.assert_allclose(
        gap, b.tight(gamma, eps_t, eps_r, r_max), rtol=1e-9, atol=1e-12 * r_max / (1 - gamma)
    )


@given(floats(0.0, 0.9), floats(0.0, 2.0), floats(0.0, 1.0), r_maxes)
def test_tight_vmax_is_attained_in_its_tightness_range(gamma, eps_t, frac, v_max):
    eps_r = frac * (1 - gamma) * v_max
    r_top = (1 - gamma) * v_max
    gap = _two_state_gap(gamma, eps_t, r_top, r_top - eps_r)
    np.testing.assert_allclose(
        gap, b.tight_vmax(gamma, eps_t, eps_r, v_max), rtol=1e-9, atol=1e-12 * v_max
    )


@given(st.integers(1, 40), floats(0.0, 2.0), floats(0.0, 1.0))
def test_tight_finite_is_attained_by_the_two_state_witness(horizon, eps_t, eps_r):
    x = eps_t / 2
    P_hat = np.array([[1 - x, x], [0.0, 1.0]])
    v, v_hat = np.zeros(2), np.zeros(2)
    for _ in range(horizon):
        v = np.array([1.0, 0.0]) + v
        v_hat = np.array([1.0 - eps_r, 0.0]) + P_hat @ v_hat
    np.testing.assert_allclose(
        v[0] - v_hat[0], b.tight_finite(horizon, eps_t, eps_r), rtol=1e-9, atol=1e-12 * horizon
    )


@given(floats(0.05, 0.9), floats(0.0, 1.0), floats(0.0, 1.0), st.integers(2, 6))
def test_options_tight_is_attained_by_the_uniform_witness(gamma, eps_frac, eps_r, n):
    """Appendix B.3.1: options move uniformly to every other state with discounted mass
    gamma/(|S|-1) (reward 1); the estimate has gamma/(|S|-1) - eps_t and reward 1 - eps_r."""
    eps_t = eps_frac * gamma / (n - 1)
    off = 1 - np.eye(n)
    v = np.linalg.solve(np.eye(n) - gamma / (n - 1) * off, np.ones(n))
    v_hat = np.linalg.solve(np.eye(n) - (gamma / (n - 1) - eps_t) * off, np.full(n, 1 - eps_r))
    np.testing.assert_allclose(
        v[0] - v_hat[0], b.options_tight(gamma, eps_t, eps_r, n), rtol=1e-9, atol=1e-12
    )


@given(st.integers(0, 2**32 - 1), st.integers(2, 6), floats(0.0, 1.0))
def test_state_distributions_respect_the_drift_bounds(seed, n, mix):
    """Eq. 4.10 and the L1 recursion on random chains P, P_hat = (1 - mix) P + mix Q."""
    rng = np.random.default_rng(seed)
    P = rng.dirichlet(np.ones(n), size=n)
    P_hat = (1 - mix) * P + mix * rng.dirichlet(np.ones(n), size=n)
    eps_t = min(2.0, float(np.abs(P - P_hat).sum(axis=1).max()))
    d, d_hat = np.eye(n)[0], np.eye(n)[0]
    for t in range(12):
        l1 = float(np.abs(d - d_hat).sum())
        assert b.overlap_mass(d / d.sum(), d_hat / d_hat.sum()) >= b.overlap_drift(eps_t, t) - 1e-12
        assert l1 <= b.l1_drift_from_overlap(eps_t, t) + 1e-12
        assert l1 <= b.l1_drift(eps_t, t) + 1e-12
        d, d_hat = d @ P, d_hat @ P_hat


# ---------------------------------------------------------------------------------------------
# Overlap and drift relations.
# ---------------------------------------------------------------------------------------------


@given(eps_ts, st.integers(0, 10**6))
@example(2.0, 0)
@example(2.0, 1)
@example(1e-300, 10**6)
def test_l1_drift_from_overlap_never_exceeds_min_of_two_and_l1_drift(eps_t, t):
    assert b.l1_drift_from_overlap(eps_t, t) <= min(2.0, b.l1_drift(eps_t, t))


@given(eps_ts, st.integers(0, 1000))
def test_l1_drift_from_overlap_is_twice_one_minus_overlap_drift(eps_t, t):
    """Eq. 4.8 applied to the bound of Eq. 4.10."""
    np.testing.assert_allclose(
        b.l1_drift_from_overlap(eps_t, t), 2 * (1 - b.overlap_drift(eps_t, t)), atol=1e-13
    )


@given(st.integers(0, 2**32 - 1), st.integers(1, 8), st.integers(1, 4))
def test_overlap_mass_equals_one_minus_half_l1(seed, n, rows):
    rng = np.random.default_rng(seed)
    p = rng.dirichlet(np.ones(n), size=rows)
    q = rng.dirichlet(np.full(n, 0.3), size=rows)
    np.testing.assert_allclose(
        b.overlap_mass(p, q), 1 - np.abs(p - q).sum(axis=-1) / 2, rtol=0, atol=1e-14
    )


def test_overlap_broadcasts_over_leading_axes():
    p = np.full((3, 1, 4), 0.25)
    q = np.eye(4)[None, :2, :]  # (1, 2, 4)
    assert b.overlap(p, q).shape == (3, 2, 4)
    mass = b.overlap_mass(p, q)
    assert mass.shape == (3, 2)
    np.testing.assert_allclose(mass, 0.25)


@pytest.mark.parametrize(
    "p, q, match",
    [
        ([0.5, 0.6], [0.5, 0.5], r"row p sums to"),
        ([0.5, 0.5], [1.2, -0.2], r"p_hat\[1\].*negative"),
        ([0.5, np.nan], [0.5, 0.5], r"p\[1\] = nan is not finite"),
        ([0.5, 0.5], [1.0, 0.0, 0.0], r"same number of states"),
        (0.5, [1.0], r"p must have a non-empty last axis"),
    ],
)
def test_overlap_rejects_non_distributions(p, q, match):
    with pytest.raises(ValueError, match=match):
        b.overlap(p, q)
    with pytest.raises(ValueError, match=match):
        b.overlap_mass(p, q)


# ---------------------------------------------------------------------------------------------
# Shapes and types.
# ---------------------------------------------------------------------------------------------

_SCALAR_CALLS = {
    "classic": (0.9, 0.1, 0.1),
    "tight": (0.9, 0.1, 0.1),
    "classic_vmax": (0.9, 0.1, 0.1, 3.0),
    "tight_vmax": (0.9, 0.1, 0.1, 3.0),
    "classic_finite": (10, 0.1, 0.1),
    "tight_finite": (10, 0.1, 0.1),
    "options_classic": (0.9, 0.01, 0.1, 4),
    "options_tight": (0.9, 0.01, 0.1, 4),
    "optimal_policy_loss": (0.9, 0.1, 0.1),
    "l1_drift": (0.1, 5),
    "l1_drift_from_overlap": (0.1, 5),
    "overlap_drift": (0.1, 5),
    "sharp": (0.9, 0.1, 0.1),
    "sharp_vmax": (0.9, 0.1, 0.1, 3.0),
    "sharp_finite": (10, 0.1, 0.1),
    "options_sharp": (0.9, 0.01, 0.1, 4),
    "optimal_policy_loss_sharp": (0.9, 0.1, 0.1),
    "l1_drift_sharp": (0.1, 5),
}


@pytest.mark.parametrize("name", sorted(_SCALAR_CALLS))
def test_scalar_arguments_give_a_python_float(name):
    value = b.BOUNDS[name](*_SCALAR_CALLS[name])
    assert type(value) is float
    assert np.isfinite(value)


@pytest.mark.parametrize("name", sorted(_SCALAR_CALLS))
def test_bounds_broadcast_to_the_shape_of_the_arguments(name):
    """Each argument in turn becomes a column or a row; the result has the broadcast shape and
    agrees elementwise with scalar calls."""
    args = _SCALAR_CALLS[name]
    for i, a in enumerate(args):
        for j, c in enumerate(args):
            if i >= j:
                continue
            arr_args = list(args)
            arr_args[i] = np.full((3, 1), a)
            arr_args[j] = np.full((1, 2), c)
            out = b.BOUNDS[name](*arr_args)
            assert isinstance(out, np.ndarray)
            assert out.shape == (3, 2)
            np.testing.assert_array_equal(out, b.BOUNDS[name](*args))


def test_array_argument_gives_an_ndarray_even_of_size_one():
    out = b.tight(np.array([0.5]), 0.5, 0.25)
    assert isinstance(out, np.ndarray) and out.shape == (1,)


def test_tight_broadcasts_elementwise_over_a_grid():
    gamma = np.linspace(0, 0.99, 7)[:, None]
    eps = np.linspace(0, 1, 5)[None, :]
    grid = b.tight(gamma, eps, eps)
    expected = [[b.tight(float(g), float(e), float(e)) for e in eps[0]] for g in gamma[:, 0]]
    np.testing.assert_allclose(grid, expected, rtol=0, atol=0)


def test_incompatible_shapes_raise_naming_the_arguments():
    with pytest.raises(ValueError, match=r"gamma \(2,\), eps_t \(3,\)"):
        b.tight([0.1, 0.2], [0.1, 0.2, 0.3], 0.1)


# ---------------------------------------------------------------------------------------------
# Invalid input.
# ---------------------------------------------------------------------------------------------

_BAD = [
    (b.classic, (1.0, 0.1, 0.1), "gamma"),
    (b.classic, (-0.1, 0.1, 0.1), "gamma"),
    (b.classic, (np.nan, 0.1, 0.1), "gamma"),
    (b.classic, (0.5, np.inf, 0.1), "eps_t"),
    (b.classic, (0.5, 2.01, 0.1), "eps_t"),
    (b.classic, (0.5, 0.1, 1.01), "eps_r"),
    (b.tight, (0.5, -1e-9, 0.1), "eps_t"),
    (b.tight, (0.5, 0.1, -0.1), "eps_r"),
    (b.tight, (0.5, 0.1, np.nan), "eps_r"),
    (b.tight, (0.5, 0.1, 0.1, 0.0), "r_max"),
    (b.tight, (0.5, 0.1, 0.1, -1.0), "r_max"),
    (b.tight, (0.5, 0.1, 0.1, np.inf), "r_max"),
    (b.tight, (0.5, 0.1, 1.5, 1.0), "eps_r"),
    (b.tight, ([0.5, 1.0], 0.1, 0.1), r"gamma\[1\]"),
    (b.classic_vmax, (0.5, 0.1, 0.1, 0.0), "v_max"),
    (b.tight_vmax, (0.5, 0.1, 0.1, -2.0), "v_max"),
    (b.tight_vmax, (0.5, 0.1, 2.5, 2.0), "eps_r"),
    (b.tight_vmax, (0.5, 0.1, 0.1, np.nan), "v_max"),
    (b.tight_vmax, (1.5, 0.1, 0.1, 2.0), "gamma"),
    (b.classic_finite, (0, 0.1, 0.1), "horizon"),
    (b.classic_finite, (-3, 0.1, 0.1), "horizon"),
    (b.tight_finite, (2.5, 0.1, 0.1), "horizon"),
    (b.tight_finite, (np.nan, 0.1, 0.1), "horizon"),
    (b.tight_finite, (np.inf, 0.1, 0.1), "horizon"),
    (b.tight_finite, (5, 2.5, 0.1), "eps_t"),
    (b.tight_finite, (5, 0.1, 1.5), "eps_r"),
    (b.tight_finite, (5, 0.1, 0.1, 0.0), "r_max"),
    (b.options_tight, (0.5, 0.6, 0.1, 3), "eps_t.*PER-ENTRY"),
    (b.options_tight, (0.5, -0.1, 0.1, 3), "eps_t"),
    (b.options_tight, (0.5, 0.1, 0.1, 1), "n_states"),
    (b.options_tight, (0.5, 0.1, 0.1, 2.5), "n_states"),
    (b.options_classic, (0.5, 0.1, 0.1, np.nan), "n_states"),
    (b.options_classic, (1.0, 0.1, 0.1, 3), "gamma"),
    (b.options_classic, (0.5, 0.1, 2.0, 3), "eps_r"),
    (b.options_classic, (0.5, 0.1, 0.1, 3, -1.0), "r_max"),
    (b.overlap_drift, (2.5, 3), "eps_t"),
    (b.overlap_drift, (0.5, -1), "t"),
    (b.l1_drift, (0.5, 1.5), "t"),
    (b.l1_drift, (np.inf, 1), "eps_t"),
    (b.l1_drift_from_overlap, (0.5, np.nan), "t"),
    (b.optimal_policy_loss, (1.0, 0.1, 0.1), "gamma"),
]


@pytest.mark.parametrize("func, args, match", _BAD, ids=[f"{f.__name__}-{m}" for f, _, m in _BAD])
def test_invalid_input_raises_value_error_naming_the_argument(func, args, match):
    with pytest.raises(ValueError, match=match):
        func(*args)


def test_optimal_policy_loss_rejects_an_unknown_bound_name():
    with pytest.raises(ValueError, match=r"bound = 'tighter' is not one of"):
        b.optimal_policy_loss(0.5, 0.1, 0.1, bound="tighter")


def test_optimal_policy_loss_vmax_bounds_require_v_max():
    with pytest.raises(ValueError, match="v_max is required"):
        b.optimal_policy_loss(0.5, 0.1, 0.1, bound="tight_vmax")


def test_optimal_policy_loss_rejects_v_max_with_an_r_max_bound():
    with pytest.raises(ValueError, match="v_max = 2.0 is only used"):
        b.optimal_policy_loss(0.5, 0.1, 0.1, bound="tight", v_max=2.0)


def test_optimal_policy_loss_rejects_r_max_with_a_vmax_bound():
    with pytest.raises(ValueError, match="r_max = 2.0 is not used"):
        b.optimal_policy_loss(0.5, 0.1, 0.1, 2.0, bound="classic_vmax", v_max=2.0)


@given(gammas, eps_ts, fractions01, r_maxes)
def test_optimal_policy_loss_is_twice_the_bound(gamma, eps_t, frac, r_max):
    eps_r = frac * r_max
    assert b.optimal_policy_loss(gamma, eps_t, eps_r, r_max) == 2 * b.tight(
        gamma, eps_t, eps_r, r_max
    )


# ---------------------------------------------------------------------------------------------
# No NaN anywhere on a grid that includes the edges.
# ---------------------------------------------------------------------------------------------


def test_no_nan_on_a_grid_including_the_edges():
    g = np.array([0.0, 0.5, 0.9, 0.999999, 1 - 1e-15])[:, None, None]
    et = np.array([0.0, 1e-300, 1e-12, 0.3, 1.0, 2.0 - 1e-16, 2.0])[None, :, None]
    frac = np.array([0.0, 1e-300, 0.5, 1.0])[None, None, :]
    h = np.array([1, 2, 7, 1000, 10**7])[:, None, None]
    t = np.array([0, 1, 2, 50, 10**6])[:, None, None]
    results = {
        "classic": b.classic(g, et, frac),
        "tight": b.tight(g, et, 2.0 * frac, 2.0),
        "classic_vmax": b.classic_vmax(g, et, frac * 3.0, 3.0),
        "tight_vmax": b.tight_vmax(g, et, frac * 3.0, 3.0),
        "classic_finite": b.classic_finite(h, et, frac),
        "tight_finite": b.tight_finite(h, et, frac),
        "options_classic": b.options_classic(g, et / 2 * g, frac, 5),
        "options_tight": b.options_tight(g, et / 2 * g, frac, 5),
        "overlap_drift": b.overlap_drift(et, t),
        "l1_drift": b.l1_drift(et, t),
        "l1_drift_from_overlap": b.l1_drift_from_overlap(et, t),
    }
    for name, value in results.items():
        assert np.all(np.isfinite(value)), name
        assert np.all(value >= 0), name
    np.testing.assert_array_equal(results["overlap_drift"][0], 1.0)  # t = 0: 0 ** 0 = 1
    np.testing.assert_array_equal(results["overlap_drift"][1:, -1], 0.0)  # eps_t = 2, t >= 1


# ---------------------------------------------------------------------------------------------
# Registry.
# ---------------------------------------------------------------------------------------------


def test_registry_lists_every_bound_once_under_its_function_name():
    names = [info.name for info in b.BOUND_INFO]
    assert len(names) == len(set(names))
    assert set(names) == set(_SCALAR_CALLS)
    for info in b.BOUND_INFO:
        assert b.BOUNDS[info.name] is info.func
        assert info.func.__name__ == info.name
        assert info.reference and info.description and "\n" not in info.description
        assert info.kind in {"classic", "tight", "sharp"}
        assert b.BOUND_INFO[[i.name for i in b.BOUND_INFO].index(info.sharp)].kind in {
            "sharp", "tight"}
        assert info.family in {
            "discounted",
            "v_max",
            "finite-horizon",
            "options",
            "policy-loss",
            "drift",
        }


def test_every_public_function_cites_the_thesis():
    for name in b.__all__:
        obj = getattr(b, name)
        if callable(obj) and not isinstance(obj, type):
            doc = obj.__doc__ or ""
            assert "thesis" in doc or "Eq." in doc or "Sec." in doc, name
