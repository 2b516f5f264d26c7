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
    "numbered_in_text",
    "cited_equations",
    "Coverage",
    "coverage",
]

#: The two kinds of numbered equation.
KINDS = ("definition", "claim")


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
    """

    number: str
    section: str
    what: str
    kind: str

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"Equation {self.number}: kind = {self.kind!r} is not one of {KINDS}")


_D, _C = "definition", "claim"

#: Every numbered equation of the thesis, in the order of the text.
EQUATIONS: tuple[Equation, ...] = (
    Equation("2.1", "2.1.4", "Q-learning update Q <- (1-alpha) Q + alpha (R + gamma max Q')", _D),
    Equation("2.2", "2.2.3", "Hoeffding L1 radius of the empirical transitions", _C),
    Equation("2.3", "2.2.3", "Hoeffding radius of the empirical rewards", _C),
    Equation("2.4", "2.2.3", "the simulation lemma as chapter 2 prints it", _C),
    Equation("2.5", "2.3.1", "bootstrapped target y = r + gamma max_a' Q(s', a')", _D),
    Equation("2.6", "2.3.1", "semi-gradient step theta <- theta + (y - Q) grad Q", _D),
    Equation("2.7", "2.3.5", "bonus-based target y = r + B(s, a) + gamma max_a' Q(s', a')", _D),
    Equation("3.1", "3.1", "CFN regression f = argmin E[L(s, y)], L the squared error", _D),
    Equation("3.2", "3.1.1", "second moment of the coin-flip mean, E[z_n^2] = 1/n", _C),
    Equation("3.3", "3.1.3", "CFN least-squares objective on coin-flip label vectors", _D),
    Equation("3.4", "3.1.3", "CFN bonus B(s) = sqrt(||f(s)||^2 / d) ~ 1/sqrt(N(s))", _D),
    Equation("3.5", "3.1.5", "CFN replay priority alpha/n_updates + (1-alpha)||f||^2/d", _D),
    Equation("4.1", "4.1", "policy-conditioned chain P^pi and reward R^pi", _D),
    Equation("4.2", "4.1", "transition premise ||P^pi_s - P_hat^pi_s||_1 <= eps_T", _D),
    Equation("4.3", "4.1", "reward premise ||R^pi - R_hat^pi||_inf <= eps_R", _D),
    Equation("4.4", "4.1.1", "classic simulation lemma", _C),
    Equation("4.5", "4.1.1", "Bellman equation V = R + gamma P V (and its series)", _C),
    Equation("4.6", "4.1.1", "recursion of the classic proof", _C),
    Equation("4.7", "4.1.2", "L1 distance to the overlap = difference of L1 norms", _C),
    Equation("4.8", "4.1.2", "overlap identity ||p_bar||_1 = 1 - ||p - p_hat||_1 / 2", _C),
    Equation("4.9", "4.1.2", "overlap premise ||P_bar^pi_s||_1 >= 1 - eps_T/2", _C),
    Equation("4.10", "4.1.2", "overlap retained after t steps >= (1 - eps_T/2)^t", _C),
    Equation("4.11", "4.1.3", "Theorem 1, the tight simulation lemma", _C),
    Equation("4.12", "4.2", "the proof step of Theorem 2", _C),
    Equation("4.13", "4.2", "Theorem 2, the V_MAX-dependent bound", _C),
    Equation("5.1", "5.1", "DOIE's optimistic Q^+ = kappa Q + (1 - kappa) Q_MAX", _D),
    Equation("5.2", "5.1", "DOIE bootstrap Q <- r + gamma max_a' Q^+(s', a')", _D),
    Equation("5.3", "5.1", "DOIE acting pi(s) = argmax_a Q^+(s, a)", _D),
    Equation("5.4", "5.1", "knownness kappa(x) = beta(d_min(x))", _D),
    Equation("5.5", "5.1", "distance to the nearest observed point d_min", _D),
    Equation("5.6", "5.1", "kernel beta(d) = 1 / (1 + (d/d0)^2)", _D),
    Equation("5.7", "5.1", "weighted metric d(x1, x2) = ||A x1 - A x2||_2", _D),
    Equation("5.8", "5.1.1", "covering-set distance d_hat_min = max(min d - eps, 0)", _D),
    Equation("5.9", "5.1.1", "covering-set knownness kappa_hat = beta(d_hat_min)", _D),
    Equation("5.10", "5.1.1", "kappa_hat >= kappa", _C),
    Equation("5.11", "5.2.3", "value shaping Q_MAX = r_g gamma^(|s_g - s| / v_max) >= Q*", _C),
    Equation("6.1", "6.1.3", "MBIE's optimistic transition (L1 ball argmax)", _D),
    Equation("6.2", "6.1.3", "MBIE's optimistic backup", _D),
    Equation("6.3", "6.2.1", "V_MAX interpolation backup", _D),
    Equation("6.4", "6.2.2", "VMI with a bonus, and its rewriting as an added term", _D),
    Equation("6.5", "6.2.2", "lambda = kappa / (gamma V_MAX)", _D),
    Equation("A.1", "A.1.2", "Var[z_n^2] from the fourth moment", _C),
    Equation("B.1", "B.3", "options premises: per-entry multi-time errors", _D),
    Equation("D.1", "D.1", "MBIE's backup (appendix D)", _D),
    Equation("D.2", "D.1", "distributional Q of the empirical targets", _D),
    Equation("D.3", "D.1", "distributional MBIE's optimistic Q", _D),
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
