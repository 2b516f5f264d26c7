"""``tabular.solve`` is unchanged by its speed work: every answer of
``tests/data/make_regression_solve.py`` against the file it wrote with the package at commit
d33a36e (before the solver loop reused ``T v - v`` within a step).

Values agree to rounding (other machines' compiled kernels may round differently); policies,
the work counts and the route agree exactly.
"""

from __future__ import annotations

import numpy as np
import pytest
from _regression import assert_unchanged, maker, stored


@pytest.fixture(scope="module")
def now() -> dict[str, np.ndarray]:
    return maker("make_regression_solve").cases()


STORED = stored("regression_solve.npz")


def test_same_cases(now):
    assert sorted(now) == sorted(STORED)


@pytest.mark.parametrize("name", sorted(STORED))
def test_solve_result_unchanged(now, name):
    assert_unchanged(STORED[name], now[name], rtol=1e-12)
