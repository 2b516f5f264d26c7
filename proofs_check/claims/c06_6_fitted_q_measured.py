"""The bridge between the two halves: the deep targets of chapters 2, 5 and 6 trained by fitted
Q iteration reach the tabular backups' fixed points, measured by the ``fitted-q`` validation
experiment (:mod:`deep.validate.fitted_q`) at small scale."""

from __future__ import annotations

from ..ledger import Profile, Status, check, claim
from ._measured import measured_evidence

_RULES = {
    "plain": "Eq. 2.5; Sec. 6.1.1",
    "bbe": "Eq. 2.7; Sec. 6.1.2, 6.2.2",
    "vmi": "Eq. 6.4-6.5, Sec. 6.2.1",
    "doie": "Eq. 5.1-5.2, Sec. 5.1",
}

for _rule, _ref in _RULES.items():
    claim(
        f"fitted-q-{_rule}",
        _ref + " (the deep target and the tabular backup are one rule)",
        f"On a one-hot MDP with frozen exact counts, fitted Q iteration with the '{_rule}' "
        "deep target converges to the fixed point of the same rule's tabular backup on the "
        "empirical model: in every setting the mean over 10 seeds of the final sup-norm "
        "distance / V_MAX is below 0.05 (95% interval of the largest setting's mean).",
        Status.REPRODUCED,
        measured=True,
    )

claim(
    "fitted-q-bounded",
    "Sec. 6.2.2 (after Eq. 6.5); Eq. 5.1",
    "Trained on the same frozen data, VMI's and DOIE's values stay at most V_MAX in every run "
    "(as their tabular fixed points do).",
    Status.REPRODUCED,
    measured=True,
)


def _rule_check(rule: str):
    def fitted_q_converges(profile: Profile):
        return measured_evidence("fitted-q", profile,
                                 lambda v: f"'{rule}' deep target" in v["claim"])  # fmt: skip

    fitted_q_converges.__name__ = f"fitted_q_{rule}_converges"
    return fitted_q_converges


for _rule in _RULES:
    check(f"fitted-q-{_rule}")(_rule_check(_rule))


@check("fitted-q-bounded")
def fitted_q_bounded(profile: Profile):
    return measured_evidence("fitted-q", profile, lambda v: "at most V_MAX" in v["claim"])
