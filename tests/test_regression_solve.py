"""``tabular.solve`` is unchanged by its speed work: every answer of
``tests/data/make_regression_solve.py`` against the file it wrote with the package at commit
d33a36e (before the solver loop reused ``T v - v`` within a step).

Values agree to rounding (other machines' compiled kernels may round differently); policies,
the work counts and the route agree exactly.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def now() -> dict[str, np.ndarray]:
    spec = importlib.util.spec_from_file_location(
        "make_regression_solve", DATA / "make_regression_solve.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.cases()


with np.load(DATA / "regression_solve.npz") as _f:
    STORED = {k: _f[k] for k in _f.files}


def test_same_cases(now):
    assert sorted(now) == sorted(STORED)


@pytest.mark.parametrize("name", sorted(STORED))
def test_solve_result_unchanged(now, name):
    old, new = STORED[name], now[name]
    assert new.shape == old.shape
    if np.issubdtype(old.dtype, np.integer):
        np.testing.assert_array_equal(new, old)
    else:
        scale = max(1.0, float(np.max(np.abs(old), initial=0.0)))
        np.testing.assert_allclose(new, old, rtol=1e-12, atol=1e-12 * scale)
