"""The paper's printed equations for its arm, as sympy data, and their verdicts.

Each printed equation is kept as the paper prints it (misprints included) in the paper's
own symbols: ``c_{23}`` for cos(q2 + q3), ``h_{122}`` for a velocity coefficient, ``U_{21}`` for
a derivative matrix. :func:`verdicts` sets each one beside ledlib's derivation
(:mod:`ledlib.symbolic`, and the numeric trace formulas of :mod:`ledlib.lagrange_euler` for the
U-matrix sums) and says whether they are equal and, if not, what the difference is.

Readings of the locked model (joint 2 locked, paper section 3). The paper stars the locked
model's coefficients and uses two numberings:

* **positions** — the model's own joints 1, 2, 3 are the arm's joints 1, 3, 4. Eqs 19–27 and
  30 need this reading (``D_22^*`` is the inertia of joint 3, ``D_23^*`` couples joints 3, 4).
* **joints** — the arm's numbers 1, 3, 4, with 2 meaning the locked joint (its rate and
  acceleration are zero). Eqs 16–18, 28, 29, 31 and 32 are printed in this numbering.

The locked angle: eqs 18 and 21 write ``c_3`` and ``c_34`` where the derivation gives
cos(q2⁰ + q3) and cos(q2⁰ + q3 + q4), and keep ``c_2`` for cos q2⁰: read the paper's q3 as
measured from the horizontal (the locked angle q2⁰ absorbed into it). ``ANGLES`` holds that
reading; with q2⁰ = 0 it is the plain one.
"""

import functools
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from .paper import paper_arm
from .symbolic import closed_form, paper_notation

m1, m2, m3, m4 = sp.symbols("m1:5", positive=True)
l1, l2, l3, l4 = sp.symbols("l1:5", positive=True)
g = sp.Symbol("g", positive=True)
#: The angle joint 2 is locked at in section 3 (rad).
q2_0 = sp.Symbol("q2_0", real=True)
q1, q2, q3, q4 = sp.symbols("q1:5", real=True)


def c(digits):
    """The paper's ``c_{23}`` (cos of a sum of joint angles), a plain Symbol."""
    return sp.Symbol(f"c_{{{digits}}}")


def s(digits):
    """The paper's ``s_{23}``."""
    return sp.Symbol(f"s_{{{digits}}}")


def D(i, k):
    """Symbol ``D_{ik}`` as printed."""
    return sp.Symbol(f"D_{{{i}{k}}}")


def h(i, k, m):
    """Symbol ``h_{ikm}`` as printed."""
    return sp.Symbol(f"h_{{{i}{k}{m}}}")


def C(i):
    """Symbol ``C_{i}`` as printed."""
    return sp.Symbol(f"C_{{{i}}}")


def qd(i):
    """Symbol for the paper's joint rate q̇_i."""
    return sp.Symbol(rf"\dot{{q}}_{{{i}}}")


def qdd(i):
    """Symbol for the paper's joint acceleration q̈_i."""
    return sp.Symbol(rf"\ddot{{q}}_{{{i}}}")


#: The reading of the paper's c/s symbols in the locked model (see the module docstring).
ANGLES = {c("2"): sp.cos(q2_0), c("3"): sp.cos(q2_0 + q3), c("34"): sp.cos(q2_0 + q3 + q4),
          c("4"): sp.cos(q4), c("44"): sp.cos(2 * q4)}

# -- eq 2: the Lagrangian ------------------------------------------------------------------------
#: Eq 2's kinetic part as printed: L_K = Σ_i Σ_{j≤i} Σ_{k≤l} Tr(U_ij J_i U_ikᵀ) q̇_i q̇_k, as
#: (factor, which rates multiply, upper limit of k). The printed limit ``l`` is defined nowhere;
#: read as i or as n it gives the same sum (U_ik = 0 for k > i), so it is no misprint.
EQ2_PRINTED = {"factor": sp.Integer(1), "rates": "i k", "k_upper": "l"}
EQ2_DERIVED = {"factor": sp.Rational(1, 2), "rates": "j k", "k_upper": "i"}

# -- eq 5: pseudo-inertia ---------------------------------------------------------------------------
Ixx, Iyy, Izz, Ixy, Ixz, Iyz = sp.symbols("I_xx I_yy I_zz I_xy I_xz I_yz", real=True)
xb, yb, zb = sp.symbols(r"\bar{x} \bar{y} \bar{z}", real=True)
_m = sp.Symbol("m_i", positive=True)
_diag = (-Ixx + Iyy + Izz) / 2
#: Eq 5 as printed: all three diagonal terms alike.
EQ5 = sp.Matrix([[_diag, Ixy, Ixz, _m * xb],
                 [Ixy, _diag, Iyz, _m * yb],
                 [Ixz, Iyz, _diag, _m * zb],
                 [_m * xb, _m * yb, _m * zb, _m]])

# -- eq 33: a rod link -------------------------------------------------------------------------------
_l = sp.Symbol("l_i", positive=True)
#: Eq 33 as printed: J(4,1) = −½ m l².
EQ33 = sp.Matrix([[_m * _l**2 / 3, 0, 0, -_m * _l / 2],
                  [0, 0, 0, 0],
                  [0, 0, 0, 0],
                  [-_m * _l**2 / 2, 0, 0, _m]])

# -- eqs 11–14, 16–18: gravity as U-matrix sums ------------------------------------------------------
#: Each term −m G U_{ab} r_c as (mass label, a, b, r label); labels "1*" are the locked model's
#: link 1 with link 2 lumped in.
EQ11_14 = {
    "11": ("C_1", 1, [("1", 1, 1, "1"), ("2", 2, 1, "2"), ("3", 3, 1, "3"), ("4", 4, 1, "4")]),
    "12": ("C_2", 2, [("2", 2, 2, "2"), ("3", 3, 2, "3"), ("4", 4, 2, "4")]),
    "13": ("C_3", 3, [("3", 3, 3, "3"), ("4", 4, 3, "4")]),
    "14": ("C_4", 4, [("4", 4, 4, "4")]),
}
#: Eqs 16, 17 and the first line of the C4* pair in 18, in the joint numbering (1*, 3, 4).
EQ16_18_U = {
    "16": ("C_1^*", 1, [("1*", 1, 1, "1"), ("3", 3, 1, "3"), ("4", 1, 1, "4")]),
    "17": ("C_3^*", 3, [("3", 3, 3, "3"), ("4", 4, 3, "4")]),
    "18": ("C_4^*", 4, [("4", 4, 4, "4")]),
}
#: The printed values: eq 16's second line and eq 18.
EQ16_VALUE = sp.Integer(0)
EQ18 = {
    "C_3^*": m3 * g * l3 * c("3") / 2 + m3 * g * l4 * c("44") / 2,
    "C_4^*": m4 * g * l4 * c("34") / 2,
}

# -- eqs 15, 19, 20: D as trace sums ---------------------------------------------------------------
#: Each term Tr(U_ja J_j U_jbᵀ) as (j, a, b).
EQ15 = {
    (1, 1): [(1, 1, 1), (2, 1, 1), (3, 1, 1), (4, 1, 1)],
    (1, 2): [(2, 2, 1), (3, 2, 1), (4, 2, 1)],
    (1, 3): [(3, 3, 1), (4, 3, 1)],
    (1, 4): [(4, 4, 1)],
    (2, 2): [(2, 2, 2), (3, 2, 2), (4, 2, 2)],
    (2, 3): [(3, 3, 2), (4, 3, 2)],
    (2, 4): [(4, 4, 2)],
    (3, 3): [(3, 3, 3), (4, 3, 3)],
    (3, 4): [(4, 4, 3)],
    (4, 4): [(4, 4, 4)],
}
#: Eqs 19 (diagonal) and 20 (off-diagonal), positions 1..3.
EQ19_20 = {
    (1, 1): [(1, 1, 1), (2, 1, 1), (3, 1, 1)],
    (2, 2): [(2, 2, 2), (3, 2, 2)],
    (3, 3): [(3, 3, 3)],
    (1, 2): [(2, 2, 1), (3, 2, 1)],
    (1, 3): [(3, 3, 1)],
    (2, 3): [(3, 3, 2)],
}

# -- eqs 21–26: D of the locked model ----------------------------------------------------------------
EQ21_26 = {
    "21": ("D_11^*", (1, 1),
           m2 * l2**2 * (sp.Rational(1, 2) - c("2") + c("2") ** 2) + m1 * l2**2 * c("2") ** 2
           + m3 * l3**2 * c("3") ** 2 / 3 + m2 * l2 * l3 * c("2") * c("3") + m3 * l2**2 * c("2") ** 2
           + m4 * l4**2 * c("34") ** 2 / 3 + m4 * l3 * l4 * c("2") * c("34") + m4 * l2 * l4 * c("2") * c("34")
           + m4 * l3**2 * c("3") ** 2 + m4 * l2**2 * c("2") ** 2),
    "22": ("D_22^*", (2, 2), (m3 * l3**2 + m4 * l4**2) / 3 + m4 * l3 * (l4 * c("4") + l3)),
    "23": ("D_33^*", (3, 3), m4 * l4**2 / 3),
    "24": ("D_12^*", (1, 2), sp.Integer(0)),
    "25": ("D_13^*", (1, 3), sp.Integer(0)),
    "26": ("D_23^*", (2, 3), m4 * l4 * (l4 / 3 + l3 * c("4") / 2)),
}
#: Eq 21 read term by term: (printed term, derived term) pairs, 0 for a missing or extra term.
#: The verdict checks that they account for derived − printed exactly.
EQ21_CORRECTIONS = [
    (m2 * l2**2 * (sp.Rational(1, 2) - c("2") + c("2") ** 2), m2 * l2**2 * c("2") ** 2 / 3),
    (m1 * l2**2 * c("2") ** 2, sp.Integer(0)),
    (m2 * l2 * l3 * c("2") * c("3"), m3 * l2 * l3 * c("2") * c("3")),
    (m4 * l3 * l4 * c("2") * c("34"), m4 * l3 * l4 * c("3") * c("34")),
    (sp.Integer(0), 2 * m4 * l2 * l3 * c("2") * c("3")),
]

# -- eqs 6–9: eq 3 written out for the first four joints -----------------------------------------
def _printed_row(i, d_pairs):
    """Eqs 6–9's pattern: the listed D terms, h_ikk q̇_k², each pair h_ikm q̇_k q̇_m (k < m) once, C_i."""
    rates = [(k, m) for k in range(1, 5) for m in range(k, 5)]
    return (sum(D(a, b) * qdd(b if a == i else a) for a, b in d_pairs)
            + sum(h(i, k, m) * qd(k) * qd(m) for k, m in rates) + C(i))


#: eq → (left-hand side as printed, the row it expands, right-hand side as printed)
EQ6_9 = {
    "6": ("T_1", 1, _printed_row(1, [(1, 1), (1, 2), (1, 3), (1, 4)])),
    "7": ("T_2", 2, _printed_row(2, [(2, 2), (2, 3), (2, 4)])),
    "8": ("T_3", 3, _printed_row(3, [(1, 3), (2, 3), (3, 3), (3, 4)])),
    "9": ("T_3", 4, _printed_row(4, [(1, 4), (2, 4), (3, 4), (4, 4)])),
}


# -- eqs 27–32: velocity terms and torques of the locked model -------------------------------------
#: (name, numbering, printed expression, what it must equal: ("h", i) or ("T", i) in that numbering)
EQ27_32 = {
    "27": ("h_1^*", "positions", h(1, 2, 2) * qd(1) * qd(2) + h(1, 2, 1) * qd(1) * qd(2)
           + h(1, 3, 3) * qd(1) * qd(3) + h(1, 3, 1) * qd(1) * qd(3), ("h", 1)),
    "28": ("h_3^*", "joints", h(3, 1, 1) * qd(1) ** 2 + h(3, 3, 3) * qd(3) ** 2
           + 2 * h(3, 3, 4) * qd(3) * qd(4) + h(3, 4, 4) * qd(4) ** 2, ("h", 3)),
    "29": ("h_4^*", "joints", h(4, 1, 1) * qd(1) ** 2 + h(4, 3, 3) * qd(3) ** 2, ("h", 4)),
    "30": ("T_1^*", "positions", D(1, 1) * qdd(1) + D(1, 2) * qdd(2) + D(1, 3) * qdd(3)
           + 2 * h(1, 1, 2) * qd(1) * qd(2) + 2 * h(1, 1, 3) * qd(1) * qd(3) + C(1), ("T", 1)),
    "31": ("T_3^*", "joints", D(3, 1) * qdd(1) + D(3, 3) * qdd(3) + D(3, 4) * qdd(4) + h(3, 1, 1) * qd(1) ** 2
           + h(3, 3, 3) * qd(3) ** 2 + h(3, 4, 4) * qd(4) ** 2 + h(3, 3, 4) * qd(3) * qd(4) + C(3), ("T", 3)),
    "32": ("T_4^*", "joints", D(4, 1) * qdd(1) + D(4, 2) * qdd(2) + D(4, 4) * qdd(4) + h(4, 1, 1) * qd(1) ** 2
           + h(4, 2, 2) * qd(2) ** 2 + C(4), ("T", 4)),
}
#: Printed index → position in the locked model (None: the locked joint 2, rate zero).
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


def _trace_verdicts(eq_label, table, n, locked):
    robot, q = _numeric_model(locked)
    U, J = robot.u_matrices(q), robot.chain().J
    D = robot.inertia_matrix(q)
    out = []
    for (i, k), terms in table.items():
        expected = {(j, k, i) for j in range(max(i, k), n + 1)}
        canon = {(j, min(a, b), max(a, b)) for j, a, b in terms}
        canon_expected = {(j, min(a, b), max(a, b)) for j, a, b in expected}
        details = [f"term {_trace_text(t)} not in the general sum" for t in sorted(canon - canon_expected)]
        details += [f"term {_trace_text(t)} missing" for t in sorted(canon_expected - canon)]
        value = sum(np.trace(U[j - 1, a - 1] @ J[j - 1] @ U[j - 1, b - 1].T) for j, a, b in terms)
        if not np.isclose(value, D[i - 1, k - 1], rtol=1e-10, atol=1e-12):
            details.append(f"value {value:.6g} differs from D{i}{k} = {D[i - 1, k - 1]:.6g}")
        star = "^*" if locked else ""
        out.append(Verdict(eq_label, f"D_{i}{k}{star}", not details, 0,
                           "positions" if locked else "joints = positions", tuple(details)))
    return out


def _gravity_verdicts(table, locked):
    """Eqs 11–14 (full model) or 16–18 (locked, joint numbering): structure and value."""
    robot, q = _numeric_model(locked)
    U, J = robot.u_matrices(q), robot.chain().J
    G = np.append(robot.gravity, 0.0)
    C_num = robot.gravity_terms(q)
    links = (1, 3, 4) if locked else (1, 2, 3, 4)
    position = {j: p for p, j in enumerate(links, start=1)}
    out = []
    for eq, (name, i, printed) in table.items():
        expected = [("1*" if locked and j == 1 else str(j), j, i, str(j)) for j in links if j >= i]
        reading = "joints (1* = links 1 and 2)" if locked else "joints"
        verdict = _u_structure(eq, name, i, printed, expected, reading)
        # the printed sum evaluated with ledlib's numeric U and J (m r̄ = J[:, 3])
        value = -sum(G @ U[position[a] - 1, position[b] - 1] @ J[position[int(r)] - 1][:, 3]
                     for _, a, b, r in printed)
        value_ok = bool(np.isclose(value, C_num[position[i] - 1], rtol=1e-10, atol=1e-12))
        details = verdict.details
        if not value_ok:
            details += (f"value {value:.6g} differs from derived {C_num[position[i] - 1]:.6g}",)
        elif details:
            vertical = all(np.allclose(G @ U[j, 0], 0.0, atol=1e-12) for j in range(len(links)))
            reason = ": G U_j1 = 0 for every link j (joint 1 is vertical; checked)" if vertical else ""
            details += (f"its value is still right{reason}",)
        out.append(Verdict(eq, name, not details, 0, reading, details))
    return out


def _digits(sym):
    return [int(x) for x in sym.name[3:-1]]


def _coefficient(kind, digits):
    return (D if kind == "D" else h)(*digits)


def _canonical(sym, pos, locked):
    """A printed D/h symbol in canonical form (symmetric indices sorted), or 0 if it is zero.

    Zero either because an index is the locked joint (its rate and acceleration are zero) or
    because the coefficient is identically zero; :func:`_dropped_terms` reports both.
    """
    digits = _digits(sym)
    if any(pos.get(x) is None for x in digits):
        return sp.Integer(0)  # the locked joint: its rate and acceleration are zero
    if sym.name.startswith("D_"):
        a, b = digits
        return D(min(a, b), max(a, b)) if locked.D[pos[a] - 1, pos[b] - 1] != 0 else sp.Integer(0)
    a, b, c_ = digits
    return h(a, min(b, c_), max(b, c_)) if locked.christoffel(pos[a], pos[b], pos[c_]) != 0 else sp.Integer(0)


def _rate_text(expr):
    """``2 q̇_1 q̇_2`` style text for a product of printed rates and accelerations."""
    parts = []
    for factor in sp.Mul.make_args(expr):
        if factor.is_Number:
            parts.insert(0, sp.sstr(factor))
            continue
        base, exp = factor.as_base_exp()
        dot = "q̈" if base.name.startswith(r"\ddot") else "q̇"
        parts.append(f"{dot}_{base.name[-2]}" + ("²" if exp == 2 else ""))
    return " ".join(parts)


def _term_text(term):
    sym = next(x for x in term.free_symbols if x.name.startswith(("D_", "h_")))
    return f"{sym.name[0]}_{''.join(map(str, _digits(sym)))} {_rate_text(term / sym)}"


def _dropped_terms(printed, difference, pos, locked):
    """Printed terms that vanish — a locked joint's rate or an identically zero coefficient.

    Each is matched with the derived term it most likely stands for, if derived − printed has one:
    the same rates with another coefficient (zero coefficient), or the locked joint's index
    replaced by a moving joint's throughout (locked joint). Returns (details, printed as read).
    """
    left = set(sp.Add.make_args(difference))
    details, read = [], printed
    locked_joints = [j for j, p in pos.items() if p is None]
    for term in sorted(sp.Add.make_args(sp.expand(printed)), key=sp.default_sort_key):
        syms = [x for x in term.free_symbols if x.name.startswith(("D_", "h_"))]
        if not syms or _canonical(syms[0], pos, locked) != 0:
            continue
        sym = syms[0]
        kind, digits, rates = sym.name[0], _digits(sym), term / sym
        name = f"{kind}_{''.join(map(str, digits))}"
        meant = None
        here = [j for j in locked_joints if j in digits]
        if here:
            j = here[0]
            for other in sorted(x for x, p in pos.items() if p is not None):
                swap = {qd(j): qd(other), qdd(j): qdd(other)}
                candidate = _coefficient(kind, [other if d == j else d for d in digits]) * rates.xreplace(swap)
                canon = candidate.xreplace({x: _canonical(x, pos, locked) for x in candidate.free_symbols
                                            if x.name.startswith(("D_", "h_"))})
                if canon in left:
                    meant, found = candidate, canon
                    break
            dot = "q̈" if kind == "D" else "q̇"
            what = f"printed {_term_text(term)}: joint {j} is locked ({dot}_{j} = 0)"
        else:
            for found in sorted(left, key=sp.default_sort_key):
                others = [x for x in found.free_symbols if x.name.startswith(("D_", "h_"))]
                if len(others) == 1 and sp.expand(found / others[0] - rates) == 0:
                    meant = found
                    break
            what = f"printed {name} ≡ 0 (zero coefficient)"
        if meant is None:
            details.append(what + " — the term vanishes")
            continue
        left.discard(found)
        details.append(f"{what} — {_term_text(meant) if here else _term_text(meant).split()[0]} meant")
        read = read - term + meant
    return details, read


def _locked_difference(derived, printed, pos, locked):
    """derived − printed, with the printed symbols canonical and the locked joint's rates zero."""
    canon = {sym: _canonical(sym, pos, locked) for sym in printed.free_symbols if sym.name.startswith(("D_", "h_"))}
    canon.update({x(j): 0 for j, p in pos.items() if p is None for x in (qd, qdd)})
    return sp.expand(derived - printed.xreplace(canon))


def _velocity_verdicts():
    """Eqs 27–32: the printed sums of coefficient symbols against the derived structure."""
    _, locked = derived_models()
    out = []
    for eq, (name, numbering, printed, (kind, i)) in EQ27_32.items():
        pos = NUMBERINGS[numbering]
        label = {p: j for j, p in pos.items() if p is not None}
        p_i = pos[i]
        derived = sp.Integer(0)
        for k in range(1, 4):
            for m in range(k, 4):
                if locked.christoffel(p_i, k, m) != 0:
                    derived += (1 if k == m else 2) * h(i, label[k], label[m]) * qd(label[k]) * qd(label[m])
        if kind == "T":
            for k in range(1, 4):
                if locked.D[p_i - 1, k - 1] != 0:
                    derived += D(*sorted((i, label[k]))) * qdd(label[k])
            derived += C(i)
        difference = _locked_difference(derived, printed, pos, locked)
        dropped, read = _dropped_terms(printed, difference, pos, locked)
        details = [*dropped, *_term_details(difference)]
        if difference != 0 and read != printed and _locked_difference(derived, read, pos, locked) == 0:
            details.append("read so, it equals the derivation (checked)")
        reading = "positions: 1, 2, 3 = joints 1, 3, 4" if numbering == "positions" else "joints 1, 3, 4"
        out.append(Verdict(eq, name, difference == 0, difference, reading, tuple(details)))
    return out


def _expansion_verdicts():
    """Eqs 6–9 against eq 3 for joint i: Σ_k D_ik q̈_k + Σ_k Σ_m h_ikm q̇_k q̇_m + C_i, in general terms.

    D and h are symmetric (D_ik = D_ki, h_ikm = h_imk), so the derived row is written with sorted
    indices and each cross pair k < m carries the factor 2 of the double sum.
    """
    out = []
    for eq, (label, i, printed) in EQ6_9.items():
        derived = sum(D(*sorted((i, k))) * qdd(k) for k in range(1, 5)) + C(i)
        derived += sum((1 if k == m else 2) * h(i, k, m) * qd(k) * qd(m) for k in range(1, 5) for m in range(k, 5))
        canon = {D(a, b): D(*sorted((a, b))) for a in range(1, 5) for b in range(1, 5)}
        details = list(_term_details(derived - printed.xreplace(canon)))
        if label != f"T_{i}":
            details.insert(0, f"left-hand side printed {label}, the row is T_{i}")
        out.append(Verdict(eq, f"T_{i}", not details, sp.expand(derived - printed.xreplace(canon)),
                           "general terms (any arm); D_ik = D_ki", tuple(details)))
    return out


def _eq2_verdict():
    """Eq 2's kinetic part against ½ q̇ᵀ D q̇, built from the per-link trace terms.

    The printed upper limit ``l`` of k is read both as i and as n: the two sums are asserted equal
    (link i's U_ik is zero for k > i), so ``l`` is reported as undefined but harmless, not as a
    difference. The ½ and the rates (q̇_i where q̇_j belongs) are the misprints.
    """
    full, _ = derived_models()
    n = full.n
    qdot = full.qd

    def energy(factor, rates, k_upper):
        if k_upper not in ("i", "n"):
            raise ValueError(f"eq 2: read the upper limit of k as 'i' or 'n', not {k_upper!r}")
        total = sp.Integer(0)
        for i in range(1, n + 1):
            for j in range(1, i + 1):
                for k in range(1, (i if k_upper == "i" else n) + 1):
                    a = qdot[i - 1] if rates == "i k" else qdot[j - 1]
                    total += full.trace_term(i, j, k) * a * qdot[k - 1]
        return factor * total

    derived = sp.expand(sum(full.D[a, b] * qdot[a] * qdot[b] for a in range(n) for b in range(n)) / 2)
    corrected = sp.expand(energy(**EQ2_DERIVED))
    assert sp.expand(corrected - derived) == 0, "eq 2 corrected must equal ½ q̇ᵀ D q̇"
    printed = {}
    for reading in ("i", "n"):
        printed[reading] = sp.expand(energy(EQ2_PRINTED["factor"], EQ2_PRINTED["rates"], reading))
    assert sp.expand(printed["i"] - printed["n"]) == 0, "eq 2: k up to i and k up to n must give the same sum"
    assert sp.expand(energy(EQ2_DERIVED["factor"], EQ2_DERIVED["rates"], "n") - derived) == 0
    printed_equal = _vanishes(printed["n"] - derived)
    details = []
    for key, what in (("factor", "factor"), ("rates", "rates")):
        if EQ2_PRINTED[key] != EQ2_DERIVED[key]:
            details.append(f"{what}: printed {EQ2_PRINTED[key]}, derived {EQ2_DERIVED[key]}")
    # the potential part: Σ m_i G T_i r̄_i = −V, checked numerically with ledlib's forward kinematics
    robot, qs = _numeric_model(False)
    frames = robot.fkine(qs)
    G = np.append(robot.gravity, 0.0)
    potential = sum(link.mass * G @ frames[i + 1] @ np.append(link.com, 1.0) for i, link in enumerate(robot.links))
    values = dict(zip((m1, m2, m3, m4, l1, l2, l3, l4), (5.0, 4.0, 3.0, 1.5, 0.5, 0.4, 0.35, 0.15), strict=True))
    values.update({g: 9.81, **dict(zip(full.q, qs, strict=True))})
    if not np.isclose(potential, -float(full.V.subs(values)), rtol=1e-10):
        details.append("potential part differs")
    if details:
        details.append("with these corrections it equals ½ q̇ᵀ D q̇ (asserted)")
    details.append("upper limit l of k is defined nowhere, but harmless: read as i or as n the sum is the "
                   "same, U_ik = 0 for k > i (asserted)")
    return Verdict("2", "L", not details[:-1] and printed_equal, None,
                   "k up to l read as up to i or up to n (the same sum)", tuple(details))


@functools.cache
def verdicts():
    """Every printed equation checked against ledlib's derivation, in the paper's order.

    Returns
    -------
    list of Verdict
        Eqs 2, 5, 6–9, 11–14, 15, 16–18, 19–20, 21–26, 27–32 and 33.

    Examples
    --------
    >>> lines = {v.eq + " " + v.name: v.equal for v in verdicts()}
    >>> lines["22 D_22^*"], lines["21 D_11^*"]
    (True, False)
    """
    _, locked = derived_models()
    out = [_eq2_verdict()]
    # eq 5: general pseudo-inertia, moments and products of inertia about frame i's origin
    inertia_origin = sp.Matrix([[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]])
    com = sp.Matrix([xb, yb, zb])
    about_com = inertia_origin - _m * ((com.T * com)[0] * sp.eye(3) - com * com.T)
    from .inertia import pseudo_inertia, rod
    J = sp.Matrix(pseudo_inertia(_m, list(com), about_com.tolist())).applyfunc(sp.expand)
    out.append(_matrix("5", "J_i", EQ5, J, "I about frame i's origin; I_xy = ∫xy dm (FGL's product of inertia)"))
    out += _expansion_verdicts()
    out += _gravity_verdicts(EQ11_14, locked=False)
    out += _trace_verdicts("15", EQ15, 4, locked=False)
    out += _gravity_verdicts(EQ16_18_U, locked=True)
    out.append(_closed("16", "C_1^* (value)", EQ16_VALUE, locked.C[0], "joints"))
    for key, printed in EQ18.items():
        position = {"C_3^*": 2, "C_4^*": 3}[key]
        out.append(_closed("18", key, printed, locked.C[position - 1], "joints; c_3 = cos(q2⁰+q3)"))
    out += _trace_verdicts("19–20", EQ19_20, 3, locked=True)
    for eq, (name, (i, k), printed) in EQ21_26.items():
        reading = "positions; c_2 = cos q2⁰, c_3 = cos(q2⁰+q3)" if eq == "21" else "positions"
        corrections = EQ21_CORRECTIONS if eq == "21" else ()
        out.append(_closed(eq, name, printed, locked.D[i - 1, k - 1], reading, corrections=corrections))
    out += _velocity_verdicts()
    rod_J = sp.Matrix(pseudo_inertia(_m, *rod(_m, _l)))
    out.append(_matrix("33", "J_i (rod)", EQ33, rod_J, "rod along −x_i from frame i's origin"))
    return out
