"""Sec. 2.2.1 (Figure 2.2) and Sec. 2.3.4: "optimism explores where dithering does not",
measured on an exploration benchmark someone else wrote and scores, bsuite's DeepSea, by the
``deep-sea`` validation experiment (:mod:`deep.validate.deep_sea`) at small scale.

The records are read as JSON (:func:`deep.validate.runner.read_summary`): neither torch nor
bsuite is needed to give these claims their status."""

from __future__ import annotations

from ..ledger import Profile, Status, check, claim
from ._measured import measured_evidence

claim(
    "sec-2.2.1-deep-sea-doie",
    "Sec. 2.2.1 (Figure 2.2), Sec. 2.3.4; Eq. 5.2-5.3",
    "Optimism explores where dithering does not: on bsuite's DeepSea, DOIE's DQN (optimistic "
    "initialisation through count knownness) solves the sizes N >= 12 by bsuite's criterion in "
    "more runs than epsilon-greedy DQN, with bsuite's DQN settings for both (bsuite's score over "
    "N >= 12 within the episode budget; 95% interval over 10 seeds of the difference above 0).",
    Status.REPRODUCED,
    measured=True,
)

claim(
    "sec-2.2.1-deep-sea-bonus",
    "Sec. 2.2.1 (Figure 2.2), Sec. 2.3.4; Eq. 2.7, Eq. 6.4-6.5",
    "Optimism explores where dithering does not: on bsuite's DeepSea, BBE and VMI, each with "
    "CFN's learned pseudocounts and with exact counts (bonus scale 1), each solve the sizes "
    "N >= 12 in more runs than epsilon-greedy DQN (bsuite's score over N >= 12 within the "
    "episode budget; 95% interval over 10 seeds of each difference above 0).",
    Status.REPRODUCED,
    measured=True,
)

claim(
    "sec-2.2.1-deep-sea-dithering",
    "Sec. 2.2.1 (Figure 2.2); bsuite's deep_sea baseline",
    "Dithering fails beyond small sizes, as in bsuite's published picture: epsilon-greedy "
    "DQN's bsuite score over the DeepSea sizes N >= 12 is below one half (95% interval over "
    "10 seeds).",
    Status.REPRODUCED,
    measured=True,
)


@check("sec-2.2.1-deep-sea-doie")
def doie_beats_dithering(profile: Profile):
    return measured_evidence("deep-sea", profile,
                             lambda v: v["claim"].startswith("optimism explores where dithering "
                                                             "does not: doie-"))  # fmt: skip


@check("sec-2.2.1-deep-sea-bonus")
def bonuses_beat_dithering(profile: Profile):
    return measured_evidence("deep-sea", profile,
                             lambda v: any(f"does not: {n} beats" in v["claim"]
                                           for n in ("bbe-cfn", "bbe-counts", "vmi-cfn",
                                                     "vmi-counts")))  # fmt: skip


@check("sec-2.2.1-deep-sea-dithering")
def dithering_fails(profile: Profile):
    return measured_evidence("deep-sea", profile,
                             lambda v: v["claim"].startswith("epsilon-greedy DQN fails"))
