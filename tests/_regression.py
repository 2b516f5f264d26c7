"""What the regression tests share: load a maker script of ``tests/data`` and its stored file,
and compare a value with its stored one (integers exactly, floats to rounding)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

DATA = Path(__file__).parent / "data"


def maker(name: str):
    """The module ``tests/data/<name>.py`` (its ``cases()`` computes the values now)."""
    spec = importlib.util.spec_from_file_location(name, DATA / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def stored(npz: str) -> dict[str, np.ndarray]:
    """Every array of ``tests/data/<npz>``."""
    with np.load(DATA / npz) as f:
        return {k: f[k] for k in f.files}


def assert_unchanged(old: np.ndarray, new: np.ndarray, rtol: float) -> None:
    """``new`` is ``old``: same shape, integers equal, floats within ``rtol`` (relative to
    ``max(1, max|old|)``)."""
    assert new.shape == old.shape
    if np.issubdtype(old.dtype, np.integer):
        np.testing.assert_array_equal(new, old)
    else:
        scale = max(1.0, float(np.max(np.abs(old), initial=0.0)))
        np.testing.assert_allclose(new, old, rtol=rtol, atol=rtol * scale)
