"""Internal numerics of :mod:`simlemma.bounds` and :mod:`simlemma.sharp`: the boundary checks
every bound runs (each error names the argument and its value), cancellation-free power and
geometric sums, and the trusted kernels of the formulas that a printed bound and its sharp
counterpart share. Nothing here validates twice; the public functions call the ``_*_args``
checks once and then the kernels."""

from __future__ import annotations

import numpy as np

from tabular._validation import (
    as_float_array,
    check_eps_t,
    check_gamma,
    check_integer,
    check_range,
)

#: Number of terms of the alternating series used by :func:`tight_finite` when
#: ``H * eps_t / 2 <= 1``; the truncation error is below ``4 / 21!`` relative (see
#: :func:`_geometric_sums`).
_SERIES_TERMS = 20

#: Return type of every bound: a float for scalar input, an ndarray otherwise.
Bound = float | np.ndarray

_EPS_R_HINT = " (eps_r is a sup-norm reward error; rewards lie in [0, r_max])"
_EPS_R_VMAX_HINT = " (eps_r is a sup-norm reward error; rewards lie in [0, v_max])"
_OPTIONS_EPS_T_HINT = (
    " (for the options bounds eps_t is a PER-ENTRY bound |P^o[s, s'] - P^o_hat[s, s']| on "
    "multi-time transition models, whose entries lie in [0, gamma], so 0 <= eps_t <= gamma)"
)


# --------------------------------------------------------------------------------------------
# Validation and numerics helpers (internal: they trust their inputs).
# --------------------------------------------------------------------------------------------


def _all_scalar(*args: object) -> bool:
    return all(np.ndim(a) == 0 for a in args)


def _broadcast(**arrays: np.ndarray) -> list[np.ndarray]:
    """``np.broadcast_arrays`` with an error that names the arguments and their shapes."""
    try:
        return list(np.broadcast_arrays(*arrays.values()))
    except ValueError:
        shapes = ", ".join(f"{k} {np.shape(v)}" for k, v in arrays.items())
        raise ValueError(f"arguments cannot be broadcast together: {shapes}") from None


def _finite_float_args(**args: object) -> dict[str, np.ndarray]:
    """Convert each argument to float64 (naming it if it is NaN/inf), then check broadcasting."""
    arrs = {k: as_float_array(v, k) for k, v in args.items()}
    _broadcast(**arrs)
    return arrs


def _check_r_max(r_max: object, name: str = "r_max") -> np.ndarray:
    return check_range(r_max, name, 0.0, None, lo_open=True)


def _check_eps_r(eps_r: object, upper: np.ndarray, hint: str) -> np.ndarray:
    return check_range(eps_r, "eps_r", 0.0, upper, hint=hint)


def _result(value: np.ndarray, scalar: bool, func: str) -> float | np.ndarray:
    """Return ``value`` as a float (scalar inputs) or an ndarray; refuse NaN or overflow."""
    value = np.asarray(value, dtype=np.float64)
    if not np.all(np.isfinite(value)):
        # Unreachable for inputs of moderate size; the forms used never produce NaN, but
        # astronomically large r_max / v_max or gamma within 1e-160 of 1 can overflow.
        raise OverflowError(
            f"{func}: the bound overflows float64 for these arguments (largest finite "
            f"double is {np.finfo(np.float64).max:g})"
        )
    return float(value) if scalar else value


def _discounted_args(gamma, eps_t, eps_r, upper, upper_name, hint):
    """Validate ``(gamma, eps_t, eps_r, r_max | v_max)`` and broadcast them."""
    _finite_float_args(gamma=gamma, eps_t=eps_t, eps_r=eps_r, **{upper_name: upper})
    g = check_gamma(gamma)
    et = check_eps_t(eps_t)
    up = _check_r_max(upper, upper_name)
    er = _check_eps_r(eps_r, up, hint)
    return _broadcast(gamma=g, eps_t=et, eps_r=er, **{upper_name: up})


def _log1m(x: np.ndarray) -> np.ndarray:
    """``log(1 - x)`` for ``x`` in ``[0, 1]``, ``-inf`` at ``x = 1`` (no warning)."""
    with np.errstate(divide="ignore"):
        return np.log1p(-x)


def _pow1m(x: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``(1 - x) ** t`` for ``x`` in ``[0, 1]``, integer ``t >= 0``, with ``0 ** 0 = 1``.

    Evaluated as ``exp(t * log1p(-x))``: unlike ``(1 - x) ** t`` it does not round ``1 - x``
    first, which would cost a relative error ``t * 1e-16`` for small ``x``.
    """
    with np.errstate(invalid="ignore"):
        expo = np.where(t == 0, 0.0, t * _log1m(x))
    return np.exp(expo)


def _one_minus_pow1m(x: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``1 - (1 - x) ** t`` with full relative accuracy for small ``x``: ``-expm1(t log1p(-x))``."""
    with np.errstate(invalid="ignore"):
        expo = np.where(t == 0, 0.0, t * _log1m(x))
    return -np.expm1(expo)


def _geometric_sums(x: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r"""``S = sum_{t<H} (1-x)^t`` and ``D = H - S = sum_{t<H} (1 - (1-x)^t)``, both accurately.

    ``x`` in ``[0, 1]``, ``h`` a float array of integers ``>= 1``. Let ``u = H x``.

    * ``u <= 1``: ``D`` by its binomial series, from
      :math:`S = (1 - (1-x)^H)/x = \sum_{k \ge 1} (-1)^{k+1} \binom{H}{k} x^{k-1}`, hence
      :math:`D = \sum_{k=2}^{H} (-1)^k \binom{H}{k} x^{k-1}`. Successive terms shrink by at
      least ``u / (k + 1)``, so the alternating sum loses no accuracy, and stopping after
      ``k = 20`` leaves a relative error below ``4 / 21!`` of the leading term ``C(H, 2) x``.
      Then ``S = H - D`` (no cancellation: ``D <= H u / 2 <= H / 2``). This branch covers
      ``x = 0`` (``D = 0``, ``S = H``) exactly.
    * ``u > 1``: the closed form ``S = -expm1(H log1p(-x)) / x`` (``S = 1`` at ``x = 1``) and
      ``D = H - S``; here ``S / H <= (1 - e^{-u}) / u < 0.64``, so the subtraction loses less
      than two bits.
    """
    u = h * x
    small = u <= 1.0
    xs = np.where(small, x, 0.0)
    term = 0.5 * h * (h - 1.0) * xs
    d_series = term
    for k in range(3, _SERIES_TERMS + 1):
        # C(H, k) x^(k-1) = C(H, k-1) x^(k-2) * (H - k + 1) / k * x, with alternating sign;
        # the factor (H - k + 1) is 0 once k > H, which ends the finite sum exactly.
        term = term * (-(h - (k - 1.0)) / k) * xs
        d_series = d_series + term
    xl = np.where(small, 1.0, x)
    s_closed = _one_minus_pow1m(xl, h) / xl
    s = np.where(small, h - d_series, s_closed)
    d = np.where(small, d_series, h - s_closed)
    return s, d


# --------------------------------------------------------------------------------------------


def _tight_kernel(g: np.ndarray, et: np.ndarray, er: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Eq. 4.11 in its cancellation-free form (trusted, validated inputs)."""
    one_m_g = 1.0 - g
    gx = g * (0.5 * et)
    return er / one_m_g + (r - er) * gx / (one_m_g * (one_m_g + gx))


def _tight_vmax_kernel(g: np.ndarray, et: np.ndarray, er: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Eq. 4.13 with the denominator written without cancellation (trusted inputs)."""
    gx = g * (0.5 * et)
    return (er + gx * v) / ((1.0 - g) + gx)


def _finite_args(horizon, eps_t, eps_r, r_max):
    _finite_float_args(horizon=horizon, eps_t=eps_t, eps_r=eps_r, r_max=r_max)
    h = check_integer(horizon, "horizon", 1).astype(np.float64)
    et = check_eps_t(eps_t)
    r = _check_r_max(r_max)
    er = _check_eps_r(eps_r, r, _EPS_R_HINT)
    return _broadcast(horizon=h, eps_t=et, eps_r=er, r_max=r)


def _tight_finite_kernel(h: np.ndarray, et: np.ndarray, er: np.ndarray, r: np.ndarray):
    """Appendix B.2's improved bound, ``eps_r H + (r_max - eps_r) D`` (trusted inputs)."""
    _, d = _geometric_sums(0.5 * et, h)
    return er * h + (r - er) * d


def _options_args(gamma, eps_t, eps_r, n_states, r_max):
    _finite_float_args(gamma=gamma, eps_t=eps_t, eps_r=eps_r, n_states=n_states, r_max=r_max)
    g = check_gamma(gamma)
    et = check_range(eps_t, "eps_t", 0.0, g, hint=_OPTIONS_EPS_T_HINT)
    n = check_integer(n_states, "n_states", 2).astype(np.float64)
    r = _check_r_max(r_max)
    er = _check_eps_r(
        eps_r, r, " (eps_r is a sup-norm error on multi-time option rewards in [0, r_max])"
    )
    return _broadcast(gamma=g, eps_t=et, eps_r=er, n_states=n, r_max=r)


def _options_kernel(g: np.ndarray, b: np.ndarray, er: np.ndarray, r: np.ndarray) -> np.ndarray:
    """``r/(1-g) - (r-er)/(1-g+b)`` without cancellation, ``b = (|S|-1) eps_t`` (trusted)."""
    one_m_g = 1.0 - g
    return er / one_m_g + (r - er) * b / (one_m_g * (one_m_g + b))


def _drift_args(eps_t, t):
    _finite_float_args(eps_t=eps_t, t=t)
    et = check_eps_t(eps_t)
    steps = check_integer(t, "t", 0).astype(np.float64)
    return _broadcast(eps_t=et, t=steps)


def _l1_drift_kernel(et: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """``2 (1 - (1 - eps_t/2)^t)``, clipped at ``t eps_t`` (Bernoulli) so that the inequality
    holds exactly in floating point (trusted inputs)."""
    return np.minimum(2.0 * _one_minus_pow1m(0.5 * et, steps), steps * et)
