"""The engine that judges a printed equation: a :class:`Verdict` says whether it equals ledlib's
derivation and, if not, which terms differ; the derived models it is judged against.
"""

import functools
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from ..symbolic import closed_form, paper_notation
from .arm import paper_arm
from .equations import (
    ANGLES,
    g,
    l1,
    l2,
    l3,
    l4,
    m1,
    m2,
    m3,
    m4,
    q2_0,
    s,
)

NUMBERINGS = {"positions": {1: 1, 2: 2, 3: 3}, "joints": {1: 1, 2: None, 3: 2, 4: 3}}


@dataclass(frozen=True)
class Verdict:
    """One printed equation beside the derived one.

    Attributes
    ----------
    eq : str
        Equation number in the paper ("21").
    name : str
        What it defines, in the paper's symbols ("D_11^*").
    equal : bool
        Printed and derived agree (under ``reading``).
    difference : sympy expression or Matrix
        derived − printed, simplified, in the paper's symbols (0 if equal).
    reading : str
        The numbering and angle reading used.
    details : tuple of str
        Which term, index or factor differs, and notes on printed terms that vanish (a locked
        joint's rate, an identically zero coefficient) and on harmless readings (eq 2's ``l``).
    """

    eq: str
    name: str
    equal: bool
    difference: object
    reading: str
    details: tuple = field(default=())

    @property
    def line(self):
        """A short deterministic line: ``eq 22 D_22^*: equal``."""
        verdict = "equal" if self.equal else "DIFFERENT: " + "; ".join(self.details)
        return f"eq {self.eq} {self.name}: {verdict}"


@functools.cache
def derived_models():
    """The symbolic paper arm in closed form: (full, joint 2 locked at q2⁰), both ClosedForm.

    >>> full, locked = derived_models()
    >>> full.n, locked.robot.joint_numbers
    (4, (1, 3, 4))
    """
    robot = paper_arm(masses=(m1, m2, m3, m4), lengths=(l1, l2, l3, l4), gravity=g)
    return closed_form(robot), closed_form(robot.lock(2, at=q2_0))


def to_paper_symbols(expr, angles=None):
    """Write a derived expression in the paper's c/s symbols under an angle reading.

    Parameters
    ----------
    expr : sympy expression
    angles : dict, optional
        Paper symbol → derived expression (default: :data:`ANGLES` for the locked model;
        pass ``{}`` for the plain ``c_23 = cos(q2 + q3)`` notation).

    Examples
    --------
    >>> from ledlib.paper.equations import q3
    >>> to_paper_symbols(sp.cos(q2_0 + q3) * l3)
    c_{3}*l3
    """
    angles = ANGLES if angles is None else angles
    inverse = {v: k for k, v in angles.items()}
    inverse.update({sp.sin(v.args[0]): s(str(k)[3:-1]) for k, v in angles.items() if isinstance(v, sp.cos)})
    return paper_notation(expr.xreplace(inverse))


def _vanishes(expr):
    """True if ``expr`` is zero at three sample points (it can hide trig identities symbolically)."""
    symbols = sorted(expr.free_symbols, key=lambda x: x.name)
    for seed in range(3):
        point = {x: sp.Rational(3 * k + seed + 2, 7 + seed) for k, x in enumerate(symbols)}
        if abs(sp.N(expr.subs(point), 30)) > 1e-20:
            return False
    return True


def _term_details(difference):
    """'+2 c_2 c_3 l2 l3 m4' style lines: the monomials of derived − printed."""
    difference = sp.expand(difference)
    if difference == 0:
        return ()
    return ("derived − printed = " + sp.sstr(difference, order="lex"),)


def _closed(eq, name, printed, derived, reading, angles=None, corrections=()):
    """A printed closed form against the derived one; ``corrections``: (printed, derived) term pairs."""
    angles = ANGLES if angles is None else angles
    derived_paper = sp.expand(to_paper_symbols(derived, angles))
    difference = sp.expand(derived_paper - printed)
    equal = difference == 0 or _vanishes(printed.xreplace(angles) - derived)
    if equal:
        return Verdict(eq, name, True, 0, reading, ())
    details = []
    if corrections:
        printed_terms = set(sp.Add.make_args(sp.expand(printed)))
        listed = all(set(sp.Add.make_args(sp.expand(p))) <= printed_terms for p, _ in corrections if p != 0)
        accounted = sp.expand(sum(d - p for p, d in corrections) - difference) == 0
        if listed and accounted:
            for p, d in corrections:
                p, d = (sp.sstr(x) for x in (p, d))
                details.append(f"term {d} missing" if p == "0" else f"term {p} should not be there" if d == "0"
                               else f"printed {p} should be {d}")
            details.append(f"these {len(corrections)} corrections account for derived − printed exactly (checked)")
        else:
            details.append("the listed term corrections do not account for the difference")
    return Verdict(eq, name, False, difference, reading, (*details, *_term_details(difference)))


def _matrix(eq, name, printed, derived, reading):
    difference = sp.simplify(derived - printed)
    details = tuple(f"J({i + 1},{k + 1}) printed {sp.sstr(printed[i, k])}, derived {sp.sstr(derived[i, k])}"
                    for i in range(4) for k in range(4) if difference[i, k] != 0)
    return Verdict(eq, name, not details, difference, reading, details)


def _u_structure(eq, name, i, printed_terms, expected_terms, reading):
    printed, expected = set(printed_terms), set(expected_terms)
    details = [f"printed term {_u_text(t)} should be {_u_text(e)}"
               for t in sorted(printed - expected) for e in sorted(expected - printed) if t[0] == e[0]]
    matched = {t[0] for t in printed - expected}
    details += [f"term {_u_text(t)} missing" for t in sorted(expected - printed) if t[0] not in matched]
    return Verdict(eq, name, not details, 0, reading, tuple(details))


def _u_text(term):
    mass, a, b, r = term
    return f"m{mass} G U{a}{b} r{r}"


def _trace_text(term):
    j, a, b = term
    return f"Tr(U{j}{a} J{j} U{j}{b}^T)"


def _numeric_model(locked):
    """A numeric paper arm (and its sample point) for checking U-matrix sums with ledlib's traces."""
    robot = paper_arm(masses=(5.0, 4.0, 3.0, 1.5), lengths=(0.5, 0.4, 0.35, 0.15))
    if locked:
        robot = robot.lock(2, at=0.3)
    q = np.linspace(0.2, 0.9, robot.n)
    return robot, q


