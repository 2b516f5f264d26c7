r"""Machine-checked proof chains: steps, their SMT-LIB 2 certificates, and their discharge.

A printed proof becomes a :class:`Proof`: a list of :class:`Step` s, one per displayed line or
inference. Every step is an implication between real quantities: its hypotheses
(:class:`Hyp`, each labelled with where it comes from: a premise of the theorem, the domain
of a parameter, a definition, a named lemma of :mod:`proofs_check.proofs.lemmas`, or the
conclusion of an earlier step or of another proof) and its goal. Norms, inner products,
overlaps and value gaps are scalar variables; the vector facts that relate them enter only
as instances of named lemmas.

A step is discharged by a tool:

* ``"z3"``: the step is rendered as an SMT-LIB 2 text (:meth:`Step.smt2`) that declares the
  variables, asserts the hypotheses, defines the goal, asserts its negation
  (:data:`NEGATED_GOAL`, on a line of its own) and runs ``(check-sat)``: ``unsat`` means the
  goal follows. The same text without the negated-goal line must answer ``sat`` (the
  hypotheses are consistent, so the step is not vacuous). A step recorded as **false as
  printed** (``expect="sat"``) expects ``sat`` with the negated goal too, and its model is a
  concrete counterexample. The text solved is exactly the text exported, by z3's SMT-LIB front
  end (what ``z3 FILE`` runs); the recorded answer is the pair ``"sat unsat"`` (or
  ``"sat sat"``): hypotheses alone, then with the negated goal.
* ``"sympy"``: an identity ``lhs == rhs`` between sympy expressions, discharged when
  ``simplify(lhs - rhs)`` is ``0`` (closed-form sums, series coefficients); its certificate is
  a short text of the two expressions (``srepr``) that :func:`verify_file` re-runs.

A termwise step (a statement about the generic term ``t`` of a sum or series) may name, in
``lift``, the lemma that turns it into the statement about the sums (``series_monotone``,
``sum_linear``); the lifted statement is what later steps may use
(:func:`from_step`). :func:`discharge` solves every step (through a content-addressed cache:
the key is the SHA-256 of the certificate text) and returns a :class:`ProofResult`: the
proof is *proved* exactly when every step answered as expected within the time limit. A step
that times out leaves the claim *tested*, with the reason; a step whose answer contradicts
its expectation is a finding, and fails the check.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import sympy as sp
import z3

__all__ = [
    "Hyp",
    "Step",
    "SympyStep",
    "Proof",
    "StepResult",
    "ProofResult",
    "discharge",
    "domain",
    "premise",
    "definition",
    "from_step",
    "from_proof",
    "TIMEOUT_MS",
    "verify_file",
    "SOURCES",
]

#: Time limit of one z3 query (milliseconds), written into every certificate.
TIMEOUT_MS = 20_000

#: Where a hypothesis may come from.
SOURCES = ("premise", "domain", "definition", "lemma", "step", "proof")

_HEADER = "; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 {name}\n"

#: The line of a certificate that negates the goal; without it, the file checks that the
#: hypotheses are consistent.
NEGATED_GOAL = "(assert (not goal))"


@dataclass(frozen=True)
class Hyp:
    """One hypothesis of a step: a boolean z3 expression and where it comes from.

    Attributes
    ----------
    expr : z3.BoolRef
    source : str
        One of :data:`SOURCES`.
    label : str
        Which premise, lemma, step or proof (e.g. ``"Eq. 4.3"``, ``"holder"``, ``"05-holder"``).
    note : str
        The hypothesis in words, written as a comment beside the assertion.
    """

    expr: z3.BoolRef
    source: str
    label: str
    note: str = ""

    def __post_init__(self) -> None:
        if self.source not in SOURCES:
            raise ValueError(f"Hyp.source = {self.source!r} is not one of {SOURCES}")


def premise(expr: z3.BoolRef, label: str, note: str = "") -> Hyp:
    """A premise of the theorem (``label`` names the thesis's equation or sentence)."""
    return Hyp(expr, "premise", label, note)


def domain(expr: z3.BoolRef, note: str = "") -> Hyp:
    """The range of a parameter (``0 <= gamma < 1``, ``0 <= eps_T <= 2``, ...)."""
    return Hyp(expr, "domain", "domain", note)


def definition(expr: z3.BoolRef, label: str, note: str = "") -> Hyp:
    """A definition: what a variable stands for (``b = 1/(1-gamma) - ...``)."""
    return Hyp(expr, "definition", label, note)


#: A symbol in ``sympy.srepr``'s output, with its assumption keywords.
_SYMBOL = re.compile(r"Symbol\('((?:[^'\\]|\\.)*)'((?:, \w+=\w+)*)\)")


def canonical_srepr(expr: sp.Basic) -> str:
    """``sympy.srepr(expr)`` with each symbol's assumption keywords in sorted order.

    sympy caches symbols by name and assumptions, and ``srepr`` prints the keywords in the
    order the *cached* instance was first built with: ``Symbol('H', integer=True,
    positive=True)`` and ``Symbol('H', positive=True, integer=True)`` are one symbol, printed
    either way depending on what the process built before. A certificate must not depend on
    that (a worker of ``--jobs 2`` and the exporting process printed the same step two ways),
    so the keywords are sorted; the text evaluates to the same expression."""

    def sort_keywords(m: re.Match[str]) -> str:
        kwargs = sorted(k for k in m.group(2).split(", ") if k)
        return f"Symbol('{m.group(1)}'" + "".join(f", {k}" for k in kwargs) + ")"

    return _SYMBOL.sub(sort_keywords, sp.srepr(expr))


def _comment(text: str) -> str:
    return " ".join(str(text).split())


@dataclass(frozen=True)
class Step:
    """One step of a proof, discharged by z3.

    Attributes
    ----------
    name : str
        File-safe and unique within its proof, ordered: ``"03-drop-third-term"``.
    line : str
        The displayed line or inference it checks, in words, with its place in the thesis.
    hyps : tuple of Hyp
    goal : z3.BoolRef
    lemmas : tuple of str
        Names of the lemmas (:data:`proofs_check.proofs.lemmas.LEMMAS`) its hypotheses use
        (:func:`proofs_check.proofs.registry.build` refuses a proof that names another).
    expect : str
        ``"unsat"``: the goal follows (the step holds). ``"sat"``: the step is false as
        printed; the solver's model is a counterexample.
    lift : str or None
        For a termwise step: the lemma that lifts the goal to the sums (see ``lifted``).
    lifted : z3.BoolRef or None
        The statement about the sums that ``lift`` gives from the termwise goal.
    variables : dict
        A description of each variable (a comment in the certificate).
    """

    name: str
    line: str
    hyps: tuple[Hyp, ...]
    goal: z3.BoolRef
    lemmas: tuple[str, ...] = ()
    expect: str = "unsat"
    lift: str | None = None
    lifted: z3.BoolRef | None = None
    variables: dict[str, str] = field(default_factory=dict)
    tool: str = "z3"
    #: For ``expect="sat"``: True when the refuted step is a line of the printed proof (an
    #: erratum), False when it shows that a hypothesis the corrected step uses is needed.
    printed: bool = True

    def __post_init__(self) -> None:
        if self.expect not in ("unsat", "sat"):
            raise ValueError(f"Step {self.name}: expect = {self.expect!r} is not 'unsat' or 'sat'")
        if (self.lift is None) != (self.lifted is None):
            raise ValueError(f"Step {self.name}: give lift and lifted together")

    @property
    def uses(self) -> tuple[str, ...]:
        """Every lemma the step relies on (its hypotheses' and its lift)."""
        names = list(self.lemmas) + [h.label for h in self.hyps if h.source == "lemma"]
        if self.lift:
            names.append(self.lift)
        return tuple(dict.fromkeys(names))

    @property
    def conclusion(self) -> z3.BoolRef:
        """What later steps may use: the lifted statement if any, else the goal."""
        return self.lifted if self.lifted is not None else self.goal

    def _symbols(self) -> list[z3.ExprRef]:
        found: dict[str, z3.ExprRef] = {}
        for e in (*(h.expr for h in self.hyps), self.goal):
            for v in _free_symbols(e):
                found.setdefault(str(v), v)
        return [found[k] for k in sorted(found)]

    def body(self) -> str:
        """Declarations, hypotheses and the goal's definition (no commands)."""
        out = []
        for v in self._symbols():
            desc = self.variables.get(str(v), "")
            out.append(f"(declare-const {v} {v.sort().sexpr()})"
                       + (f" ; {_comment(desc)}" if desc else ""))
        for h in self.hyps:
            tag = (f"[{h.source}]" if h.label == h.source else f"[{h.source}: {h.label}]") + (
                f" {h.note}" if h.note else "")
            out.append(f"(assert {h.expr.sexpr()}) ; {_comment(tag)}")
        out.append(f"(define-fun goal () Bool {self.goal.sexpr()})")
        return "\n".join(out) + "\n"

    def smt2(self, proof: str, claim_ids: Iterable[str] = ()) -> str:
        """The certificate: header comments, the body, and the two queries."""
        fname = f"{self.name}{'.refuted' if self.expect == 'sat' else ''}.smt2"
        head = [_HEADER.format(name=fname).rstrip("\n"),
                f"; proof: {proof}" + (f" (claims: {', '.join(claim_ids)})" if claim_ids else ""),
                f"; step {self.name}: {_comment(self.line)}"]
        if self.uses:
            head.append(f"; lemmas: {', '.join(self.uses)}")
        if self.lift:
            head.append(f"; termwise: the goal holds for the generic term; lemma {self.lift} "
                        f"gives the sums: {_comment(self.lifted.sexpr())}")
        want = ("unsat: the goal follows from the hypotheses" if self.expect == "unsat" else
                "sat: the step is false as printed; (get-model) prints a counterexample")
        head.append(f"; expected answer: {want}")
        head.append(f"; without the line {NEGATED_GOAL} the hypotheses alone answer sat "
                    "(they are consistent: the step is not vacuous)")
        tail = [NEGATED_GOAL, "(check-sat)"]
        if self.expect == "sat":
            tail.append("(get-model)")
        return ("\n".join(head) + "\n" + f"(set-option :timeout {TIMEOUT_MS})\n" + self.body()
                + "\n".join(tail) + "\n")

    @property
    def filename(self) -> str:
        return f"{self.name}{'.refuted' if self.expect == 'sat' else ''}.smt2"


@dataclass(frozen=True)
class SympyStep:
    """A step discharged by sympy: the identity ``lhs == rhs`` (``simplify`` of the difference
    is ``0``), optionally under ``assumptions`` (a dict of symbol name to sympy assumptions,
    used when the expressions are rebuilt from the certificate)."""

    name: str
    line: str
    lhs: sp.Expr
    rhs: sp.Expr
    lemmas: tuple[str, ...] = ()
    branch: int | None = None
    tool: str = "sympy"
    expect: str = "unsat"  # an identity that holds (the same vocabulary as z3 steps)

    def evaluate(self) -> sp.Expr:
        """``lhs - rhs`` simplified, after evaluating sums (``doit``) and, where the result is
        piecewise, taking branch ``branch`` (the certificate states its condition)."""
        return _sympy_residual(self.lhs, self.rhs, self.branch)

    @property
    def uses(self) -> tuple[str, ...]:
        return tuple(self.lemmas)

    @property
    def filename(self) -> str:
        return f"{self.name}.sympy.txt"

    def certificate(self, proof: str, claim_ids: Iterable[str] = ()) -> str:
        syms = sorted(self.lhs.free_symbols | self.rhs.free_symbols, key=str)
        srepr = canonical_srepr
        return "\n".join([
            "# simlemma proof certificate (sympy identity). Re-run with: simlemma check "
            "--verify-proofs",
            f"# proof: {proof}" + (f" (claims: {', '.join(claim_ids)})" if claim_ids else ""),
            f"# step {self.name}: {_comment(self.line)}",
            "# expected: simplify(lhs.doit() - rhs) == 0"
            + ("" if self.branch is None else f", lhs.doit() taken in its Piecewise branch "
               f"{self.branch}"),
            f"symbols: {srepr(sp.Tuple(*syms))}",
            f"branch: {self.branch}",
            f"lhs: {srepr(self.lhs)}",
            f"rhs: {srepr(self.rhs)}",
        ]) + "\n"

    # the z3-step interface used by discharge
    def smt2(self, proof: str, claim_ids: Iterable[str] = ()) -> str:
        return self.certificate(proof, claim_ids)


AnyStep = Step | SympyStep


@dataclass(frozen=True)
class Proof:
    """A printed proof (or one of ours) as a list of steps.

    Attributes
    ----------
    name : str
        The id of the claim it proves (its certificates go to ``<dir>/<name>/``).
    title : str
        What it proves, with the thesis reference.
    steps : tuple
        :class:`Step` and :class:`SympyStep` records, in order.
    The names of the other proofs whose conclusions its steps use (:func:`from_proof`) are
    :attr:`cites`; the proof counts as proved only when they are proved too.
    """

    name: str
    title: str
    steps: tuple[AnyStep, ...]
    #: False for a chain that covers only some lines of a printed proof (the steps of an
    #: erratum): it is discharged like any other, but it cannot make its claim *proved*.
    complete: bool = True

    @property
    def cites(self) -> tuple[str, ...]:
        out = [h.label.split("/", 1)[0] for s in self.steps if isinstance(s, Step)
               for h in s.hyps if h.source == "proof"]
        return tuple(dict.fromkeys(out))

    def __post_init__(self) -> None:
        names = [s.name for s in self.steps]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"Proof {self.name}: step names repeated: {dup}")

    def step(self, name: str) -> AnyStep:
        for s in self.steps:
            if s.name == name:
                return s
        raise KeyError(f"Proof {self.name} has no step {name!r}")


def from_step(step: Step, note: str = "") -> Hyp:
    """The conclusion of an earlier step (lifted to sums where the step lifts) as a
    hypothesis; only a step expected to hold can be used."""
    if step.expect != "unsat":
        raise ValueError(f"step {step.name} is false as printed; it cannot be used")
    return Hyp(step.conclusion, "step", step.name, note)


def from_proof(proof: Proof, step: str, subs: dict[str, z3.ExprRef] | None = None,
               note: str = "") -> Hyp:
    """The conclusion of step ``step`` of another proof, instantiated: each variable named in
    ``subs`` is replaced by the given expression (the other variables keep their names). The
    hypothesis is exactly the proved conclusion, renamed; the citing proof counts as proved only
    when the cited one is (:attr:`Proof.cites`)."""
    concl = proof.step(step).conclusion
    if subs:
        names = {str(v): v for v in _free_symbols(concl)}
        unknown = sorted(set(subs) - set(names))
        if unknown:
            raise ValueError(f"{proof.name}/{step}: no variable(s) {unknown} in its conclusion")
        concl = z3.substitute(concl, *[(names[k], v) for k, v in subs.items()])
    return Hyp(concl, "proof", f"{proof.name}/{step}", note)


def _free_symbols(e: z3.ExprRef) -> list[z3.ExprRef]:
    seen: dict[str, z3.ExprRef] = {}

    def walk(x: z3.ExprRef) -> None:
        if z3.is_const(x) and x.decl().kind() == z3.Z3_OP_UNINTERPRETED:
            seen.setdefault(str(x), x)
            return
        for c in x.children():
            walk(c)

    walk(e)
    return [seen[k] for k in sorted(seen)]


# --------------------------------------------------------------------------------------------
# Discharge
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StepResult:
    """What the tool answered for one step."""

    name: str
    tool: str
    expect: str
    answer: str  # "sat unsat", "sat sat", "unsat ..." (vacuous), "unknown ...", or sympy's
    ok: bool  # answered as expected
    decided: bool  # the tool gave a definite answer (no time-out)
    file: str
    sha256: str
    lemmas: tuple[str, ...]
    line: str
    counterexample: dict[str, str] | None = None
    reason: str = ""
    printed: bool = True

    def to_dict(self) -> dict[str, Any]:
        d = dict(self.__dict__)
        d["lemmas"] = list(self.lemmas)
        return d


@dataclass(frozen=True)
class ProofResult:
    """The discharge of one proof."""

    name: str
    title: str
    steps: tuple[StepResult, ...]
    cites: tuple[str, ...]
    complete: bool = True

    @property
    def discharged(self) -> bool:
        """Every step answered as expected within the time limit."""
        return all(s.ok and s.decided for s in self.steps)

    @property
    def proved(self) -> bool:
        """Discharged, and the chain covers the whole proof."""
        return self.discharged and self.complete

    @property
    def contradicted(self) -> list[StepResult]:
        """Steps whose definite answer is not the expected one (findings)."""
        return [s for s in self.steps if s.decided and not s.ok]

    @property
    def undecided(self) -> list[StepResult]:
        return [s for s in self.steps if not s.decided]

    @property
    def refuted(self) -> list[StepResult]:
        return [s for s in self.steps if s.expect == "sat" and s.ok]

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "title": self.title, "proved": self.proved,
                "complete": self.complete, "discharged": self.discharged,
                "cites": list(self.cites), "steps": [s.to_dict() for s in self.steps]}


def _cache_dir() -> Path | None:
    if os.environ.get("SIMLEMMA_PROOF_CACHE") == "0":
        return None
    from deep.validate.runner import results_root  # the one definition of the results root

    return results_root() / "proof-cache"


def _cache_get(sha: str) -> dict[str, Any] | None:
    d = _cache_dir()
    if d is None:
        return None
    p = d / f"{sha}.json"
    try:
        return json.loads(p.read_text())
    except (OSError, ValueError):
        return None


def _cache_put(sha: str, value: dict[str, Any]) -> None:
    d = _cache_dir()
    if d is None:
        return
    try:
        d.mkdir(parents=True, exist_ok=True)
        tmp = d / f".{sha}.{os.getpid()}.tmp"
        tmp.write_text(json.dumps(value, sort_keys=True))
        os.replace(tmp, d / f"{sha}.json")
    except OSError:
        pass  # a cache that cannot be written only costs time


def _value_text(v: z3.ExprRef) -> str:
    if z3.is_rational_value(v):
        return str(Fraction(v.numerator_as_long(), v.denominator_as_long()))
    if z3.is_algebraic_value(v):
        return v.as_decimal(20).rstrip("?")
    return str(v)


def _eval_smt2(text: str) -> str:
    """The answer z3's SMT-LIB front end prints for the ``(check-sat)`` of ``text`` (what
    ``z3 FILE`` prints): ``"sat"``, ``"unsat"`` or ``"unknown"``."""
    ctx = z3.Context()
    try:
        out = z3.Z3_eval_smtlib2_string(ctx.ref(), text)
    except z3.Z3Exception as exc:  # an error after the answer (e.g. no model): keep the answer
        out = exc.value.decode() if isinstance(exc.value, bytes) else str(exc.value)
    answers = [w.strip() for w in out.splitlines() if w.strip() in ("sat", "unsat", "unknown")]
    return answers[0] if answers else "error"


def _queries(text: str) -> str:
    """``"<hypotheses alone> <with the negated goal>"``, e.g. ``"sat unsat"``: the certificate
    run as it is, and without its negated-goal line (two separate, non-incremental queries)."""
    main = _eval_smt2(text.replace("(get-model)\n", ""))
    hyps = _eval_smt2(text.replace(NEGATED_GOAL + "\n", "").replace("(get-model)\n", ""))
    return f"{hyps} {main}"


def _solve_z3(text: str, expect: str) -> tuple[str, bool, dict[str, str] | None, str]:
    """Solve a certificate exactly as ``z3 FILE`` does; the model of a ``sat`` answer comes
    from the same text through z3's API."""
    answer = _queries(text)
    decided = all(a in ("sat", "unsat") for a in answer.split())
    cex = None
    reason = ""
    if answer.endswith(" sat"):
        solver = z3.Solver()
        solver.set("timeout", TIMEOUT_MS)
        solver.from_string(text.replace("(check-sat)\n", "").replace("(get-model)\n", ""))
        if solver.check() == z3.sat:
            m = solver.model()
            cex = {str(d): _value_text(m[d]) for d in sorted(m.decls(), key=str)
                   if d.arity() == 0 and str(d) != "goal"}
    if not decided:
        reason = f"not decided within {TIMEOUT_MS / 1000:g} s per query (z3 answered {answer!r})"
    return answer, decided, cex, reason


def _sympy_residual(lhs: sp.Expr, rhs: sp.Expr, branch: int | None) -> sp.Expr:
    value = lhs.doit()
    if branch is not None:
        if not isinstance(value, sp.Piecewise):
            raise ValueError(f"expected a Piecewise sum, got {value}")
        value = value.args[branch][0]
    return sp.simplify(value - rhs)


def _solve_sympy(step: SympyStep) -> tuple[str, bool, str]:
    res = step.evaluate()
    return ("identity" if res == 0 else f"residual {res}"), True, ("" if res == 0 else str(res))


def _discharge_step(step: AnyStep, proof: Proof, claim_ids: tuple[str, ...]) -> StepResult:
    text = step.smt2(proof.name, claim_ids)
    sha = hashlib.sha256(text.encode()).hexdigest()
    cached = _cache_get(sha)
    if cached is not None:
        return StepResult(**{**cached, "lemmas": tuple(cached["lemmas"])})
    if isinstance(step, SympyStep):
        answer, decided, reason = _solve_sympy(step)
        ok, cex = answer == "identity", None
    else:
        answer, decided, cex, reason = _solve_z3(text, step.expect)
        ok = answer == f"sat {step.expect}"
        if decided and not ok and answer.startswith("unsat"):
            reason = "the hypotheses are inconsistent: the step would hold vacuously"
        elif decided and not ok:
            reason = ("the goal does not follow (counterexample in the model)"
                      if step.expect == "unsat" else "the step printed as false holds")
    res = StepResult(step.name, step.tool, step.expect, answer, ok, decided, step.filename, sha,
                     step.uses, _comment(step.line), cex if step.expect == "sat" or not ok
                     else None, reason, getattr(step, "printed", True))
    if decided:
        _cache_put(sha, res.to_dict())
    return res


def discharge(proof: Proof, claim_ids: Iterable[str] = ()) -> ProofResult:
    """Solve every step of ``proof`` (through the content-addressed cache)."""
    ids = tuple(claim_ids)
    return ProofResult(proof.name, proof.title,
                       tuple(_discharge_step(s, proof, ids) for s in proof.steps), proof.cites,
                       proof.complete)


# --------------------------------------------------------------------------------------------
# Re-checking an exported certificate
# --------------------------------------------------------------------------------------------


def verify_file(path: str | os.PathLike[str]) -> str:
    """Re-run one exported certificate and return its answer: for ``.smt2``, what z3 answers
    for the hypotheses alone and with the negated goal, space-separated (``"sat unsat"`` for a
    step that holds, ``"sat sat"`` for one false as printed); for ``.sympy.txt``,
    ``"identity"`` or the residual."""
    p = Path(path)
    text = p.read_text()
    if p.name.endswith(".sympy.txt"):
        fields = dict(line.split(": ", 1) for line in text.splitlines()
                      if not line.startswith("#") and ": " in line)
        ns = {name: getattr(sp, name) for name in dir(sp) if not name.startswith("_")}
        lhs, rhs = eval(fields["lhs"], ns), eval(fields["rhs"], ns)  # noqa: S307 (srepr text)
        branch = None if fields.get("branch", "None") == "None" else int(fields["branch"])
        res = _sympy_residual(lhs, rhs, branch)
        return "identity" if res == 0 else f"residual {res}"
    return _queries(text)


def timed(fn: Callable[[], Any]) -> tuple[Any, float]:
    """``(fn(), seconds)``; timings stay out of evidence."""
    t0 = time.perf_counter()
    return fn(), time.perf_counter() - t0
