"""The constructor options of the novelty modules, checked strictly (``tabular._options``).

Each module lists its keyword options in ``OPTIONS``: name -> checker ``(value, name) ->
value``. The constructor checks each option with its checker, and :func:`check_options`
checks a keyword dictionary against the same table without building the module (what
``deep.dqn.check_config`` does with a configuration's ``novelty_kwargs``, before any training):
an unknown name is refused, and each value must pass its checker. Checks that need the
observation shape (the lengths of ``low`` and ``high``) run only when the module is built.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from tabular._options import (
    check_callable,
    check_flag,
    check_int,
    check_name,
    check_number,
    show,
)

__all__ = [
    "Checker",
    "check_options",
    "flag",
    "count",
    "positive",
    "nonnegative",
    "unit_interval",
    "optional_positive",
    "widths",
    "factory",
    "choice",
    "bound",
]

Checker = Callable[[object, str], Any]


def flag(x: object, name: str) -> bool:
    """A ``bool``."""
    return check_flag(x, name)


def count(x: object, name: str) -> int:
    """An integer ``>= 1`` (an integral float such as ``20.0`` counts, as before)."""
    return check_int(x, name, 1, floats=True)


def positive(x: object, name: str) -> float:
    """A finite real ``> 0``."""
    return check_number(x, name, 0.0, lo_open=True)


def nonnegative(x: object, name: str) -> float:
    """A finite real ``>= 0``."""
    return check_number(x, name, 0.0)


def unit_interval(x: object, name: str) -> float:
    """A real in ``[0, 1]``."""
    return check_number(x, name, 0.0, 1.0)


def optional_positive(x: object, name: str) -> float | None:
    """``None`` or a finite real ``> 0``."""
    return None if x is None else positive(x, name)


def widths(x: object, name: str) -> tuple[int, ...]:
    """A list or tuple of integers ``>= 1`` (hidden-layer widths; empty: no hidden layer)."""
    if not isinstance(x, (list, tuple)):
        raise TypeError(f"{name} must be a list or tuple of layer widths, got {show(x)}")
    return tuple(count(h, f"{name}[{i}]") for i, h in enumerate(x))


def factory(x: object, name: str) -> Callable[..., Any] | None:
    """``None`` or a callable."""
    return check_callable(x, name)


def choice(*choices: str) -> Checker:
    """A checker for a string that is one of ``choices``."""

    def check(x: object, name: str) -> str:
        return check_name(x, name, list(choices))

    return check


def bound(x: object, name: str) -> object:
    """``None``, a finite real, or a non-empty list, tuple or array of finite reals (``low``,
    ``high``; their length is checked against the observation when the module is built)."""
    if x is None:
        return None
    if not isinstance(x, (list, tuple, np.ndarray)):
        check_number(x, name)
        return x
    try:
        arr = np.asarray(x)
    except ValueError:  # ragged
        raise TypeError(f"{name} must be a number or a flat list of numbers, got {show(x)}") \
            from None
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"{name} must hold real numbers, got {show(x)}")
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    bad = ~np.isfinite(arr.astype(np.float64).reshape(-1))
    if bad.any():
        i = int(np.argmax(bad))
        raise ValueError(f"{name}[{i}] = {arr.reshape(-1)[i].item()!r} must be finite")
    return x


def check_options(module: type, options: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Check the keyword options of novelty class ``module`` (its ``OPTIONS`` table); returns
    the checked values by name. ``prefix`` names the dictionary in messages
    (``"novelty_kwargs"`` gives ``novelty_kwargs['d0'] = ...``)."""
    table: dict[str, Checker] = getattr(module, "OPTIONS", {})
    if not isinstance(options, Mapping):
        raise TypeError(f"{prefix or 'options'} must be a dict of keyword arguments, got "
                        f"{show(options)}")  # fmt: skip
    out = {}
    for key, value in options.items():
        label = f"{prefix}[{key!r}]" if prefix else str(key)
        if key not in table:
            names = ", ".join(sorted(table))
            if len(names) > 90:
                names = names[:87].rsplit(", ", 1)[0] + ", ..."
            where = f"{prefix} key {show(key)}" if prefix else f"option {show(key)}"
            raise TypeError(f"{where} is not an option of {module.__name__} (options: "
                            f"{names})")  # fmt: skip
        out[key] = table[key](value, label)
    return out
