"""Sec. 6.3 (Figure 6.1) and Sec. 6.2.2: the experimental statements of chapter 6, measured by
the ``vmi-vs-bbe`` validation experiment (:mod:`deep.validate.vmi_vs_bbe`) at small scale."""

from __future__ import annotations

from ..ledger import Profile, Status, check, claim
from ._measured import measured_evidence

claim(
    "fig-6.1-robust",
    "Sec. 6.3, Figure 6.1 and its footnote 3",
    "With Q targets clipped at V_MAX, VMI keeps learning at bonus scales at least 10x larger "
    "than the one at which BBE's return collapses (kappa_half, the largest kappa keeping half "
    "of the best return: the 95% interval over 10 seeds of log10(VMI's / BBE's) at least 1), "
    "with count-based and learned uncertainty.",
    Status.REPRODUCED,
    measured=True,
)

claim(
    "fig-6.1-small-kappa",
    "Sec. 6.3 (Figure 6.1)",
    "At small bonus scales BBE and VMI perform alike: at every kappa <= 1 (a first visit's "
    "bonus at most the largest reward) their returns, paired by seed, differ by less than a "
    "quarter of the optimal episode return (95% interval over 10 seeds).",
    Status.REPRODUCED,
    measured=True,
)

claim(
    "sec-6.2.2-bounded",
    "Eq. 6.4-6.5, Sec. 6.2.2",
    "Trained without clipping, VMI's values stay at most V_MAX (max Q / V_MAX <= 1.05, network "
    "error allowed) in every run at every bonus scale.",
    Status.REPRODUCED,
    measured=True,
)


@check("fig-6.1-robust")
def vmi_vs_bbe_collapse(profile: Profile):
    return measured_evidence("vmi-vs-bbe", profile, lambda v: "10x" in v["claim"]
                             and "clipping on" in v["claim"])  # fmt: skip


@check("fig-6.1-small-kappa")
def vmi_vs_bbe_small_kappa(profile: Profile):
    return measured_evidence("vmi-vs-bbe", profile, lambda v: "small kappa" in v["claim"])


@check("sec-6.2.2-bounded")
def vmi_vs_bbe_bounded(profile: Profile):
    return measured_evidence("vmi-vs-bbe", profile, lambda v: "at most V_MAX" in v["claim"])
