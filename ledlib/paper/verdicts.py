"""Every printed equation of :mod:`ledlib.paper.equations` beside ledlib's derivation, judged
by :mod:`ledlib.paper.judge`: :func:`verdicts`, in the paper's order, and :func:`verdict_table`,
the same as one table to read.
"""

import functools
import re

import numpy as np
import sympy as sp

from ..model.inertia import pseudo_inertia, rod
from .equations import (
    EQ2_DERIVED,
    EQ2_PRINTED,
    EQ5,
    EQ6_9,
    EQ11_14,
    EQ15,
    EQ16_18_U,
    EQ16_VALUE,
    EQ18,
    EQ19_20,
    EQ21_26,
    EQ21_CORRECTIONS,
    EQ27_32,
    EQ33,
    C,
    D,
    Ixx,
    Ixy,
    Ixz,
    Iyy,
    Iyz,
    Izz,
    _l,
    _m,
    g,
    h,
    l1,
    l2,
    l3,
    l4,
    m1,
    m2,
    m3,
    m4,
    qd,
    qdd,
    xb,
    yb,
    zb,
)
from .judge import (
    NUMBERINGS,
    Verdict,
    _closed,
    _matrix,
    _numeric_model,
    _term_details,
    _trace_text,
    _u_structure,
    _vanishes,
    derived_models,
)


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


_READABLE = ((re.compile(r"\\ddot\{q\}_\{(\w+)\}"), "q̈\\1"), (re.compile(r"\\dot\{q\}_\{(\w+)\}"), "q̇\\1"),
             (re.compile(r"([A-Za-z])_\{(\w+)\}"), "\\1\\2"), (re.compile(r"\b([CDTh])_(\d+)"), "\\1\\2"),
             (re.compile(r"\*\*2\b"), "²"),
             (re.compile(r"\*"), "·"))


def _readable(text):
    """A detail line with sympy's ``\\dot{q}_{3}*h_{334}`` (and ``h_334``) written ``q̇3·h334`` (display only)."""
    for pattern, replacement in _READABLE:
        text = pattern.sub(replacement, text)
    return text


def verdict_table():
    """Every verdict of :func:`verdicts` as one table, a row per printed coefficient.

    Returns
    -------
    pandas.DataFrame
        Columns ``eq`` (the paper's equation number, str), ``name`` (what it defines),
        ``equal`` (bool), ``reading`` (numbering and angle reading used) and ``what differs``
        (the verdict's details joined by "; ", with sympy's ``\\dot{q}_{3}*h_{334}`` written
        ``q̇3·h334``; empty where printed and derived agree), in the paper's order.

    Examples
    --------
    >>> table = verdict_table()
    >>> list(table.columns)
    ['eq', 'name', 'equal', 'reading', 'what differs']
    >>> row = table[table["eq"] == "31"].iloc[0]
    >>> bool(row["equal"]), row["what differs"].split("; ")[-1]
    (False, 'derived − printed = q̇3·q̇4·h334')
    """
    import pandas as pd

    rows = [{"eq": v.eq, "name": v.name, "equal": v.equal, "reading": v.reading,
             "what differs": "; ".join(_readable(d) for d in v.details)} for v in verdicts()]
    return pd.DataFrame(rows, columns=["eq", "name", "equal", "reading", "what differs"])
