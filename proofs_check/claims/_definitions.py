"""Shared by the definition entries (status *definition*, the ``c0N_*definitions`` modules):
evidence that an implementing function computes the printed formula, and that the code said to
use it calls it.

A definition entry's check evaluates the formula as the thesis prints it, directly (loops or
plain numpy, written here, not through the implementing function), on seeded random inputs,
and compares it with the implementing function; :func:`callers_missing` reads the source of
the modules the statement names as users (the deep layer too, without importing torch) and
reports any that never calls the function.
"""

from __future__ import annotations

import ast
from collections.abc import Sequence
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from ..ledger import Evidence

__all__ = ["ROOT", "calls", "callers_missing", "agreement"]

#: The repository root (the packages ``tabular``, ``simlemma``, ``deep`` live under it).
ROOT = Path(__file__).resolve().parents[2]


@cache
def _called_names(path: str) -> frozenset[str]:
    tree = ast.parse((ROOT / path).read_text(), filename=path)
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            if isinstance(f, ast.Name):
                out.add(f.id)
            elif isinstance(f, ast.Attribute):
                out.add(f.attr)
    return frozenset(out)


def calls(path: str, name: str) -> bool:
    """Whether the module at ``path`` (relative to :data:`ROOT`) calls ``name`` (a bare name or
    an attribute, e.g. ``rules.td_target``)."""
    return name in _called_names(path)


def callers_missing(name: str, callers: Sequence[str]) -> list[str]:
    """The modules of ``callers`` that do not call ``name``."""
    return [p for p in callers if not calls(p, name)]


def agreement(
    what: str,
    implemented: Any,
    direct: Any,
    *,
    instances: int,
    uses: Sequence[tuple[str, Sequence[str]]] = (),
    atol: float = 1e-12,
    rtol: float = 1e-12,
    details: dict[str, Any] | None = None,
) -> Evidence:
    """Evidence that ``implemented`` equals ``direct`` (elementwise, within
    ``atol + rtol |direct|``; exactly for integer arrays) and that every module of ``uses``
    (``(function name, modules)`` pairs) calls its function."""
    a, b = np.asarray(implemented), np.asarray(direct)
    same_shape = a.shape == b.shape
    if not same_shape:
        err, ok = float("inf"), False
    elif a.dtype.kind in "iub" and b.dtype.kind in "iub":
        err = float(np.max(np.abs(a.astype(np.int64) - b.astype(np.int64)), initial=0))
        ok = err == 0
    else:
        diff = np.abs(a.astype(np.float64) - b.astype(np.float64))
        err = float(np.max(diff, initial=0.0))
        ok = bool(np.all(diff <= atol + rtol * np.abs(b)))
    missing = {name: callers_missing(name, mods) for name, mods in uses}
    missing = {k: v for k, v in missing.items() if v}
    used = "; ".join(f"{name} called by {', '.join(mods)}" for name, mods in uses)
    summary = f"{what}: the implementation equals the printed formula on {instances} seeded " \
        f"instances (max |difference| {err:.1e})"
    if used:
        summary += f"; {used}"
    if missing:
        summary += f"; NOT called by {missing}"
    return Evidence(
        kind="property",
        passed=ok and same_shape and not missing,
        summary=summary,
        instances=instances,
        details={"max_abs_difference": err, "atol": atol, "rtol": rtol,
                 "uses": {name: list(mods) for name, mods in uses},
                 "not_called_by": missing, **(details or {})},
    )  # fmt: skip
