"""A proof certificate's text does not depend on what the process built before it.

sympy caches symbols by name and assumptions, and ``srepr`` prints the assumption keywords in
the order the cached instance was first built with, so a worker of ``simlemma paper --jobs 2``
and the exporting process once printed the same sympy step two ways, and the export refused
the certificate (``sec-B.2-classic/07-closed-form``)."""

from __future__ import annotations

import subprocess
import sys

import sympy as sp

from proofs_check.proofs.core import canonical_srepr

_TEXT = """
import hashlib, sympy as sp
from proofs_check.proofs.formulas import b2_classic
# an earlier computation of the same expression with H built the other way round (the ledger
# claim of App. B.2 does this): sympy's cache hands that H back inside the step's expression
H = sp.Symbol("H", {first})
b2_classic(H, sp.Symbol("epsilon_T", nonnegative=True), sp.Symbol("epsilon_R", nonnegative=True))
from proofs_check.proofs.registry import CLAIM_PROOFS, build
p = build("sec-B.2-classic")
step = [s for s in p.steps if s.filename.endswith(".sympy.txt")][0]
text = step.smt2(p.name, CLAIM_PROOFS.get(p.name, ()))
print(hashlib.sha256(text.encode()).hexdigest())
"""


def test_symbol_keywords_are_printed_in_one_order():
    a = sp.Symbol("H_cert", positive=True, integer=True)
    text = canonical_srepr(a * sp.Symbol("e_cert", nonnegative=True) + 1)
    assert "Symbol('H_cert', integer=True, positive=True)" in text
    ns = {n: getattr(sp, n) for n in dir(sp) if not n.startswith("_")}
    assert eval(text, ns) == a * sp.Symbol("e_cert", nonnegative=True) + 1


def test_the_certificate_is_the_same_whichever_symbol_order_came_first():
    shas = []
    for first in ("integer=True, positive=True", "positive=True, integer=True"):
        out = subprocess.run([sys.executable, "-c", _TEXT.format(first=first)], check=True,
                             capture_output=True, text=True)  # fmt: skip
        shas.append(out.stdout.strip())
    assert shas[0] == shas[1] and len(shas[0]) == 64
