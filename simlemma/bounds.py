r"""Simulation-lemma bounds of thesis chapter 4 and appendix B, one pure function per result.

Conventions (the package README's notation table):

* ``eps_t`` is an **L1** distance between next-state distributions,
  :math:`\|P_s - \hat P_s\|_1 \le \epsilon_T` (Eq. 4.2), so it lies in ``[0, 2]``; the total
  variation distance is ``eps_t / 2``. (The options bounds are the one exception: there
  ``eps_t`` is a per-entry bound on multi-time models, see :func:`options_tight`.)
* ``eps_r`` is a sup-norm reward error, :math:`\|R - \hat R\|_\infty \le \epsilon_R` (Eq. 4.3).
* Rewards lie in ``[0, r_max]``, so ``0 <= eps_r <= r_max`` and
  ``V_MAX = r_max / (1 - gamma)``. The thesis states everything for ``r_max = 1``; the bounds
  here are scaled (both sides of every inequality are homogeneous of degree one in
  ``(eps_r, r_max)``).

Every function broadcasts its arguments against each other (numpy rules), returns a Python
``float`` when every argument is a scalar and an ``ndarray`` otherwise, and raises
``ValueError`` naming the argument and its value for input outside the domain (NaN and
infinity included). Formulas are evaluated in forms that are algebraically equal to the printed
ones but add only non-negative terms, so that a tiny bound keeps full relative accuracy; each
docstring states the printed formula and the form used. No function returns NaN.

The registry :data:`BOUND_INFO` (and the name -> function map :data:`BOUNDS`) lists every bound
with its thesis reference and its family's sharp bound; the command-line table and the
tightness witnesses use it. The sharp bounds (the exact suprema, in every regime) are defined in
:mod:`simlemma.sharp` and re-exported here; the shared checks and kernels are in
``simlemma._bound_kernels``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from tabular._validation import as_float_array, check_distribution_rows

from ._bound_kernels import (
    _EPS_R_HINT,
    _EPS_R_VMAX_HINT,
    Bound,
    _all_scalar,
    _broadcast,
    _discounted_args,
    _drift_args,
    _finite_args,
    _l1_drift_kernel,
    _options_args,
    _options_kernel,
    _pow1m,
    _result,
    _tight_finite_kernel,
    _tight_kernel,
    _tight_vmax_kernel,
)
from .sharp import (
    l1_drift_sharp,
    optimal_policy_loss_sharp,
    options_sharp,
    sharp,
    sharp_finite,
    sharp_vmax,
)

__all__ = [
    "BOUNDS",
    "BOUND_INFO",
    "BoundInfo",
    "classic",
    "classic_finite",
    "classic_vmax",
    "l1_drift",
    "l1_drift_from_overlap",
    "optimal_policy_loss",
    "optimal_policy_loss_sharp",
    "options_classic",
    "options_sharp",
    "options_tight",
    "overlap",
    "overlap_drift",
    "overlap_mass",
    "sharp",
    "sharp_finite",
    "sharp_vmax",
    "l1_drift_sharp",
    "tight",
    "tight_finite",
    "tight_vmax",
]

# Discounted bounds (Sec. 4.1, 4.2, appendix B.1).
# --------------------------------------------------------------------------------------------


def classic(gamma: ArrayLike, eps_t: ArrayLike, eps_r: ArrayLike, r_max: ArrayLike = 1.0) -> Bound:
    r"""Original simulation lemma (thesis Eq. 4.4, proof in appendix B.1 after Jiang 2018).

    .. math::

        |V^\pi_s - \hat V^\pi_s| \le \frac{\epsilon_R}{1-\gamma}
            + \frac{\gamma\,\epsilon_T\,R_{MAX}}{2(1-\gamma)^2}

    In code: ``eps_r / (1 - gamma) + gamma * eps_t * r_max / (2 * (1 - gamma) ** 2)``,
    evaluated as ``eps_r / (1 - gamma) + r_max * (gamma * eps_t / 2) / ((1 - gamma) ** 2)``.

    It solves the recursion of Eq. 4.6, ``D <= eps_r + gamma eps_t r_max / (2 (1 - gamma)) +
    gamma D``, where the value is centred at its midpoint ``r_max / (2 (1 - gamma))`` before
    Hölder's inequality. The thesis prints it for ``r_max = 1``; it is scaled here. As printed
    in the thesis it is **not** clipped at ``V_MAX = r_max / (1 - gamma)``, although
    ``V_MAX`` is a trivial bound; for large misspecification the returned value exceeds it.

    Parameters
    ----------
    gamma : array_like
        Discount factor in ``[0, 1)``.
    eps_t : array_like
        L1 distance between next-state distributions, Eq. 4.2, in ``[0, 2]`` (total variation
        is ``eps_t / 2``).
    eps_r : array_like
        Sup-norm reward error, Eq. 4.3, in ``[0, r_max]``.
    r_max : array_like, optional
        Rewards of both MDPs lie in ``[0, r_max]``; ``r_max > 0``. Default 1 (the thesis).

    Returns
    -------
    float or ndarray
        The bound on ``|V^pi_s - V_hat^pi_s|``, of the broadcast shape of the arguments (a
        ``float`` if they are all scalars).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite or outside its range, naming it and its value.
    """
    scalar = _all_scalar(gamma, eps_t, eps_r, r_max)
    g, et, er, r = _discounted_args(gamma, eps_t, eps_r, r_max, "r_max", _EPS_R_HINT)
    one_m_g = 1.0 - g
    # Same operation order as in `tight`, so that tight <= classic holds bit for bit.
    value = er / one_m_g + r * (g * (0.5 * et)) / (one_m_g * one_m_g)
    return _result(value, scalar, "classic")


def tight(gamma: ArrayLike, eps_t: ArrayLike, eps_r: ArrayLike, r_max: ArrayLike = 1.0) -> Bound:
    r"""Improved simulation lemma, thesis Theorem 1, Eq. 4.11 (scaled to rewards in [0, r_max]).

    .. math::

        |V^\pi_s - \hat V^\pi_s| \le \frac{R_{MAX}}{1-\gamma}
            - \frac{R_{MAX} - \epsilon_R}{1 - \gamma(1 - \epsilon_T/2)}

    In code (printed form): ``r_max / (1 - gamma) - (r_max - eps_r) / (1 - gamma * (1 - x))``
    with ``x = eps_t / 2``. The printed form cancels catastrophically when the bound is small,
    so it is evaluated in the algebraically equal form

    ``eps_r / (1 - gamma) + (r_max - eps_r) * gamma * x / ((1 - gamma) * (1 - gamma + gamma x))``

    (equivalently ``(eps_r (1 - gamma) + gamma x r_max) / ((1 - gamma)(1 - gamma + gamma x))``),
    a sum of non-negative terms with full relative accuracy; it returns ``eps_r`` exactly at
    ``gamma = 0`` and ``V_MAX = r_max / (1 - gamma)`` exactly at ``eps_r = r_max``.

    The bound is attained (Sec. 4.1.4): two self-looping states with rewards ``r_max`` and 0;
    the estimate lowers the reward of the first by ``eps_r`` and leaks ``x`` of its
    self-transition to the second. Its first-order Taylor expansion at ``eps_t = eps_r = 0`` is
    :func:`classic`, and ``tight <= classic`` everywhere (the denominator
    ``1 - gamma + gamma x`` is at least ``1 - gamma``).

    Parameters
    ----------
    gamma : array_like
        Discount factor in ``[0, 1)``.
    eps_t : array_like
        L1 distance between next-state distributions, Eq. 4.2, in ``[0, 2]`` (total variation
        is ``eps_t / 2``).
    eps_r : array_like
        Sup-norm reward error, Eq. 4.3, in ``[0, r_max]``.
    r_max : array_like, optional
        Rewards of both MDPs lie in ``[0, r_max]``; ``r_max > 0``. Default 1 (the thesis).

    Returns
    -------
    float or ndarray
        The bound, of the broadcast shape of the arguments (a ``float`` for scalars).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite or outside its range, naming it and its value.
    """
    scalar = _all_scalar(gamma, eps_t, eps_r, r_max)
    g, et, er, r = _discounted_args(gamma, eps_t, eps_r, r_max, "r_max", _EPS_R_HINT)
    return _result(_tight_kernel(g, et, er, r), scalar, "tight")




def classic_vmax(gamma: ArrayLike, eps_t: ArrayLike, eps_r: ArrayLike, v_max: ArrayLike) -> Bound:
    r"""Classic simulation lemma with a known value bound (Eq. 4.6 with the value centred at
    ``V_MAX / 2``, as in Jiang 2018 and appendix B.1); the comparator of Theorem 2.

    .. math::

        |V^\pi_s - \hat V^\pi_s| \le \frac{\epsilon_R + \gamma\,\epsilon_T V_{MAX} / 2}{1-\gamma}

    In code: ``(eps_r + gamma * (eps_t / 2) * v_max) / (1 - gamma)``.

    It solves ``D <= eps_r + gamma eps_t ||V - v_max/2||_inf + gamma D`` with
    ``||V - v_max / 2||_inf <= v_max / 2``, valid when ``0 <= V, V_hat <= v_max``. Not clipped at
    ``v_max`` (which is itself a trivial bound).

    Parameters
    ----------
    gamma : array_like
        Discount factor in ``[0, 1)``.
    eps_t : array_like
        L1 distance between next-state distributions, Eq. 4.2, in ``[0, 2]`` (total variation
        is ``eps_t / 2``).
    eps_r : array_like
        Sup-norm reward error, in ``[0, v_max]`` (non-negative rewards and values make every
        reward at most ``v_max``).
    v_max : array_like
        Bound ``0 <= V^pi_s, V_hat^pi_s <= v_max`` for all policies and states; ``v_max > 0``.

    Returns
    -------
    float or ndarray
        The bound, of the broadcast shape of the arguments (a ``float`` for scalars).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite or outside its range, naming it and its value.
    """
    scalar = _all_scalar(gamma, eps_t, eps_r, v_max)
    g, et, er, v = _discounted_args(gamma, eps_t, eps_r, v_max, "v_max", _EPS_R_VMAX_HINT)
    value = (er + (g * (0.5 * et)) * v) / (1.0 - g)
    return _result(value, scalar, "classic_vmax")


def tight_vmax(gamma: ArrayLike, eps_t: ArrayLike, eps_r: ArrayLike, v_max: ArrayLike) -> Bound:
    r"""V_MAX-dependent bound, thesis Theorem 2, Eq. 4.13.

    .. math::

        |V^\pi_s - \hat V^\pi_s| \le
            \frac{\epsilon_R + \gamma \frac{\epsilon_T}{2} V_{MAX}}{1 - \gamma(1 - \epsilon_T/2)}

    In code: ``(eps_r + gamma * x * v_max) / (1 - gamma + gamma * x)`` with ``x = eps_t / 2``
    (the printed denominator ``1 - gamma * (1 - x)`` rewritten without cancellation).

    It solves the recursion of Eq. 4.12,
    ``D <= eps_r + gamma x v_max + gamma (1 - x) D``. With ``v_max = r_max / (1 - gamma)`` it
    equals :func:`tight` (Theorem 1).

    Notes
    -----
    * Tightness (Sec. 4.2.1) is claimed, and the witness exists, only for
      ``eps_r <= (1 - gamma) v_max``. For larger ``eps_r`` the formula exceeds ``v_max``
      (``(eps_r + gamma x v) / (1 - gamma + gamma x) > v`` iff ``eps_r > (1 - gamma) v``), so
      it is vacuous: ``0 <= V, V_hat <= v_max`` already gives ``|V - V_hat| <= v_max``. It is
      returned unclipped, as printed. In that regime it is also *decreasing* in ``eps_t``
      (``d/dx = gamma ((1 - gamma) v_max - eps_r) / (1 - gamma + gamma x)^2``), from
      ``eps_r / (1 - gamma)`` at ``eps_t = 0`` down to ``eps_r + gamma v_max`` at
      ``eps_t = 2``; it is non-decreasing in ``eps_t`` exactly when
      ``eps_r <= (1 - gamma) v_max``, and always non-decreasing in ``eps_r``.
    * Thesis errata. (i) The remark after Theorem 2, "when ``V_MAX = 1/(1-gamma)`` this bound
      exactly matches Theorem 2", means Theorem 1. (ii) The step before Eq. 4.12 cites
      "``||P_bar||_1 <= 1 - eps_T/2`` from Equation 4.9", but Eq. 4.9 is the lower bound
      ``||P_bar||_1 >= 1 - eps_T/2``. The step is still valid: with ``m = ||P_bar||_1`` the
      bracket is ``(1 - m) V_MAX + m ||V - V_hat||_inf``, a convex combination that is
      non-increasing in ``m`` because ``||V - V_hat||_inf <= V_MAX``; so it is largest at the
      smallest admissible ``m = 1 - eps_T/2``, i.e. with weight at most ``eps_T/2`` on
      ``V_MAX``.

    Parameters
    ----------
    gamma : array_like
        Discount factor in ``[0, 1)``.
    eps_t : array_like
        L1 distance between next-state distributions, Eq. 4.2, in ``[0, 2]`` (total variation
        is ``eps_t / 2``).
    eps_r : array_like
        Sup-norm reward error, in ``[0, v_max]``.
    v_max : array_like
        Bound ``0 <= V^pi_s, V_hat^pi_s <= v_max`` for all policies and states; ``v_max > 0``.

    Returns
    -------
    float or ndarray
        The bound, of the broadcast shape of the arguments (a ``float`` for scalars).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite or outside its range, naming it and its value.
    """
    scalar = _all_scalar(gamma, eps_t, eps_r, v_max)
    g, et, er, v = _discounted_args(gamma, eps_t, eps_r, v_max, "v_max", _EPS_R_VMAX_HINT)
    return _result(_tight_vmax_kernel(g, et, er, v), scalar, "tight_vmax")




# --------------------------------------------------------------------------------------------
# Finite horizon (appendix B.2).
# --------------------------------------------------------------------------------------------




def classic_finite(
    horizon: ArrayLike, eps_t: ArrayLike, eps_r: ArrayLike, r_max: ArrayLike = 1.0
) -> Bound:
    r"""Classic finite-horizon, undiscounted simulation lemma (thesis appendix B.2).

    .. math::

        |V^\pi_{0,s} - \hat V^\pi_{0,s}| \le \epsilon_R H + \epsilon_T R_{MAX} \frac{H(H-1)}{4}

    In code: ``eps_r * H + eps_t * r_max * H * (H - 1) / 4``.

    It sums the per-step recursion ``D_h <= eps_r + eps_t r_max (H - h - 1) / 2 + D_{h+1}``
    (the value at step ``h + 1`` lies in ``[0, (H - h - 1) r_max]`` and is centred at its
    midpoint). Not clipped at ``H r_max``.

    Parameters
    ----------
    horizon : array_like of int
        Number of steps ``H >= 1`` (integers, or integral floats). ``H = 0`` is rejected: the
        bound would be the empty sum 0, but a process with no steps is not a use case.
    eps_t : array_like
        L1 distance between next-state distributions, in ``[0, 2]`` (total variation is
        ``eps_t / 2``), at every step.
    eps_r : array_like
        Sup-norm reward error, in ``[0, r_max]``.
    r_max : array_like, optional
        Per-step rewards lie in ``[0, r_max]``; ``r_max > 0``. Default 1.

    Returns
    -------
    float or ndarray
        The bound, of the broadcast shape of the arguments (a ``float`` for scalars).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite, out of range, or ``horizon`` is not an integer.
    """
    scalar = _all_scalar(horizon, eps_t, eps_r, r_max)
    h, et, er, r = _finite_args(horizon, eps_t, eps_r, r_max)
    value = er * h + et * r * (h * (h - 1.0)) / 4.0
    return _result(value, scalar, "classic_finite")


def tight_finite(
    horizon: ArrayLike, eps_t: ArrayLike, eps_r: ArrayLike, r_max: ArrayLike = 1.0
) -> Bound:
    r"""Improved finite-horizon, undiscounted simulation lemma (thesis appendix B.2).

    .. math::

        |V^\pi_{0,s} - \hat V^\pi_{0,s}| \le H R_{MAX}
            - (R_{MAX} - \epsilon_R) \frac{2}{\epsilon_T}\left(1 - (1 - \epsilon_T/2)^H\right)

    In code (printed form): ``H * r_max - (r_max - eps_r) * S`` with
    ``S = sum_{t<H} (1 - x) ** t = (1 - (1 - x) ** H) / x`` and ``x = eps_t / 2``. The printed
    ``2 / eps_t`` has a removable 0/0 at ``eps_t = 0``, where ``S = H`` and the bound is
    ``eps_r * H``. Evaluated in the algebraically equal form

    ``eps_r * H + (r_max - eps_r) * D``, ``D = H - S = sum_{t<H} (1 - (1 - x) ** t)``,

    with ``D`` from a binomial series when ``H x <= 1`` and from
    ``H + expm1(H log1p(-x)) / x`` otherwise (see ``_geometric_sums``), accurate to a few ulps
    relative for all ``eps_t`` including tiny ones; continuous at ``eps_t -> 0``, exactly
    ``eps_r H`` at ``eps_t = 0`` and exactly ``H r_max`` at ``eps_r = r_max``.

    ``tight_finite <= classic_finite``: ``S <= H`` and, by Bernoulli's inequality,
    ``1 - (1 - x)^t <= t x`` so ``D <= x H (H - 1) / 2``.

    Parameters
    ----------
    horizon : array_like of int
        Number of steps ``H >= 1`` (integers, or integral floats).
    eps_t : array_like
        L1 distance between next-state distributions, in ``[0, 2]`` (total variation is
        ``eps_t / 2``), at every step.
    eps_r : array_like
        Sup-norm reward error, in ``[0, r_max]``.
    r_max : array_like, optional
        Per-step rewards lie in ``[0, r_max]``; ``r_max > 0``. Default 1.

    Returns
    -------
    float or ndarray
        The bound, of the broadcast shape of the arguments (a ``float`` for scalars).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite, out of range, or ``horizon`` is not an integer.
    """
    scalar = _all_scalar(horizon, eps_t, eps_r, r_max)
    h, et, er, r = _finite_args(horizon, eps_t, eps_r, r_max)
    return _result(_tight_finite_kernel(h, et, er, r), scalar, "tight_finite")




# --------------------------------------------------------------------------------------------
# Options (Sec. 4.1.6, appendix B.3).
# --------------------------------------------------------------------------------------------




def options_classic(
    gamma: ArrayLike,
    eps_t: ArrayLike,
    eps_r: ArrayLike,
    n_states: ArrayLike,
    r_max: ArrayLike = 1.0,
) -> Bound:
    r"""Existing bound for phi-relative options (Abel et al. 2020), as quoted in thesis Sec. 4.1.6.

    .. math::

        |V^{\pi_{o^*}}_s - V^{\pi_{\hat o}}_s| \le
            \frac{\epsilon_R + |S|\,\epsilon_T R_{MAX}}{(1-\gamma)^2}

    In code: ``(eps_r + n_states * eps_t * r_max) / (1 - gamma) ** 2``.

    Unlike :func:`classic`, this is *not* the first-order expansion of its tight counterpart:
    the expansion of :func:`options_tight` at zero error is
    ``eps_r / (1 - gamma) + (n_states - 1) eps_t r_max / (1 - gamma) ** 2``, smaller in both
    terms.

    Parameters
    ----------
    gamma : array_like
        Discount factor in ``[0, 1)``.
    eps_t : array_like
        Per-entry bound on the multi-time transition models,
        ``|P^o[s, s'] - P^o_hat[s, s']| <= eps_t`` (Eq. B.1), in ``[0, gamma]``. This is *not*
        an L1 distance.
    eps_r : array_like
        Sup-norm error of the multi-time option rewards, in ``[0, r_max]``.
    n_states : array_like of int
        Number of (abstract) states ``|S| >= 2``.
    r_max : array_like, optional
        Multi-time option rewards ``R^o`` lie in ``[0, r_max]``; ``r_max > 0``. Default 1.

    Returns
    -------
    float or ndarray
        The bound, of the broadcast shape of the arguments (a ``float`` for scalars).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite, out of range, or ``n_states`` is not an integer.
    """
    scalar = _all_scalar(gamma, eps_t, eps_r, n_states, r_max)
    g, et, er, n, r = _options_args(gamma, eps_t, eps_r, n_states, r_max)
    one_m_g = 1.0 - g
    value = (er + n * et * r) / (one_m_g * one_m_g)
    return _result(value, scalar, "options_classic")


def options_tight(
    gamma: ArrayLike,
    eps_t: ArrayLike,
    eps_r: ArrayLike,
    n_states: ArrayLike,
    r_max: ArrayLike = 1.0,
) -> Bound:
    r"""Improved bound for phi-relative options, thesis Sec. 4.1.6 and appendix B.3.

    .. math::

        |V^{\pi_{o^*}}_s - V^{\pi_{\hat o}}_s| \le \frac{R_{MAX}}{1-\gamma}
            - \frac{R_{MAX} - \epsilon_R}{1 - \gamma + (|S| - 1)\epsilon_T}

    In code (printed form): ``r_max / (1 - gamma) - (r_max - eps_r) / (1 - gamma + b)`` with
    ``b = (n_states - 1) * eps_t``; evaluated in the algebraically equal, cancellation-free form
    ``eps_r / (1 - gamma) + (r_max - eps_r) * b / ((1 - gamma) * (1 - gamma + b))``.

    Appendix B.3 adds an absorbing state so that every multi-time row has mass ``gamma``; a
    per-entry error ``eps_t`` on the ``|S| - 1`` reachable entries then gives the overlap
    lower bound ``||P_bar^o_s||_1 >= gamma - (|S| - 1) eps_t`` and the geometric sum above.
    The bound is attained (B.3.1) for ``eps_t <= gamma / (|S| - 1)``.

    Notes
    -----
    When ``(n_states - 1) * eps_t > gamma`` the overlap lower bound ``gamma - (|S| - 1) eps_t``
    is negative. The recursion's overlap is really ``max(0, gamma - (|S| - 1) eps_t)``, which
    would give ``r_max / (1 - gamma) - (r_max - eps_r)``; the formula as printed returns a
    larger value there, so it is still a valid bound, only looser.

    Parameters
    ----------
    gamma : array_like
        Discount factor in ``[0, 1)``.
    eps_t : array_like
        Per-entry bound on the multi-time transition models,
        ``|P^o[s, s'] - P^o_hat[s, s']| <= eps_t`` (Eq. B.1). Entries of a multi-time model lie
        in ``[0, gamma]``, so ``0 <= eps_t <= gamma``. This is *not* an L1 distance.
    eps_r : array_like
        Sup-norm error of the multi-time option rewards, in ``[0, r_max]``.
    n_states : array_like of int
        Number of (abstract) states ``|S| >= 2``.
    r_max : array_like, optional
        Multi-time option rewards ``R^o`` lie in ``[0, r_max]``; ``r_max > 0``. Default 1.

    Returns
    -------
    float or ndarray
        The bound, of the broadcast shape of the arguments (a ``float`` for scalars).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite, out of range, or ``n_states`` is not an integer.
    """
    scalar = _all_scalar(gamma, eps_t, eps_r, n_states, r_max)
    g, et, er, n, r = _options_args(gamma, eps_t, eps_r, n_states, r_max)
    return _result(_options_kernel(g, (n - 1.0) * et, er, r), scalar, "options_tight")




# --------------------------------------------------------------------------------------------
# Value loss of the optimal policy of the estimate (Sec. 4.1.5).
# --------------------------------------------------------------------------------------------

_POLICY_LOSS_BOUNDS = ("tight", "classic", "tight_vmax", "classic_vmax")


def optimal_policy_loss(
    gamma: ArrayLike,
    eps_t: ArrayLike,
    eps_r: ArrayLike,
    r_max: ArrayLike = 1.0,
    *,
    bound: str = "tight",
    v_max: ArrayLike | None = None,
) -> Bound:
    r"""Loss of the estimate's optimal policy on the true MDP, thesis Sec. 4.1.5.

    .. math::

        V^{\pi^*}_s - V^{\hat\pi^*}_s \le |V^{\pi^*}_s - \hat V^{\pi^*}_s|
            + |\hat V^{\hat\pi^*}_s - V^{\hat\pi^*}_s| \le 2\,B(\gamma, \epsilon_T, \epsilon_R)

    In code: ``2 * B(gamma, eps_t, eps_r, r_max)`` (or ``2 * B(gamma, eps_t, eps_r, v_max)``),
    where ``B`` is the simulation-lemma bound named by ``bound``.

    Parameters
    ----------
    gamma : array_like
        Discount factor in ``[0, 1)``.
    eps_t : array_like
        L1 distance between next-state distributions, in ``[0, 2]`` (total variation is
        ``eps_t / 2``).
    eps_r : array_like
        Sup-norm reward error, in ``[0, r_max]`` (or ``[0, v_max]`` for the ``*_vmax`` bounds).
    r_max : array_like, optional
        Reward range ``[0, r_max]`` for ``"tight"`` and ``"classic"``. Default 1. The
        ``*_vmax`` bounds do not use it; passing a value other than 1 with them is an error.
    bound : {"tight", "classic", "tight_vmax", "classic_vmax"}, optional
        Which bound to double: :func:`tight` (default), :func:`classic`, :func:`tight_vmax` or
        :func:`classic_vmax`.
    v_max : array_like, optional
        Required by, and only allowed with, the ``*_vmax`` bounds.

    Returns
    -------
    float or ndarray
        Twice the chosen bound (a ``float`` for scalar arguments).

    Raises
    ------
    ValueError
        For an unknown ``bound``, a missing or superfluous ``v_max``, or arguments outside the
        domain of the chosen bound.
    """
    if not isinstance(bound, str) or bound not in _POLICY_LOSS_BOUNDS:
        raise ValueError(f"bound = {bound!r} is not one of {_POLICY_LOSS_BOUNDS}")
    if bound.endswith("_vmax"):
        if v_max is None:
            raise ValueError(f"v_max is required when bound = {bound!r}")
        if np.any(as_float_array(r_max, "r_max") != 1.0):
            raise ValueError(
                f"r_max = {r_max!r} is not used by bound = {bound!r}; pass v_max instead"
            )
        func = tight_vmax if bound == "tight_vmax" else classic_vmax
        value = func(gamma, eps_t, eps_r, v_max)
    else:
        if v_max is not None:
            raise ValueError(
                f"v_max = {v_max!r} is only used by the *_vmax bounds, not bound = {bound!r}"
            )
        func = tight if bound == "tight" else classic
        value = func(gamma, eps_t, eps_r, r_max)
    return 2.0 * value


# --------------------------------------------------------------------------------------------
# Overlap and distribution drift (Sec. 4.1.2).
# --------------------------------------------------------------------------------------------


def _distribution_pair(p, p_hat):
    P = as_float_array(p, "p")
    Q = as_float_array(p_hat, "p_hat")
    for arr, name in ((P, "p"), (Q, "p_hat")):
        if arr.ndim == 0 or arr.shape[-1] == 0:
            raise ValueError(
                f"{name} must have a non-empty last axis (the next state), got shape {arr.shape}"
            )
    if P.shape[-1] != Q.shape[-1]:
        raise ValueError(
            f"p and p_hat must have the same number of states on the last axis, got shapes "
            f"{P.shape} and {Q.shape}"
        )
    _broadcast(p=P, p_hat=Q)
    check_distribution_rows(P, "p")
    check_distribution_rows(Q, "p_hat")
    return P, Q


def overlap(p: ArrayLike, p_hat: ArrayLike) -> np.ndarray:
    r"""Elementwise overlap of two distributions, thesis Sec. 4.1.2.

    .. math:: \bar p_i = \min(p_i, \hat p_i)

    In code: ``np.minimum(p, p_hat)``.

    Parameters
    ----------
    p, p_hat : (..., S) array_like
        Distributions over the last axis (non-negative, each row summing to 1 within
        :data:`tabular._validation.PROB_ATOL`); leading axes broadcast.

    Returns
    -------
    (..., S) ndarray
        The overlap, of the broadcast shape of ``p`` and ``p_hat``.

    Raises
    ------
    ValueError
        If an input is not finite, has no last axis, or a row is negative or does not sum to 1.
    """
    P, Q = _distribution_pair(p, p_hat)
    return np.minimum(P, Q)


def overlap_mass(p: ArrayLike, p_hat: ArrayLike) -> Bound:
    r"""Overlap mass of two distributions, thesis Eq. 4.8.

    .. math:: \|\bar p\|_1 = \sum_i \min(p_i, \hat p_i) = 1 - \frac{\|p - \hat p\|_1}{2}

    In code: ``np.minimum(p, p_hat).sum(axis=-1)``, which equals
    ``1 - np.abs(p - p_hat).sum(axis=-1) / 2`` for distributions (one minus the total variation
    distance).

    Parameters
    ----------
    p, p_hat : (..., S) array_like
        Distributions over the last axis (non-negative, rows summing to 1 within
        :data:`tabular._validation.PROB_ATOL`); leading axes broadcast.

    Returns
    -------
    float or (...) ndarray
        The overlap mass of each pair of rows (a ``float`` for two 1-D inputs).

    Raises
    ------
    ValueError
        If an input is not finite, has no last axis, or a row is negative or does not sum to 1.
    """
    P, Q = _distribution_pair(p, p_hat)
    mass = np.minimum(P, Q).sum(axis=-1)
    return float(mass) if mass.ndim == 0 else mass




def overlap_drift(eps_t: ArrayLike, t: ArrayLike) -> Bound:
    r"""Lower bound on the overlap mass of the t-step state distributions, thesis Eq. 4.10.

    .. math:: \|\bar M^t_{s_0}\|_1 \ge (1 - \epsilon_T/2)^t

    In code: ``(1 - eps_t / 2) ** t``, evaluated as ``exp(t * log1p(-eps_t / 2))`` (with
    ``0 ** 0 = 1``).

    Parameters
    ----------
    eps_t : array_like
        One-step L1 distance between next-state distributions, in ``[0, 2]`` (total variation
        is ``eps_t / 2``).
    t : array_like of int
        Number of steps, ``t >= 0``.

    Returns
    -------
    float or ndarray
        The lower bound, in ``[0, 1]`` (a ``float`` for scalar arguments).

    Raises
    ------
    ValueError
        If ``eps_t`` is outside ``[0, 2]`` or ``t`` is not an integer ``>= 0``.
    """
    scalar = _all_scalar(eps_t, t)
    et, steps = _drift_args(eps_t, t)
    return _result(_pow1m(0.5 * et, steps), scalar, "overlap_drift")


def l1_drift(eps_t: ArrayLike, t: ArrayLike) -> Bound:
    r"""L1-recursion bound on the drift of the t-step state distributions, thesis Sec. 4.1.2.

    .. math:: \|P^t_{s_0} - \hat P^t_{s_0}\|_1 \le t\,\epsilon_T

    In code: ``t * eps_t``. Unbounded in ``t`` (and not clipped at 2, the largest L1 distance):
    this is the compounding that the original simulation lemma implicitly assumes.

    Parameters
    ----------
    eps_t : array_like
        One-step L1 distance between next-state distributions, in ``[0, 2]`` (total variation
        is ``eps_t / 2``).
    t : array_like of int
        Number of steps, ``t >= 0``.

    Returns
    -------
    float or ndarray
        The bound (a ``float`` for scalar arguments).

    Raises
    ------
    ValueError
        If ``eps_t`` is outside ``[0, 2]`` or ``t`` is not an integer ``>= 0``.
    """
    scalar = _all_scalar(eps_t, t)
    et, steps = _drift_args(eps_t, t)
    return _result(steps * et, scalar, "l1_drift")


def l1_drift_from_overlap(eps_t: ArrayLike, t: ArrayLike) -> Bound:
    r"""L1 drift bound implied by the overlap recursion (thesis Eq. 4.10 via Eq. 4.8).

    .. math:: \|P^t_{s_0} - \hat P^t_{s_0}\|_1 = 2(1 - \|\bar M^t_{s_0}\|_1)
        \le 2\left(1 - (1 - \epsilon_T/2)^t\right)

    In code: ``2 * (1 - (1 - eps_t / 2) ** t)``, evaluated as
    ``-2 * expm1(t * log1p(-eps_t / 2))`` (full relative accuracy for small ``eps_t``).

    It never exceeds ``min(2, t * eps_t)`` (Bernoulli: ``1 - (1 - x)^t <= t x``); the result is
    clipped at ``t * eps_t`` to keep that inequality exact in floating point (the clip changes
    the value by at most an ulp).

    Parameters
    ----------
    eps_t : array_like
        One-step L1 distance between next-state distributions, in ``[0, 2]`` (total variation
        is ``eps_t / 2``).
    t : array_like of int
        Number of steps, ``t >= 0``.

    Returns
    -------
    float or ndarray
        The bound, in ``[0, 2]`` (a ``float`` for scalar arguments).

    Raises
    ------
    ValueError
        If ``eps_t`` is outside ``[0, 2]`` or ``t`` is not an integer ``>= 0``.
    """
    scalar = _all_scalar(eps_t, t)
    et, steps = _drift_args(eps_t, t)
    return _result(_l1_drift_kernel(et, steps), scalar, "l1_drift_from_overlap")


# --------------------------------------------------------------------------------------------
# Registry.
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BoundInfo:
    """One bound of chapter 4: its function, thesis reference and a one-line description.

    Attributes
    ----------
    name : str
        The function's name in this module (a key of :data:`BOUNDS`).
    func : callable
        The function.
    reference : str
        Where the result is stated in the thesis.
    description : str
        One line: what is bounded, and by what.
    family : str
        ``"discounted"`` (R_MAX premises), ``"v_max"``, ``"finite-horizon"``, ``"options"``,
        ``"policy-loss"`` or ``"drift"``; bounds of one family take the same arguments.
    kind : str
        ``"classic"`` (the earlier, linearised bound), ``"tight"`` (the thesis's bound) or
        ``"sharp"`` (the exact supremum under the family's premises, our result).
    sharp : str
        Name of the family's sharp bound (for the drift family's overlap lower bound, Eq. 4.10,
        itself: it is attained). A bound and its sharp counterpart take the same positional
        arguments.
    """

    name: str
    func: Callable[..., Any]
    reference: str
    description: str
    family: str
    kind: str
    sharp: str


#: Every bound of chapter 4 and appendix B, in the order of the thesis.
BOUND_INFO: tuple[BoundInfo, ...] = (
    BoundInfo(
        name="classic",
        func=classic,
        reference="Eq. 4.4 (appendix B.1)",
        description="original simulation lemma: eps_r/(1-g) + g eps_t r_max/(2(1-g)^2)",
        family="discounted",
        kind="classic",
        sharp="sharp",
    ),
    BoundInfo(
        name="tight",
        func=tight,
        reference="Theorem 1, Eq. 4.11",
        description="tight simulation lemma: r_max/(1-g) - (r_max-eps_r)/(1-g(1-eps_t/2))",
        family="discounted",
        kind="tight",
        sharp="sharp",
    ),
    BoundInfo(
        name="classic_vmax",
        func=classic_vmax,
        reference="Eq. 4.6 centred at V_MAX/2 (Jiang 2018, appendix B.1)",
        description="classic lemma with known V_MAX: (eps_r + g eps_t v_max/2)/(1-g)",
        family="v_max",
        kind="classic",
        sharp="sharp_vmax",
    ),
    BoundInfo(
        name="tight_vmax",
        func=tight_vmax,
        reference="Theorem 2, Eq. 4.13",
        description="V_MAX-dependent bound: (eps_r + g eps_t v_max/2)/(1-g(1-eps_t/2))",
        family="v_max",
        kind="tight",
        sharp="sharp_vmax",
    ),
    BoundInfo(
        name="classic_finite",
        func=classic_finite,
        reference="appendix B.2",
        description="classic finite-horizon lemma: eps_r H + eps_t r_max H(H-1)/4",
        family="finite-horizon",
        kind="classic",
        sharp="sharp_finite",
    ),
    BoundInfo(
        name="tight_finite",
        func=tight_finite,
        reference="appendix B.2",
        description="tight finite-horizon lemma: H r_max - (r_max-eps_r)(2/eps_t)(1-(1-eps_t/2)^H)",
        family="finite-horizon",
        kind="tight",
        sharp="sharp_finite",
    ),
    BoundInfo(
        name="options_classic",
        func=options_classic,
        reference="Sec. 4.1.6 (Abel et al. 2020)",
        description="options, per-entry eps_t: (eps_r + |S| eps_t r_max)/(1-g)^2",
        family="options",
        kind="classic",
        sharp="options_sharp",
    ),
    BoundInfo(
        name="options_tight",
        func=options_tight,
        reference="Sec. 4.1.6, appendix B.3",
        description="options, per-entry eps_t: r_max/(1-g) - (r_max-eps_r)/(1-g+(|S|-1)eps_t)",
        family="options",
        kind="tight",
        sharp="options_sharp",
    ),
    BoundInfo(
        name="optimal_policy_loss",
        func=optimal_policy_loss,
        reference="Sec. 4.1.5",
        description="loss of the estimate's optimal policy on the true MDP: 2 x the chosen bound",
        family="policy-loss",
        kind="tight",
        sharp="optimal_policy_loss_sharp",
    ),
    BoundInfo(
        name="l1_drift",
        func=l1_drift,
        reference="Sec. 4.1.2 (L1 recursion)",
        description="L1 drift of t-step state distributions: t eps_t",
        family="drift",
        kind="classic",
        sharp="l1_drift_sharp",
    ),
    BoundInfo(
        name="l1_drift_from_overlap",
        func=l1_drift_from_overlap,
        reference="Eq. 4.10 via Eq. 4.8",
        description="L1 drift of t-step state distributions: 2(1-(1-eps_t/2)^t)",
        family="drift",
        kind="tight",
        sharp="l1_drift_sharp",
    ),
    BoundInfo(
        name="overlap_drift",
        func=overlap_drift,
        reference="Eq. 4.10",
        description="lower bound on the overlap mass of t-step state distributions: (1-eps_t/2)^t",
        family="drift",
        kind="tight",
        sharp="overlap_drift",
    ),
    # The exact suprema (our results; the ledger's beyond-* claims prove and check them).
    BoundInfo(
        name="sharp",
        func=sharp,
        reference="Theorem 1, Eq. 4.11 (sup; one state: ledger beyond-small-S)",
        description="exact supremum under Theorem 1's premises: Eq. 4.11 (one state: eps_r/(1-g))",
        family="discounted",
        kind="sharp",
        sharp="sharp",
    ),
    BoundInfo(
        name="sharp_vmax",
        func=sharp_vmax,
        reference="Theorem 2, Eq. 4.13; ledger beyond-thm-2",
        description="exact supremum under Theorem 2's premises: min(Eq. 4.13, v_max)",
        family="v_max",
        kind="sharp",
        sharp="sharp_vmax",
    ),
    BoundInfo(
        name="sharp_finite",
        func=sharp_finite,
        reference="appendix B.2 (sup)",
        description="exact supremum over H undiscounted steps: appendix B.2's improved bound",
        family="finite-horizon",
        kind="sharp",
        sharp="sharp_finite",
    ),
    BoundInfo(
        name="options_sharp",
        func=options_sharp,
        reference="appendix B.3; ledger beyond-options",
        description="options supremum: r_max/(1-g) - (r_max-eps_r)/(1-max(0, g-(|S|-1)eps_t))",
        family="options",
        kind="sharp",
        sharp="options_sharp",
    ),
    BoundInfo(
        name="optimal_policy_loss_sharp",
        func=optimal_policy_loss_sharp,
        reference="Sec. 4.1.5; ledger beyond-sec-4.1.5",
        description="supremum of the estimate's optimal-policy loss: min(2 Eq. 4.11, V_MAX)",
        family="policy-loss",
        kind="sharp",
        sharp="optimal_policy_loss_sharp",
    ),
    BoundInfo(
        name="l1_drift_sharp",
        func=l1_drift_sharp,
        reference="Eq. 4.10 via Eq. 4.8 (sup)",
        description="supremum of the L1 drift of t-step state distributions: 2(1-(1-eps_t/2)^t)",
        family="drift",
        kind="sharp",
        sharp="l1_drift_sharp",
    ),
)

#: Name -> function for every bound in :data:`BOUND_INFO`.
BOUNDS: dict[str, Callable[..., Any]] = {info.name: info.func for info in BOUND_INFO}
