"""Public results are unchanged by refactors: every value of ``tests/data/make_regression.py``
against the file it wrote with the package before the fast-path refactor (commit 605ef52).

Values agree to rounding (the compiled kernels sum in another order than the numpy code they
replace); integer results (policies) agree exactly.
"""

from __future__ import annotations

import numpy as np
import pytest
from _regression import assert_unchanged, maker, stored


@pytest.fixture(scope="module")
def now() -> dict[str, np.ndarray]:
    return maker("make_regression").cases()


STORED = stored("regression_public.npz")


def test_same_cases(now):
    assert sorted(now) == sorted(STORED)


@pytest.mark.parametrize("name", sorted(STORED))
def test_public_result_unchanged(now, name):
    assert_unchanged(STORED[name], now[name], rtol=1e-11)
