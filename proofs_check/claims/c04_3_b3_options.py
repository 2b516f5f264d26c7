"""Appendix B.3 and B.3.1: the options bound (Sec. 4.1.6), its L1 and overlap steps, and its
tightness witness.
"""

from __future__ import annotations

import itertools

import numpy as np
import sympy as sp

import tabular
from simlemma import bounds, witnesses

from ..ledger import Evidence, Profile, Status, check, claim
from ._chain_pairs import StepAudit, _residual, audit_evidence, er, et, g, ratio_evidence


def option_pair(rng: np.random.Generator, adversarial: bool, zero_diag: bool = True):
    """One option per abstract state: multi-time rows with mass <= gamma, per-entry error eps."""
    S = int(rng.integers(2, 7))
    gm = float(rng.uniform(0.05, 0.95))
    mass = gm * rng.uniform(0.5, 1.0, (S, 1))
    P = rng.dirichlet(np.full(S, 0.7), size=S)
    if zero_diag:
        np.fill_diagonal(P, 0.0)
        P /= P.sum(1, keepdims=True)
    P *= mass
    r_max = 1.0
    R = rng.uniform(0, r_max, S)
    eps = float(rng.choice([rng.uniform(0, 0.05), rng.uniform(0, gm / max(S - 1, 1))]))
    e_r = float(rng.uniform(0, 0.5))
    if adversarial:
        v = np.linalg.solve(np.eye(S) - P, R)
        order = np.argsort(-v)
        Ph = P - eps * (v[None, :] >= np.median(v))  # less mass toward high-value states
        Ph[:, order[-1]] += eps * rng.random()
        Rh = R - e_r * (v >= np.median(v))
    else:
        Ph = P + eps * rng.uniform(-1, 1, P.shape)
        Rh = R + e_r * rng.uniform(-1, 1, S)
    Ph = np.clip(Ph, 0, gm)
    if zero_diag:
        np.fill_diagonal(Ph, 0.0)
    over = Ph.sum(1) - gm
    Ph[over > 0] *= (gm / Ph.sum(1)[over > 0])[:, None]
    Rh = np.clip(Rh, 0, r_max)
    return P, R, Ph, Rh, gm


def option_pairs(profile: Profile, claim_id: str, n=None, zero_diag=True):
    rng = np.random.default_rng(profile.rng_seed(claim_id, "options"))
    n = profile.instances if n is None else n
    return [option_pair(rng, i % 2 == 1, zero_diag) for i in range(n)]


def augment(P: np.ndarray, gm: float) -> np.ndarray:
    """Add the absorbing state s_x of B.3: every row then has mass gamma."""
    S = len(P)
    A = np.zeros((S + 1, S + 1))
    A[:S, :S] = P
    A[:S, S] = gm - P.sum(1)
    A[S, S] = gm
    return A


claim(
    "sec-B.3",
    "App. B.3 (and Sec. 4.1.6)",
    "Options bound: for one-option-per-state multi-time models with zero diagonal (an option "
    "cannot terminate where it starts), rows of mass <= gamma, rewards in [0, R_MAX], "
    "per-entry transition error eps_T and reward error eps_R, |V - V_hat| <= R_MAX/(1-gamma) - "
    "(R_MAX - eps_R)/(1 - gamma + (|S|-1) eps_T).",
    Status.TEXT_ERROR,
    erratum="App. B.3: (1) the definition of an option: the tuple is (I_o, beta_o, pi_o) but "
    "the next clause writes 'beta_0 ⊆ S' (a zero for the letter o); corrected: beta_o ⊆ S is "
    "the set the option terminates in. (2) 'we can follow the same algebraic steps as in the "
    "main body': the step mirroring Eq. 4.10's induction, ||M^t||_1 >= b^t with b = gamma - "
    "(|S|-1) eps_T, needs b >= 0, which B.3 does not assume; for (|S|-1) eps_T > gamma an even "
    "power of b is positive while the overlap can be 0 (z3 counterexample recorded in the "
    "proof chain). Corrected: ||M^t||_1 >= max(0, b)^t, which gives R_MAX/(1-gamma) - "
    "(R_MAX - eps_R)/(1 - max(0, b)) (the supremum, beyond-options), at most the printed bound; "
    "so the printed bound holds for every eps_T, its proof only for (|S|-1) eps_T <= gamma.",
)


@check("sec-B.3")
def options_bound_on_pairs(profile: Profile) -> Evidence:
    meas, clm = [], []
    for P, R, Ph, Rh, gm in option_pairs(profile, "sec-B.3"):
        om = tabular.OptionModel(P[:, None, :], R[:, None], gm)
        omh = tabular.OptionModel(Ph[:, None, :], Rh[:, None], gm)
        gap = np.abs(tabular.option_value_gap(om, omh, np.zeros(len(R), dtype=int))).max()
        e = float(np.abs(P - Ph).max())
        meas.append(float(gap))
        clm.append(bounds.options_tight(gm, min(e, gm), float(np.abs(R - Rh).max()), len(R)))
    return ratio_evidence("|V - V_hat| / options bound (random and adversarial option models)",
                          meas, clm)


claim(
    "sec-B.3-l1",
    "App. B.3, the two displays after the absorbing state",
    "With zero diagonal and the absorbing state s_x added, |P_{s,s_x} - P_hat_{s,s_x}| <= "
    "(|S|-1) eps_T and ||P_s - P_hat_s||_1 <= 2(|S|-1) eps_T. The zero diagonal is needed: with "
    "a nonzero diagonal the counts become |S| and 2|S| eps_T.",
    Status.HOLDS,
)


@check("sec-B.3-l1")
def options_l1_step(profile: Profile) -> Evidence:
    audit, cex = StepAudit(), None
    for zd in (True, False):
        for P, R, Ph, _Rh, gm in option_pairs(profile, "sec-B.3-l1", zero_diag=zd):
            S = len(R)
            e = float(np.abs(P - Ph).max())
            A, B = augment(P, gm), augment(Ph, gm)
            xdiff = np.abs(A[:S, S] - B[:S, S])
            l1 = np.abs(A[:S] - B[:S]).sum(1)
            audit.instances += 1
            if zd:
                audit.le("|P_sx - P_hat_sx| <= sum over s' != s, s_x", xdiff,
                         np.abs(P - Ph).sum(1))
                audit.le("|P_sx - P_hat_sx| <= (|S|-1) eps_T", xdiff, (S - 1) * e + 1e-15)
                audit.le("L1 <= 2(|S|-1) eps_T", l1, 2 * (S - 1) * e + 1e-15)
            else:
                audit.le("nonzero diagonal: L1 <= 2|S| eps_T", l1, 2 * S * e + 1e-15)
                if cex is None and np.any(l1 > 2 * (S - 1) * e * (1 + 1e-9)):
                    s = int(np.argmax(l1 - 2 * (S - 1) * e))
                    cex = {"P": P.tolist(), "P_hat": Ph.tolist(), "state": s, "eps_T": e,
                           "L1": float(l1[s]), "2(|S|-1) eps_T": 2 * (S - 1) * e}
    # a tight instance of the |S| count with a diagonal: every entry of one row lowered by eps
    S, gm, e = 3, 0.9, 0.1
    P = np.full((S, S), gm / S)
    Ph = P.copy()
    Ph[0] -= e
    l1 = np.abs(augment(P, gm)[0] - augment(Ph, gm)[0]).sum()
    exact = abs(l1 - 2 * S * e) <= 1e-12
    return audit_evidence(audit, "B.3 L1 step (zero diagonal; and |S| with a diagonal)",
                          extra_ok=cex is not None and exact, counterexample=cex,
                          details={"diagonal_row_lowered_L1": l1, "equals_2|S|eps_T": exact})


claim(
    "sec-B.3-overlap",
    "App. B.3, overlap display (analogue of Eq. 4.9) and the geometric step",
    "With the absorbing state, every row has mass gamma in both models, so the overlap row mass "
    "is gamma - L1/2 >= gamma - (|S|-1) eps_T; the t-step overlap then keeps at least "
    "max(0, gamma - (|S|-1) eps_T)^t, which gives the options bound.",
    Status.HOLDS,
)


@check("sec-B.3-overlap")
def options_overlap_step(profile: Profile) -> Evidence:
    audit = StepAudit()
    for P, R, Ph, _Rh, gm in option_pairs(profile, "sec-B.3-overlap"):
        S = len(R)
        e = float(np.abs(P - Ph).max())
        A, B = augment(P, gm), augment(Ph, gm)
        o = np.minimum(A, B).sum(1)[:S]
        audit.instances += 1
        audit.eq("overlap = gamma - L1/2", o, gm - np.abs(A[:S] - B[:S]).sum(1) / 2)
        audit.le("overlap >= gamma - (|S|-1) eps_T", gm - (S - 1) * e, o)
        base = max(0.0, gm - (S - 1) * e)
        X, Y = np.eye(S + 1), np.eye(S + 1)
        for t in range(25):
            audit.le("t-step overlap >= max(0, gamma - (|S|-1)eps)^t", base**t,
                     np.minimum(X, Y).sum(1)[:S])
            X, Y = X @ A, Y @ B
    return audit_evidence(audit, "B.3 overlap steps")


claim(
    "sec-B.3.1",
    "App. B.3.1",
    "Tightness witness of the options bound: |S| abstract states, each option moving to every "
    "other state with discounted probability gamma/(|S|-1) and reward R_MAX; the estimate uses "
    "gamma/(|S|-1) - eps_T and R_MAX - eps_R. Its gap equals the options bound whenever "
    "(|S|-1) eps_T <= gamma (the estimated entries stay non-negative).",
    Status.TIGHT,
)


@check("sec-B.3.1")
def options_witness(profile: Profile) -> Evidence:
    n = sp.symbols("n", integer=True, positive=True)
    R = sp.symbols("R_MAX", positive=True)
    # by symmetry V is constant: V = R + gamma V and V_hat = R - eps_R + (gamma - (n-1)eps) V_hat
    v = sp.solve(sp.Symbol("V") - R - g * sp.Symbol("V"), sp.Symbol("V"))[0]
    vh = sp.solve(sp.Symbol("W") - (R - er) - (g - (n - 1) * et) * sp.Symbol("W"),
                  sp.Symbol("W"))[0]
    res = _residual(v - vh - (R / (1 - g) - (R - er) / (1 - g + (n - 1) * et)))
    worst, cnt = 0.0, 0
    for gm, S, frac, e_r in itertools.product((0.3, 0.9, 0.99), (2, 3, 6), (0.0, 0.5, 1.0),
                                              (0.0, 0.4)):
        c = witnesses.options_tight(gm, frac * gm / (S - 1), e_r, S).check()
        worst = max(worst, c.relative_error)
        cnt += 1
    return Evidence(kind="witness", passed=res == 0 and worst <= 1e-12,
                    summary=f"symmetric closed form: gap - options bound = {res}; "
                    f"simlemma.witnesses.options_tight: |gap/bound - 1| <= {worst:.1e} on {cnt} "
                    "points with (|S|-1) eps_T <= gamma", instances=cnt, worst_ratio=1 + worst,
                    residual=str(res))

