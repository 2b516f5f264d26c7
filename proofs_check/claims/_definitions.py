"""Shared by the entries that record a numbered equation (the definition entries of the
``c0N_*definitions`` modules, and every other entry whose reference cites an equation):
evidence that the implementing function computes the formula *as the thesis prints it*, or,
where the printed formula is wrong, that the code computes the corrected one and that the
printed one gives a different value on a concrete input.

Each entry writes the printed formula as its own small function, ``printed_eq_X_Y(...)``, from
the printed symbols (loops or plain numpy, never through the implementing function), with the
printed form quoted in its docstring; an erratum entry also writes ``corrected_eq_X_Y(...)``.
Its check evaluates them on seeded random inputs against the code:

* :func:`agreement`: code = printed formula (within a tolerance), and the modules said to use
  the function call it (:func:`callers_missing` reads their source, the deep layer too, without
  importing torch);
* :func:`erratum_agreement`: code = corrected formula on every input, printed formula !=
  corrected formula on at least one, and the first such input is stored as the evidence's
  ``counterexample`` (the input, the printed value, the corrected value, the code's value).
"""

from __future__ import annotations

import ast
from collections.abc import Sequence
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from ..ledger import Evidence

__all__ = ["ROOT", "calls", "callers_missing", "agreement", "erratum_agreement", "jsonable"]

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
    reading: str | None = None,
) -> Evidence:
    """Evidence that ``implemented`` equals ``direct`` (elementwise, within
    ``atol + rtol |direct|``; exactly for integer arrays) and that every module of ``uses``
    (``(function name, modules)`` pairs) calls its function. ``direct`` is the printed formula
    evaluated on the inputs; ``reading`` names the reading taken where the printed symbols
    leave something open (it goes into the summary)."""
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
    summary = f"{what}: code = printed formula" + (f" (read {reading})" if reading else "") \
        + f" on {instances} seeded instances (max |difference| {err:.1e})"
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


def jsonable(x: Any) -> Any:
    """``x`` with numpy scalars and arrays turned into Python floats, ints and lists."""
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, np.bool_ | bool):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.floating):
        return float(x)
    return x


def _gap(a: Any, b: Any) -> float:
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        return float("inf")
    return float(np.max(np.abs(a - b), initial=0.0))


def erratum_agreement(
    what: str,
    *,
    printed: Sequence[Any],
    corrected: Sequence[Any],
    code: Sequence[Any],
    inputs: Sequence[dict[str, Any]],
    uses: Sequence[tuple[str, Sequence[str]]] = (),
    atol: float = 1e-12,
    rtol: float = 1e-12,
    min_gap: float = 1e-9,
    details: dict[str, Any] | None = None,
) -> Evidence:
    """Evidence for an erratum in a printed formula, one value (scalar or array) per seeded
    instance in each sequence: the code equals ``corrected`` on every instance (within
    ``atol + rtol |corrected|``), ``printed`` differs from ``corrected`` by more than
    ``min_gap`` on at least one, and the modules of ``uses`` call their functions. The first
    disagreeing instance becomes the ``counterexample``: its ``inputs`` entry with the printed,
    corrected and code values."""
    n = len(inputs)
    if not (len(printed) == len(corrected) == len(code) == n) or n == 0:
        raise ValueError(f"{what}: printed, corrected, code and inputs need one entry per "
                         f"instance, got {len(printed)}, {len(corrected)}, {len(code)}, {n}")
    code_err, code_ok = 0.0, True
    disagree: list[int] = []
    largest = 0.0
    for i in range(n):
        c, k, p = (np.asarray(x, dtype=np.float64) for x in (corrected[i], code[i], printed[i]))
        e = _gap(k, c)
        code_err = max(code_err, e)
        code_ok &= c.shape == k.shape and bool(np.all(np.abs(k - c) <= atol + rtol * np.abs(c)))
        g = _gap(p, c)
        if g > min_gap:
            disagree.append(i)
            largest = max(largest, g)
    missing = {name: callers_missing(name, mods) for name, mods in uses}
    missing = {k: v for k, v in missing.items() if v}
    ce = None
    if disagree:
        i = disagree[0]
        ce = jsonable({"input": inputs[i], "printed": printed[i], "corrected": corrected[i],
                       "code": code[i]})
    summary = (f"{what}: code = corrected formula on {n} seeded instances (max |difference| "
               f"{code_err:.1e}); the printed formula differs from it on {len(disagree)} of {n} "
               f"(largest gap {largest:.3g})")
    if ce is not None:
        summary += f"; e.g. printed {_short(ce['printed'])} vs corrected {_short(ce['corrected'])}"
    if uses:
        summary += "; " + "; ".join(f"{name} called by {', '.join(mods)}" for name, mods in uses)
    if missing:
        summary += f"; NOT called by {missing}"
    return Evidence(
        kind="property",
        passed=code_ok and bool(disagree) and not missing,
        summary=summary,
        instances=n,
        counterexample=ce,
        details={"max_abs_difference_code_corrected": code_err, "printed_differs_on": len(disagree),
                 "largest_printed_gap": largest, "atol": atol, "rtol": rtol, "min_gap": min_gap,
                 "uses": {name: list(mods) for name, mods in uses}, "not_called_by": missing,
                 **(details or {})},
    )  # fmt: skip


def _short(x: Any) -> str:
    if isinstance(x, float):
        return f"{x:.6g}"
    if isinstance(x, list) and len(x) <= 4 and all(isinstance(v, float) for v in x):
        return "[" + ", ".join(f"{v:.4g}" for v in x) + "]"
    return str(x)[:40]
