"""Closed-form dynamic coefficients D(q), h(q, q̇), C(q) in sympy, and fast numpy code from them.

The paper (eqs 3, 4, 11–15) defines the coefficients by trace sums over the 4×4 matrices
U_ij. Expanding those sums and then simplifying them is slow (about a minute for D of the
four-joint paper arm) and the result reads like nothing a textbook prints. This module
derives the same coefficients from the energies instead, keeping every piece small:

1. **Body-frame velocity Jacobians.** Walking out along the chain, the angular velocity ω and
   the velocity v of frame j's origin produced by a unit rate of joint k are carried into
   frame j by the single link transform A_j = [R t; 0 1]:
   ``ω ← Rᵀω``, ``v ← Rᵀ(v + ω × t)``, and the new joint adds ``ω = Rᵀz``, ``v = Rᵀ(z × t)``
   (revolute) or ``v = Rᵀz`` (prismatic). In its own frame a link's Jacobian does not depend on
   the joints before it that merely turn the whole chain, and each entry is a short sum of
   ``cos``/``sin`` of angle sums: every step is expanded and its products merged back into
   angle sums (``c_2 c_3 − s_2 s_3 → c_23``, sympy's ``fu.TR10i``) before the next one.
2. **Kinetic energy, link by link.** With v_c = v + ω × r̄ the velocity of the centre of mass,
   ``D = Σ_links m v_cᵀ v_c + ωᵀ I_c ω`` (I_c about the centre of mass, link axes). Each
   link's share of each D_ik is simplified on its own, keeping the shorter of the product
   form (D_11 stays a sum of squared horizontal reaches) and the expanded, angle-summed form.
   A fixed link (``joint="fixed"``, e.g. a locked joint) is a body carried by the link before
   it: its Jacobian is that link's, transported by the constant A; that is the same as
   lumping ``J ← J + A J_fixed Aᵀ`` into the previous link's pseudo-inertia.
3. **h from D.** The paper's ``h_ikm = Σ_j Tr(U_jkm J_j U_jiᵀ)`` equals the Christoffel symbol
   of the first kind, ``h_ikm = ½(∂D_ik/∂q_m + ∂D_im/∂q_k − ∂D_km/∂q_i)``, formed per link from
   the compact D and simplified per term; ``h_i = Σ_k Σ_m h_ikm q̇_k q̇_m``.
4. **C from the potential energy.** ``V = −Σ_links m G·p_c`` with the height of each centre of
   mass carried along the chain like the velocities; ``C_i = ∂V/∂q_i``, the paper's
   ``C_i = −Σ_j m_j G U_ji r̄_j``. **C is the gravity vector** (paper notation), not the Coriolis
   matrix of many other libraries; Coriolis and centrifugal terms are h.

:meth:`ClosedForm.numeric` turns the result into vectorised numpy code (common subexpressions
eliminated once, then evaluated on blocks of samples that stay in cache).

Indexing: ``cf.D[i-1, k-1]`` is D_ik and ``cf.christoffel(i, k, m)`` is h_ikm, with i, k, m the
**positions** 1..n of the moving joints in the model. For a full robot they are the joint
numbers; after ``robot.lock(2, ...)`` position p is joint ``robot.joint_numbers[p-1]``
(positions 1, 2, 3 are joints 1, 3, 4), while the symbols keep the joint numbers
(``cf.q == (q1, q3, q4)``).
"""

import functools
import math
import time

import numpy as np
import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.simplify.fu import TR10i

from .errors import LedlibError

__all__ = ["ClosedForm", "NumericClosedForm", "closed_form", "exact", "paper_arm_numeric", "paper_notation"]

#: Samples per block in the generated numpy code: temporaries of this size stay in cache.
BLOCK = 4096


# -- exact numbers -----------------------------------------------------------------------------
def _exact_float(x, angle):
    """A float as an exact sympy number: a simple multiple of π for angles, else a rational."""
    x = float(x)
    if x == 0:
        return sp.Integer(0)
    if angle:
        r = sp.Rational(x / math.pi).limit_denominator(720)
        if abs(float(r) * math.pi - x) <= 1e-12 * max(1.0, abs(x)):
            return r * sp.pi
    r = sp.Rational(x).limit_denominator(10**6)
    if abs(float(r) - x) <= 1e-15 * abs(x):
        return r
    return sp.Rational(repr(x))


def exact(value, angle=False):
    """A parameter value as an exact sympy expression, so that e.g. ``cos(π/2)`` is exactly 0.

    :class:`~ledlib.robot.Link` stores numbers as floats (α = 90° becomes 1.5707963…); the
    closed forms need them exact.

    Parameters
    ----------
    value : float or sympy expression
        A number (floats inside sympy expressions are converted too).
    angle : bool
        Recognise simple multiples of π (denominator ≤ 720) — use for α_i and θ_i, rad.

    Returns
    -------
    sympy expression

    Examples
    --------
    >>> exact(1.5707963267948966, angle=True), exact(0.4), exact(0.05333333333333334)
    (pi/2, 2/5, 4/75)
    >>> exact(0.5 * sp.Symbol("m"))
    m/2
    """
    if isinstance(value, sp.Basic):
        floats = value.atoms(sp.Float)
        return value.xreplace({f: _exact_float(f, angle) for f in floats}) if floats else value
    return _exact_float(value, angle)


# -- small-piece simplification ----------------------------------------------------------------
def _multiple_angles(expr):
    """Arguments of sin/cos with a symbol counted more than once (2·q2 + q3)."""
    found = set()
    for f in expr.atoms(sp.sin, sp.cos):
        coeffs = f.args[0].as_coefficients_dict()
        if any(abs(c) > 1 for c in coeffs.values() if c.is_Rational):
            found.add(f.args[0])
    return found


def _angle_sums(expr):
    """Expand, then merge products of cos/sin back into functions of angle sums.

    Merges that would create multiple angles (``s_2 c_23 + c_2 s_23 → sin(2 q_2 + q_3)``) are
    refused: the products read better.
    """
    expr = sp.expand(expr)
    if not expr.has(sp.sin, sp.cos):
        return expr
    merged = sp.expand(TR10i(expr))
    return expr if _multiple_angles(merged) - _multiple_angles(expr) else merged


def _pythagoras(expr):
    """sin(x)² → 1 − cos(x)² (so that sin² + cos² collapses), then :func:`_angle_sums`."""
    expr = sp.expand(expr)
    squares = {p: (1 - sp.cos(p.base.args[0]) ** 2) ** (p.exp // 2) * sp.sin(p.base.args[0]) ** (p.exp % 2)
               for p in expr.atoms(sp.Pow)
               if isinstance(p.base, sp.sin) and p.exp.is_Integer and p.exp >= 2}
    return _angle_sums(expr.xreplace(squares)) if squares else _angle_sums(expr)


def _flip_signs(expr):
    """(−x)² → x² and (−a − b)·c → −(a + b)·c, for reading."""
    def negative_sum(e):
        return e.is_Add and e.could_extract_minus_sign()

    expr = expr.replace(lambda e: e.is_Pow and e.exp.is_even and negative_sum(e.base),
                        lambda e: (-e.base) ** e.exp)

    def flip(e):
        sign, factors = 1, []
        for f in e.args:
            if negative_sum(f):
                sign, f = -sign, -f
            factors.append(f)
        return sign * sp.Mul(*factors)

    return expr.replace(lambda e: e.is_Mul and any(negative_sum(f) for f in e.args), flip)


def _common_factor(expr):
    """Pull out the symbols every term shares, leaving the numbers inside: m4 l4 (l4/3 + l3 c4/2)."""
    if not expr.is_Add:
        return expr
    powers = None
    for term in expr.args:
        mine = {}
        for factor in sp.Mul.make_args(term):
            base, exp = factor.as_base_exp()
            if base.is_Symbol and exp.is_Integer and exp > 0:
                mine[base] = exp
        powers = mine if powers is None else {b: min(e, mine[b]) for b, e in powers.items() if b in mine}
        if not powers:
            return expr
    common = sp.Mul(*(b**e for b, e in powers.items()))
    return common * sp.Add(*(sp.expand(t / common) for t in expr.args), evaluate=False)


def _trig_count(expr):
    return sum(1 for e in sp.preorder_traversal(expr) if isinstance(e, (sp.sin, sp.cos)))


def _shortest(expr):
    """The shortest of the product form and the expanded, angle-summed forms of a small piece.

    Shortest means fewest sin/cos evaluations, then fewest operations.
    """
    if expr == 0 or not expr.free_symbols:
        return expr
    summed = _angle_sums(expr)
    candidates = [_flip_signs(expr), summed, _common_factor(summed)]
    if expr.has(sp.sin):
        candidates.append(_pythagoras(expr))
    return min(candidates, key=lambda e: (_trig_count(e), sp.count_ops(e), len(str(e))))


def _vec(*entries):
    return sp.Matrix(entries)


def _cross(a, b):
    return _vec(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return sum((a[i] * b[i] for i in range(3)), sp.Integer(0))


class ClosedForm:
    """The closed-form coefficients of a manipulator (built by :func:`closed_form`).

    Attributes
    ----------
    robot : Manipulator
        The model they were derived from.
    q, qd, qdd : tuple of sympy.Symbol, (n,)
        Joint values (rad or m), rates and accelerations, named by ``robot.joint_numbers``
        (``q1, q3, q4`` after locking joint 2 of four).
    parameters : tuple of sympy.Symbol
        Every symbol of the model's parameters (masses, lengths, g, lock angles), sorted by
        name; :meth:`numeric` takes them as keyword arguments of the same names. Some may not
        appear in the coefficients (the paper arm's m1 and l1: link 1 lies on joint 1's axis).
    D : sympy.Matrix, (n, n)
        Inertia matrix, paper eqs 4 and 15; ``D[i-1, k-1]`` is D_ik, kg·m² (revolute).
    h : sympy.Matrix, (n, 1)
        Coriolis and centrifugal terms ``h_i = Σ_k Σ_m h_ikm q̇_k q̇_m``, paper eq 3, N·m.
    C : sympy.Matrix, (n, 1)
        **Gravity** terms, paper eqs 11–14, N·m.
    V : sympy expression
        Potential energy, J (zero with every centre of mass at the base origin's height).
    seconds : float
        Wall-clock time the derivation took, s.
    """

    def __init__(self, robot, q, qd, qdd, D, link_D, C, V_parts, owners, seconds):
        self.robot = robot
        self.n = len(q)
        self.q, self.qd, self.qdd = q, qd, qdd
        self.D, self.C = D, C
        self.V = sum(V_parts, sp.Integer(0))
        self._link_D = link_D  # per body: {(i, k): share of D_ik}, i ≤ k, 0-based
        self._V_parts = V_parts
        self._owners = owners  # per body: 0-based position of the moving link it belongs to
        self._gamma = {}
        start = time.perf_counter()
        self.h = sp.Matrix([self._h_row(i) for i in range(self.n)])
        self.seconds = seconds + time.perf_counter() - start
        symbols = _robot_symbols(robot)
        self.parameters = tuple(sorted(symbols, key=lambda s: s.name))

    def _d(self, shares, i, k):
        return shares.get((min(i, k), max(i, k)), sp.Integer(0))

    def _gamma_entry(self, i, k, m):
        key = (i, min(k, m), max(k, m))
        if key not in self._gamma:
            q = self.q
            total = sp.Integer(0)
            for shares in self._link_D:
                piece = (sp.diff(self._d(shares, i, k), q[m]) + sp.diff(self._d(shares, i, m), q[k])
                         - sp.diff(self._d(shares, k, m), q[i])) / 2
                total += _shortest(piece)
            self._gamma[key] = total
        return self._gamma[key]

    def _h_row(self, i):
        qd = self.qd
        row = sp.Integer(0)
        for k in range(self.n):
            for m in range(k, self.n):
                weight = qd[k] ** 2 if k == m else 2 * qd[k] * qd[m]
                row += self._gamma_entry(i, k, m) * weight
        return row

    def christoffel(self, i, k, m):
        """h_ikm = ½(∂D_ik/∂q_m + ∂D_im/∂q_k − ∂D_km/∂q_i), paper eq 3, kg·m².

        Parameters
        ----------
        i, k, m : int
            Positions 1..n of the moving joints in the model (joint ``robot.joint_numbers[p-1]``
            at position p; after ``lock(2)`` positions 1, 2, 3 are joints 1, 3, 4).

        Returns
        -------
        sympy expression
            Symmetric in k and m; equal to the paper's ``Σ_j Tr(U_jkm J_j U_jiᵀ)``.

        Examples
        --------
        >>> from ledlib import paper_arm
        >>> m, l = sp.symbols("m1:5", positive=True), sp.symbols("l1:5", positive=True)
        >>> cf = closed_form(paper_arm(masses=m, lengths=l).lock(2, at=0))
        >>> cf.christoffel(3, 2, 2)  # joint 4 from joint 3's rate squared
        l3*l4*m4*sin(q4)/2
        """
        self._check_positions("christoffel", i=i, k=k, m=m)
        return self._gamma_entry(i - 1, k - 1, m - 1)

    def trace_term(self, j, i, k):
        """Tr(U_ji J_j U_jkᵀ) in closed form: moving link j's share of D_ik, paper eq 15, kg·m².

        Parameters
        ----------
        j, i, k : int
            Positions 1..n; J_j is moving link j with the fixed links after it lumped in.

        Returns
        -------
        sympy expression (zero if j < max(i, k))

        Examples
        --------
        >>> from ledlib import paper_arm
        >>> m, l = sp.symbols("m1:5", positive=True), sp.symbols("l1:5", positive=True)
        >>> cf = closed_form(paper_arm(masses=m, lengths=l))
        >>> cf.trace_term(4, 4, 4)
        l4**2*m4/3
        """
        self._check_positions("trace_term", j=j, i=i, k=k)
        key = (min(i, k) - 1, max(i, k) - 1)
        pairs = zip(self._link_D, self._owners, strict=True)
        return sum((shares.get(key, 0) for shares, owner in pairs if owner == j - 1), sp.Integer(0))

    def gravity_term(self, j, i):
        """−m_j G U_ji r̄_j in closed form: moving link j's share of C_i, paper eqs 11–14, N·m.

        Parameters
        ----------
        j, i : int
            Positions 1..n; link j with the fixed links after it lumped in.

        Returns
        -------
        sympy expression (zero if j < i)

        Examples
        --------
        >>> from ledlib import paper_arm
        >>> m, l = sp.symbols("m1:5", positive=True), sp.symbols("l1:5", positive=True)
        >>> cf = closed_form(paper_arm(masses=m, lengths=l, gravity=sp.Symbol("g")))
        >>> cf.gravity_term(4, 4)
        g*l4*m4*cos(q2 + q3 + q4)/2
        """
        self._check_positions("gravity_term", j=j, i=i)
        return sum((_shortest(sp.diff(v, self.q[i - 1])) for v, owner in zip(self._V_parts, self._owners, strict=True)
                    if owner == j - 1), sp.Integer(0))

    def _check_positions(self, where, **indices):
        for name, p in indices.items():
            if isinstance(p, bool) or not isinstance(p, (int, np.integer)) or not 1 <= p <= self.n:
                raise LedlibError(f"{where}: index {name}={p!r} is out of range 1..{self.n} "
                                  f"(positions of joints {self.robot.joint_numbers})")

    @property
    def torque(self):
        """T = D q̈ + h + C, paper eq 4, as a sympy Matrix (n, 1) in q, q̇, q̈, N·m.

        Examples
        --------
        >>> from ledlib import paper_arm
        >>> cf = closed_form(paper_arm(masses=(1, 1, 1, 1), lengths=(1, 1, 1, 1)))
        >>> cf.torque.shape
        (4, 1)
        """
        return self.D * sp.Matrix(self.qdd) + self.h + self.C

    def numeric(self):
        """Vectorised numpy functions of the closed forms (:class:`NumericClosedForm`).

        Examples
        --------
        >>> from ledlib import paper_arm
        >>> f = closed_form(paper_arm(masses=(1, 1, 1, 1), lengths=(1, 1, 1, 1))).numeric()
        >>> f.gravity_terms([0, 0, 0, 0]).round(3).tolist()   # N·m
        [0.0, 44.145, 19.62, 4.905]
        """
        return NumericClosedForm(self)

    def __repr__(self):
        return f"ClosedForm(n={self.n}, joints={self.robot.joint_numbers}, parameters={self.parameters})"


def _rotation(theta, alpha):
    ct, st, ca, sa = sp.cos(theta), sp.sin(theta), sp.cos(alpha), sp.sin(alpha)
    return sp.Matrix([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0, sa, ca]])


def _robot_symbols(robot):
    """Every free symbol in the robot's parameters and gravity."""
    values = list(robot.gravity)
    for link in robot.links:
        values += [link.a, link.alpha, link.d, link.theta, link.mass, *list(link.com),
                   *np.asarray(link.inertia.tolist(), dtype=object).ravel()]
    return set().union(*(x.free_symbols for x in values if isinstance(x, sp.Basic)))


def _joint_symbols(robot):
    names = robot.joint_numbers
    q = tuple(sp.Symbol(f"q{j}", real=True) for j in names)
    qd = tuple(sp.Symbol(f"qd{j}", real=True) for j in names)
    qdd = tuple(sp.Symbol(f"qdd{j}", real=True) for j in names)
    return q, qd, qdd


def closed_form(robot):
    """Derive D(q), h(q, q̇) and C(q) of ``robot`` in closed form.

    Parameters
    ----------
    robot : Manipulator
        Any open chain; parameters may be numbers or sympy expressions, gravity too
        (``paper_arm(gravity=sp.Symbol("g", positive=True))``). Floats are made exact first
        (:func:`exact`). A locked model (``robot.lock(2, at=...)``) works the same way.

    Returns
    -------
    ClosedForm
        ``.D`` (n, n), ``.h`` (n, 1), ``.C`` (n, 1) as sympy Matrices, ``.christoffel(i, k, m)``,
        ``.numeric()``; indices are positions 1..n of the moving joints.

    Notes
    -----
    Method in the module docstring. For the paper's arm with symbolic masses, lengths and g the
    whole derivation takes a few seconds (``ClosedForm.seconds``).

    Examples
    --------
    The paper's arm, fully symbolic; D_11 comes out as a sum of squared horizontal reaches:

    >>> from ledlib import paper_arm
    >>> m, l = sp.symbols("m1:5", positive=True), sp.symbols("l1:5", positive=True)
    >>> g = sp.Symbol("g", positive=True)
    >>> cf = closed_form(paper_arm(masses=m, lengths=l, gravity=g))
    >>> cf.q, cf.C[3]
    ((q1, q2, q3, q4), g*l4*m4*cos(q2 + q3 + q4)/2)
    >>> cf.D[3, 3], cf.D[2, 3]
    (l4**2*m4/3, l4*m4*(l3*cos(q4)/2 + l4/3))
    """
    start = time.perf_counter()
    q, qd, qdd = _joint_symbols(robot)
    clash = {s.name for s in q + qd + qdd} & {s.name for s in _robot_symbols(robot)}
    if clash:
        raise LedlibError(f"closed_form: parameter symbols {sorted(clash)} clash with the joint symbols")
    n = len(q)
    gravity = _vec(*(exact(x) for x in robot.gravity))
    omega = [sp.zeros(3, 1) for _ in range(n)]  # Jacobian columns of the current frame, in it
    vel = [sp.zeros(3, 1) for _ in range(n)]
    g_here, height = gravity, sp.Integer(0)    # gravity in the current frame; G·p of its origin
    link_D, V_parts, owners = [], [], []
    p = -1  # position of the last moving joint
    for link in robot.links:
        a, d = exact(link.a), exact(link.d)
        alpha, theta = exact(link.alpha, angle=True), exact(link.theta, angle=True)
        if link.joint == "revolute":
            p += 1
            theta = theta + q[p]
        elif link.joint == "prismatic":
            p += 1
            d = d + q[p]
        R = _rotation(theta, alpha)
        t = _vec(a * sp.cos(theta), a * sp.sin(theta), d)
        Rt = R.T
        for k in range(p + 1 if link.joint == "fixed" else p):
            if omega[k].is_zero_matrix and vel[k].is_zero_matrix:
                continue
            vel[k] = (Rt * (vel[k] + _cross(omega[k], t))).applyfunc(_pythagoras)
            omega[k] = (Rt * omega[k]).applyfunc(_pythagoras)
        z = _vec(0, 0, 1)
        if link.joint == "revolute":
            omega[p] = (Rt * z).applyfunc(_pythagoras)
            vel[p] = (Rt * _cross(z, t)).applyfunc(_pythagoras)
        elif link.joint == "prismatic":
            vel[p] = (Rt * z).applyfunc(_pythagoras)
        height = _pythagoras(height + _dot(g_here, t))
        g_here = (Rt * g_here).applyfunc(_pythagoras)
        # this link as a body: mass, centre of mass and inertia about it, in its frame
        mass = exact(link.mass)
        com = _vec(*(exact(x) for x in list(link.com)))
        inertia = sp.Matrix(3, 3, [exact(x) for x in np.asarray(link.inertia.tolist(), dtype=object).ravel()])
        if (mass == 0 and inertia.is_zero_matrix) or p < 0:
            continue  # no body, or a fixed link before the first joint (part of the base)
        owners.append(p)
        V_parts.append(_shortest(-mass * (height + _dot(g_here, com))))
        vc = [(vel[k] + _cross(omega[k], com)).applyfunc(_pythagoras) for k in range(p + 1)]
        shares = {}
        for i in range(p + 1):
            for k in range(i, p + 1):
                share = mass * _dot(vc[i], vc[k]) + (omega[i].T * inertia * omega[k])[0]
                share = _shortest(share)
                if share != 0:
                    shares[i, k] = share
        link_D.append(shares)
    D = sp.zeros(n, n)
    for i in range(n):
        for k in range(i, n):
            D[i, k] = D[k, i] = sum((s.get((i, k), 0) for s in link_D), sp.Integer(0))
    C = sp.Matrix([sum((_shortest(sp.diff(v, q[i])) for v in V_parts), sp.Integer(0)) for i in range(n)])
    return ClosedForm(robot, q, qd, qdd, D, link_D, C, V_parts, owners, time.perf_counter() - start)


# -- numeric code ------------------------------------------------------------------------------
def _compile(name, outputs, arrays, parameters):
    """Python source for ``name(*arrays, params) -> list of outputs`` via cse, and the function."""
    printer = NumPyPrinter({"fully_qualified_modules": True, "allow_unknown_functions": False})
    inputs = {}
    lines = [f"def {name}({', '.join(f'a{k}' for k in range(len(arrays)))}, p):"]
    for k, symbols in enumerate(arrays):
        for j, s in enumerate(symbols):
            inputs[s] = sp.Symbol(f"a{k}_{j}")
            lines.append(f"    a{k}_{j} = a{k}[..., {j}]")
    for j, s in enumerate(parameters):
        inputs[s] = sp.Symbol(f"p_{j}")
        lines.append(f"    p_{j} = p[{j}]")
    outputs = [sp.sympify(e).xreplace(inputs) for e in outputs]
    temps, reduced = sp.cse(outputs, symbols=sp.numbered_symbols("x"), optimizations="basic")
    for t, e in temps:
        lines.append(f"    {t} = {printer.doprint(e)}")
    lines.append(f"    return [{', '.join(printer.doprint(e) for e in reduced)}]")
    source = "\n".join(lines)
    namespace = {"numpy": np}
    exec(compile(source, f"<ledlib.symbolic {name}>", "exec"), namespace)  # our own generated code
    return namespace[name], source


class NumericClosedForm:
    """Vectorised numpy evaluation of a :class:`ClosedForm` (built by :meth:`ClosedForm.numeric`).

    Every method takes joint arrays of shape (n,) or (N, n) — rad, rad/s, rad/s² (m, m/s, m/s²
    for prismatic joints), columns in the order of ``cf.q``; q, q̇ and q̈ must have the same
    shape — and the parameters as keyword arguments named like their symbols (``m1=4.0,
    l2=0.4, g=9.81``; kg, m, m/s², rad). The code is generated once per method, on first use.

    Samples. Each parameter is a number (or shape (1,)): one value for every sample; or an
    array of shape (N,): one value per sample. With joint arrays (N, n) the N must match; with
    joint arrays (n,) the parameter arrays set N (they must agree), the one configuration is
    used for every sample and the result has N rows — a sweep over a parameter at one
    configuration (as in numpy, any array parameter, even of shape (1,), gives a result with
    sample rows). Any other shape raises :class:`~ledlib.errors.LedlibError` naming the
    parameter, its shape and the allowed shapes.

    Attributes
    ----------
    parameters : tuple of str
        The keyword arguments the methods take (each needs those its coefficients contain;
        the others are accepted and ignored).
    n : int
        Number of moving joints.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> m, l = sp.symbols("m1:5", positive=True), sp.symbols("l1:5", positive=True)
    >>> f = closed_form(paper_arm(masses=m, lengths=l)).numeric()
    >>> f.parameters
    ('l1', 'l2', 'l3', 'l4', 'm1', 'm2', 'm3', 'm4')
    >>> values = dict(l1=0.5, l2=0.4, l3=0.35, l4=0.15, m1=5.0, m2=4.0, m3=3.0, m4=1.5)
    >>> f.inverse_dynamics(np.zeros((5, 4)), np.zeros((5, 4)), np.zeros((5, 4)), **values).shape
    (5, 4)

    A sweep of the last link's mass (kg) at one configuration: one row per value.

    >>> f.inertia_matrix(np.zeros(4), **(values | {"m4": np.array([1.0, 2.0, 3.0])}))[:, 3, 3].round(4).tolist()
    [0.0075, 0.015, 0.0225]
    """

    def __init__(self, cf):
        self.cf = cf
        self.n = cf.n
        self.parameters = tuple(s.name for s in cf.parameters)
        self._functions = {}
        self.sources = {}

    def _outputs(self, kind):
        cf, n = self.cf, self.n
        if kind == "inverse_dynamics":
            return list(cf.torque), (cf.q, cf.qd, cf.qdd)
        if kind == "inertia_matrix":
            return [cf.D[i, k] for i in range(n) for k in range(i, n)], (cf.q,)
        if kind == "velocity_terms":
            return list(cf.h), (cf.q, cf.qd)
        return list(cf.C), (cf.q,)

    def _function(self, kind):
        """The generated function of one method and the parameter names it needs."""
        if kind not in self._functions:
            outputs, arrays = self._outputs(kind)
            inputs = set().union(*arrays)
            used = set().union(*(sp.sympify(e).free_symbols for e in outputs)) - inputs
            used = sorted(used, key=lambda s: s.name)
            function, self.sources[kind] = _compile(kind, outputs, arrays, used)
            self._functions[kind] = function, tuple(s.name for s in used)
        return self._functions[kind]

    def _arrays(self, arrays, names):
        out = []
        for x, name in zip(arrays, names, strict=True):
            try:
                a = np.asarray(x, dtype=float)
            except (TypeError, ValueError):
                raise LedlibError(f"{name} is not an array of numbers: {x!r}") from None
            if a.ndim not in (1, 2) or a.shape[-1] != self.n:
                raise LedlibError(f"{name} has shape {a.shape}: expected ({self.n},) or (N, {self.n}) "
                                  f"for a model with {self.n} moving joints")
            out.append(a)
        shapes = {a.shape for a in out}
        if len(shapes) > 1:
            given = ", ".join(f"{name} {a.shape}" for a, name in zip(out, names, strict=True))
            raise LedlibError(f"mismatched shapes: {given}; all must be (n,) or the same (N, n)")
        return out

    def _parameters(self, kind, needed, values, batch):
        """The needed parameter values as float arrays of shape () or (N,), and the sample shape.

        ``batch`` is the joint arrays' sample shape: () for q (n,), (N,) for q (N, n). A parameter
        may be a number, shape (1,) (one value for every sample) or shape (N,) (one per sample);
        with q (n,), array parameters set N themselves and must agree on it.
        """
        missing = [p for p in needed if p not in values]
        unknown = sorted(set(values) - set(self.parameters))
        if missing or unknown:
            raise LedlibError(f"{kind}: parameters missing {missing}, unknown {unknown}; this model takes "
                              f"{list(self.parameters)}")
        arrays = {}
        for p in values:
            try:
                arrays[p] = np.asarray(values[p], dtype=float)
            except (TypeError, ValueError):
                raise LedlibError(f"{kind}: parameter {p}={values[p]!r} is not a number") from None
        if batch:
            N, source = batch[0], f"q has {batch[0]} samples"
        else:
            lengths = {p: a.shape[0] for p, a in arrays.items() if a.ndim == 1 and a.shape[0] != 1}
            N = max(lengths.values(), default=1)
            first = min((p for p, n in lengths.items() if n == N), default=None)
            source = (f"parameter {first} has {N} values, q of shape ({self.n},) is used for each" if first
                      else f"q of shape ({self.n},) is one configuration")
        for p, a in arrays.items():
            if a.shape not in ((), (1,), (N,)):
                per_sample = f" or ({N},) (one per sample: {source})" if N != 1 else f" ({source})"
                raise LedlibError(f"{kind}: parameter {p} has shape {a.shape}; allowed: () or (1,) (one value "
                                  f"for all samples){per_sample}")
        # numpy's rule: any parameter of shape (N,) or (1,) makes the result (N, ...), also for q (n,)
        shape = batch or ((N,) if any(a.ndim == 1 for a in arrays.values()) else ())
        return [arrays[p].reshape(()) if arrays[p].shape == (1,) else arrays[p] for p in needed], shape

    def _evaluate(self, kind, arrays, names, values, width):
        arrays = self._arrays(arrays, names)
        function, needed = self._function(kind)
        params, shape = self._parameters(kind, needed, values, arrays[0].shape[:-1])
        out = np.empty((*shape, width))
        if not shape:
            for k, column in enumerate(function(*arrays, params)):
                out[k] = column
            return out
        arrays = [np.broadcast_to(x, (*shape, self.n)) for x in arrays]  # q (n,): the same q for every sample
        for start in range(0, shape[0], BLOCK):
            part = slice(start, start + BLOCK)
            p = [v[part] if v.ndim else v for v in params]
            for k, column in enumerate(function(*(x[part] for x in arrays), p)):
                out[part, k] = column
        return out

    def inverse_dynamics(self, q, qd, qdd, **parameters):
        """T = D q̈ + h + C, paper eq 4: (n,) or (N, n), N·m (N for prismatic joints).

        Parameters
        ----------
        q, qd, qdd : array_like, (n,) or (N, n)
            Joint values, rates and accelerations, rad, rad/s, rad/s²; all the same shape.
        **parameters : float or array_like, () or (N,)
            The model's parameters by symbol name (see the class docstring for samples).

        Returns
        -------
        numpy.ndarray, (n,) or (N, n)
            (N, n) also for q (n,) with parameter arrays of N values.

        Examples
        --------
        >>> from ledlib import paper_arm
        >>> robot = paper_arm()
        >>> f = closed_form(robot).numeric()
        >>> q, qd, qdd = [0.1, 0.2, 0.3, 0.4], [1, -1, 0.5, 2], [0.3, 0.1, -2, 1]
        >>> bool(np.allclose(f.inverse_dynamics(q, qd, qdd), robot.inverse_dynamics(q, qd, qdd)))
        True
        """
        return self._evaluate("inverse_dynamics", (q, qd, qdd), ("q", "qd", "qdd"), parameters, self.n)

    def inertia_matrix(self, q, **parameters):
        """D(q), paper eqs 4 and 15: (n, n) or (N, n, n), kg·m² (revolute).

        (N, n, n) also for q (n,) with parameter arrays of N values (class docstring).

        Examples
        --------
        >>> from ledlib import paper_arm
        >>> f = closed_form(paper_arm(masses=(1, 1, 1, 1), lengths=(1, 1, 1, 1))).numeric()
        >>> f.inertia_matrix([0, 0, 0, 0])[3].round(4).tolist()
        [0.0, 1.3333, 0.8333, 0.3333]
        """
        n = self.n
        upper = self._evaluate("inertia_matrix", (q,), ("q",), parameters, n * (n + 1) // 2)
        D = np.empty((*upper.shape[:-1], n, n))
        i, k = np.triu_indices(n)
        D[..., i, k] = upper
        D[..., k, i] = upper
        return D

    def velocity_terms(self, q, qd, **parameters):
        """h(q, q̇), paper eq 3 (Coriolis and centrifugal): (n,) or (N, n), N·m.

        (N, n) also for q (n,) with parameter arrays of N values (class docstring).

        Examples
        --------
        >>> from ledlib import paper_arm
        >>> f = closed_form(paper_arm(masses=(1, 1, 1, 1), lengths=(1, 1, 1, 1))).numeric()
        >>> (f.velocity_terms([0, 0, 0.5, 0], [0, 1, 0, 0]).round(4) + 0.0).tolist()   # q̇2 = 1 rad/s
        [0.0, 0.0, 0.9589, 0.2397]
        """
        return self._evaluate("velocity_terms", (q, qd), ("q", "qd"), parameters, self.n)

    def gravity_terms(self, q, **parameters):
        """C(q), paper eqs 11–14 — the **gravity** vector: (n,) or (N, n), N·m.

        (N, n) also for q (n,) with parameter arrays of N values (class docstring).

        Examples
        --------
        >>> from ledlib import paper_arm
        >>> m, l = sp.symbols("m1:5", positive=True), sp.symbols("l1:5", positive=True)
        >>> f = closed_form(paper_arm(masses=m, lengths=l, gravity=sp.Symbol("g"))).numeric()
        >>> float(f.gravity_terms(np.zeros(4), m2=2.0, m3=0.0, m4=0.0, l2=1.0, l3=1.0, l4=1.0, g=9.81)[1])
        9.81
        >>> f.gravity_terms(np.zeros(4), m2=2.0, m3=0.0, m4=np.array([1.0, 2.0]), l2=1.0, l3=1.0, l4=1.0,
        ...                 g=9.81)[:, 3].round(3).tolist()   # N·m at joint 4, for m4 = 1 and 2 kg
        [4.905, 9.81]
        """
        return self._evaluate("gravity_terms", (q,), ("q",), parameters, self.n)


# -- reading -----------------------------------------------------------------------------------
def paper_notation(expr, labels=None):
    """Replace cos/sin of joint-angle sums by the paper's symbols c_23, s_234 (for display only).

    Parameters
    ----------
    expr : sympy expression or Matrix
    labels : dict, optional
        Symbol → label text. Default: ``q<j>`` → ``"<j>"``, e.g. ``cos(q2 + q3)`` → ``c_{23}``;
        a lock angle ``q<j>_0`` → ``"<j>^{0}"``; other symbols keep their names.

    Returns
    -------
    sympy expression or Matrix
        With new Symbols named ``c_{23}``, ``s_{4}``; not for computing.

    Examples
    --------
    >>> q2, q3 = sp.symbols("q2 q3", real=True)
    >>> paper_notation(sp.cos(q2 + q3) ** 2 + sp.sin(q2))
    c_{23}**2 + s_{2}
    """
    labels = dict(labels or {})

    def label(s):
        if s in labels:
            return labels[s]
        name = s.name
        if name.startswith("q") and name[1:].isdigit():
            return name[1:]
        if name.startswith("q") and name.endswith("_0") and name[1:-2].isdigit():
            return name[1:-2] + "^{0}"  # a locked joint's angle q2_0 → 2⁰
        return name

    def symbol(f):
        arg = f.args[0]
        terms = sorted(arg.as_ordered_terms(), key=lambda t: sorted(x.name for x in t.free_symbols))
        text = ""
        for t in terms:
            coeff, rest = t.as_coeff_Mul()
            if not rest.is_Symbol or abs(coeff) != 1:
                return None
            text += ("-" if coeff < 0 else "") + label(rest)
        return sp.Symbol(("c" if isinstance(f, sp.cos) else "s") + "_{" + text + "}")

    mapping = {}
    for f in (expr.atoms(sp.sin, sp.cos)):
        s = symbol(f)
        if s is not None:
            mapping[f] = s
    return expr.xreplace(mapping)


@functools.cache
def paper_arm_numeric():
    """The compiled numeric closed form of the paper's arm, symbolic in m_i, l_i and g (cached).

    For ``python -m ledlib bench``: the returned :class:`NumericClosedForm` takes keyword
    parameters ``g`` (m/s²), ``l1..l4`` (m) and ``m1..m4`` (kg); l1 and m1 may be left out, as
    they do not enter the dynamics (link 1 is a rod on the vertical axis of joint 1).

    Examples
    --------
    >>> f = paper_arm_numeric()
    >>> f.parameters
    ('g', 'l1', 'l2', 'l3', 'l4', 'm1', 'm2', 'm3', 'm4')
    >>> T = f.inverse_dynamics(np.zeros(4), np.zeros(4), np.zeros(4),
    ...                        g=9.81, l2=0.4, l3=0.35, l4=0.15, m2=4.0, m3=3.0, m4=1.5)
    >>> T.round(3).tolist()   # N·m, arm stretched out horizontally
    [0.0, 36.91, 11.404, 1.104]
    """
    from .paper import paper_arm
    masses = sp.symbols("m1:5", positive=True)
    lengths = sp.symbols("l1:5", positive=True)
    g = sp.Symbol("g", positive=True)
    return closed_form(paper_arm(masses=masses, lengths=lengths, gravity=g)).numeric()
