r"""The bounds of chapter 4 and appendix B exactly as the thesis prints them, and the sharp
suprema of :mod:`simlemma.sharp`, written once for the proof chains.

Each function uses only ``+ - * /`` on its arguments (squares as products: SMT-LIB's ``^``
is handled less well by z3's command-line front end), so the same function builds a z3
expression (from ``z3.Real`` variables) and a sympy expression (from sympy symbols). Printed
forms keep the thesis's symbols (rewards in ``[0, 1]`` where the thesis assumes it); the
``r_max`` forms are the package's scaled versions (rewards in ``[0, r_max]``), which are the
printed ones at ``r_max = 1``. Powers with a symbolic exponent (``(1 - eps_T/2)^H``) are passed
in as variables, since the solvers work over the reals.
"""

from __future__ import annotations

__all__ = [
    "eq_4_4",
    "eq_4_11",
    "eq_4_13",
    "classic",
    "tight",
    "classic_vmax",
    "tight_vmax",
    "b2_classic",
    "b2_tight",
    "options_classic",
    "options_tight",
    "zmax",
    "zmin",
]


def eq_4_4(g, et, er):
    r"""Eq. 4.4 as printed: :math:`\frac{\epsilon_R}{1-\gamma} + \frac{\gamma\epsilon_T}
    {2(1-\gamma)^2}`."""
    return er / (1 - g) + g * et / (2 * (1 - g) * (1 - g))


def eq_4_11(g, et, er):
    r"""Eq. 4.11 as printed: :math:`\frac{1}{1-\gamma} - \frac{1-\epsilon_R}
    {1-\gamma(1-\epsilon_T/2)}`."""
    return 1 / (1 - g) - (1 - er) / (1 - g * (1 - et / 2))


def eq_4_13(g, et, er, vm):
    r"""Eq. 4.13 as printed: :math:`\frac{\epsilon_R + \gamma\frac{\epsilon_T}{2}V_{MAX}}
    {1 - \gamma(1 - \frac{\epsilon_T}{2})}`."""
    return (er + g * (et / 2) * vm) / (1 - g * (1 - et / 2))


def classic(g, et, er, r):
    """Eq. 4.4 with rewards in ``[0, r]`` (``simlemma.bounds.classic``)."""
    return er / (1 - g) + g * et * r / (2 * (1 - g) * (1 - g))


def tight(g, et, er, r):
    """Eq. 4.11 with rewards in ``[0, r]`` (``simlemma.bounds.tight``)."""
    return r / (1 - g) - (r - er) / (1 - g * (1 - et / 2))


def classic_vmax(g, et, er, vm):
    """Eq. 4.6's recursion solved with ``V_MAX`` in place of ``1/(1-gamma)``
    (``simlemma.bounds.classic_vmax``)."""
    return (er + g * et * vm / 2) / (1 - g)


def tight_vmax(g, et, er, vm):
    """Eq. 4.13 (``simlemma.bounds.tight_vmax``)."""
    return eq_4_13(g, et, er, vm)


def b2_classic(H, et, er, r=1):
    """Appendix B.2's first result, :math:`\\epsilon_R H + \\epsilon_T H(H-1)/4` (with
    ``r``: the ``eps_T`` term scaled by ``r``)."""
    return er * H + et * r * H * (H - 1) / 4


def b2_tight(H, et, er, q_h, r=1):
    r"""Appendix B.2's second result as printed, :math:`H - (1-\epsilon_R)\frac{2}{\epsilon_T}
    (1 - (1-\epsilon_T/2)^H)`, with ``q_h`` standing for :math:`(1-\epsilon_T/2)^H` (and the
    scaled form ``H r - (r - eps_R)(2/eps_T)(1 - q_h)``); undefined at ``eps_T = 0``."""
    return H * r - (r - er) * (2 / et) * (1 - q_h)


def options_classic(g, et, er, n, r):
    """Abel et al.'s bound as printed in Sec. 4.1.6, :math:`(\\epsilon_R + |S|\\epsilon_T
    R_{MAX})/(1-\\gamma)^2`."""
    return (er + n * et * r) / ((1 - g) * (1 - g))


def options_tight(g, et, er, n, r):
    """Sec. 4.1.6 / appendix B.3 as printed, :math:`R_{MAX}/(1-\\gamma) - (R_{MAX} -
    \\epsilon_R)/(1 - \\gamma + (|S|-1)\\epsilon_T)`."""
    return r / (1 - g) - (r - er) / (1 - g + (n - 1) * et)


def _symbolic(*xs) -> bool:
    import z3

    return any(isinstance(x, z3.ExprRef) for x in xs)


def zmin(a, b):
    """``min(a, b)``: a z3 ``If`` for z3 expressions, ``numpy.minimum`` for numbers."""
    if _symbolic(a, b):
        import z3

        return z3.If(a <= b, a, b)
    import numpy as np

    return np.minimum(a, b)


def zmax(a, b):
    """``max(a, b)``: a z3 ``If`` for z3 expressions, ``numpy.maximum`` for numbers."""
    if _symbolic(a, b):
        import z3

        return z3.If(a >= b, a, b)
    import numpy as np

    return np.maximum(a, b)
