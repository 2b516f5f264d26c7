"""The named lemmas of the proof chains: each vector statement holds on seeded random instances
(property tests), every lemma a step cites is one of them, and each is cited somewhere."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from proofs_check.proofs.core import Step
from proofs_check.proofs.lemmas import LEMMAS
from proofs_check.proofs.registry import all_proofs


@pytest.mark.parametrize("name", sorted(LEMMAS))
@given(seed=st.integers(0, 2**32 - 1))
def test_lemma_holds_on_random_instances(name, seed):
    assert LEMMAS[name].sample(np.random.default_rng(seed)), name


def test_every_cited_lemma_is_stated_once():
    cited = {lem for p in all_proofs() for s in p.steps for lem in s.uses}
    assert cited <= set(LEMMAS)


def test_every_lemma_is_cited_by_some_proof():
    cited = {lem for p in all_proofs() for s in p.steps for lem in s.uses}
    assert set(LEMMAS) - cited == set(), "lemmas stated but never used"


def test_an_unknown_lemma_is_refused():
    import z3

    from proofs_check.proofs.core import Proof
    from proofs_check.proofs.registry import unknown_lemmas

    x = z3.Real("x")
    bad = Proof("t", "test", (Step("01-x", "a step", (), x >= 0, lemmas=("no_such_lemma",)),))
    with pytest.raises(ValueError, match="unknown lemma"):
        unknown_lemmas(bad)
