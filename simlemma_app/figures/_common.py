"""Helpers shared by the figure modules of :mod:`simlemma_app.figures`.

Input checks of the compute functions (:func:`grid`, :func:`scalar`, and :func:`readonly` for
the arrays of a record), the line styles and axes helpers of the plot functions, and the file
writing of :func:`simlemma_app.figures.write_figures` (:func:`write_figure`: compute, plot, save
every format atomically, then report through the ``on_written`` callback).

Matplotlib is imported only inside the functions that need it.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from tabular._validation import check_range
from tabular.sweep import atomic_target

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

#: Progress callback of :func:`simlemma_app.figures.write_figures`:
#: ``on_written(name, seconds, paths)`` as each figure's files are in place.
OnWritten = Callable[[str, float, list[Path]], object]

#: Output formats :func:`simlemma_app.figures.write_figures` accepts, with the metadata that
#: makes the bytes reproducible (no creation date).
FORMAT_METADATA: dict[str, dict[str, Any]] = {
    "png": {},
    "pdf": {"CreationDate": None, "ModDate": None},
    "svg": {"Date": None},
}

#: Line styles of the bounds: classic (dashed red), tight (solid blue), trivial bound (dotted).
CLASSIC_STYLE = {"color": "tab:red", "linestyle": "--"}
TIGHT_STYLE = {"color": "tab:blue", "linestyle": "-"}
REFERENCE_STYLE = {"color": "0.4", "linestyle": ":", "linewidth": 1.0}


# --------------------------------------------------------------------------------------------
# Compute side: checks at the boundary and read-only arrays.
# --------------------------------------------------------------------------------------------


def readonly(x: object) -> np.ndarray:
    """A float64 copy of ``x`` that cannot be written to (the arrays of a data record)."""
    arr = np.array(x, dtype=np.float64, copy=True)
    arr.flags.writeable = False
    return arr


def grid(values: object, name: str, lo: float, hi: float, *, hi_open: bool = False) -> np.ndarray:
    """A non-empty 1-D grid of finite values in ``[lo, hi]`` (or ``[lo, hi)``)."""
    arr = check_range(values, name, lo, hi, hi_open=hi_open)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D array, got shape {arr.shape}")
    return arr


def scalar(value: object, name: str, lo: float, hi: float, *, hi_open: bool = False) -> float:
    """A finite scalar in ``[lo, hi]`` (or ``[lo, hi)``), as a Python float."""
    arr = check_range(value, name, lo, hi, hi_open=hi_open)
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar, got shape {arr.shape}")
    return float(arr)


# --------------------------------------------------------------------------------------------
# Plot side: a two-panel figure and its scales.
# --------------------------------------------------------------------------------------------


def new_figure(width: float = 10.0, height: float = 4.0) -> tuple[Figure, Any]:
    """A constrained-layout figure with two panels side by side (no pyplot, no backend)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    axes = fig.subplots(1, 2)
    return fig, axes


def set_scales(ax: Any, x: np.ndarray, ys: Sequence[np.ndarray], *, logx: bool) -> None:
    """Log axes when every plotted value is positive; otherwise linear, from 0."""
    positive = all(np.all(y > 0) for y in ys)
    if logx and np.all(x > 0):
        ax.set_xscale("log")
    if positive:
        ax.set_yscale("log")
    else:
        top = max(float(np.max(y)) for y in ys)
        ax.set_ylim(0.0, 1.05 * max(top, 1.0))


# --------------------------------------------------------------------------------------------
# Writing files.
# --------------------------------------------------------------------------------------------


def check_formats(formats: str | Iterable[str]) -> list[str]:
    """The requested formats, each a key of :data:`FORMAT_METADATA`, without repeats."""
    fmts = [formats] if isinstance(formats, str) else list(formats)
    bad = [f for f in fmts if f not in FORMAT_METADATA]
    if bad or not fmts:
        raise ValueError(f"formats = {fmts!r}: each must be one of {sorted(FORMAT_METADATA)}")
    return list(dict.fromkeys(fmts))


def save_atomically(fig: Figure, path: Path, fmt: str) -> None:
    """Write ``fig`` to a temporary file next to ``path``, then ``os.replace`` it into place."""
    with atomic_target(path) as tmp:
        fig.savefig(tmp, format=fmt, metadata=FORMAT_METADATA[fmt])


def write_figure(
    name: str,
    compute: Callable[[], Any],
    plot: Callable[[Any], Figure],
    out: Path,
    fmts: Sequence[str],
    on_written: OnWritten | None = None,
) -> list[Path]:
    """Build ``plot(compute())`` and save it as ``out / f"{name}.{fmt}"`` for each format
    (:func:`save_atomically`); then call ``on_written(name, seconds, paths)``, ``seconds``
    being the wall time of compute, plot and save. Returns the paths, in the order of ``fmts``.
    """
    start = time.perf_counter()
    fig = plot(compute())
    paths = [out / f"{name}.{fmt}" for fmt in fmts]
    for fmt, path in zip(fmts, paths, strict=True):
        save_atomically(fig, path, fmt)
    if on_written is not None:
        on_written(name, time.perf_counter() - start, paths)
    return paths
