r"""The thesis's numbered equations, and which ledger entries cover each of them.

:data:`EQUATIONS` is the table of every numbered equation of chapters 2-6 and appendices A-D
(chapters 1 and 7 number none): its number, the section that displays it, a few words on what
it is, and its kind, ``"definition"`` (it defines a quantity, an update rule or a premise) or
``"claim"`` (it asserts something that could be false: a bound, an identity, an inequality).
``tests/test_equation_coverage.py`` checks, when the thesis text is present, that the table is
exactly the set of numbers the text displays (:func:`numbered_in_text`).

Coverage is read from the ledger entries' ``reference`` strings, with no list kept by hand:
an entry covers every equation its reference cites (:func:`cited_equations`). The citation
forms recognised are

* ``Eq. 4.4``, ``Eq 4.4``, ``Eqs. 4.4``, ``Equation 4.4``, ``Equations 4.4``;
* a range within one chapter, ``Eq. 4.7-4.8`` (an en dash too), expanded to ``4.7, 4.8``;
* a list after one keyword, ``Eqs. 5.2, 5.3 and 5.9`` or ``Eq. 6.4 / 6.5``;

and a citation that only *locates* the claim is not coverage: one right after ``before``,
``after``, ``vs``, ``analogue of`` or ``like`` (``"chain of inequalities before Eq. 4.10"``
covers nothing of Eq. 4.10). :func:`coverage` then maps each equation of the table to the ids
of the entries covering it, and also lists the numbers a reference cites that the thesis does
not number (a wrong reference).

An entry whose status is :attr:`proofs_check.ledger.Status.DEFINITION` states a definition
and checks that the code implementing it computes the printed formula; the claim modules
``c0N_*definitions.py`` hold them.

Every equation also says how its printed form relates to the code (:attr:`Equation.relation`,
one of the forms of :data:`RELATIONS`): the code computes it as printed; as printed under a
reading the covering entry states (where the printed symbols leave something open); or a
corrected form, the printed one being an erratum recorded, with an input on which the two
disagree, in the named entry; or no code implements it and it is a statement the ledger checks.
A relation may end with a note on an erratum in the text around the formula (``...; <note>
(erratum in <id>)``). :func:`relation_errata` lists the entry ids a relation names.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

__all__ = [
    "Equation",
    "EQUATIONS",
    "KINDS",
    "RELATIONS",
    "relation_errata",
    "numbered_in_text",
    "cited_equations",
    "Coverage",
    "coverage",
]

#: The two kinds of numbered equation.
KINDS = ("definition", "claim")

#: The forms an :attr:`Equation.relation` takes (before an optional ``"; <note> (erratum in
#: <id>)"``): regular expressions over the whole relation's first clause.
RELATIONS = (
    r"code = printed",
    r"code = printed, with a stated reading \(.+\)",
    r"code = corrected \(erratum in [\w.-]+\)",
    r"statement only \(no code\)",
    r"statement only \(no code\), false as printed \(erratum in [\w.-]+\)",
)
_RELATION = re.compile(rf"^(?:{'|'.join(RELATIONS)})(?:; [^;]+ \(erratum in [\w.-]+\))*$")
_ERRATUM_ID = re.compile(r"\(erratum in ([\w.-]+)\)")


def relation_errata(relation: str) -> tuple[str, ...]:
    """The ledger entry ids a relation names as holding an erratum, in order."""
    return tuple(_ERRATUM_ID.findall(relation))


@dataclass(frozen=True)
class Equation:
    """One numbered equation of the thesis.

    Attributes
    ----------
    number : str
        As printed, e.g. ``"4.11"``, ``"D.3"``.
    section : str
        The section displaying it, e.g. ``"4.1.3"``.
    what : str
        A few words on what it is.
    kind : str
        ``"definition"`` or ``"claim"`` (:data:`KINDS`).
    relation : str
        How the printed form relates to the code, one of the forms of :data:`RELATIONS`,
        e.g. ``"code = printed"`` or ``"code = corrected (erratum in eq-5.2)"``.
    """

    number: str
    section: str
    what: str
    kind: str
    relation: str

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"Equation {self.number}: kind = {self.kind!r} is not one of {KINDS}")
        if not _RELATION.match(self.relation):
            raise ValueError(f"Equation {self.number}: relation = {self.relation!r} is not of a "
                             f"form of RELATIONS")

    @property
    def errata(self) -> tuple[str, ...]:
        """The entries its relation names as holding an erratum (:func:`relation_errata`)."""
        return relation_errata(self.relation)


_D, _C = "definition", "claim"
_P = "code = printed"
_NO = "statement only (no code)"


def _read(reading: str) -> str:
    return f"code = printed, with a stated reading ({reading})"


def _fixed(entry: str) -> str:
    return f"code = corrected (erratum in {entry})"


#: Every numbered equation of the thesis, in the order of the text, with how its printed form
#: relates to the code (the covering entries check it; chapter 4's bounds are checked against
#: their printed forms in ``tests/test_equation_coverage.py``).
EQUATIONS: tuple[Equation, ...] = (
    Equation("2.1", "2.1.4", "Q-learning update Q <- (1-alpha) Q + alpha (R + gamma max Q')", _D,
             _read("the unindexed Q of the max is Q_k")),
    Equation("2.2", "2.2.3", "Hoeffding L1 radius of the empirical transitions", _C,
             _read("capped at 2, the largest L1 distance")),
    Equation("2.3", "2.2.3", "Hoeffding radius of the empirical rewards", _C,
             _read("capped at R_MAX")),
    Equation("2.4", "2.2.3", "the simulation lemma as chapter 2 prints it", _C,
             _fixed("eq-2.4")),
    Equation("2.5", "2.3.1", "bootstrapped target y = r + gamma max_a' Q(s', a')", _D, _P),
    Equation("2.6", "2.3.1", "semi-gradient step theta <- theta + (y - Q) grad Q", _D,
             _read("the gradient at (s_t, a_t); step size 1, a learning rate in practice")),
    Equation("2.7", "2.3.5", "bonus-based target y = r + B(s, a) + gamma max_a' Q(s', a')", _D,
             _P),
    Equation("3.1", "3.1", "CFN regression f = argmin E[L(s, y)], L the squared error", _D, _P),
    Equation("3.2", "3.1.1", "second moment of the coin-flip mean, E[z_n^2] = 1/n", _C, _P),
    Equation("3.3", "3.1.3", "CFN least-squares objective on coin-flip label vectors", _D, _P),
    Equation("3.4", "3.1.3", "CFN bonus B(s) = sqrt(||f(s)||^2 / d) ~ 1/sqrt(N(s))", _D, _P),
    Equation("3.5", "3.1.5", "CFN replay priority alpha/n_updates + (1-alpha)||f||^2/d", _D,
             _read("n_updates = 1 for a state never sampled, where 1/0 is undefined")
             + "; the prior normalisation before it (erratum in sec-3.1.5-prior)"),
    Equation("4.1", "4.1", "policy-conditioned chain P^pi and reward R^pi", _D, _P),
    Equation("4.2", "4.1", "transition premise ||P^pi_s - P_hat^pi_s||_1 <= eps_T", _D,
             _read("eps_T the smallest constant satisfying the premise")),
    Equation("4.3", "4.1", "reward premise ||R^pi - R_hat^pi||_inf <= eps_R", _D,
             _read("eps_R the smallest constant satisfying the premise")),
    Equation("4.4", "4.1.1", "classic simulation lemma", _C, _P),
    Equation("4.5", "4.1.1", "Bellman equation V = R + gamma P V (and its series)", _C, _P),
    Equation("4.6", "4.1.1", "recursion of the classic proof", _C, _NO),
    Equation("4.7", "4.1.2", "L1 distance to the overlap = difference of L1 norms", _C, _P),
    Equation("4.8", "4.1.2", "overlap identity ||p_bar||_1 = 1 - ||p - p_hat||_1 / 2", _C, _P),
    Equation("4.9", "4.1.2", "overlap premise ||P_bar^pi_s||_1 >= 1 - eps_T/2", _C,
             _NO + "; Sec. 4.2 cites it as <= (erratum in thm-2-proof)"),
    Equation("4.10", "4.1.2", "overlap retained after t steps >= (1 - eps_T/2)^t", _C,
             _NO + "; a line of its derivation uses max for min (erratum in sec-4.1.2-chain)"),
    Equation("4.11", "4.1.3", "Theorem 1, the tight simulation lemma", _C, _P),
    Equation("4.12", "4.2", "the proof step of Theorem 2", _C,
             _NO + "; its derivation cites Eq. 4.9 the wrong way (erratum in thm-2-proof)"),
    Equation("4.13", "4.2", "Theorem 2, the V_MAX-dependent bound", _C,
             _P + "; the remark after it names Theorem 2 for Theorem 1 (erratum in "
             "sec-4.2-remark)"),
    Equation("5.1", "5.1", "DOIE's optimistic Q^+ = kappa Q + (1 - kappa) Q_MAX", _D,
             _P + "; the sentence after it is false (erratum in eq-5.1)"),
    Equation("5.2", "5.1", "DOIE bootstrap, printed Q <- r + max_a' gamma Q^+(s, a') (at s)", _D,
             _fixed("eq-5.2")),
    Equation("5.3", "5.1", "DOIE acting pi(s) = argmax_a Q^+(s, a)", _D,
             _read("ties to the lowest action index")),
    Equation("5.4", "5.1", "knownness kappa(x) = beta(d_min(x))", _D, _P),
    Equation("5.5", "5.1", "distance to the nearest observed point d_min", _D, _P),
    Equation("5.6", "5.1", "kernel beta(d) = 1 / (1 + (d/d0)^2)", _D, _P),
    Equation("5.7", "5.1", "weighted metric d(x1, x2) = ||A x1 - A x2||_2", _D, _P),
    Equation("5.8", "5.1.1", "covering-set distance d_hat_min = max(min d - eps, 0)", _D, _P),
    Equation("5.9", "5.1.1", "covering-set knownness kappa_hat = beta(d_hat_min)", _D, _P),
    Equation("5.10", "5.1.1", "kappa_hat >= kappa", _C,
             _NO + "; its proof is cited as 'Appendix A' and headed 'Equation 11' (erratum in "
             "eq-5.10)"),
    Equation("5.11", "5.2.3", "value shaping Q_MAX = r_g gamma^(|s_g - s| / v_max) >= Q*", _C,
             _NO + ", false as printed (erratum in eq-5.11)"),
    Equation("6.1", "6.1.3", "MBIE's optimistic transition (L1 ball argmax)", _D,
             _read("V_hat_i the value the backup multiplies; footnote 2's V_MAX state optional")),
    Equation("6.2", "6.1.3", "MBIE's optimistic backup", _D, _fixed("eq-6.2")),
    Equation("6.3", "6.2.1", "V_MAX interpolation backup", _D, _P),
    Equation("6.4", "6.2.2", "VMI with a bonus, and its rewriting as an added term", _D, _P),
    Equation("6.5", "6.2.2", "lambda = kappa / (gamma V_MAX)", _D,
             _read("the weight lambda B clipped to [0, 1]")),
    Equation("A.1", "A.1.2", "Var[z_n^2] from the fourth moment", _C, _P),
    Equation("B.1", "B.3", "options premises: per-entry multi-time errors", _D,
             _read("the o-th option approximates the o-th; the smallest eps_T, eps_R")),
    Equation("D.1", "D.1", "MBIE's backup (appendix D)", _D,
             _read("V_{t-1} is V_hat_{t-1}, and T_hat is chosen against it")),
    Equation("D.2", "D.1", "distributional Q of the empirical targets", _D,
             _read("Q_D a probability mass function, its integrals sums")),
    Equation("D.3", "D.1", "distributional MBIE's optimistic Q", _D, _fixed("eq-D.3")),
)

_BY_NUMBER = {e.number: e for e in EQUATIONS}

# ---------------------------------------------------------------------------------------------
# The numbers the thesis text displays.
# ---------------------------------------------------------------------------------------------

_NUM = r"(?:[0-9]+|[A-Z])\.[0-9]+"
_DISPLAY = re.compile(r"\$\$(.+?)\$\$", re.S)
#: ``\tag{4.8}`` or a trailing ``(2.1)`` / ``(\text{D.2})`` (before optional punctuation).
_TAG = re.compile(
    rf"\\tag\{{\s*({_NUM})\s*\}}|\(\s*(?:\\text\{{\s*)?({_NUM})\s*\}}?\s*\)\s*[.,;]?\s*$"
)


def numbered_in_text(text: str) -> list[str]:
    r"""The equation numbers displayed in ``text`` (the thesis as Markdown with LaTeX), in order.

    A number is one attached to a display (``$$ ... $$``): a ``\tag{X.Y}`` inside it, or an
    ``(X.Y)`` / ``(\text{X.Y})`` closing it. Cross-references in the prose (``(Eq. 2.1)``)
    are outside displays and are not numbers.
    """
    out = []
    for m in _DISPLAY.finditer(text):
        t = _TAG.search(m.group(1).strip())
        if t:
            out.append(t.group(1) or t.group(2))
    return out


# ---------------------------------------------------------------------------------------------
# Citations in a ledger reference.
# ---------------------------------------------------------------------------------------------

_ITEM = rf"{_NUM}(?:\s*[-\u2013]\s*{_NUM})?"
_CITE = re.compile(
    rf"\b(?:Eqs?|Equations?)\b\.?\s*({_ITEM}(?:\s*(?:,|/|\band\b)\s*{_ITEM})*)"
)
_LOCATOR = re.compile(r"\b(?:before|after|vs\.?|analogue of|like)\s*$", re.I)


def _expand(item: str) -> list[str]:
    parts = [p.strip() for p in re.split(r"[-\u2013]", item)]
    if len(parts) == 1:
        return parts
    (c0, a), (c1, b) = (p.split(".") for p in parts)
    if c0 != c1 or int(b) < int(a):
        raise ValueError(f"equation range {item!r} must run forwards within one chapter")
    return [f"{c0}.{k}" for k in range(int(a), int(b) + 1)]


def cited_equations(reference: str) -> tuple[str, ...]:
    """The equation numbers a ledger reference cites as its subject, in order, without repeats.

    ``"Sec. 4.1.2, Eq. 4.7-4.8"`` gives ``("4.7", "4.8")``; ``"Eqs. 5.2, 5.3 and 5.9"`` gives
    ``("5.2", "5.3", "5.9")``; ``"Sec. 4.1.2, chain of inequalities before Eq. 4.10"`` gives
    ``()`` (a locator, see the module docstring). A backwards or cross-chapter range raises
    ``ValueError``.
    """
    out: list[str] = []
    for m in _CITE.finditer(reference):
        if _LOCATOR.search(reference[: m.start()]):
            continue
        for item in re.split(r"\s*(?:,|/|\band\b)\s*", m.group(1)):
            for n in _expand(item):
                if n not in out:
                    out.append(n)
    return tuple(out)


# ---------------------------------------------------------------------------------------------
# Coverage.
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Coverage:
    """Which ledger entries cover each numbered equation.

    Attributes
    ----------
    by_equation : tuple of (number, tuple of entry ids)
        Every equation of :data:`EQUATIONS`, in order, with the entries citing it.
    entries : int
        Ledger entries considered.
    definitions : int
        Of them, entries with the status *definition*.
    unknown : tuple of (entry id, number)
        Numbers a reference cites that the thesis does not number.
    """

    by_equation: tuple[tuple[str, tuple[str, ...]], ...]
    entries: int
    definitions: int
    unknown: tuple[tuple[str, str], ...] = ()

    @property
    def covered(self) -> tuple[str, ...]:
        return tuple(n for n, ids in self.by_equation if ids)

    @property
    def uncovered(self) -> tuple[str, ...]:
        return tuple(n for n, ids in self.by_equation if not ids)

    def _of_kind(self, kind: str) -> tuple[int, int]:
        rows = [(n, ids) for n, ids in self.by_equation if _BY_NUMBER[n].kind == kind]
        return sum(1 for _, ids in rows if ids), len(rows)

    def line(self) -> str:
        """One line for the terminal, e.g. ``coverage: 46 of 46 numbered equations have a
        ledger entry (17 of 17 claims, 29 of 29 definitions); 92 entries, 14 of them
        definitions``, then the uncovered numbers and the unknown citations, if any."""
        (cc, nc), (cd, nd) = self._of_kind("claim"), self._of_kind("definition")
        text = (
            f"coverage: {len(self.covered)} of {len(self.by_equation)} numbered equations have "
            f"a ledger entry ({cc} of {nc} claims, {cd} of {nd} definitions); {self.entries} "
            f"entries, {self.definitions} of them definitions"
        )
        if self.uncovered:
            text += f"; no entry yet: Eq. {', '.join(self.uncovered)}"
        if self.unknown:
            text += "; citing unnumbered equations: " + ", ".join(
                f"{i} (Eq. {n})" for i, n in self.unknown
            )
        return text

    def to_dict(self) -> dict[str, Any]:
        (cc, nc), (cd, nd) = self._of_kind("claim"), self._of_kind("definition")
        return {
            "equations": len(self.by_equation),
            "covered": len(self.covered),
            "claims": {"covered": cc, "numbered": nc},
            "definitions": {"covered": cd, "numbered": nd},
            "entries": self.entries,
            "definition_entries": self.definitions,
            "uncovered": list(self.uncovered),
            "unknown": [list(u) for u in self.unknown],
            "by_equation": {n: list(ids) for n, ids in self.by_equation},
            "relations": {e.number: e.relation for e in EQUATIONS},
        }


def _status_of(entry: Any) -> str:
    # a ledger Claim has .status (the Status it claims); a runner ClaimResult has .claimed
    claimed = getattr(entry, "claimed", None)
    return str(claimed if claimed is not None else entry.status)


def coverage(entries: Iterable[Any]) -> Coverage:
    """Map each numbered equation to the entries whose reference cites it.

    Parameters
    ----------
    entries : iterable of ledger claims
        Anything with ``id``, ``reference`` and ``status`` (:class:`proofs_check.ledger.Claim`)
        or ``claimed`` (:class:`proofs_check.runner.ClaimResult`).
    """
    from .ledger import Status

    by: dict[str, list[str]] = {e.number: [] for e in EQUATIONS}
    unknown: list[tuple[str, str]] = []
    n = n_def = 0
    for entry in entries:
        n += 1
        n_def += _status_of(entry) == Status.DEFINITION.value
        for num in cited_equations(entry.reference):
            if num in by:
                by[num].append(entry.id)
            else:
                unknown.append((entry.id, num))
    return Coverage(
        tuple((e.number, tuple(by[e.number])) for e in EQUATIONS), n, n_def, tuple(unknown)
    )
