"""Appendix B.3's premises for options (Eq. B.1), status *definition* (see
:mod:`._definitions`)."""

from __future__ import annotations

import numpy as np

from simlemma import premises
from tabular import OptionModel

from ..ledger import Evidence, Profile, Status, check, claim
from ._definitions import agreement

claim(
    "eq-B.1",
    "App. B.3, Eq. B.1",
    "Definition, the premises of the options bound: every option o* of the optimal set has an "
    "approximating option o_hat with |P^{o*}_{s,s'} - P^{o_hat}_{s,s'}| <= eps_T for all s, s' "
    "(per entry, not per row as in Eq. 4.2) and |R^{o*}_s - R^{o_hat}_s| <= eps_R for all s, "
    "with the discounted multi-time models of Sutton et al. (1999) (rows summing to at most "
    "gamma). Implemented by simlemma.premises.option_transition_error and "
    "option_reward_error, which pair the o-th option of one tabular.OptionModel with the o-th "
    "of the other and return the smallest eps_T and eps_R; used by simlemma.compare. Two "
    "readings: the printed 'exists o_hat' is the pairing given (the o-th option of the estimate "
    "approximates the o-th of the model; the printed premise lets any pairing serve, the code "
    "checks the one it is handed), and eps_T, eps_R are the smallest constants satisfying the "
    "printed inequalities. Code = printed formula under these readings.",
    Status.DEFINITION,
)


def _option_model(rng: np.random.Generator, S: int, n_opt: int, gamma: float) -> OptionModel:
    """Random discounted multi-time models: rows summing to between gamma / 2 and gamma."""
    P = rng.dirichlet(np.ones(S), (S, n_opt)) * gamma * rng.uniform(0.5, 1.0, (S, n_opt, 1))
    return OptionModel(P, rng.uniform(0, 1 / (1 - gamma), (S, n_opt)), gamma)


def printed_eq_B_1(om: OptionModel, om_hat: OptionModel) -> tuple[float, float]:
    r"""Eq. B.1 as printed, for the pairing o* <-> o_hat by index: the least ``\epsilon_T`` with
    ``|P^{o^*}_{s,s'} - P^{\hat o}_{s,s'}| \le \epsilon_T`` for all ``s, s'`` and the least
    ``\epsilon_R`` with ``|R^{o^*}_s - R^{\hat o}_s| \le \epsilon_R`` for all ``s``, by
    loops over every option, state and successor."""
    S, n_opt = om.R.shape
    e_t = max(abs(om.P[s, o, t] - om_hat.P[s, o, t])
              for s in range(S) for o in range(n_opt) for t in range(S))
    e_r = max(abs(om.R[s, o] - om_hat.R[s, o]) for s in range(S) for o in range(n_opt))
    return float(e_t), float(e_r)


@check("eq-B.1")
def option_errors_are_eq_B_1(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-B.1", "inputs"))
    n = max(20, profile.instances // 4)
    impl, direct = [], []
    for _ in range(n):
        S, n_opt = int(rng.integers(2, 6)), int(rng.integers(1, 4))
        gamma = float(rng.uniform(0.1, 0.99))
        om, om_hat = (_option_model(rng, S, n_opt, gamma) for _ in range(2))
        e_t, e_r = printed_eq_B_1(om, om_hat)
        impl += [premises.option_transition_error(om, om_hat),
                 premises.option_reward_error(om, om_hat)]
        direct += [e_t, e_r]
    return agreement("Eq. B.1", np.array(impl), np.array(direct), instances=n, atol=0, rtol=0,
                     uses=[("option_transition_error", ["simlemma/compare.py"]),
                           ("option_reward_error", ["simlemma/compare.py"])])  # fmt: skip
