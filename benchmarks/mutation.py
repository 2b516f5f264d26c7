"""Mutation harness: does a wrong formula survive the ledger and the tests? (issue 17, part 5)

Run: ``python benchmarks/mutation.py [--only FILE,...] [--jobs N] [--json OUT] [--list]``
(from the repository root, with the project's virtualenv). Options: ``--mutant ID,...`` runs
only those mutants (ids as printed, ``file:line#k``); ``--rerun OUT`` the survivors of an
earlier ``--json OUT``; ``--both`` runs the ledger even when the tests already killed a mutant
(to see which of the two catches it); ``--without-tests FILES`` leaves test files out of the
kill sets (what the rest catches without them); ``--check-equivalent`` runs the mutants judged
equivalent too; ``--no-confirm`` skips the file-level re-run of survivors; ``--retrace``
recomputes the traced coverage. The exit status is 1 when a non-equivalent mutant survives.

What it does
------------
1. Copies the working tree to a temporary directory (:func:`_mutation_exec.snapshot`); the
   working tree is never written.
2. Traces, once per version of the sources (cached in ``~/.cache/simlemma-mutation``), which
   tests of :data:`TRACED_TESTS` and which claims of the quick ledger execute each line of the
   mutation sites, how long each takes and whether it passes unmutated. A test or claim that
   fails unmutated is left out of every kill set (and listed).
3. Generates the one-node mutants of :data:`SITES` (:mod:`_mutants`: the operators, and what
   is never mutated and why).
4. For each mutant, in a worker's own copy of the tree: ``pytest -x`` on the tests that execute
   the mutated line (fastest first), then, if they pass, ``simlemma check --only <the claims
   that execute it> --no-report --no-store``. The mutant is **killed** when either fails
   (an exception, a crash or the time limit, 20 s plus twice the unmutated duration, count as
   failures; pytest's usage errors are not). A mutant that survives and is not in
   :data:`EQUIVALENT` is run again against every test and claim that executes any line of its
   file (the line-level selection misses code run in subprocesses). At the end every test and
   claim that killed a mutant runs once more on the unmutated tree: a kill by one that fails
   there too is void (an error).
5. Prints one line per mutant (``file:line``, the change, killed-by or ``SURVIVED``, seconds)
   in a deterministic order, then the kill rate over non-equivalent mutants, the equivalent
   mutants with their reasons, the survivors, the total time and the load average.

The measured claims (``measured=True``: the validation experiments, minutes of training) are
not in the kill sets; their training code (``deep/dqn.py``, ``deep/validate/``) is mutated and
killed by the tests, and the stored records they read are keyed by a fingerprint of that code
(``deep/validate/runner.py``).

Equivalent mutants
------------------
A mutant is judged equivalent when no input in the functions' domain can observe it. Each
judgement is a row of :data:`EQUIVALENT`, keyed by file, the stripped text of the mutated line
and the change (as printed), with the reason; it is made by reading the code, never at run
time. Equivalent mutants are listed, not run; with ``--check-equivalent`` they are run too, and
one that is killed is reported as a wrong row.

Timing: on the 2-core machine, with other jobs sharing it, a killed mutant takes 2-5 s (a fork,
the project's imports, the first failing test); a survivor runs every test and claim of its
line, up to a minute or two. The first run also traces the coverage (about 10 minutes).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import tempfile
import time
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import _mutants as M  # noqa: E402
from _mutation_exec import Pool, Step, Task, cache_dir, snapshot, tree_hash  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Site:
    """Where and how to mutate one file: ``ops`` everywhere, or only in ``functions`` (each
    with its operators); ``skip``: functions left alone, with ``why``."""

    ops: tuple[str, ...] = M.FORMULA
    functions: dict[str, tuple[str, ...]] | None = None
    skip: tuple[str, ...] = ()
    why: str = ""


_VALIDATE_CALLS = M.CALL_SITE
#: The mutation sites (issue 17, part 5).
SITES: dict[str, Site] = {
    "tabular/rules.py": Site(skip=("namespace",),
                             why="namespace: picks the array namespace (plumbing, no formula)"),
    "tabular/backups.py": Site(),
    "tabular/optimistic.py": Site(
        skip=("numba_available", "_load_kernels", "_kernels_for", "_trusted_kernels",
              "_float_array", "_sparse_csr", "_fused_failed", "_launch"),
        why="implementation selection (numba or numpy: the tests check both give the same "
            "numbers, so choosing one is a speed change), the input conversions that only "
            "refuse bad input, the re-check that names the bad row after a compiled kernel "
            "flagged it, and the serial/parallel chunking of a compiled kernel",
    ),  # fmt: skip
    "simlemma/bounds.py": Site(),
    "simlemma/_bound_kernels.py": Site(skip=("_finite_float_args", "_result"),
                                       why="argument conversion and the overflow refusal"),
    "simlemma/sharp.py": Site(),
    "simlemma/premises.py": Site(),
    "deep/targets.py": Site(),
    "deep/dqn.py": Site(functions={"_train": M.CALL_SITE, "_v_max": M.FORMULA}),
    "deep/validate/fitted_q.py": Site(functions={
        f: _VALIDATE_CALLS for f in ("collect", "_novelty", "_tables", "doie_fixed_point",
                                     "tabular_fixed_point", "fitted_q_iteration", "run")}),
    "deep/validate/vmi_vs_bbe.py": Site(functions={"run": _VALIDATE_CALLS}),
    "deep/validate/doie_coverage.py": Site(functions={"_cover_sizes": _VALIDATE_CALLS,
                                                      "run": _VALIDATE_CALLS}),
    "deep/validate/cfn_counts.py": Site(functions={"random_trajectory": _VALIDATE_CALLS,
                                                   "run": _VALIDATE_CALLS}),
    # issue 19: the numpy twins of Eq. 5.8-5.9 on the knownness query path, and CFN's reuse of
    # its frozen prior's outputs (Eq. 3.4 from cached rows)
    "deep/novelty/knownness.py": Site(functions={
        "_d_hat_numpy": M.FORMULA, "_kappa_numpy": M.FORMULA, "Knownness._kappa": M.CALL_SITE,
        "Knownness._knownness": M.CALL_SITE, "Knownness.d_min_hat": M.CALL_SITE,
        "Knownness._bonus": M.FORMULA}),
    "deep/novelty/cfn.py": Site(functions={
        "CFN._prior": M.FORMULA, "CFN._f": M.FORMULA, "CFN._cached_slots": M.FORMULA,
        "CFN._cached_raw": M.FORMULA, "CFN._bonus_of_visits": M.FORMULA,
        "CFN._bonus": M.FORMULA, "CFN._flush": M.CALL_SITE}),
}  # fmt: skip

#: The test files traced for coverage: every file that imports a mutation site (the CLI,
#: figure, notebook, paper and ledger-report tests are left out: they run the same library
#: calls through subprocesses or the whole ledger, and take minutes).
TRACED_TESTS = (
    "tests/test_optimistic.py", "tests/test_fast_path.py", "tests/test_validate.py",
    "tests/test_certified.py", "tests/test_deep_dqn.py", "tests/test_validate_fitted_q.py",
    "tests/test_deep_novelty.py", "tests/test_validate_cfn_counts.py",
    "tests/test_validate_doie_coverage.py", "tests/test_rules.py", "tests/test_backups.py",
    "tests/test_bounds.py", "tests/test_sharp.py", "tests/test_witnesses.py",
    "tests/test_compare.py", "tests/test_drift.py", "tests/test_robust.py",
    "tests/test_regression.py", "tests/test_strategies.py", "tests/test_agents.py",
    "tests/test_empirical.py", "tests/test_claims_other.py", "tests/test_claims_new_ledger.py",
    "tests/test_adversarial.py", "tests/test_knownness.py", "tests/test_tabular.py",
    "tests/test_bad_input.py", "tests/test_dqn_call_sites.py",
    "tests/test_mutation_killers.py", "tests/test_measured_fingerprint.py",
    "tests/test_mutation_killers_2.py", "tests/test_mutation_killers_3.py",
    "tests/test_inputs_rules.py", "tests/test_inputs_deep.py", "tests/test_inputs_configs.py",
    "tests/test_cfn_prior_cache.py", "tests/test_knownness_bitwise.py",
)  # fmt: skip

# Reasons shared by several rows of EQUIVALENT.
_TD_SWAP = ("td_target(r, v_next, gamma) is r + gamma * v_next: exchanging v_next and gamma "
            "exchanges the two factors of one product, which IEEE arithmetic computes exactly "
            "alike")  # fmt: skip
_PRODUCT = "the two factors of one product exchanged: IEEE multiplication is commutative"
_REORDER = ("the same real number rounded in another order (kappa / (gamma V_MAX) * B against "
            "B / (gamma V_MAX) * kappa): a relative difference of a few float32 ulps at most, "
            "below every tolerance of the package")  # fmt: skip
_MINIMUM = ("clip_target is an elementwise minimum, which is commutative (both arguments are "
            "brought to the same dtype and device first)")  # fmt: skip

_NAMESPACE = ("namespace() returns the one array namespace its array arguments share, in any "
              "order (mixed namespaces are an error in any order; scalars and None are skipped)")
_SUM_ORDER = ("expected_value(v, p) computes the same sums as expected_value(p, v) (p @ v, v @ p "
              "and sum(p * v, -1) are the same products added up); only the summation order, the "
              "last bits of rounding, can differ")  # fmt: skip
_FAST_PATH = ("only chooses between the compiled kernel and the array-API code of the same formula "
              "for float64 numpy input (same dtype and type out; the tests check they agree to "
              "1e-12): a speed change")  # fmt: skip
_ALL_ANY = "all() and any() over the arguments do not depend on their order"
_ALL_SCALAR = ("_all_scalar(*args) is all(np.ndim(a) == 0 for a in args): the order of its "
               "arguments does not matter")  # fmt: skip
_SHAPES = ("np.broadcast_shapes is order-independent, and here only checks that the shapes "
           "broadcast (its result is not used)")  # fmt: skip
_UNVISITED = ("the reward or bonus of an unvisited pair is never read: optimistic_value_iteration "
              "fixes Q at unvisited pairs to V_MAX (fixed = ~visited), and V_MAX is required "
              "as soon as one pair is unvisited")  # fmt: skip
_NO_FIXED = "fixed_value is read only for fixed pairs, and with v_max None there are none"
_BROADCAST = "np.broadcast_shapes gives the same shape (or the same error) in any argument order"
_BEST_ONLY = ("the only walk position it adds is the best state's own (when n_walk = S - 1), "
              "last in the order and of value vb: mass moved from it to itself changes neither "
              "the expectation (take * (vb - vb) = 0) nor the transition (taken, then given "
              "back through `removed`)")  # fmt: skip
_BLOCKS = ("the walk over the sorted states goes by blocks of doubling width; the blocks still "
           "tile positions 0 .. n_pos contiguously, in order, so only their sizes (the speed) "
           "change")  # fmt: skip

_NO_ZERO_ACTIONS = ("they differ only for a required action count a == 0, and _tensor never gets "
                    "one: target() passes a = -1 (any) for q_next_target, refuses its "
                    "n_actions == 0, and passes a = n_actions >= 1 for the others")  # fmt: skip
_SIGNED_ZERO = ("np.minimum returns its second argument on a tie, so exchanging its arguments "
                "changes a bit only where they are equal and of opposite sign, i.e. +0.0 and "
                "-0.0, which needs a -0.0 among the inputs (validation accepts -0.0 as 0): "
                "equal values (-0.0 == 0.0) with at most the sign of a zero changed, and with "
                "every zero input given as +0.0 the same bits")  # fmt: skip

#: Mutants judged equivalent: ``(file, stripped line, change as printed, reason)``.
EQUIVALENT: tuple[tuple[str, str, str, str], ...] = (
    ("deep/validate/fitted_q.py", "for i in range(len(s)):", "s  =>  s_next",
     "s_next is allocated two lines above as np.empty(len(s)): range(len(s_next)) is "
     "range(len(s))"),
    ("deep/validate/fitted_q.py", '"n_samples": int(len(data.s)),', "data.s  =>  data.s_next",
     "data.s and data.s_next are both the N transitions' arrays (collect() allocates s_next "
     "with len(s) entries): the same length"),
    ("tabular/rules.py", "return xp.maximum(diff, xp.zeros_like(diff))",
     "xp.maximum(diff, xp.zeros_like(diff))  =>  xp.maximum(xp.zeros_like(diff), diff)",
     "the elementwise maximum of diff and a zero array: NaN propagates from either side, and "
     "the order can only change which zero of a tie is returned, i.e. the sign of 0 when diff "
     "is -0.0, which needs d_min = -0.0 given with eps = +0.0 (numpy returns the second "
     "argument on a tie, torch the first, so the unmutated code already gives +0.0 on one "
     "backend and -0.0 on the other): equal values, at most a zero's sign"),
    ("deep/validate/fitted_q.py",
     "y = targets.target(rule, rewards, terminated, q_target(next_obs), gamma,", "q_target  =>  q",
     "each round first loads q's weights into q_target (load_state_dict) and nothing steps in "
     "between: at this point the two networks hold the same parameters, and the same CPU "
     "forward pass of the same input gives the same bits (no dropout or batch statistics in "
     "ScaledQ's MLP)"),
    *[("deep/validate/fitted_q.py", line,
       "rules.empirical_expectation(R, P, u, gamma)  =>  rules.empirical_expectation(R, u, P, "
       "gamma)", "empirical_expectation(R, u, P, gamma) is td_target(R, expected_value(u, P), "
       "gamma), and expected_value(u (S,), P (SA, S)) is sum(u * P, -1), the same sums as P @ u "
       "(both float64): only the summation order, the last bits of rounding, can differ")
      for line in ("return rules.q_plus(rules.empirical_expectation(R, P, u, gamma), knownness, "
                   "v_max)", "return rules.empirical_expectation(R, P, u, gamma), k, bound")],
    ("deep/validate/fitted_q.py", "w = rules.vmi_weight(kappa, bonus, gamma, v_max)",
     "rules.vmi_weight(kappa, bonus, gamma, v_max)  =>  rules.vmi_weight(bonus, kappa, gamma, "
     "v_max)", "kappa / (gamma V_MAX) * B against B / (gamma V_MAX) * kappa, clipped to [0, 1]: "
     "the same real number rounded in another order, float64 here (a few ulps at most; the "
     "fixed point it feeds is compared with the networks' at 1e-8 at best)"),
    ("deep/validate/fitted_q.py", "w = rules.vmi_weight(kappa, bonus, gamma, v_max)",
     "rules.vmi_weight(kappa, bonus, gamma, v_max)  =>  rules.vmi_weight(kappa, bonus, v_max, "
     "gamma)", "vmi_weight divides by gamma * v_max: " + _PRODUCT + "; both are checked > 0 "
     "by the same rule, and here both are (gamma in (0, 1), V_MAX = 1 / (1 - gamma))"),
    *[("deep/targets.py", line, change, _NO_ZERO_ACTIONS)
      for line in ("or (a is not None and a >= 0 and shape[1] != a)",
                   'want.append(str(a) if a >= 0 else "A")')
      for change in ("a >= 0  =>  a > 0", "0  =>  1")],
    ("deep/targets.py", 'q_next_target = _tensor(q_next_target, "q_next_target", b, -1)',
     "1  =>  2", "a = -2 instead of -1 for 'any number of actions': _tensor only tests a >= 0 "
     "(false for both) and a is not None, so every branch and message is the same"),
    ("tabular/rules.py", "return _expected_value(p, v)",
     "_expected_value(p, v)  =>  _expected_value(v, p)", _SUM_ORDER + " (the branch then tests "
     "p.ndim instead of v.ndim: each of the four cases of one- or more-dimensional p and v "
     "still gives p @ v, v @ p or sum(v * p, -1), after the same dtype promotion)"),
    ("tabular/rules.py", "dtype = xp.result_type(p, v)",
     "xp.result_type(p, v)  =>  xp.result_type(v, p)",
     "type promotion is symmetric: result_type(a, b) is result_type(b, a) in numpy, torch and "
     "the array API standard's promotion table"),
    ("deep/targets.py", "y = rules.td_target(rewards, _gather(q_plus, a_star), gamma_t)",
     "rules.td_target(rewards, _gather(q_plus, a_star), gamma_t)  =>  "
     "rules.td_target(rewards, gamma_t, _gather(q_plus, a_star))", _TD_SWAP),
    ("deep/targets.py", "y = rules.td_target(rewards, v_next, gamma_t)",
     "rules.td_target(rewards, v_next, gamma_t)  =>  rules.td_target(rewards, gamma_t, v_next)",
     _TD_SWAP),
    ("deep/targets.py", "w = rules.vmi_weight(scale, bonus, gamma, v_max)",
     "rules.vmi_weight(scale, bonus, gamma, v_max)  =>  rules.vmi_weight(bonus, scale, gamma, "
     "v_max)", _REORDER),
    ("deep/targets.py", "w = rules.vmi_weight(scale, bonus, gamma, v_max)",
     "rules.vmi_weight(scale, bonus, gamma, v_max)  =>  rules.vmi_weight(scale, bonus, v_max, "
     "gamma)", "vmi_weight divides by gamma * v_max: " + _PRODUCT),
    ("deep/targets.py", "y = rules.clip_target(y, v_max)",
     "rules.clip_target(y, v_max)  =>  rules.clip_target(v_max, y)", _MINIMUM),
    ("tabular/rules.py", "xp = namespace(kappa, bonus, v_max)",
     "namespace(kappa, bonus, v_max)  =>  namespace(bonus, kappa, v_max)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(kappa, bonus, v_max)",
     "namespace(kappa, bonus, v_max)  =>  namespace(kappa, v_max, bonus)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(q_next, knownness_next, q_max_next, r, gamma)",
     "namespace(q_next, knownness_next, q_max_next, r, gamma)  =>  namespace(knownness_next, "
     "q_next, q_max_next, r, gamma)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(q_next, knownness_next, q_max_next, r, gamma)",
     "namespace(q_next, knownness_next, q_max_next, r, gamma)  =>  namespace(q_next, "
     "knownness_next, q_max_next, gamma, r)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(q_next, knownness_next, q_max_next, r, gamma)",
     "namespace(q_next, knownness_next, q_max_next, r, gamma)  =>  namespace(q_next, "
     "knownness_next, r, q_max_next, gamma)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(q_next, knownness_next, q_max_next, r, gamma)",
     "namespace(q_next, knownness_next, q_max_next, r, gamma)  =>  namespace(q_next, "
     "q_max_next, knownness_next, r, gamma)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(q, knownness, q_max)",
     "namespace(q, knownness, q_max)  =>  namespace(knownness, q, q_max)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(q, knownness, q_max)",
     "namespace(q, knownness, q_max)  =>  namespace(q, q_max, knownness)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(d_min, eps)",
     "namespace(d_min, eps)  =>  namespace(eps, d_min)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(y, v_max)",
     "namespace(y, v_max)  =>  namespace(v_max, y)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(n_updates, f)",
     "namespace(n_updates, f)  =>  namespace(f, n_updates)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(p, v)", "namespace(p, v)  =>  namespace(v, p)",
     _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(p, v, eps_t, v_max)",
     "namespace(p, v, eps_t, v_max)  =>  namespace(p, eps_t, v, v_max)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(p, v, eps_t, v_max)",
     "namespace(p, v, eps_t, v_max)  =>  namespace(p, v, v_max, eps_t)", _NAMESPACE),
    ("tabular/rules.py", "xp = namespace(p, v, eps_t, v_max)",
     "namespace(p, v, eps_t, v_max)  =>  namespace(v, p, eps_t, v_max)", _NAMESPACE),
    *[("tabular/rules.py", "xp = namespace(r, p, v, gamma, eps_t, v_max)",
       f"namespace(r, p, v, gamma, eps_t, v_max)  =>  namespace({args})", _NAMESPACE)
      for args in ("p, r, v, gamma, eps_t, v_max", "r, p, gamma, v, eps_t, v_max",
                   "r, p, v, eps_t, gamma, v_max", "r, p, v, gamma, v_max, eps_t",
                   "r, v, p, gamma, eps_t, v_max")],
    ("tabular/rules.py", "return min(float(y), float(v_max))",
     "min(float(y), float(v_max))  =>  min(float(v_max), float(y))",
     "min of two floats is commutative on the rule's domain (finite inputs: NaN, where the "
     "builtin min is order-dependent, never reaches a rule)"),
    ("tabular/rules.py", "return xp.minimum(y, _as(xp, v_max, y))",
     "xp.minimum(y, _as(xp, v_max, y))  =>  xp.minimum(_as(xp, v_max, y), y)", _MINIMUM),
    ("tabular/rules.py", "take = xp.minimum(take, ps)",
     "xp.minimum(take, ps)  =>  xp.minimum(ps, take)", "the elementwise minimum is commutative"),
    ("tabular/rules.py", "moved = xp.minimum(xp.clip(half - below, 0.0, None), ws)",
     "xp.minimum(xp.clip(half - below, 0.0, None), ws)  =>  xp.minimum(ws, xp.clip(half - "
     "below, 0.0, None))", "the elementwise minimum is commutative"),
    ("tabular/rules.py", "if v.ndim == 1:", "1  =>  0",
     "a 1-D v then takes sum(p * v, -1) instead of p @ v: the same sums (v.ndim is never 0 "
     "here); only the summation order, the last bits of rounding, can differ"),
    ("tabular/rules.py", "return td_target(r, expected_value(p, v), gamma)",
     "td_target(r, expected_value(p, v), gamma)  =>  td_target(r, gamma, expected_value(p, v))",
     _TD_SWAP),
    ("tabular/rules.py", "isinstance(x, (int, float)) or (isinstance(x, np.ndarray) and "
     "x.dtype == np.float64)", "isinstance(x, (int, float)) or (isinstance(x, np.ndarray) and "
     "x.dtype == np.float64)  =>  isinstance(x, (int, float)) and (isinstance(x, np.ndarray) "
     "and x.dtype == np.float64)", _FAST_PATH),
    ("tabular/rules.py", "if _is_numpy64(p, v, eps_t):",
     "_is_numpy64(p, v, eps_t)  =>  _is_numpy64(p, eps_t, v)", _ALL_ANY),
    ("tabular/rules.py", "if _is_numpy64(p, v, eps_t):",
     "_is_numpy64(p, v, eps_t)  =>  _is_numpy64(v, p, eps_t)", _ALL_ANY),
    ("tabular/rules.py", "return bbe_target(r, expected_value(p, v), bonus, gamma)",
     "expected_value(p, v)  =>  expected_value(v, p)", _SUM_ORDER),
    ("tabular/rules.py", "return vmi_target(r, expected_value(p, v), weight, v_max, gamma)",
     "expected_value(p, v)  =>  expected_value(v, p)", _SUM_ORDER),
    ("tabular/backups.py",
     "return rules.td_target(r + er, rules.mbie_expectation(p, v, et, vm), g)",
     "rules.td_target(r + er, rules.mbie_expectation(p, v, et, vm), g)  =>  rules.td_target(r "
     "+ er, g, rules.mbie_expectation(p, v, et, vm))", _TD_SWAP),
    ("tabular/backups.py", "return rules.mbie_eb_expectation(r, p, v, g, b)",
     "rules.mbie_eb_expectation(r, p, v, g, b)  =>  rules.mbie_eb_expectation(r, v, p, g, b)",
     _SUM_ORDER),
    ("tabular/backups.py", "return rules.vmi_expectation(r, p, v, g, w, vm)",
     "rules.vmi_expectation(r, p, v, g, w, vm)  =>  rules.vmi_expectation(r, v, p, g, w, vm)",
     _SUM_ORDER),
    *[("tabular/backups.py", "np.broadcast_shapes(r.shape, vn.shape, w.shape, vm.shape, g.shape)",
       "np.broadcast_shapes(r.shape, vn.shape, w.shape, vm.shape, g.shape)  =>  "
       f"np.broadcast_shapes({args})", _SHAPES)
      for args in ("r.shape, vn.shape, vm.shape, w.shape, g.shape",
                   "r.shape, vn.shape, w.shape, g.shape, vm.shape",
                   "r.shape, w.shape, vn.shape, vm.shape, g.shape",
                   "vn.shape, r.shape, w.shape, vm.shape, g.shape")],
    ("tabular/backups.py", 'return model.p_hat("self-loop"), model.r_hat(0.0), visited, g',
     "0.0  =>  1.0", _UNVISITED),
    ("tabular/backups.py", "R = np.where(visited, R, 0.0)", "0.0  =>  1.0", _UNVISITED),
    ("tabular/backups.py", "return np.where(visited, arr, 0.0)", "0.0  =>  1.0", _UNVISITED),
    ("tabular/backups.py",
     "gamma=g, S=S, A=A, fixed=fixed, fixed_value=0.0 if vm is None else vm,", "0.0  =>  1.0",
     _NO_FIXED),
    ("tabular/backups.py", "q = np.minimum(q, vm)", "np.minimum(q, vm)  =>  np.minimum(vm, q)",
     "the elementwise minimum is commutative"),
    *[("tabular/optimistic.py",
       "lead = np.broadcast_shapes(p.shape[:-1], v.shape[:-1], eps_t.shape)",
       "np.broadcast_shapes(p.shape[:-1], v.shape[:-1], eps_t.shape)  =>  "
       f"np.broadcast_shapes({args})",
       "the same shape in any argument order, and no error reaches here: expectation_checked's "
       "only caller, rules.mbie_expectation, refuses batch shapes that do not broadcast first "
       "(_check_batch_shapes, naming p, v and eps_t), so numpy's message, whose argument "
       "numbers the order would change, is never raised")
      for args in ("p.shape[:-1], eps_t.shape, v.shape[:-1]",
                   "v.shape[:-1], p.shape[:-1], eps_t.shape")],
    *[("tabular/optimistic.py",
       "lead = np.broadcast_shapes(p.shape[:-1], vv.shape[:-1], eps.shape)",
       "np.broadcast_shapes(p.shape[:-1], vv.shape[:-1], eps.shape)  =>  "
       f"np.broadcast_shapes({args})", _BROADCAST)
      for args in ("p.shape[:-1], eps.shape, vv.shape[:-1]",
                   "vv.shape[:-1], p.shape[:-1], eps.shape")],
    ("tabular/optimistic.py",
     "return _flat_plan(lead, p, vv, eps, vx, sign, p_hat, need_order=need_order)",
     "p_hat  =>  p", "the source is only re-checked to name a bad row after a compiled kernel "
     "flagged one, and only when dense; p is p_hat converted to a float array, so the same "
     "check names the same row with the same message"),
    ("tabular/optimistic.py", "take = np.minimum(m, np.maximum(r[:, None] - before, 0.0))",
     "np.minimum(m, np.maximum(r[:, None] - before, 0.0))  =>  np.minimum(np.maximum(r[:, "
     "None] - before, 0.0), m)", "the elementwise minimum is commutative"),
    ("tabular/optimistic.py", "done = left <= 0", "left <= 0  =>  left < 0",
     "a row with exactly nothing left stays in the walk for another block and takes "
     "min(m, max(0 - before, 0)) = 0 from every state there"),
    ("tabular/optimistic.py", "rem[active] = np.where(done, 0.0, left)", "0.0  =>  1.0",
     "a finished row leaves `active` on the next line and rem (a private copy) is never read "
     "for it again"),
    *[("tabular/optimistic.py", "lo, width = hi, 2 * width", change, _BLOCKS)
      for change in ("2 * width  =>  2", "2 * width  =>  width", "2  =>  1", "2  =>  3")],
    ("tabular/optimistic.py", "inside = np.arange(lo, hi)[None, :] < plan.n_walk[rows, None]",
     "np.arange(lo, hi)[None, :] < plan.n_walk[rows, None]  =>  np.arange(lo, hi)[None, :] <= "
     "plan.n_walk[rows, None]", _BEST_ONLY),
    ("tabular/optimistic.py", "return np.where(inside, m, 0.0), cols", "0.0  =>  1.0",
     _BEST_ONLY),
    ("tabular/optimistic.py",
     'out = p @ v if plan.shared else np.einsum("ns,ns->n", p, v)',
     "np.einsum('ns,ns->n', p, v)  =>  np.einsum('ns,ns->n', v, p)",
     "the same products p[n, s] v[n, s], summed in the same order"),
    *[("simlemma/bounds.py", f"scalar = _all_scalar({a})",
       f"_all_scalar({a})  =>  _all_scalar({b})", _ALL_SCALAR) for a, b in (
        ("eps_t, t", "t, eps_t"),
        ("gamma, eps_t, eps_r, n_states, r_max", "eps_t, gamma, eps_r, n_states, r_max"),
        ("gamma, eps_t, eps_r, n_states, r_max", "gamma, eps_r, eps_t, n_states, r_max"),
        ("gamma, eps_t, eps_r, n_states, r_max", "gamma, eps_t, eps_r, r_max, n_states"),
        ("gamma, eps_t, eps_r, n_states, r_max", "gamma, eps_t, n_states, eps_r, r_max"),
        ("gamma, eps_t, eps_r, r_max", "eps_t, gamma, eps_r, r_max"),
        ("gamma, eps_t, eps_r, r_max", "gamma, eps_r, eps_t, r_max"),
        ("gamma, eps_t, eps_r, r_max", "gamma, eps_t, r_max, eps_r"),
        ("gamma, eps_t, eps_r, v_max", "eps_t, gamma, eps_r, v_max"),
        ("gamma, eps_t, eps_r, v_max", "gamma, eps_r, eps_t, v_max"),
        ("gamma, eps_t, eps_r, v_max", "gamma, eps_t, v_max, eps_r"),
        ("horizon, eps_t, eps_r, r_max", "eps_t, horizon, eps_r, r_max"),
        ("horizon, eps_t, eps_r, r_max", "horizon, eps_r, eps_t, r_max"),
        ("horizon, eps_t, eps_r, r_max", "horizon, eps_t, r_max, eps_r"),
    )],
    *[("simlemma/sharp.py", f"scalar = _all_scalar({a})",
       f"_all_scalar({a})  =>  _all_scalar({b})", _ALL_SCALAR) for a, b in (
        ("eps_t, t", "t, eps_t"),
        ("gamma, eps_t, eps_r, n_states, r_max", "eps_t, gamma, eps_r, n_states, r_max"),
        ("gamma, eps_t, eps_r, n_states, r_max", "gamma, eps_r, eps_t, n_states, r_max"),
        ("gamma, eps_t, eps_r, n_states, r_max", "gamma, eps_t, eps_r, r_max, n_states"),
        ("gamma, eps_t, eps_r, n_states, r_max", "gamma, eps_t, n_states, eps_r, r_max"),
        ("gamma, eps_t, eps_r, r_max", "eps_t, gamma, eps_r, r_max"),
        ("gamma, eps_t, eps_r, r_max", "gamma, eps_r, eps_t, r_max"),
        ("gamma, eps_t, eps_r, r_max", "gamma, eps_t, r_max, eps_r"),
        ("gamma, eps_t, eps_r, r_max, n_states", "eps_t, gamma, eps_r, r_max, n_states"),
        ("gamma, eps_t, eps_r, r_max, n_states", "gamma, eps_r, eps_t, r_max, n_states"),
        ("gamma, eps_t, eps_r, r_max, n_states", "gamma, eps_t, eps_r, n_states, r_max"),
        ("gamma, eps_t, eps_r, r_max, n_states", "gamma, eps_t, r_max, eps_r, n_states"),
        ("gamma, eps_t, eps_r, v_max", "eps_t, gamma, eps_r, v_max"),
        ("gamma, eps_t, eps_r, v_max", "gamma, eps_r, eps_t, v_max"),
        ("gamma, eps_t, eps_r, v_max", "gamma, eps_t, v_max, eps_r"),
        ("gamma, eps_t, eps_r, v_max, n_states", "eps_t, gamma, eps_r, v_max, n_states"),
        ("gamma, eps_t, eps_r, v_max, n_states", "gamma, eps_r, eps_t, v_max, n_states"),
        ("gamma, eps_t, eps_r, v_max, n_states", "gamma, eps_t, eps_r, n_states, v_max"),
        ("gamma, eps_t, eps_r, v_max, n_states", "gamma, eps_t, v_max, eps_r, n_states"),
        ("horizon, eps_t, eps_r, r_max, n_states", "eps_t, horizon, eps_r, r_max, n_states"),
        ("horizon, eps_t, eps_r, r_max, n_states", "horizon, eps_r, eps_t, r_max, n_states"),
        ("horizon, eps_t, eps_r, r_max, n_states", "horizon, eps_t, eps_r, n_states, r_max"),
        ("horizon, eps_t, eps_r, r_max, n_states", "horizon, eps_t, r_max, eps_r, n_states"),
    )],
    *[("simlemma/_bound_kernels.py", "_SERIES_TERMS = 20", change,
       "the alternating series' truncation error is below 4 / (k + 1)! of its leading term "
       "(_geometric_sums' docstring): 1.6e-18 relative with 19 terms, under half an ulp of "
       "float64, so one term more or less leaves the sum unchanged")
      for change in ("20  =>  19", "20  =>  21")],
    *[("simlemma/_bound_kernels.py", "for k in range(3, _SERIES_TERMS + 1):", change,
       "the series stops one or two terms earlier (k <= 19 or 18) or one later (k <= 21): in "
       "the series' range u = H x <= 1 each term is at most u / k times the one before, so the "
       "first one left out is below 2 / 19! = 1.6e-17 of the leading term C(H, 2) x, and the "
       "partial sums stay above 2/3 of it (alternating, decreasing): every term from k = 19 on "
       "is below half an ulp of the running sum, and adding it leaves the float unchanged")
      for change in ("_SERIES_TERMS + 1  =>  _SERIES_TERMS - 1", "_SERIES_TERMS + 1  =>  "
                     "_SERIES_TERMS", "1  =>  0", "1  =>  2")],
    ("simlemma/_bound_kernels.py", "small = u <= 1.0", "u <= 1.0  =>  u < 1.0",
     "rounding only: it moves the inputs with u = H x exactly 1 from the series to the closed "
     "form, which is as accurate there (S / H = 1 - 1/e < 0.64, so D = H - S loses under two "
     "bits): both compute the same real D and S and differ only in their rounding (over every "
     "H <= 30,000 with H x == 1.0 in floats, the two D differ by at most 7 ulps; at the six "
     "largest differences, checked with fractions.Fraction, the series is 2.9-4.0 ulps and "
     "the closed form 2.0-3.1 ulps from the exact value): no tolerance of the package, and no "
     "accuracy test (4 ulps), separates them"),
    ("simlemma/_bound_kernels.py", "xl = np.where(small, 1.0, x)", "1.0  =>  2.0",
     "xl at the series' entries (small) only feeds s_closed there, which both np.where of the "
     "next lines discard; with 2.0, log1p(-2) is a NaN made under _one_minus_pow1m's "
     "np.errstate(invalid='ignore'), and a quiet NaN passes expm1 and the division without a "
     "floating-point flag, so not even a RuntimeWarning shows (0.0 would divide 0 by 0: that "
     "mutant is killed by the no-warning test)"),
    ("simlemma/sharp.py", "value = _options_kernel(g, np.minimum(k * et, g), er, r)",
     "np.minimum(k * et, g)  =>  np.minimum(g, k * et)", _SIGNED_ZERO + ": k eps_t and gamma tie "
     "only when both are zero, and then b = +-0 changes the result, er / (1 - g) + (r - er) b "
     "/ ..., only through the sign of a zero, when eps_r is -0.0 too"),
    ("simlemma/sharp.py",
     "value = np.minimum(2.0 * _tight_kernel(g, et, er, r), r / (1.0 - g))",
     "np.minimum(2.0 * _tight_kernel(g, et, er, r), r / (1.0 - g))  =>  np.minimum(r / (1.0 - "
     "g), 2.0 * _tight_kernel(g, et, er, r))", "the elementwise minimum is commutative"),
    ("simlemma/sharp.py", "value = np.minimum(2.0 * _tight_vmax_kernel(g, et, er, v), v)",
     "np.minimum(2.0 * _tight_vmax_kernel(g, et, er, v), v)  =>  np.minimum(v, 2.0 * "
     "_tight_vmax_kernel(g, et, er, v))", "the elementwise minimum is commutative"),
    ("simlemma/bounds.py", "return np.minimum(P, Q)",
     "np.minimum(P, Q)  =>  np.minimum(Q, P)", _SIGNED_ZERO + ": at p_i = p_hat_i = 0 with one "
     "of them given as -0.0, that entry's zero takes the other sign"),
    ("simlemma/bounds.py", "mass = np.minimum(P, Q).sum(axis=-1)",
     "np.minimum(P, Q)  =>  np.minimum(Q, P)", _SIGNED_ZERO + ": the entries that can change are "
     "zeros, and a sum of a row's overlap keeps its sign unless every entry is a zero (two "
     "disjoint rows) given as -0.0 in one input"),
    ("deep/dqn.py", "per = loss_fn(q_sa, y)", "loss_fn(q_sa, y)  =>  loss_fn(y, q_sa)",
     "the Huber (and squared) loss is symmetric in its two arguments, value and gradient, and "
     "y carries no gradient"),
    ("tabular/optimistic.py", "movable = np.where(cols == plan.bcol, 0.0, data)", "0.0  =>  1.0",
     _BEST_ONLY.replace("(when n_walk = S - 1)", "(its entry, when the row stores it)")),
    ("tabular/optimistic.py", "idx = np.where(valid, start[rows, None] + j, 0)", "0  =>  1",
     "the index of an invalid position is masked out on the next line (and its take is 0); "
     "an invalid position exists only beside a longer row, so index 1 exists too"),
    ("deep/dqn.py", "bonus_max = max(bonus_max, float(bonus.max()))",
     "max(bonus_max, float(bonus.max()))  =>  max(float(bonus.max()), bonus_max)",
     "max of two finite floats is commutative (bonuses are finite: the modules return them "
     "from finite observations)"),
    ("deep/dqn.py", "max_q = max(max_q, float(q_all.detach().max()) / v_max)",
     "max(max_q, float(q_all.detach().max()) / v_max)  =>  max(float(q_all.detach().max()) / "
     "v_max, max_q)", "max of two floats is commutative (Q-values are finite: a non-finite "
     "loss would already have failed the run's own checks)"),
    ("tabular/optimistic.py", "order = np.empty(0, np.int64)", "0  =>  1",
     "with need_order=False (the compiled sparse kernel) the order is never read"),
    ("tabular/optimistic.py", "vb = np.where(use, vx if vx is not None else 0.0, vbest)",
     "0.0  =>  1.0", "with vx None, use is all False, so np.where never selects this value"),
    ("tabular/optimistic.py", "active = np.flatnonzero(rem > 0)", "rem > 0  =>  rem >= 0",
     "a row with nothing left to move (rem = 0) takes min(m, max(0 - before, 0)) = 0 from every "
     "state and is then done: walking it changes nothing"),
    ("tabular/optimistic.py", "lo, width = 0, 16", "16  =>  15", _BLOCKS),
    ("tabular/optimistic.py", "lo, width = 0, 16", "16  =>  17", _BLOCKS),
    ("tabular/optimistic.py", "hi = min(n_pos, lo + width)",
     "min(n_pos, lo + width)  =>  min(lo + width, n_pos)", "min of two integers is commutative"),
    ("tabular/optimistic.py", "hi = min(n_pos, lo + width)", "lo + width  =>  width",
     _BLOCKS + " (hi = width = 2 lo > lo after the first block)"),
    ("tabular/optimistic.py", "n_pos = int(length.max(initial=0))", "0  =>  1",
     "both callers of _sparse_walk return before it when p.nnz == 0, so some row has at least "
     "one stored entry and length.max() >= 1: the initial value 1 never wins the maximum"),
    ("tabular/optimistic.py", "gained = np.flatnonzero(removed > 0)",
     "removed > 0  =>  removed >= 0",
     "removed is a sum of takes, each >= 0, so the rows it adds have removed = 0 exactly: an "
     "explicit 0.0 at (row, bcol), which sum_duplicates adds to the stored entry there (x + 0.0 "
     "= x, and a -0.0 becomes 0.0, which eliminate_zeros then drops as before) or keeps alone "
     "until eliminate_zeros removes it: the same canonical CSR matrix"),
    ("tabular/optimistic.py", "bcol = -1 if plan.bcol == plan.S else int(plan.bcol)", "1  =>  2",
     "-2 instead of -1 for 'the extra V_MAX column, held by no row': the kernel only compares "
     "bcol with stored column indices (c != bcol, indices[k] == bcol), all >= 0, so -1 and -2 "
     "both match none"),
    ("tabular/optimistic.py", "bcol = -1 if plan.bcol == plan.S else int(plan.bcol)",
     "plan.bcol == plan.S  =>  plan.bcol != plan.S",
     "rounding only. With the extra V_MAX column (bcol = S) the kernel gets S, which no stored "
     "index equals, as -1. With the best state s* inside (bcol = s*, vb = v[s*]) it gets -1: "
     "s* is then walked too, as a state of value vb, the highest, and a unit of mass moved from "
     "it to itself gains vb - vb = 0 wherever the walk meets it (after every lower state from "
     "below; from above, in the kept mass T - rem), so every branch computes the same real "
     "number, with T = tot and pv = dot instead of tot - xb and dot - xb vb: only the rounding "
     "order changes, as between the compiled and the numpy paths (3,000 "
     "random rows against exact Fraction values: within 4.2 ulps, the unmutated kernel within "
     "3.8; the tests compare the paths to 1e-12)"),
    # CFN._cached_slots: a negative slot means "not cached" wherever it is read (_cached_raw's
    # hit = slots >= 0), and a slot is used only after two checks, its visit number and its
    # stored state bit for bit
    ("deep/novelty/cfn.py", "v = np.asarray(visits, dtype=np.int64).reshape(-1)", "1  =>  2",
     "numpy's reshape takes any negative size as the one inferred dimension (numpy 2.x): "
     "reshape(-2) is reshape(-1)"),
    ("deep/novelty/cfn.py", "return np.full(v.shape, -1, dtype=np.int64)", "1  =>  2",
     "-2 instead of -1 for 'no cached slot' (an empty buffer): the only reader, _cached_raw, "
     "tests slots >= 0, so both mean a miss"),
    ("deep/novelty/cfn.py", "return np.where(ok, slots, -1)", "1  =>  2",
     "-2 instead of -1 for 'no cached slot': the only reader, _cached_raw, tests slots >= 0, "
     "so both mean a miss"),
    ("deep/novelty/cfn.py", "ok = (v >= self._n_visits - self._size) & (v < self._n_visits)",
     "v < self._n_visits  =>  v <= self._n_visits",
     "admits v = n_visits, a visit not made yet, which maps to slot ptr; the next line's test "
     "_visit[slots] == v then rejects it, since that slot holds visit n_visits - capacity "
     "(a full buffer) or -1 (never written), and every stored visit number is below "
     "n_visits"),
)  # fmt: skip


# --------------------------------------------------------------------------------------------
# Coverage (traced once per version of the sources)
# --------------------------------------------------------------------------------------------


@dataclass
class Coverage:
    """Who runs each site line: ``tests[(file, line)]`` and ``claims[(file, line)]`` (sets of
    ids), their durations, and the ids that fail unmutated."""

    tests: dict[tuple[str, int], set[str]] = field(default_factory=lambda: defaultdict(set))
    claims: dict[tuple[str, int], set[str]] = field(default_factory=lambda: defaultdict(set))
    seconds: dict[str, float] = field(default_factory=dict)
    broken: dict[str, str] = field(default_factory=dict)

    def by_file(self, index: dict[tuple[str, int], set[str]], file: str) -> set[str]:
        return set().union(*(ids for (f, _), ids in index.items() if f == file))


def _trace(pool: Pool, tree: Path, retrace: bool) -> Coverage:
    """Trace each test file and the claims, each cached (``--retrace`` ignores the cache): a
    test file by its own text, ``conftest.py`` and the site files; the claims by the site files
    and the ledger's and the application's sources. A stale entry (other library code changed)
    can only select a test that no longer runs a line, or miss one that now does (a survivor
    more, then re-run at file level); kills are checked against the unmutated tree at the end
    (:func:`_check_killers`), so no stale entry can make a false kill."""
    sites = tuple(SITES)
    site_hash = hashlib.sha256(b"".join((tree / f).read_bytes() for f in sites)).hexdigest()
    ledger = tree_hash(tree, ("proofs_check", "simlemma_app"))
    tests_dir = tree / "tests"
    conftest = (tests_dir / "conftest.py").read_bytes()
    t0 = time.perf_counter()
    raw: dict = {"tests": {}, "claims": {}}
    todo = []
    for t in TRACED_TESTS:
        path = tree / t
        if not path.exists():
            continue
        key = hashlib.sha256(path.read_bytes() + conftest + site_hash.encode()).hexdigest()[:16]
        cached = cache_dir() / f"tests-{path.stem}-{key}.json"
        if cached.exists() and not retrace:
            raw["tests"].update(json.loads(cached.read_text()))
        else:
            todo.append((cached, Step("trace-tests", (t,), 3600.0, sites)))
    claims_cache = cache_dir() / f"claims-{site_hash[:16]}-{ledger}.json"
    if claims_cache.exists() and not retrace:
        data = json.loads(claims_cache.read_text())
        raw["claims"], raw["check_failed"] = data["claims"], data["check_failed"]
    else:
        (listed,) = pool.submit(Task(None, None, (Step("list-claims", (), 300.0),))).result()
        ids = listed.data or []
        half = (len(ids) + 1) // 2
        for part in (ids[:half], ids[half:]):
            if part:
                todo.append((None, Step("trace-claims", tuple(part), 3600.0, sites)))
        # the ledger's own verdict (exit status per claim), as a kill step will see it
        todo.append((None, Step("check", tuple(ids), 3600.0)))
    futures = [(cached, step, pool.submit(Task(None, None, (step,)))) for cached, step in todo]
    for cached, step, fut in futures:
        (res,) = fut.result()
        if step.kind == "check":
            raw["check_failed"] = list(res.detail)
            continue
        if res.data is None:
            raise RuntimeError(f"tracing {step.ids[:3]} failed: {res.kind} {res.status}")
        raw["tests" if step.kind == "trace-tests" else "claims"].update(res.data)
        if cached is not None:
            cached.write_text(json.dumps(res.data))
    if any(step.kind == "trace-claims" for _, step, _ in futures):
        claims_cache.write_text(json.dumps({"claims": raw["claims"],
                                            "check_failed": raw["check_failed"]}))
    print(f"coverage: {len(raw['tests'])} tests and {len(raw['claims'])} claims "
          f"({len(todo)} traced now, {time.perf_counter() - t0:.0f} s)", flush=True)
    cov = Coverage()
    for kind, index in (("tests", cov.tests), ("claims", cov.claims)):
        for tid, rec in raw[kind].items():
            cov.seconds[tid] = float(rec.get("seconds", 0.0))
            if not rec.get("passed", True):
                cov.broken[tid] = "fails unmutated"
                continue
            for f, line in rec.get("lines", []):
                index[(f, line)].add(tid)
    for cid in raw.get("check_failed", []):
        cov.broken[cid] = "does not earn its status unmutated"
        for ids in cov.claims.values():
            ids.discard(cid)
    return cov


# --------------------------------------------------------------------------------------------
# Mutants, kill steps, outcomes
# --------------------------------------------------------------------------------------------


def _equivalent_reason(m: M.Mutant) -> str | None:
    for file, line, change, reason in EQUIVALENT:
        if file == m.file and line == m.source_line and change == m.change:
            return reason
    return None


def _all_mutants(only: set[str] | None) -> list[M.Mutant]:
    out: list[M.Mutant] = []
    for file, site in SITES.items():
        if only is not None and file not in only:
            continue
        text = (ROOT / file).read_text()
        out += M.mutants(file, text, ops=site.ops, functions=site.functions, skip=site.skip)
    return out


def _steps(cov: Coverage, m: M.Mutant, tests: set[str], claims: set[str]) -> tuple[Step, ...]:
    def order(ids: set[str]) -> tuple[str, ...]:
        return tuple(sorted(ids, key=lambda i: (cov.seconds.get(i, 0.0), i)))

    steps = []
    if tests:
        budget = sum(cov.seconds.get(t, 1.0) for t in tests)
        steps.append(Step("pytest", order(tests), 20.0 + 2.0 * budget))
    if claims:
        budget = sum(cov.seconds.get(c, 1.0) for c in claims)
        steps.append(Step("check", order(claims), 20.0 + 2.0 * budget))
    return tuple(steps)


def _selection(cov: Coverage, m: M.Mutant, level: str) -> tuple[set[str], set[str]]:
    if level == "file" or not m.run_lines:
        return cov.by_file(cov.tests, m.file), cov.by_file(cov.claims, m.file)
    tests: set[str] = set()
    claims: set[str] = set()
    for line in m.run_lines:
        tests |= cov.tests.get((m.file, line), set())
        claims |= cov.claims.get((m.file, line), set())
    return tests, claims


@dataclass
class Outcome:
    mutant: M.Mutant
    status: str  # "killed", "survived", "equivalent", "equivalent-killed", "error"
    by: str
    seconds: float
    reason: str = ""
    killers: tuple[tuple[str, str], ...] = ()  # (step kind, test or claim id)


def _verdict(results: list) -> tuple[str, str, float, tuple[tuple[str, str], ...]]:
    """``(status, killed-by text, seconds, killers)`` of a task's step results."""
    seconds = sum(r.seconds for r in results)
    for r in results:
        if r.status == "error":
            return "error", f"{r.kind}: usage error or nothing collected", seconds, ()
        if r.status != "pass":
            what = {"pytest": "tests", "check": "ledger"}[r.kind]
            how = "" if r.status == "fail" else f" ({r.status})"
            ids = tuple((r.kind, i) for i in r.detail)
            text = f"{what}{how}: {', '.join(r.detail)}" if r.detail else f"{what}{how}"
            return "killed", text, seconds, ids
    return "survived", "", seconds, ()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", help="comma-separated site files (default: every site)")
    ap.add_argument("--mutant", help="comma-separated mutant ids (file:line#k)")
    ap.add_argument("--rerun", metavar="JSON",
                    help="run the mutants that survived in this earlier --json output (matched "
                         "by file and change, so edits elsewhere in the file do not matter)")
    ap.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    ap.add_argument("--json", metavar="OUT", help="also write every outcome to this file")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--both", action="store_true",
                    help="run the ledger even when the tests killed the mutant")  # fmt: skip
    ap.add_argument("--retrace", action="store_true", help="recompute the traced coverage")
    ap.add_argument("--check-equivalent", action="store_true",
                    help="run the mutants judged equivalent too (a killed one is a wrong row)")
    ap.add_argument("--without-tests", metavar="FILES",
                    help="comma-separated test files left out of every kill set (to measure "
                         "what the other tests and the ledger catch without them)")
    ap.add_argument("--no-confirm", action="store_true",
                    help="do not re-run line-level survivors against their whole file's tests")
    args = ap.parse_args(argv)
    only = None if args.only is None else set(args.only.split(","))
    if only is not None and not only <= set(SITES):
        ap.error(f"--only: {sorted(only - set(SITES))} are not sites; the sites are "
                 f"{list(SITES)}")  # fmt: skip
    if isinstance(args.jobs, bool) or args.jobs < 1:
        ap.error(f"--jobs = {args.jobs!r} must be a positive integer")
    mutants = _all_mutants(only)
    if args.mutant:
        wanted = set(args.mutant.split(","))
        mutants = [m for m in mutants if m.id in wanted]
        missing = wanted - {m.id for m in mutants}
        if missing:
            ap.error(f"--mutant: no mutant {sorted(missing)} (see --list)")
    if args.rerun:
        rows = json.loads(Path(args.rerun).read_text())["mutants"]
        # by file, line text and change (by line number for outputs without the line text)
        wanted_rows = {(r["file"], r.get("source_line", r["line"]), r["change"])
                       for r in rows if r["status"] == "survived"}  # fmt: skip
        mutants = [m for m in mutants if (m.file, m.source_line, m.change) in wanted_rows
                   or (m.file, m.line, m.change) in wanted_rows]  # fmt: skip
        print(f"--rerun: {len(mutants)} mutants of {len(wanted_rows)} survivors in {args.rerun}")
    if args.list:
        for m in mutants:
            print(f"{m.id}  [{m.operator}]  {m.change}")
        print(f"{len(mutants)} mutants")
        return 0
    for file, site in SITES.items():
        if site.skip:
            print(f"skipped in {file}: {', '.join(site.skip)} ({site.why})")
    t_start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="simlemma-mutation-") as tmp:
        tree = snapshot(ROOT, Path(tmp))
        with Pool(tree, args.jobs, Path(tmp)) as pool:
            cov = _trace(pool, tree, args.retrace)
            if args.without_tests:
                gone = tuple(f"{t}::" for t in args.without_tests.split(","))
                for ids in cov.tests.values():
                    ids -= {i for i in ids if i.startswith(gone)}
                print(f"left out of every kill set: {args.without_tests}")
            for tid, why in sorted(cov.broken.items()):
                print(f"left out of every kill set: {tid} ({why})")
            outcomes = _run(pool, cov, mutants, tree, args.both, not args.no_confirm,
                            args.check_equivalent)
    total = time.perf_counter() - t_start
    return _report(outcomes, total, args.json)


def _run(pool: Pool, cov: Coverage, mutants: list[M.Mutant], tree: Path, both: bool,
         confirm_survivors: bool, check_equivalent: bool) -> list[Outcome]:  # fmt: skip
    texts = {f: (tree / f).read_text() for f in {m.file for m in mutants}}
    futures = []
    for m in mutants:
        if _equivalent_reason(m) is not None and not check_equivalent:
            futures.append(None)
            continue
        tests, claims = _selection(cov, m, "line")
        task = Task(m.file, M.apply(texts[m.file], m), _steps(cov, m, tests, claims), both, m.id)
        futures.append(pool.submit(task))
    outcomes: list[Outcome] = []
    confirm: list[tuple[int, object]] = []
    for i, (m, fut) in enumerate(zip(mutants, futures, strict=True)):
        reason = _equivalent_reason(m)
        if fut is None:  # judged equivalent, not run
            outcomes.append(Outcome(m, "equivalent", "", 0.0, reason or ""))
            _print(outcomes[-1])
            continue
        status, by, seconds, killers = _verdict(fut.result())
        if status == "survived" and reason is None and confirm_survivors:
            tests, claims = _selection(cov, m, "file")
            done_t, done_c = _selection(cov, m, "line")
            steps = _steps(cov, m, tests - done_t, claims - done_c)
            if steps:
                confirm.append((i, pool.submit(Task(m.file, M.apply(texts[m.file], m), steps))))
        if reason is not None and status != "error":
            status = "equivalent-killed" if status == "killed" else "equivalent"
        outcomes.append(Outcome(m, status, by, seconds, reason or "", killers))
        if not confirm or confirm[-1][0] != i:
            _print(outcomes[-1])
    for i, fut in confirm:
        status, by, seconds, killers = _verdict(fut.result())
        o = outcomes[i]
        o.seconds += seconds
        if status != "survived":
            o.status, o.by, o.killers = status, by + " (file-level)", killers
        _print(o)
    _check_killers(pool, outcomes)
    return outcomes


def _check_killers(pool: Pool, outcomes: list[Outcome]) -> None:
    """Run every test and claim that killed a mutant once more on the unmutated tree: one that
    fails there (a stale trace, a test broken meanwhile) made no kill, and its mutants are
    reported as errors."""
    tests = sorted({i for o in outcomes for k, i in o.killers if k == "pytest"})
    claims = sorted({i for o in outcomes for k, i in o.killers if k == "check"})
    steps = []
    if tests:
        steps.append(Step("pytest-all", tuple(tests), 3600.0))
    if claims:
        steps.append(Step("check", tuple(claims), 3600.0))
    if not steps:
        return
    results = pool.submit(Task(None, None, tuple(steps), run_all=True)).result()
    bad = set()
    for r in results:
        if r.status != "pass":  # no failure named (a usage error): every kill of that kind is void
            kind = "pytest" if r.kind == "pytest-all" else r.kind
            bad |= {(kind, i) for i in r.detail} or {(kind, "*")}
            print(f"killer check ({r.kind}): {r.status}, failing there: "
                  f"{', '.join(r.detail) or 'none named'}", flush=True)
    for o in outcomes:
        if o.status in ("killed", "equivalent-killed") and any(
                k in bad or (k[0], "*") in bad for k in o.killers):  # fmt: skip
            o.status, o.by = "error", f"its killer fails unmutated too ({o.by})"
    print(f"killers checked on the unmutated tree: {len(tests)} tests, {len(claims)} claims, "
          f"{len(bad)} failing there", flush=True)


def _print(o: Outcome) -> None:
    m = o.mutant
    what = {"killed": f"killed by {o.by}", "survived": "SURVIVED",
            "equivalent": "equivalent" + (" (survived)" if o.seconds else " (not run)"),
            "error": f"ERROR ({o.by})",
            "equivalent-killed": f"judged equivalent but KILLED by {o.by}"}[o.status]  # fmt: skip
    print(f"{m.file}:{m.line}  {m.change}  ->  {what}  [{o.seconds:.1f} s]", flush=True)


def _report(outcomes: list[Outcome], total: float, json_out: str | None) -> int:
    n = len(outcomes)
    eq = [o for o in outcomes if o.status == "equivalent"]
    wrong = [o for o in outcomes if o.status == "equivalent-killed"]
    surv = [o for o in outcomes if o.status == "survived"]
    errors = [o for o in outcomes if o.status == "error"]
    killed = [o for o in outcomes if o.status == "killed"]
    considered = n - len(eq)
    rate = 100.0 * (len(killed) + len(wrong)) / considered if considered else 100.0
    print()
    print(f"{n} mutants: {len(killed) + len(wrong)} killed, {len(eq)} equivalent, "
          f"{len(surv)} survived, {len(errors)} errors; kill rate {rate:.1f}% of {considered} "
          "non-equivalent")  # fmt: skip
    if eq:
        print("equivalent mutants (EQUIVALENT in benchmarks/mutation.py):")
        for o in eq:
            print(f"  {o.mutant.id}  {o.mutant.change}  -- {o.reason}")
    if wrong:
        print("judged equivalent but killed (the EQUIVALENT row is wrong):")
        for o in wrong:
            print(f"  {o.mutant.id}  {o.mutant.change}  -- killed by {o.by}")
    if surv:
        print("survivors:")
        for o in surv:
            print(f"  {o.mutant.id}  {o.mutant.change}")
    if errors:
        print("errors (neither killed nor survived):")
        for o in errors:
            print(f"  {o.mutant.id}  {o.mutant.change}  -- {o.by}")
    load = os.getloadavg()
    print(f"total {total:.0f} s on --jobs; load average {load[0]:.2f} {load[1]:.2f} "
          f"{load[2]:.2f}")  # fmt: skip
    if json_out:
        rows = [{"id": o.mutant.id, "file": o.mutant.file, "line": o.mutant.line,
                 "source_line": o.mutant.source_line, "operator": o.mutant.operator,
                 "change": o.mutant.change, "status": o.status,
                 "by": o.by, "reason": o.reason, "seconds": round(o.seconds, 2)}
                for o in outcomes]  # fmt: skip
        Path(json_out).write_text(json.dumps({"mutants": rows, "total_seconds": round(total, 1),
                                              "load_average": load}, indent=1) + "\n")
    return 1 if surv or wrong or errors else 0


if __name__ == "__main__":
    raise SystemExit(main())
