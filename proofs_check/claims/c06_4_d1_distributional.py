"""Appendix D.1: distributional MBIE (Eq. D.1-D.2, the construction) and the printed Eq. D.3.

``printed_eq_D_1``, ``printed_eq_D_2`` and ``printed_eq_D_3`` write the three displays out from
their printed symbols; the code (``tabular.backups.distributional_mbie_backup``,
``tabular.rules.distributional_mbie``) implements D.1-D.2 as printed (under the readings the
entry states) and the corrected D.3.
"""

from __future__ import annotations

import numpy as np

from tabular.backups import distributional_mbie_backup, empirical_backup, mbie_backup
from tabular.optimistic import optimistic_expectation, optimistic_transition

from ..ledger import Evidence, Profile, Status, check, claim
from ._backup_rows import _rows
from ._definitions import agreement, erratum_agreement

claim(
    "eq-D.1",
    "Appendix D.1, Eq. D.1-D.2 (the construction)",
    "Distributional MBIE, built as described (the targets r + gamma V(s') with probabilities "
    "T_tilde; the lowest eps_T/2 of that mass, splitting an atom if needed, moved to the target "
    "r + gamma V_MAX of an absorbing V_MAX state; then the mean), equals MBIE's backup with a "
    "V_MAX state (Eq. D.1) whenever V <= V_MAX. Readings: D.1's first line writes V_{t-1} "
    "where its second writes V_hat_{t-1} (one value vector, the previous iterate, against which "
    "T_hat is also chosen); D.2's Q_D is a probability mass function on the finitely many "
    "targets (its integrals are sums), and its mean sum_q q Q_D(q) is the empirical backup. "
    "tabular.backups.mbie_backup and distributional_mbie_backup compute D.1 under these "
    "readings (code = printed formula).",
    Status.HOLDS,
)
claim(
    "eq-D.3",
    "Appendix D.1, Eq. D.3",
    "Eq. D.3 as printed, Q_hat = R + gamma(eps_T/2 V_MAX + int_{V_eps}^{V_MAX} q Q_D dq) with "
    "Q_D of Eq. D.2 and V_eps cutting eps_T of mass, is not MBIE's backup (and can fall below "
    "the empirical backup). It is MBIE once corrected (see the erratum).",
    Status.FALSE,
    erratum="Appendix D.1, Eq. D.3: (1) Q_D (Eq. D.2) is the distribution of R + gamma V(s'), "
    "yet D.3 adds R and a factor gamma again outside the integral (reward counted twice, "
    "targets discounted twice); (2) V_eps is defined by int_0^{V_eps} Q_D = eps_T while "
    "eps_T/2 is moved, so the integral drops twice the mass that is added back; (3) the moved "
    "mass goes to the value V_MAX, whereas the absorbing V_MAX state yields the target "
    "R + gamma V_MAX; moving it to V_MAX overstates MBIE by eps_T/2 ((1-gamma) V_MAX - R). "
    "Corrected: "
    "Q_hat = eps_T/2 (R + gamma V_MAX) + int_{V_eps}^{...} q Q_D dq with int_0^{V_eps} Q_D = "
    "eps_T/2 (splitting the atom at V_eps); equivalently keep D.3's outer R + gamma(...) but let "
    "Q_D be the distribution of V(s') and cut eps_T/2. tabular.backups."
    "distributional_mbie_backup implements the corrected form.",
)


def printed_eq_D_1(r: float, t_hat: np.ndarray, gamma: float, v_prev: np.ndarray):
    r"""Eq. D.1's two printed lines, ``\tilde R + \gamma \sum_{s'} \hat T(s') V_{t-1}(s')``
    and ``\sum_{s'} \hat T(s') (\tilde R + \gamma \hat V_{t-1}(s'))``, for a given
    ``\hat T`` (``V_{t-1}`` read as ``\hat V_{t-1}``)."""
    first = r + gamma * sum(t_hat[j] * v_prev[j] for j in range(len(t_hat)))
    second = sum(t_hat[j] * (r + gamma * v_prev[j]) for j in range(len(t_hat)))
    return float(first), float(second)


def printed_eq_D_2(r: float, p: np.ndarray, gamma: float, v: np.ndarray) -> dict[float, float]:
    r"""Eq. D.2 as printed: ``Q_D(s, a, q) = \Pr[\tilde R(s, a) + \gamma V(s') = q \mid s' \sim
    \tilde T(s, a)]``, as a map from each target value ``q`` to its probability."""
    out: dict[float, float] = {}
    for j in range(len(p)):
        if p[j] > 0:
            q = float(r + gamma * v[j])
            out[q] = out.get(q, 0.0) + float(p[j])
    return out


def printed_eq_D_3(r: float, p: np.ndarray, v: np.ndarray, gamma: float, eps: float,
                   v_max: float) -> float:
    r"""Eq. D.3 as printed: ``\hat Q(s, a) = \tilde R + \gamma (\frac{\epsilon_T}{2} V_{MAX}
    + \int_{V_\epsilon}^{V_{MAX}} q \, Q_D(s, a, q) \, dq)``, with ``Q_D`` of Eq. D.2 and
    ``V_\epsilon`` cutting ``\int_0^{V_\epsilon} Q_D = \epsilon_T`` of the mass (the atom at
    ``V_\epsilon`` split)."""
    atoms = sorted(printed_eq_D_2(r, p, gamma, v).items())
    below, integral = 0.0, 0.0
    for q, mass in atoms:
        kept = mass - min(max(eps - below, 0.0), mass)
        integral += q * kept
        below += mass
    return r + gamma * (eps / 2 * v_max + integral)


def corrected_eq_D_3(r: float, p: np.ndarray, v: np.ndarray, gamma: float, eps: float,
                     v_max: float) -> float:
    r"""Eq. D.3 corrected: ``\frac{\epsilon_T}{2}(\tilde R + \gamma V_{MAX}) +
    \int_{V_\epsilon} q \, Q_D \, dq`` with ``\int_0^{V_\epsilon} Q_D = \epsilon_T / 2``."""
    atoms = sorted(printed_eq_D_2(r, p, gamma, v).items())
    below, integral = 0.0, 0.0
    for q, mass in atoms:
        integral += q * (mass - min(max(eps / 2 - below, 0.0), mass))
        below += mass
    return eps / 2 * (r + gamma * v_max) + integral


def _construction(r, p, v, gamma, eps, v_max, *, atoms="target", cut=None, outer=False,
                  moved="target"):
    """Eq. D.2-D.3 with each reading switchable; the defaults are the corrected construction.

    atoms: "target" (D.2: r + gamma V(s')) or "value" (V(s')); cut: mass below V_eps (default
    eps/2); outer: wrap as r + gamma(eps/2 V_MAX + integral) (the printed D.3); moved: the
    moved mass goes to "target" r + gamma V_MAX or to "vmax" V_MAX (when not outer).
    """
    cut = eps / 2 if cut is None else cut
    y = r + gamma * v if atoms == "target" else np.asarray(v, dtype=float)
    order = np.argsort(y, kind="stable")
    y, w = y[order], p[order]
    below = np.cumsum(w) - w
    kept = w - np.clip(cut - below, 0.0, w)
    integral = float(kept @ y)
    if outer:
        return r + gamma * (eps / 2 * v_max + integral)
    return eps / 2 * ((r + gamma * v_max) if moved == "target" else v_max) + integral


@check("eq-D.1")
def distributional_equals_mbie(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-D.1", "rows"))
    worst = 0.0
    for p, v, eps, gamma, r in _rows(rng, profile.instances):
        mb = float(mbie_backup(r, p, v, gamma, eps, v_max=10.0))
        lib = float(distributional_mbie_backup(r, p, v, gamma, eps, 10.0))
        ours = _construction(r, p, v, gamma, eps, 10.0)
        alt = _construction(r, p, v, gamma, eps, 10.0, atoms="value", outer=True)
        expect = float(optimistic_expectation(p, v, eps, v_max=10.0))
        worst = max(worst, abs(mb - lib), abs(mb - ours), abs(mb - alt),
                    abs(mb - (r + gamma * expect)))
    return Evidence(
        kind="property",
        passed=worst <= 1e-10,
        summary=f"distributional_mbie_backup, our construction, and D.3's outer form over the "
        f"law of V(s') with an eps_T/2 cut all equal mbie_backup(v_max) within {worst:.1e}",
        instances=profile.instances,
    )


@check("eq-D.1")
def code_is_printed_eq_D_1_and_D_2(profile: Profile) -> Evidence:
    """D.1's two lines with T_hat the code's optimistic transition (V_MAX state appended) equal
    mbie_backup; D.2's distribution has mass 1 and mean = the empirical backup (= the code's
    distributional backup at eps_T = 0)."""
    rng = np.random.default_rng(profile.rng_seed("eq-D.1", "printed"))
    impl, direct, line_gap, n = [], [], 0.0, 0
    for p, v, eps, gamma, r in _rows(rng, profile.instances):
        t_hat = optimistic_transition(p, v, eps, v_max=10.0)
        first, second = printed_eq_D_1(r, t_hat, gamma, np.append(v, 10.0))
        line_gap = max(line_gap, abs(first - second))
        qd = printed_eq_D_2(r, p, gamma, v)
        impl += [float(mbie_backup(r, p, v, gamma, eps, v_max=10.0)),
                 float(empirical_backup(r, p, v, gamma)),
                 float(distributional_mbie_backup(r, p, v, gamma, 0.0, 10.0)), 1.0]
        direct += [first, sum(q * m for q, m in qd.items()), sum(q * m for q, m in qd.items()),
                   sum(qd.values())]
        n += 1
    ev = agreement("Eq. D.1-D.2", np.array(impl), np.array(direct), instances=n, atol=1e-12,
                   rtol=1e-12, reading="with V_{t-1} = V_hat_{t-1}, T_hat chosen against it, and "
                   "Q_D a probability mass function",
                   uses=[("distributional_mbie", ["tabular/backups.py"])])  # fmt: skip
    return Evidence(**{**ev.to_dict(), "passed": ev.passed and line_gap <= 1e-12,
                       "summary": ev.summary + f"; D.1's two printed lines agree within "
                       f"{line_gap:.1e}"})


@check("eq-D.3")
def distributional_code_is_corrected_eq_D_3(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-D.3", "printed"))
    printed, corrected, code, inputs = [], [], [], []
    for p, v, eps, gamma, r in _rows(rng, profile.instances):
        printed.append(printed_eq_D_3(r, p, v, gamma, eps, 10.0))
        corrected.append(corrected_eq_D_3(r, p, v, gamma, eps, 10.0))
        code.append(float(distributional_mbie_backup(r, p, v, gamma, eps, 10.0)))
        inputs.append({"R_tilde": r, "T_tilde": p, "V": v, "gamma": gamma, "eps_t": eps,
                       "v_max": 10.0})
    return erratum_agreement("Eq. D.3", printed=printed, corrected=corrected, code=code,
                             inputs=inputs, atol=1e-10, rtol=1e-10,
                             uses=[("distributional_mbie", ["tabular/backups.py"])])


@check("eq-D.3")
def printed_d3_is_not_mbie(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-D.3", "rows"))
    n_lit = n_a = n_b = n_c = n_pess = 0
    worst_c = 0.0
    count = 0
    ce = None
    for p, v, eps, gamma, r in _rows(rng, profile.instances):
        if eps == 0 or gamma == 0:
            continue
        count += 1
        mb = float(mbie_backup(r, p, v, gamma, eps, v_max=10.0))
        lit = _construction(r, p, v, gamma, eps, 10.0, cut=eps, outer=True)
        only_a = _construction(r, p, v, gamma, eps, 10.0, outer=True)  # double r and gamma
        only_b = _construction(r, p, v, gamma, eps, 10.0, cut=eps)  # eps_T of mass cut
        only_c = _construction(r, p, v, gamma, eps, 10.0, moved="vmax")  # moved to V_MAX
        n_lit += abs(lit - mb) > 1e-9
        n_a += abs(only_a - mb) > 1e-9
        n_b += abs(only_b - mb) > 1e-9
        n_c += abs(only_c - mb) > 1e-9 or abs((1 - gamma) * 10.0 - r) < 1e-9
        worst_c = max(worst_c, abs((only_c - mb) - eps / 2 * ((1 - gamma) * 10.0 - r)))
        if lit < float(empirical_backup(r, p, v, gamma)) - 1e-9:
            n_pess += 1
            if ce is None:
                ce = {"p": p.tolist(), "v": v.tolist(), "eps_t": eps, "gamma": gamma, "r": r,
                      "printed_D3": lit, "mbie": mb,
                      "empirical": float(empirical_backup(r, p, v, gamma))}
    passed = (n_lit > 0.5 * count and n_a > 0.5 * count and n_b > 0.5 * count
              and n_c == count and worst_c <= 1e-9 and n_pess > 0)
    return Evidence(
        kind="property",
        passed=passed,
        summary=f"printed D.3 != MBIE on {n_lit}/{count} rows and below the empirical backup on "
        f"{n_pess}; each error alone breaks it: double r/gamma {n_a}, eps_T cut {n_b}, target "
        f"V_MAX {n_c} (that - MBIE = eps_T/2 ((1-gamma) V_MAX - r) within {worst_c:.1e})",
        instances=count,
        counterexample=ce,
    )
