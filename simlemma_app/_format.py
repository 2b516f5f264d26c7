"""Numbers and tables for the console output of the ``simlemma`` commands, one rule for all.

A printed number is never a float's full ``repr`` (``0.30000000000000004``) and never ``-0``;
a column of a table uses one format (:func:`sig` digits, or :func:`fixed` decimals for ratios
and probabilities), and the columns are aligned (:func:`table`: numbers to the right, text to
the left). Differences that are rounding noise against the size of the numbers they come from
(``7.75 - 7.75 = 1e-16``) print as ``0`` (:func:`sig_column`). JSON output keeps every digit;
only what a person reads goes through here.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from typing import Any

__all__ = ["fixed", "markdown_table", "nested", "seconds", "sig", "sig_column", "table"]

#: Cells a numeric column may hold besides numbers (aligned with the numbers).
_BLANKS = {"", "-", "n/a", "nan", "inf", "-inf"}
_NUMBER = re.compile(r"^[-+]?[\d,]*\.?\d+(e[-+]?\d+)?( ?[x%]| ?(us|ms|s|MB))?( ± [\d,.e+-]+)?$")


def _special(x: Any) -> str | None:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return str(x)
    x = float(x)
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return None


def sig(x: Any, digits: int = 4, *, zero: float = 0.0) -> str:
    """``x`` to ``digits`` significant digits (``g`` style), ``|x| <= zero`` as ``0``.

    Never ``-0``; ``None`` prints ``-``, NaN ``nan``, infinities ``inf`` and ``-inf``; an
    integer prints as an integer.
    """
    special = _special(x)
    if special is not None:
        return special
    if isinstance(x, int) or (hasattr(x, "dtype") and getattr(x.dtype, "kind", "") in "iu"):
        return str(int(x))
    x = float(x)
    if abs(x) <= zero or x == 0.0:
        return "0"
    return f"{x:.{digits}g}"


def fixed(x: Any, decimals: int = 4, *, thousands: bool = False) -> str:
    """``x`` with ``decimals`` decimals (ratios, probabilities, a whole column of sums); a value
    that rounds to zero prints without its sign (``0.0000``, never ``-0.0000``)."""
    special = _special(x)
    if special is not None:
        return special
    comma = "," if thousands else ""
    text = f"{float(x):{comma}.{decimals}f}"
    if text.startswith("-") and float(text.replace(",", "")) == 0.0:
        text = text[1:]
    return text


def sig_column(values: Iterable[Any], digits: int = 4, *, scale: float | None = None,
               rel: float = 1e-9) -> list[str]:  # fmt: skip
    """:func:`sig` of every value, with what is below ``rel`` times the column's scale (its
    largest magnitude, or ``scale``) printed as ``0``: rounding noise of a difference of two
    numbers of that size, not a measurement."""
    vals = list(values)
    finite = [abs(float(v)) for v in vals if _special(v) is None]
    top = scale if scale is not None else max(finite, default=0.0)
    return [sig(v, digits, zero=rel * top) for v in vals]


def seconds(s: Any) -> str:
    """A duration with three significant digits in the unit that keeps it below 1000
    (``us``, ``ms``, ``s``); never ``1e+03 ms``."""
    special = _special(s)
    if special is not None:
        return "-" if special == "nan" else special
    s = float(s)
    for factor, unit in ((1e6, "us"), (1e3, "ms")):
        if float(f"{s * factor:.3g}") < 1000:
            return f"{sig(s * factor, 3)} {unit}"
    return f"{sig(s, 3)} s" if float(f"{s:.3g}") < 1000 else f"{s:,.0f} s"


def nested(x: Any, digits: int = 4) -> str:
    """A measured value that may be a number, a list or a dict of numbers, every number to
    ``digits`` significant digits (``[0.3, 0.25]``, ``{a: 0.1}``), anything else by ``str``."""
    if isinstance(x, dict):
        return "{" + ", ".join(f"{k}: {nested(v, digits)}" for k, v in x.items()) + "}"
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(nested(v, digits) for v in x) + "]"
    if isinstance(x, bool) or x is None or isinstance(x, str):
        return str(x)
    if isinstance(x, (int, float)) or hasattr(x, "dtype"):
        return sig(x, digits)
    return str(x)


def _numeric(cells: Sequence[str]) -> bool:
    filled = [c for c in cells if c not in _BLANKS]
    return bool(filled) and all(_NUMBER.match(c) for c in filled)


def _aligns(head: Sequence[str], rows: Sequence[Sequence[str]], align: str | None) -> str:
    if align is not None:
        if len(align) != len(head):
            raise ValueError(f"align = {align!r} has {len(align)} letters for {len(head)} columns")
        return align
    cols = list(zip(*rows, strict=True)) if rows else [() for _ in head]
    return "".join("r" if _numeric(col) else "l" for col in cols)


def table(head: Sequence[str], rows: Sequence[Sequence[Any]], align: str | None = None,
          indent: str = "") -> str:  # fmt: skip
    """``rows`` under ``head`` as text columns two spaces apart, each as wide as its widest cell;
    ``align`` is one letter per column (``l`` or ``r``), by default ``r`` for a column of
    numbers and ``l`` otherwise. No trailing spaces."""
    cells = [[str(c) for c in r] for r in rows]
    for r in cells:
        if len(r) != len(head):
            raise ValueError(f"a row has {len(r)} cells for {len(head)} columns: {r}")
    how = _aligns(head, cells, align)
    widths = [max(len(str(x)) for x in col) for col in zip(head, *cells, strict=True)]

    def line(r: Sequence[str]) -> str:
        parts = [c.rjust(w) if a == "r" else c.ljust(w)
                 for c, w, a in zip(r, widths, how, strict=True)]  # fmt: skip
        return (indent + "  ".join(parts)).rstrip()

    return "\n".join([line([str(h) for h in head]), *(line(r) for r in cells)])


def markdown_table(head: Sequence[str], rows: Sequence[Sequence[Any]],
                   align: str | None = None) -> str:  # fmt: skip
    """A Markdown table whose cells are padded so the columns line up in a terminal too;
    numeric columns (or ``r`` in ``align``) are right-aligned (``---:``)."""
    cells = [[str(c) for c in r] for r in rows]
    how = _aligns(head, cells, align)
    widths = [max(3, *(len(str(x)) for x in col)) for col in zip(head, *cells, strict=True)]

    def line(r: Sequence[str]) -> str:
        parts = [c.rjust(w) if a == "r" else c.ljust(w)
                 for c, w, a in zip(r, widths, how, strict=True)]  # fmt: skip
        return "| " + " | ".join(parts) + " |"

    rule = "|" + "|".join(("-" * (w + 1) + ":") if a == "r" else ("-" * (w + 2))
                          for w, a in zip(widths, how, strict=True)) + "|"  # fmt: skip
    return "\n".join([line([str(h) for h in head]), rule, *(line(r) for r in cells)])
