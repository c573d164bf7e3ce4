"""The paper's printed equations for its arm, as sympy data, and their verdicts.

Each printed equation is kept as the paper prints it (misprints included) in the paper's
own symbols: ``c_{23}`` for cos(q2 + q3), ``h_{122}`` for a velocity coefficient, ``U_{21}`` for
a derivative matrix. :func:`ledlib.paper.verdicts.verdicts` sets each one beside ledlib's derivation
(:mod:`ledlib.symbolic`, and the numeric trace formulas of :mod:`ledlib.dynamics.lagrange_euler` for the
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


import sympy as sp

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
