"""Tests written for the survivors of the second mutation run (``benchmarks/mutation.py`` over
``simlemma/_bound_kernels.py``, ``simlemma/sharp.py``, ``simlemma/premises.py``, the second
half of ``tabular/optimistic.py``): each fails for a one-node change that every other test and
the ledger let through. Expected values come from the formulas (exact rational arithmetic where
the claim is accuracy), never from copied numbers."""

from __future__ import annotations

import warnings
from fractions import Fraction

import numpy as np
import pytest

import tabular
from simlemma import bounds, premises
from simlemma._bound_kernels import _geometric_sums
from simlemma.sharp import optimal_policy_loss_sharp, sharp_finite

# ---------------------------------------------------------------- argument checks name the pair

#: Index of eps_r and of the reward (or value) range among each family's positional arguments,
#: and valid scalars for the other arguments.
_EPS_R_AND_UPPER = {
    "discounted": (2, 3, [0.9, 0.2, 0.1, 1.0]),
    "v_max": (2, 3, [0.9, 0.2, 0.1, 10.0]),
    "finite-horizon": (2, 3, [7, 0.2, 0.1, 1.0]),
    "options": (2, 4, [0.9, 0.05, 0.1, 3, 1.0]),
    "policy-loss": (2, 3, [0.9, 0.02, 0.01, 1.0]),
}


@pytest.mark.parametrize(
    "name", [i.name for i in bounds.BOUND_INFO if i.family in _EPS_R_AND_UPPER]
)
def test_eps_r_and_its_upper_end_that_do_not_broadcast_are_named_with_their_shapes(name):
    """``eps_r`` of shape (3,) against ``r_max`` (or ``v_max``) of shape (2,), every other
    argument a valid scalar: the broadcasting error names both arguments with their shapes
    (the finiteness-and-shape check runs on every argument before the range checks, which
    would otherwise compare the two arrays and fail with numpy's own message)."""
    info = next(i for i in bounds.BOUND_INFO if i.name == name)
    i_er, i_up, args = _EPS_R_AND_UPPER[info.family]
    args = list(args)
    args[i_er] = np.array([0.0, 0.01, 0.02])
    args[i_up] = np.array([args[i_up], 2.0 * args[i_up]])
    upper = "v_max" if info.family == "v_max" else "r_max"
    with pytest.raises(ValueError, match="cannot be broadcast together") as err:
        info.func(*args)
    assert "eps_r (3,)" in str(err.value) and f"{upper} (2,)" in str(err.value)


# ---------------------------------------------------------------- the horizon sums, accurately


def _exact_sums(x: float, h: int) -> tuple[Fraction, Fraction]:
    """``S = sum_{t<H} (1-x)^t`` and ``D = H - S`` in exact rational arithmetic."""
    fx = Fraction(x)
    s = Fraction(h) if fx == 0 else (1 - (1 - fx) ** h) / fx
    return s, h - s


def _ulps(got: float, exact: Fraction) -> float:
    return float(abs(Fraction(got) - exact)) / float(np.spacing(float(exact)))


#: (H, u = H x) with x in [0, 1]: both sides of the series' range u <= 1, and well beyond it.
_HORIZON_POINTS = [(h, u) for h in (3, 100, 1000)
                   for u in (0.0, 0.3, 0.9, 1.0, 1.5, 1.9, 2.0, 3.0, 8.0) if u <= h]  # fmt: skip


def test_the_geometric_sums_are_accurate_to_a_few_ulps_on_both_sides_of_the_series_range():
    """``_geometric_sums`` (the sums behind appendix B.2's bound) returns ``S`` and ``D`` to
    within 4 ulps of their exact values for every ``u = H x``, inside the binomial series'
    range ``u <= 1`` and beyond it (its docstring: no accuracy lost in either branch)."""
    x = np.array([u / h for h, u in _HORIZON_POINTS])
    h = np.array([float(h) for h, _ in _HORIZON_POINTS])
    s, d = _geometric_sums(x, h)
    for k, (hk, uk) in enumerate(_HORIZON_POINTS):
        want_s, want_d = _exact_sums(float(x[k]), hk)
        assert _ulps(float(s[k]), want_s) <= 4, ("S", hk, uk)
        if want_d:
            assert _ulps(float(d[k]), want_d) <= 4, ("D", hk, uk)
        else:
            assert d[k] == 0.0


def test_appendix_b2s_bound_is_accurate_to_a_few_ulps_beyond_the_series_range():
    """``tight_finite(H, eps_t, 0, 1)`` is ``D(eps_t / 2, H)`` of appendix B.2's improved bound;
    compared with its exact value at ``H eps_t / 2`` between 1 and 3, where a series carried
    past its range loses tens of ulps."""
    for h in (100, 1000):
        for u in (1.5, 1.9, 2.0, 3.0):
            eps_t = 2.0 * u / h
            got = bounds.tight_finite(h, eps_t, 0.0, 1.0)
            _, want = _exact_sums(0.5 * eps_t, h)
            assert _ulps(got, want) <= 4, (h, u)
            assert sharp_finite(h, eps_t, 0.0, 1.0) == got


@pytest.mark.parametrize("func", [bounds.tight_finite, sharp_finite])
def test_the_horizon_bounds_raise_no_floating_point_warning(func):
    """Valid arguments give no RuntimeWarning: neither a short horizon (the series branch, where
    the closed form is masked) nor a horizon of 10^17 (the closed form, where the series is
    masked) evaluates the other branch's formula on values it cannot take."""
    h = np.array([5.0, 40.0, 1e17, 3e17])
    eps_t = np.array([0.01, 0.02, 0.5, 1e-3])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = func(h, eps_t, 0.0, 1.0)
        for k in range(h.size):
            assert func(h[k], eps_t[k], 0.0, 1.0) == out[k]
    assert np.all(np.isfinite(out))


# ---------------------------------------------------------------- Sec. 4.1.5 under Theorem 2


@pytest.mark.parametrize("func", [
    optimal_policy_loss_sharp,
    lambda g, et, er, v_max: bounds.optimal_policy_loss(g, et, er, bound="tight_vmax", v_max=v_max),
])  # fmt: skip
def test_the_v_max_policy_loss_broadcasts_each_argument_alone(func):
    """Sec. 4.1.5 with Theorem 2's premises (``v_max=``): a float for scalar arguments and, when
    any one of gamma, eps_t, eps_r, v_max is an array, an array of its shape holding the scalar
    values."""
    pairs = {"gamma": (0.9, 0.5), "eps_t": (0.02, 0.3), "eps_r": (0.01, 0.2),
             "v_max": (10.0, 4.0)}  # fmt: skip
    base = {k: a for k, (a, _) in pairs.items()}

    def call(**kw):
        kw = {**base, **kw}
        return func(kw["gamma"], kw["eps_t"], kw["eps_r"], v_max=kw["v_max"])

    assert isinstance(call(), float)
    for name, (a, b) in pairs.items():
        out = call(**{name: np.array([a, b])})
        assert isinstance(out, np.ndarray) and out.shape == (2,), name
        want = [call(**{name: a}), call(**{name: b})]
        np.testing.assert_allclose(out, want, rtol=1e-12, err_msg=name)
        assert want[0] != want[1], name


# ---------------------------------------------------------------- premises: the pair's order


def _models(kind: str, S: int = 3):
    rng = np.random.default_rng(7)
    if kind == "option":
        P = rng.dirichlet(np.ones(S), (S, 2)) * 0.9
        return tabular.OptionModel(P, rng.random((S, 2)), 0.9)
    P, R = rng.dirichlet(np.ones(S), (S, 2)), rng.random((S, 2))
    return tabular.MDP(P, R, 0.9) if kind == "mdp" else tabular.FiniteHorizonMDP(P, R, 4)


@pytest.mark.parametrize(
    "func, kind",
    [(premises.transition_error, "mdp"), (premises.reward_error, "mdp"),
     (premises.transition_error, "horizon"), (premises.reward_error, "horizon"),
     (premises.option_transition_error, "option"), (premises.option_reward_error, "option")],
)  # fmt: skip
def test_each_premise_names_the_model_and_the_estimate_in_their_order(func, kind):
    """A bad estimate is named as the estimate (``..._hat``), a bad true model as the model,
    and a size mismatch lists the model's shape first."""
    m = _models(kind)
    with pytest.raises(TypeError, match=r"^mdp_hat must be a tabular"):
        func(m, "not a model")
    with pytest.raises(TypeError, match=r"^mdp must be a tabular"):
        func("not a model", m)
    big = _models(kind, S=4)
    with pytest.raises(ValueError, match=r"got \(3, 2, 3\) and \(4, 2, 4\)"):
        func(m, big)
    if kind == "mdp":
        other = _models("horizon")
        with pytest.raises(TypeError, match=r"got MDP and FiniteHorizonMDP"):
            func(m, other)
