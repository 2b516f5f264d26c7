"""Strict checks of configuration options: the sweeps' arguments (:mod:`tabular.sweep`,
:mod:`tabular.explore`) and the deep layer's configurations (``deep.dqn.DQNConfig``, the
novelty modules' and the replay buffer's options).

Configurations are data that a record stores, so their checks are strict about kinds where a
conversion would misread: a flag must be a ``bool`` (``bool("no")`` is ``True``), a keyword
dictionary a ``dict`` with string keys (not a string or a list of pairs), a number a real
scalar (not a string, a list or a boolean) inside its stated interval and finite, an integer
an integer. ``TypeError`` for a wrong kind, ``ValueError`` for a value outside its domain;
every message names the option and shows the value (shortened: never a dump).
"""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Callable
from typing import Any

import numpy as np

__all__ = [
    "MAX_INT",
    "show",
    "check_flag",
    "check_number",
    "check_int",
    "check_kwargs",
    "check_json",
    "check_name",
    "check_callable",
    "check_path",
]

#: Upper end of every integer option without a tighter one: int64 arithmetic on it (counts,
#: array sizes, step numbers) cannot overflow.
MAX_INT = 2**62


def show(x: object, limit: int = 40) -> str:
    """``repr(x)`` shortened to ``limit`` characters, with its kind when that is not obvious."""
    if isinstance(x, int) and not isinstance(x, bool) and x.bit_length() > 100:
        return f"an integer of {x.bit_length()} bits"
    try:
        text = repr(x)
    except Exception:  # a repr that fails (huge numbers, broken objects) is not the error
        text = f"<{type(x).__name__}>"
    if len(text) > limit:
        text = text[: limit - 3] + "..."
    if isinstance(x, (bool, int, float, str, list, tuple, dict, np.generic)) or x is None:
        return text  # the repr shows the kind
    return f"{type(x).__name__} {text}"


def check_flag(x: object, name: str) -> bool:
    """A ``bool`` (or numpy ``bool_``); strings, numbers and ``None`` are refused."""
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    raise TypeError(f"{name} must be a bool (True or False), got {show(x)}")


def _is_real_scalar(x: object, numpy: bool = True) -> bool:
    if isinstance(x, (bool, np.bool_)):
        return False
    if not numpy:
        return isinstance(x, (int, float))
    if isinstance(x, (numbers.Real, np.integer, np.floating)):
        return True
    return isinstance(x, np.ndarray) and x.ndim == 0 and x.dtype.kind in "iuf"


def _interval(lo: float | None, hi: float | None, lo_open: bool, hi_open: bool) -> str:
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None else "]"
    low = "-inf" if lo is None else f"{lo:g}"
    high = "inf" if hi is None else f"{hi:g}"
    return f"{left}{low}, {high}{right}"


def check_number(
    x: object,
    name: str,
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    numpy: bool = True,
) -> float:
    """A finite real scalar in the interval from ``lo`` to ``hi`` (``None``: unbounded on
    that side; ``lo_open`` / ``hi_open`` exclude the end), as a ``float``. ``numpy=False``
    admits only Python ``int`` and ``float`` (what a JSON record holds)."""
    if not _is_real_scalar(x, numpy):
        raise TypeError(f"{name} must be a real number, got {show(x)}")
    value = float(x)
    if not math.isfinite(value):
        raise ValueError(f"{name} = {value!r} must be finite")
    below = lo is not None and (value <= lo if lo_open else value < lo)
    above = hi is not None and (value >= hi if hi_open else value > hi)
    if below or above:
        raise ValueError(f"{name} = {value!r} is outside {_interval(lo, hi, lo_open, hi_open)}")
    return value


def check_int(
    x: object, name: str, lo: int = 0, hi: int = MAX_INT, *, numpy: bool = True,
    floats: bool = False,
) -> int:  # fmt: skip
    """An integer in ``[lo, hi]`` as a Python ``int``. ``numpy=False`` admits only a Python
    ``int`` (what a JSON record holds); ``floats=True`` also an integral float (``20.0``)."""
    if isinstance(x, (bool, np.bool_)):
        raise TypeError(f"{name} must be an integer, got {show(x)}")
    if isinstance(x, int) or (numpy and isinstance(x, np.integer)):
        value = int(x)
    elif floats and isinstance(x, (float, np.floating)) and math.isfinite(x) and x == int(x):
        value = int(x)
    else:
        raise TypeError(f"{name} must be an integer, got {show(x)}")
    if not lo <= value <= hi:
        top = f"{hi}" if hi < MAX_INT else "2**62"
        raise ValueError(f"{name} = {show(value)} is outside [{lo}, {top}]")
    return value


def check_name(x: object, name: str, choices: Any) -> str:
    """A string that is one of ``choices`` (a few shown in the message, never all)."""
    if not isinstance(x, str):
        raise TypeError(f"{name} must be a string, one of {_few(choices)}, got {show(x)}")
    if x not in choices:
        raise ValueError(f"{name} = {show(x)} is not one of {_few(choices)}")
    return x


def _few(choices: Any, n: int = 8) -> str:
    items = sorted(choices) if not isinstance(choices, (list, tuple)) else list(choices)
    text = ", ".join(map(str, items[:n]))
    return f"[{text}{', ...' if len(items) > n else ''}]"


def check_kwargs(x: object, name: str) -> dict[str, Any]:
    """A keyword dictionary: a ``dict`` whose keys are identifiers (``None`` is ``{}``)."""
    if x is None:
        return {}
    if not isinstance(x, dict):
        raise TypeError(f"{name} must be a dict of keyword arguments, got {show(x)}")
    for key in x:
        if not isinstance(key, str) or not key.isidentifier():
            raise TypeError(f"{name} keys must be identifiers (keyword names), got {show(key)}")
    return x


def check_json(x: object, name: str, depth: int = 0) -> None:
    """``x`` is data a JSON record can hold and read back equal: ``None``, a ``bool``, an
    ``int``, a finite ``float``, a ``str``, or a list, tuple or string-keyed dict of these."""
    if depth > 20:
        raise ValueError(f"{name} is nested more than 20 levels deep")
    if x is None or isinstance(x, (bool, int, str)):
        return
    if isinstance(x, float):
        if not math.isfinite(x):
            raise ValueError(f"{name} = {x!r} must be finite (a record stores it as JSON)")
        return
    if isinstance(x, (list, tuple)):
        for i, item in enumerate(x):
            check_json(item, f"{name}[{i}]", depth + 1)
        return
    if isinstance(x, dict):
        for key, item in x.items():
            if not isinstance(key, str):
                raise TypeError(f"{name} keys must be strings, got {show(key)}")
            check_json(item, f"{name}[{key!r}]", depth + 1)
        return
    raise TypeError(f"{name} must be JSON data (a record stores it), got {show(x)}")


def check_callable(x: object, name: str, *, optional: bool = True) -> Callable[..., Any] | None:
    """A callable (or ``None`` when ``optional``)."""
    if x is None and optional:
        return None
    if not callable(x):
        raise TypeError(f"{name} must be callable{' or None' if optional else ''}, got {show(x)}")
    return x


def check_path(x: object, name: str) -> os.PathLike[str] | str | None:
    """``None``, a non-empty ``str`` or an ``os.PathLike``."""
    if x is None:
        return None
    if isinstance(x, str):
        if not x:
            raise ValueError(f"{name} must be a non-empty path, got ''")
        return x
    if isinstance(x, os.PathLike):
        return x
    raise TypeError(f"{name} must be a path (str or os.PathLike), got {show(x)}")
