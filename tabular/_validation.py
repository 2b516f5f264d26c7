"""Input validation shared by :mod:`tabular` and :mod:`simlemma`.

Public entry points call these once, at the boundary; internal helpers trust their inputs.
Every error names the argument, the rule it broke and the offending value (``../STYLE.md``
section 5). ``ValueError`` is raised for a bad value or shape, ``TypeError`` for a wrong kind.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

#: Absolute tolerance on the row sums of transition matrices: a row of ``P`` must sum to 1
#: within this tolerance (and a multi-time option row to at most ``gamma`` plus it).
PROB_ATOL = 1e-9


def _first_bad(mask: np.ndarray) -> tuple[int, ...]:
    """Index of the first ``True`` entry of ``mask`` (C order)."""
    return tuple(int(i) for i in np.unravel_index(int(np.argmax(mask)), mask.shape))


def _py(x: object) -> object:
    """A numpy scalar as the Python number it holds, so ``!r`` shows ``0.97``, not
    ``np.float64(0.97)`` (numpy >= 2 reprs)."""
    return x.item() if isinstance(x, np.generic) else x


def _fmt_index(name: str, idx: tuple[int, ...]) -> str:
    if not idx:
        return name
    return f"{name}[{', '.join(str(i) for i in idx)}]"


#: Array kinds a float conversion would accept but misread: booleans, strings (``"0.5"``
#: parses), dates and durations, raw bytes.
_NOT_REAL_KINDS = {"b": "booleans", "U": "strings", "S": "bytes", "M": "dates", "m": "durations",
                   "V": "raw bytes"}  # fmt: skip


def _describe(x: object) -> str:
    """A short description of ``x`` for an error message (never the whole array)."""
    if isinstance(x, np.ndarray):
        return f"an array of dtype {x.dtype} and shape {x.shape}"
    if isinstance(x, (list, tuple)):
        return f"a {type(x).__name__} of length {len(x)}"
    text = repr(x)
    return f"{type(x).__name__} {text if len(text) <= 60 else text[:57] + '...'}"


def _reject_complex(x: object, name: str) -> None:
    """``TypeError`` for complex input (a float conversion would drop the imaginary part) and
    for arrays of booleans, strings or dates (which it would misread)."""
    if isinstance(x, (bool, np.bool_)):
        raise TypeError(f"{name} must be a real number, got the boolean {x!r}")
    dtype = getattr(x, "dtype", None)
    if isinstance(x, np.ndarray) and dtype is not None and dtype.kind in _NOT_REAL_KINDS:
        raise TypeError(f"{name} must hold real numbers, got {_NOT_REAL_KINDS[dtype.kind]} "
                        f"(dtype {dtype}, shape {x.shape})")  # fmt: skip
    try:
        complex_input = isinstance(x, complex) or np.iscomplexobj(x)
    except (TypeError, ValueError):  # ragged or non-numeric: the float conversion reports it
        return
    if complex_input:
        raise TypeError(f"{name} must be real, got complex values (dtype {np.asarray(x).dtype})")


def as_float_array(x: object, name: str) -> np.ndarray:
    """Convert ``x`` to a float64 array, rejecting non-numeric input and NaN or infinity."""
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{name} must be numeric, got a string {x!r}")
    _reject_complex(x, name)
    try:
        arr = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be numeric, got {_describe(x)}") from exc
    if not np.isfinite(arr).all():
        idx = _first_bad(~np.isfinite(arr))
        raise ValueError(f"{_fmt_index(name, idx)} = {arr[idx]} is not finite")
    return arr


def check_range(
    x: object,
    name: str,
    lo: float | None = None,
    hi: float | np.ndarray | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    hint: str = "",
) -> np.ndarray:
    """Return ``x`` as a float array after checking ``lo <= x <= hi`` elementwise.

    ``hi`` may itself be an array broadcastable against ``x`` (for example ``eps_r <= r_max``).
    ``lo_open`` / ``hi_open`` make the corresponding end of the interval strict.
    """
    _reject_complex(x, name)
    if lo is not None and hi is not None and np.ndim(hi) == 0 and not isinstance(x, (str, bytes)):
        # Fast path: in range (NaN fails both comparisons and infinity the finite bound), so
        # finite too; a failure falls through to the checks that name the offending entry.
        try:
            arr = np.asarray(x, dtype=np.float64)
        except (TypeError, ValueError):
            pass
        else:
            above = arr > lo if lo_open else arr >= lo
            below = arr < hi if hi_open else arr <= hi
            if np.isfinite(hi) and np.isfinite(lo) and (above & below).all():
                return arr
    arr = as_float_array(x, name)

    def interval() -> str:
        return (
            f"{'(' if lo_open else '['}{'-inf' if lo is None else lo}, "
            f"{'inf' if hi is None or np.ndim(hi) else hi}{')' if hi_open else ']'}"
        )

    if lo is not None:
        bad = arr <= lo if lo_open else arr < lo
        if bad.any():
            idx = _first_bad(np.asarray(bad))
            raise ValueError(
                f"{_fmt_index(name, idx)} = {_py(arr[idx])!r} is outside {interval()}{hint}"
            )
    if hi is not None:
        hi_arr = np.asarray(hi, dtype=np.float64)
        bad = arr >= hi_arr if hi_open else arr > hi_arr
        if bad.any():
            bad = np.broadcast_to(bad, np.broadcast_shapes(arr.shape, hi_arr.shape))
            idx = _first_bad(bad)
            val = np.broadcast_to(arr, bad.shape)[idx]
            bound = np.broadcast_to(hi_arr, bad.shape)[idx]
            shown = (
                interval() if not np.ndim(hi) else f"the allowed range (upper end {_py(bound)!r})"
            )
            raise ValueError(f"{_fmt_index(name, idx)} = {_py(val)!r} is outside {shown}{hint}")
    return arr


def check_gamma(gamma: object, name: str = "gamma") -> np.ndarray:
    """Discount factors must lie in ``[0, 1)``."""
    return check_range(gamma, name, 0.0, 1.0, hi_open=True)


def check_eps_t(eps_t: object, name: str = "eps_t") -> np.ndarray:
    """An L1 distance between two distributions lies in ``[0, 2]``."""
    return check_range(
        eps_t, name, 0.0, 2.0, hint=" (eps_t is an L1 distance; total variation is eps_t / 2)"
    )


def check_scalar_gamma(gamma: object, name: str = "gamma") -> float:
    """Scalar discount factor in ``[0, 1)``."""
    arr = check_gamma(gamma, name)
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar, got an array of shape {arr.shape}")
    return float(arr)


def check_integer(x: object, name: str, minimum: int) -> np.ndarray:
    """Integer-valued array (ints or integral floats) with every entry ``>= minimum``."""
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{name} must be an integer, got a string {x!r}")
    arr = np.asarray(x)
    if arr.dtype == bool or not (
        np.issubdtype(arr.dtype, np.integer) or np.issubdtype(arr.dtype, np.floating)
    ):
        raise TypeError(f"{name} must be an integer, got {x!r}")
    if np.issubdtype(arr.dtype, np.floating):
        if not np.isfinite(arr).all():
            idx = _first_bad(~np.isfinite(arr))
            raise ValueError(f"{_fmt_index(name, idx)} = {arr[idx]} is not finite")
        frac = arr != np.round(arr)
        if frac.any():
            idx = _first_bad(frac)
            raise ValueError(f"{_fmt_index(name, idx)} = {_py(arr[idx])!r} is not an integer")
        arr = np.round(arr).astype(np.int64)
    low = arr < minimum
    if low.any():
        idx = _first_bad(low)
        raise ValueError(f"{_fmt_index(name, idx)} = {_py(arr[idx])!r} must be >= {minimum}")
    return arr.astype(np.int64)


def check_scalar_int(x: object, name: str, minimum: int) -> int:
    """A single integer ``>= minimum`` (bools are rejected)."""
    if isinstance(x, bool) or not isinstance(x, (numbers.Integral, np.integer, float, np.floating)):
        if not (isinstance(x, np.ndarray) and x.ndim == 0):
            raise TypeError(f"{name} must be an integer, got {type(x).__name__} {x!r}")
    arr = check_integer(x, name, minimum)
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar integer, got shape {arr.shape}")
    return int(arr)


def check_distribution_rows(
    P: np.ndarray, name: str, *, row_sum: float | None = 1.0, max_row_sum: float | None = None
) -> None:
    """Check that ``P`` (any shape, next state last) has non-negative rows summing correctly.

    ``row_sum``: every row must sum to this value within :data:`PROB_ATOL`.
    ``max_row_sum``: alternatively, every row must sum to at most this value plus the tolerance
    (multi-time option models, thesis appendix B.3).
    """
    neg = P < 0
    if neg.any():
        idx = _first_bad(neg)
        raise ValueError(f"{_fmt_index(name, idx)} = {_py(P[idx])!r} is negative")
    sums = P.sum(axis=-1)
    if row_sum is not None:
        bad = np.abs(sums - row_sum) > PROB_ATOL
        if bad.any():
            idx = _first_bad(bad)
            raise ValueError(
                f"row {_fmt_index(name, idx)} sums to {_py(sums[idx])!r}, expected {row_sum} "
                f"within {PROB_ATOL:g}"
            )
    if max_row_sum is not None:
        bad = sums > max_row_sum + PROB_ATOL
        if bad.any():
            idx = _first_bad(bad)
            raise ValueError(
                f"row {_fmt_index(name, idx)} sums to {_py(sums[idx])!r}, expected at most "
                f"{max_row_sum} (within {PROB_ATOL:g})"
            )


# --------------------------------------------------------------------------------------------
# Array-API inputs (tabular.rules, deep.targets): cheap checks for code that runs every step
# --------------------------------------------------------------------------------------------
# What an argument of a rule may be, and what happens to it (the policy the docstring of
# :mod:`tabular.rules` states): a Python real number (finite; ints and bools become floats),
# or an array of an array-API library whose dtype decides, once per (array type, dtype) and
# then from a cache: real floating of 32 bits or more as given; integer and boolean arrays
# cast to the backend's default floating dtype; float16 and bfloat16 to float32; anything
# else refused. Array *values* are never inspected (no pass over the data, no device sync).

_KEEP, _TO_DEFAULT_FLOAT, _TO_FLOAT32, _NOT_REAL = range(4)
#: (array type, dtype) -> one of the four actions above.
_DTYPE_ACTIONS: dict[tuple[type, object], int] = {}


def _classify_array(x: object, name: str) -> int:
    """The action for ``x``'s dtype (cached); ``TypeError`` if ``x`` is not an array."""
    from array_api_compat import array_namespace

    dtype = getattr(x, "dtype", None)
    try:
        xp = None if dtype is None or isinstance(x, (str, bytes)) else array_namespace(x)
    except TypeError:
        xp = None
    if xp is None:
        raise TypeError(
            f"{name} must be a real number or an array (numpy, torch, array-api-strict or "
            f"another array-API library), got {_describe(x)}"
        )
    if xp.isdtype(dtype, "real floating"):
        action = _KEEP if xp.finfo(dtype).bits >= 32 else _TO_FLOAT32
    elif xp.isdtype(dtype, ("bool", "integral")):
        action = _TO_DEFAULT_FLOAT
    else:
        action = _NOT_REAL
    _DTYPE_ACTIONS[(type(x), dtype)] = action
    return action


def _cast_array(x: object, name: str, action: int) -> object:
    from array_api_compat import array_namespace

    if action == _NOT_REAL:
        raise TypeError(
            f"{name} must hold real numbers, got dtype {x.dtype} (shape {tuple(x.shape)})"
        )
    xp = array_namespace(x)
    if action == _TO_FLOAT32:
        return xp.astype(x, xp.float32)
    default = xp.asarray(0.0).dtype  # the backend's default floating dtype (torch: settable)
    return xp.astype(x, default)


def real_input(x: object, name: str) -> object:
    """``x`` as a rule computes with it: a finite Python float, or a floating array of the same
    namespace and device (integer and boolean arrays cast to the backend's default floating
    dtype, float16 and bfloat16 to float32).

    A Python ``int`` or ``bool`` becomes a ``float``; a number on the host (a Python number or
    a numpy scalar) that is NaN or infinite is refused (``ValueError``). Array entries
    (0-d arrays and tensors included) are not inspected.
    ``TypeError`` for anything that is neither a real number nor a real array (lists,
    strings, complex numbers or arrays, ``None``).
    """
    if isinstance(x, float):  # Python floats and numpy float64 scalars
        if math.isfinite(x):
            return x
        raise ValueError(f"{name} = {float(x)!r} is not finite")
    if isinstance(x, int):  # bool included
        try:
            return float(x)
        except OverflowError:
            raise ValueError(f"{name} = {x} is too large for a float") from None
    try:
        action = _DTYPE_ACTIONS[(type(x), x.dtype)]  # type: ignore[attr-defined]
    except (KeyError, AttributeError, TypeError):
        action = _classify_array(x, name)
    if isinstance(x, np.generic) and action != _NOT_REAL and not math.isfinite(float(x)):
        raise ValueError(f"{name} = {float(x)!r} is not finite")  # a number on the host
    if action == _KEEP:
        return x
    return _cast_array(x, name, action)


def check_positive_number(x: object, name: str, what: str) -> None:
    """A number on the host ``x`` (a Python number or a numpy scalar, already
    :func:`real_input`) must be ``> 0``: ``what`` says why. Arrays pass unchecked (their
    values are not inspected)."""
    if isinstance(x, (float, np.generic)) and not x > 0.0:
        raise ValueError(f"{name} = {float(x)!r} must be > 0 ({what})")


def check_last_axis(x: object, name: str, what: str) -> int:
    """``x`` has a last axis (``what`` it holds) with at least one entry; returns its length.
    A Python number or a 0-d array, or an empty last axis, is refused (``ValueError``)."""
    shape = getattr(x, "shape", None)
    if shape is None or len(shape) == 0:
        got = "a 0-d array" if shape is not None else f"the number {x!r}"
        raise ValueError(f"{name} must have a last axis ({what}), got {got}")
    n = shape[-1]
    if n == 0:
        raise ValueError(f"{name} has an empty last axis ({what}): shape {tuple(shape)}")
    return n
