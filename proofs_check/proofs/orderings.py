r"""Orderings and monotonicity of every bound family, proved over whole domains (ours).

``orderings``: each sharp supremum is at most its family's printed bounds, the tight bounds at
most the classic ones, and the drift witness attains the sharp drift. ``monotonicity``: each
bound of :mod:`simlemma.bounds` and :mod:`simlemma.sharp` is monotone in each argument over
its whole domain, in the direction given (two points ``x <= x'`` of one argument, every other
argument fixed; for Eq. 4.13 in ``eps_T`` the direction depends on the regime). Bounds with a
symbolic power (``(1 - eps_T/2)^H``) are handled through their sums over ``t`` (termwise, then
lifted), with the powers' monotonicity proved by induction on ``t``.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import sympy as sp
import z3

from . import lemmas as L
from .core import Proof, Step, SympyStep, definition, domain, from_step, premise
from .formulas import (
    classic,
    classic_vmax,
    options_classic,
    options_tight,
    tight,
    tight_vmax,
    zmax,
    zmin,
)

__all__ = ["orderings", "monotonicity", "BOUND_FORMULAS"]

g, eT, eR, r, vm, H, t = z3.Reals("gamma eps_T eps_R r_max v_max H t")
n = z3.Real("n")  # |S|, relaxed to a real >= 2: what holds for every real holds for integers
q, qt, qn = z3.Reals("q q_t q_next")

_V = {"gamma": "discount", "eps_T": "transition error (L1; per entry for the options bounds)",
      "eps_R": "reward error", "r_max": "rewards lie in [0, r_max]", "v_max": "value bound",
      "H": "horizon", "t": "step", "n": "number of abstract states |S|", "q": "1 - eps_T/2",
      "q_t": "(1 - eps_T/2)^t", "q_next": "(1 - eps_T/2)^(t+1)"}


def _sharp_vmax(g_, et, er, v):
    return zmin(tight_vmax(g_, et, er, v), v)


def _options_sharp(g_, et, er, n_, r_, diag=False):
    k = n_ if diag else n_ - 1
    return r_ / (1 - g_) - (r_ - er) / (1 - zmax(0, g_ - k * et))


def _loss_sharp(g_, et, er, r_):
    return zmin(2 * tight(g_, et, er, r_), r_ / (1 - g_))


def _dom_discounted(er_hi):
    return (domain(z3.And(g >= 0, g < 1), "0 <= gamma < 1"),
            domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
            domain(z3.And(eR >= 0, eR <= er_hi, er_hi > 0), "0 <= eps_R <= the reward range"))


def _dom_options():
    return (domain(z3.And(g > 0, g < 1), "0 < gamma < 1"),
            domain(z3.And(eT >= 0, eT <= g), "0 <= eps_T <= gamma (per entry)"),
            domain(z3.And(eR >= 0, eR <= r, r > 0), "0 <= eps_R <= r_max"),
            domain(n >= 2, "|S| >= 2"))


#: The closed forms the proofs use for each function of simlemma.bounds / simlemma.sharp
#: (arguments in the functions' order); the ledger checks the package against them.
BOUND_FORMULAS: dict[str, Callable] = {
    "classic": classic,
    "tight": tight,
    "classic_vmax": classic_vmax,
    "tight_vmax": tight_vmax,
    "sharp_vmax": _sharp_vmax,
    "options_classic": options_classic,
    "options_tight": options_tight,
    "options_sharp": _options_sharp,
    "optimal_policy_loss": lambda g_, et, er, r_: 2 * tight(g_, et, er, r_),
    "optimal_policy_loss_sharp": _loss_sharp,
}


def _bernoulli() -> tuple[Step, Step]:
    """1 - q^t <= t (1 - q) for q in [0, 1], integers t >= 0 (Bernoulli), by induction."""
    base = Step("bernoulli-base", "Bernoulli's inequality at t = 0: 1 - q^0 = 0 <= 0",
                (definition(qt == 1, "q^0 = 1"), definition(t == 0, "t = 0")),
                1 - qt <= t * (1 - q), variables=_V)
    step = Step("bernoulli-step", "Bernoulli's inequality, induction step: 1 - q^(t+1) = (1 - "
                "q^t) + q^t (1 - q) <= (t + 1)(1 - q)",
                (domain(z3.And(q >= 0, q <= 1), "0 <= q <= 1"),
                 L.power_range(q, qt), L.lemma_hyp("power_range", qn == q * qt, "q^(t+1)"),
                 premise(1 - qt <= t * (1 - q), "induction hypothesis")),
                1 - qn <= (t + 1) * (1 - q), lift="induction", lifted=1 - qt <= t * (1 - q),
                variables=_V)
    return base, step


@cache
def orderings() -> Proof:
    dv = _dom_discounted(r)
    dvm = _dom_discounted(vm)
    do = _dom_options()
    b_base, b_step = _bernoulli()
    steps: list = [
        Step("01-tight-le-classic", "Eq. 4.11 <= Eq. 4.4, rewards in [0, r_max]", dv,
             tight(g, eT, eR, r) <= classic(g, eT, eR, r), variables=_V),
        Step("02-sharp-one-state-le-tight", "sharp with one state, eps_R/(1-gamma), <= Eq. 4.11",
             dv, eR / (1 - g) <= tight(g, eT, eR, r), variables=_V),
        Step("03-tight-vmax-le-classic-vmax", "Eq. 4.13 <= its classic counterpart "
             "(eps_R + gamma eps_T v_max/2)/(1-gamma)", dvm,
             tight_vmax(g, eT, eR, vm) <= classic_vmax(g, eT, eR, vm), variables=_V),
        Step("04-sharp-vmax-le-tight-vmax", "min(Eq. 4.13, v_max) <= Eq. 4.13", dvm,
             _sharp_vmax(g, eT, eR, vm) <= tight_vmax(g, eT, eR, vm), variables=_V),
        Step("05-sharp-vmax-one-state", "with one state, min(eps_R/(1-gamma), v_max) <= "
             "min(Eq. 4.13, v_max)", dvm,
             zmin(eR / (1 - g), vm) <= _sharp_vmax(g, eT, eR, vm), variables=_V),
        Step("06-options-tight-le-classic", "the options bound <= Abel et al.'s", do,
             options_tight(g, eT, eR, n, r) <= options_classic(g, eT, eR, n, r), variables=_V),
        Step("07-options-sharp-le-tight", "the options supremum <= the printed options bound",
             do, _options_sharp(g, eT, eR, n, r) <= options_tight(g, eT, eR, n, r),
             variables=_V),
        Step("08-options-diagonal-between", "with a nonzero diagonal the supremum (|S| in place "
             "of |S| - 1) is at least the zero-diagonal one and at most the printed bound with "
             "|S| + 1 states, which compare evaluates", do,
             z3.And(_options_sharp(g, eT, eR, n, r) <= _options_sharp(g, eT, eR, n, r, True),
                    _options_sharp(g, eT, eR, n, r, True) <= options_tight(g, eT, eR, n + 1, r)),
             variables=_V),
        Step("09-loss-sharp-le-printed", "min(2 Eq. 4.11, V_MAX) <= 2 Eq. 4.11", dv,
             _loss_sharp(g, eT, eR, r) <= 2 * tight(g, eT, eR, r), variables=_V),
        b_base, b_step,
    ]
    # finite horizon: termwise r - (r - eps_R) q^t <= eps_R + eps_T r t / 2, then sums over t < H
    S_t, S_c, G, qH = z3.Reals("S_tight S_classic G q_H")
    V = {**_V, "S_tight": "sum_{t<H} (r - (r - eps_R) q^t)", "S_classic": "sum_{t<H} (eps_R + "
         "eps_T r t/2)", "G": "sum_{t<H} q^t", "q_H": "q^H"}
    dfin = (domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
            domain(z3.And(eR >= 0, eR <= r, r > 0), "0 <= eps_R <= r_max"),
            definition(q == 1 - eT / 2, "q"), domain(t >= 0, "t >= 0"))
    term = Step("10-finite-termwise", "termwise: r - (r - eps_R) q^t <= eps_R + eps_T r t/2 "
                "(Bernoulli, since 1 - q = eps_T/2)",
                (*dfin, from_step(b_step), L.power_range(q, qt)),
                r - (r - eR) * qt <= eR + eT * r * t / 2, lift="series_monotone",
                lifted=S_t <= S_c, variables=V)
    ts, Hs = sp.symbols("t", integer=True, nonnegative=True), sp.symbols("H", integer=True,
                                                                         positive=True)
    es, ers, rs = sp.symbols("epsilon_T epsilon_R r_max", nonnegative=True)
    csum = SympyStep("11-finite-classic-sum", "sum_{t<H} (eps_R + eps_T r t/2) = eps_R H + "
                     "eps_T r H(H-1)/4, the classic finite-horizon bound",
                     sp.Sum(ers + es * rs * ts / 2, (ts, 0, Hs - 1)),
                     ers * Hs + es * rs * Hs * (Hs - 1) / 4, lemmas=("series_linear",))
    tsum = Step("12-finite-tight-sum", "sum_{t<H} (r - (r - eps_R) q^t) = H r - (r - eps_R)(1 - "
                "q^H)/(1 - q), the improved finite-horizon bound (eps_T > 0)",
                (*dfin[:3], domain(H >= 1, "H >= 1"), premise(eT > 0, "eps_T > 0"),
                 L.geometric_finite(G, q, qH, H),
                 L.lemma_hyp("series_linear", S_t == H * r - (r - eR) * G, "linearity")),
                S_t == H * r - (r - eR) * (2 / eT) * (1 - qH), variables=V)
    one = Step("13-finite-one-state", "termwise eps_R <= r - (r - eps_R) q^t, so the one-state "
               "supremum eps_R H is at most the improved bound", (*dfin, L.power_range(q, qt)),
               eR <= r - (r - eR) * qt, lift="series_monotone", lifted=eR * H <= S_t,
               variables=V)
    drift = Step("14-drift-sharp-le-printed", "the sharp drift 2(1 - q^t) <= t eps_T, the printed "
                 "L1 recursion (Bernoulli)", (*dfin, from_step(b_step)),
                 2 * (1 - qt) <= t * eT, variables=V)
    a_t, a_n = z3.Reals("a_t a_next")
    Vd = {**V, "a_t": "P_hat^t_{s0}(s0): the mass still at s0 in the estimate",
          "a_next": "P_hat^{t+1}_{s0}(s0)"}
    dw = Step("15-drift-witness", "the drift witness (s0 keeps its mass in M; M_hat leaks "
              "eps_T/2 of it per step into an absorbing state): P_hat^t_{s0}(s0) = q^t by "
              "induction, so ||P^t_{s0} - P_hat^t_{s0}||_1 = 2(1 - q^t) and the overlap is q^t",
              (*dfin, premise(a_t == qt, "induction hypothesis"),
               L.lemma_hyp("chapman_kolmogorov", a_n == q * a_t, "only s0 feeds s0"),
               L.lemma_hyp("power_range", qn == q * qt, "q^(t+1)"), L.power_range(q, qt)),
              z3.And(a_n == qn, (1 - a_t) + (1 - a_t) == 2 * (1 - qt), zmin(1, a_t) == qt),
              lift="induction", lifted=a_t == qt, variables=Vd)
    steps += [term, csum, tsum, one, drift, dw]
    return Proof("order-bounds", "Sharp <= printed, tight <= classic, for every family (ours)",
                 tuple(steps))


def _mono(name: str, f, args: tuple, which: int, dom: tuple, up: bool = True,
          extra: tuple = ()) -> Step:
    """``f`` at two values ``x <= x_2`` of argument ``which`` (both in its domain: every domain
    hypothesis is repeated for ``x_2``), the others fixed."""
    x = args[which]
    x2 = z3.Real(f"{x}_2") if x.sort() == z3.RealSort() else z3.Int(f"{x}_2")
    dom2 = tuple(domain(z3.substitute(h.expr, (x, x2)), h.note + f" (for {x}_2)")
                 for h in dom if any(str(v) == str(x) for v in _symbols(h.expr)))
    args2 = tuple(x2 if i == which else a for i, a in enumerate(args))
    f1, f2 = f(*args), f(*args2)
    word = "non-decreasing" if up else "non-increasing"
    return Step(f"{name}-{x}", f"{name} is {word} in {x}",
                (*dom, *dom2, domain(x <= x2, f"{x} <= {x}_2"), *extra),
                f1 <= f2 if up else f1 >= f2, variables={**_V, f"{x}_2": f"a second {x}"})


def _symbols(e):
    from .core import _free_symbols

    return _free_symbols(e)


@cache
def monotonicity() -> Proof:
    dv, dvm, do = _dom_discounted(r), _dom_discounted(vm), _dom_options()
    steps: list = []
    for name, f in (("classic", classic), ("tight", tight),
                    ("optimal_policy_loss", BOUND_FORMULAS["optimal_policy_loss"]),
                    ("optimal_policy_loss_sharp", _loss_sharp)):
        args = (g, eT, eR, r)
        steps += [_mono(name, f, args, k, dv) for k in range(4)]
    for name, f in (("classic_vmax", classic_vmax), ("sharp_vmax", _sharp_vmax)):
        args = (g, eT, eR, vm)
        steps += [_mono(name, f, args, k, dvm) for k in range(4)]
    args = (g, eT, eR, vm)
    steps += [_mono("tight_vmax", tight_vmax, args, k, dvm) for k in (0, 2, 3)]
    up = _mono("tight_vmax", tight_vmax, args, 1, dvm,
               extra=(premise(eR <= (1 - g) * vm, "regime"),))
    down = _mono("tight_vmax", tight_vmax, args, 1, dvm, up=False,
                 extra=(premise(eR >= (1 - g) * vm, "regime"),))
    steps += [Step(up.name + "-low-eps-r", up.line + " when eps_R <= (1-gamma) v_max", up.hyps,
                   up.goal, variables=up.variables),
              Step(down.name + "-high-eps-r", down.line + " when eps_R >= (1-gamma) v_max",
                   down.hyps, down.goal, variables=down.variables)]
    # one-state forms of the sharp bounds (n_states=1) and the printed L1 drift t eps_T
    one = lambda g_, et, er, r_: er / (1 - g_)  # noqa: E731
    one_vm = lambda g_, et, er, v: zmin(er / (1 - g_), v)  # noqa: E731
    steps += [_mono("sharp_one_state", one, (g, eT, eR, r), k, dv) for k in (0, 1, 2, 3)]
    steps += [_mono("sharp_vmax_one_state", one_vm, (g, eT, eR, vm), k, dvm) for k in range(4)]
    ddrift = (domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"), domain(t >= 0, "t >= 0"))
    steps += [_mono("l1_drift", lambda et, t_: t_ * et, (eT, t), k, ddrift) for k in (0, 1)]
    oargs = (g, eT, eR, n, r)
    for name, f in (("options_classic", options_classic), ("options_tight", options_tight),
                    ("options_sharp", _options_sharp)):
        steps += [_mono(name, f, oargs, k, do) for k in range(5)]
    # finite horizon and drift: through the terms of their sums over t
    q2, qt2 = z3.Reals("q_2 q_t_2")
    V = {**_V, "q_2": "1 - eps_T_2/2", "q_t_2": "(1 - eps_T_2/2)^t"}
    e2 = z3.Real("eps_T_2")
    pow_step = Step("power-monotone", "0 <= q_2 <= q <= 1 gives q_2^t <= q^t (induction on t: "
                    "q_2^(t+1) = q_2 q_2^t <= q q^t)",
                    (domain(z3.And(q2 >= 0, q2 <= q, q <= 1), "0 <= q_2 <= q <= 1"),
                     premise(z3.And(qt2 <= qt, qt2 >= 0), "induction hypothesis"),
                     L.power_range(q, qt)),
                    q2 * qt2 <= q * qt, lift="induction", lifted=qt2 <= qt, variables=V)
    dfin = (domain(z3.And(eT >= 0, eT <= e2, e2 <= 2), "0 <= eps_T <= eps_T_2 <= 2"),
            domain(z3.And(eR >= 0, eR <= r, r > 0), "0 <= eps_R <= r_max"),
            definition(z3.And(q == 1 - eT / 2, q2 == 1 - e2 / 2), "q, q_2"),
            L.power_range(q, qt), L.power_range(q2, qt2))
    r2, er2 = z3.Reals("r_max_2 eps_R_2")
    T1, T2 = z3.Reals("TF TF_2")
    V = {**V, "TF": "tight_finite at the first point (a sum over t < H)",
         "TF_2": "tight_finite at the second point"}
    steps += [
        pow_step,
        Step("tight_finite-eps_T", "each term r - (r - eps_R) q^t of tight_finite is "
             "non-decreasing in eps_T (so is their sum over t < H)",
             (*dfin, from_step(pow_step)), r - (r - eR) * qt <= r - (r - eR) * qt2,
             lift="series_monotone", lifted=T1 <= T2, variables=V),
        Step("tight_finite-eps_R", "each term is non-decreasing in eps_R",
             (*dfin, domain(z3.And(eR <= er2, er2 <= r), "eps_R <= eps_R_2 <= r_max")),
             r - (r - eR) * qt <= r - (r - er2) * qt, lift="series_monotone",
             lifted=T1 <= T2, variables={**V, "eps_R_2": "a second eps_R"}),
        Step("tight_finite-r_max", "each term is non-decreasing in r_max",
             (*dfin, domain(r <= r2, "r_max <= r_max_2")),
             r - (r - eR) * qt <= r2 - (r2 - eR) * qt, lift="series_monotone",
             lifted=T1 <= T2, variables={**V, "r_max_2": "a second r_max"}),
        Step("tight_finite-H", "adding a step adds the term r - (r - eps_R) q^H >= 0", dfin,
             r - (r - eR) * qt >= 0, variables=V),
        Step("classic_finite-all", "classic_finite = eps_R H + eps_T r H(H-1)/4 is "
             "non-decreasing in each of H >= 1, eps_T, eps_R, r_max",
             (domain(z3.And(H >= 1, eT >= 0, eR >= 0, r > 0), "domain"),
              domain(z3.And(e2 >= eT, er2 >= eR, r2 >= r), "second points")),
             z3.And(eR * H + eT * r * H * (H - 1) / 4 <= eR * (H + 1) + eT * r * (H + 1) * H / 4,
                    eR * H + eT * r * H * (H - 1) / 4 <= er2 * H + e2 * r2 * H * (H - 1) / 4),
             variables={**V, "eps_R_2": "a second eps_R", "r_max_2": "a second r_max"}),
        Step("l1_drift_sharp-eps_T-t", "2(1 - q^t) is non-decreasing in eps_T (q^t falls) and "
             "in t (q^(t+1) <= q^t); overlap_drift q^t is non-increasing in both",
             (*dfin, from_step(pow_step), L.lemma_hyp("power_range", qn == q * qt, "q^(t+1)")),
             z3.And(2 * (1 - qt) <= 2 * (1 - qt2), qn <= qt, qt2 <= qt), variables=V),
    ]
    return Proof("monotone-bounds", "Each bound is monotone in each argument (ours)",
                 tuple(steps))
