"""Sec. 5.2 (Figures 5.3 and 5.5): the experimental statements of chapter 5, measured by the
``doie-coverage`` validation experiment (:mod:`deep.validate.doie_coverage`) at small scale."""

from __future__ import annotations

from ..ledger import Profile, Status, check, claim
from ._measured import measured_evidence

claim(
    "fig-5.3-coverage",
    "Sec. 5.2.1, Figure 5.3",
    "DOIE (optimistic initialisation through knownness) covers the point maze faster than "
    "epsilon-greedy exploration and than a count-bonus method: more of the maze's cells "
    "visited after the same number of episodes (95% interval over 10 seeds of the smaller of "
    "the two differences above 0).",
    Status.REPRODUCED,
    measured=True,
)

claim(
    "fig-5.5-cover-size",
    "Sec. 5.1.1 (Algorithm 2), Figure 5.5",
    "Filtering with a larger radius eps makes the knownness computation much faster: at the "
    "largest radius the covering set is at least 10 times smaller than at the smallest (a "
    "query's cost grows with the size of the set; 95% interval over 10 seeds).",
    Status.REPRODUCED,
    measured=True,
)

claim(
    "fig-5.5-exploration",
    "Sec. 5.2.1, Figure 5.5",
    "More aggressive filtering (a larger radius) lowers exploration: DOIE's coverage after "
    "the same number of episodes is lower at the largest radius than at the smallest (95% "
    "interval over 10 seeds).",
    Status.REPRODUCED,
    measured=True,
)


@check("fig-5.3-coverage")
def doie_covers_faster(profile: Profile):
    return measured_evidence("doie-coverage", profile, lambda v: "covers" in v["claim"])


@check("fig-5.5-cover-size")
def radius_shrinks_cover(profile: Profile):
    return measured_evidence("doie-coverage", profile, lambda v: "covering set" in v["claim"])


@check("fig-5.5-exploration")
def radius_lowers_exploration(profile: Profile):
    return measured_evidence("doie-coverage", profile,
                             lambda v: "lowers exploration" in v["claim"])  # fmt: skip
