"""Sec. 3.2 (Figures 3.2, 3.3) and appendix A.5 (Figures A.3, A.4): the experimental statements
of chapter 3, measured by the ``cfn-counts`` validation experiment
(:mod:`deep.validate.cfn_counts`) at small scale."""

from __future__ import annotations

from ..ledger import Profile, Status, check, claim
from ._measured import measured_evidence

claim(
    "fig-3.2-accuracy",
    "Sec. 3.2.1, Figure 3.2",
    "Under a fixed exploration policy on a visual gridworld, CFN's bonus predicts the "
    "count-based bonus 1/sqrt(N(s)) with high accuracy (Pearson correlation over visited "
    "states >= 0.8), better than RND's (95% interval over 10 seeds, paired by seed).",
    Status.REPRODUCED,
    measured=True,
)

claim(
    "fig-3.3-ablations",
    "Sec. 3.2.2, Figure 3.3; appendix A.5.3, Figure A.4",
    "Prioritized sampling (Eq. 3.5) and the random prior each make CFN's bonus more accurate: "
    "the full CFN's mean squared error against 1/sqrt(N(s)) is below that of each ablation "
    "(95% interval over 10 seeds of the smallest paired gap above 0).",
    Status.REPRODUCED,
    measured=True,
)

claim(
    "fig-A.3-zero-coins",
    "Appendix A.5.2, Figure A.3",
    "With zero coin labels (c = 0), states visited more than once get almost no exploration "
    "bonus: over the states with N(s) >= 2 the mean bonus is below a tenth of the mean "
    "1/sqrt(N(s)) (95% interval over 10 seeds), so the random prior alone does not explain "
    "CFN's accuracy.",
    Status.REPRODUCED,
    measured=True,
)


@check("fig-3.2-accuracy")
def cfn_predicts_counts(profile: Profile):
    return measured_evidence("cfn-counts", profile, lambda v: "better than RND" in v["claim"])


@check("fig-3.3-ablations")
def cfn_ablations(profile: Profile):
    return measured_evidence("cfn-counts", profile, lambda v: "Prioritized" in v["claim"])


@check("fig-A.3-zero-coins")
def cfn_zero_coins(profile: Profile):
    return measured_evidence("cfn-counts", profile, lambda v: "zero coin" in v["claim"])
