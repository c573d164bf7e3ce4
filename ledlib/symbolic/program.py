"""A closed form as a straight-line program: every intermediate quantity named once.

The unsimplified derivation (``closed_form(robot, simplify=False)``) builds its quantities —
cos/sin of the joint angles, the Jacobian entries of every frame, each link's share of D_ik, its
Newton–Euler force and moment (:func:`newton_euler_shares`) — as small expressions in earlier
*intermediates* (:meth:`Program.define`), never expanding a product. Derivatives are taken
through the program in forward mode: the derivative of each intermediate is itself one, built
from the derivatives of the intermediates it uses — along time for the velocity terms
(:meth:`Program.rate`, one pass), by one joint for a Christoffel symbol on request
(:meth:`Program.diff`). A general six-joint arm is a program of a few hundred lines of a few
operations each, derived in seconds, and its numeric code (:mod:`ledlib.symbolic.codegen`) is
the program printed line by line: the program *is* the elimination of common subexpressions,
none has to be searched for.

The closed forms in the joint symbols are the program's outputs with the intermediates
substituted back (:meth:`Program.expand`); exact, as the program is, for symbolic parameters.
"""

import sympy as sp

from .vectors import cross, dot, matvec, vec


class Program:
    """Named intermediates x_k = expr_k (in joint symbols, parameters and earlier intermediates).

    Parameters
    ----------
    q, qd : sequence of sympy.Symbol, (n,)
        The joint symbols and their rates; the program tracks which joints each intermediate
        depends on.

    Examples
    --------
    >>> q1, q2, qd1, qd2, m = sp.symbols("q1 q2 qd1 qd2 m", real=True)
    >>> p = Program((q1, q2), (qd1, qd2))
    >>> c = p.define(sp.cos(q1 + q2))
    >>> x = p.define(m * c**2 + q2)
    >>> p.expand(p.diff(x, 1))
    -2*m*sin(q1 + q2)*cos(q1 + q2) + 1
    >>> len(p.lines([p.diff(x, 1)]))   # cos, sin and the derivative of x
    3
    """

    def __init__(self, q, qd):
        self.q, self.qd = tuple(q), tuple(qd)
        self._position = {s: p for p, s in enumerate(self.q)}
        self._expr = {}      # intermediate → its expression
        self._deps = {}      # intermediate → frozenset of joint positions it depends on
        self._order = []     # intermediates in the order they were defined
        self._named = {}     # expression → intermediate (each expression is named once)
        self._derivative = {}
        self._expanded = {}

    def deps(self, expr):
        """The joint positions (0-based) an expression depends on, through intermediates too."""
        found = set()
        for s in expr.free_symbols:
            if s in self._deps:
                found |= self._deps[s]
            elif s in self._position:
                found.add(self._position[s])
        return frozenset(found)

    def define(self, expr):
        """The intermediate that names ``expr`` (numbers, symbols and their negatives stay as they are).

        Returns
        -------
        sympy expression
            A new or earlier intermediate x_k, ``−x_k``, or ``expr`` itself if it is that small.
        """
        expr = sp.sympify(expr)
        if expr.is_Atom or (expr.is_Mul and len(expr.args) == 2 and expr.args[0] == -1 and expr.args[1].is_Atom):
            return expr
        sign = -1 if expr.as_coeff_Mul()[0].is_negative else 1  # c·x and −c·x share one intermediate
        expr = sign * expr
        if expr not in self._named:
            x = sp.Dummy(f"x{len(self._order)}")
            self._expr[x], self._deps[x], self._named[expr] = expr, self.deps(expr), x
            self._order.append(x)
        return sign * self._named[expr]

    def diff(self, expr, m):
        """∂expr/∂q_m (m a 0-based position) through the program, forward mode, as an intermediate."""
        return self.define(self._forward(sp.sympify(expr), m))

    def rate(self, expr):
        """d expr/dt = Σ_m ∂expr/∂q_m q̇_m through the program, forward mode, as an intermediate."""
        return self.define(self._forward(sp.sympify(expr), "rate"))

    def _forward(self, e, key):
        """The derivative of ``e`` along ``key`` (a position m, or ``"rate"``), not yet named."""
        deps = self.deps(e)
        if not deps or (key != "rate" and key not in deps):
            return sp.Integer(0)
        if e in self._expr:
            if (e, key) not in self._derivative:
                self._derivative[e, key] = self.define(self._forward(self._expr[e], key))
            return self._derivative[e, key]
        if e in self._position:
            p = self._position[e]
            return self.qd[p] if key == "rate" else sp.Integer(int(p == key))
        if e.is_Add:
            return sp.Add(*(self._forward(a, key) for a in e.args))
        if e.is_Mul:
            terms = []
            for k, a in enumerate(e.args):
                da = self._forward(a, key)
                if da != 0:
                    terms.append(sp.Mul(*e.args[:k], da, *e.args[k + 1:]))
            return sp.Add(*terms)
        if e.is_Pow and not self.deps(e.exp):
            return e.exp * e.base ** (e.exp - 1) * self._forward(e.base, key)
        (u,) = e.args  # what is left depends on q through one argument: cos, sin of a joint angle
        return self.define(e.fdiff()) * self._forward(u, key)

    def _needed(self, exprs):
        """The intermediates ``exprs`` use, directly or not, in the order of definition."""
        stack = [s for e in exprs for s in sp.sympify(e).free_symbols if s in self._expr]
        seen = set()
        while stack:
            s = stack.pop()
            if s not in seen:
                seen.add(s)
                stack.extend(t for t in self._expr[s].free_symbols if t in self._expr and t not in seen)
        index = {s: k for k, s in enumerate(self._order)}
        return sorted(seen, key=index.__getitem__)

    def lines(self, exprs):
        """The (intermediate, expression) pairs that ``exprs`` need, each after those it uses."""
        return [(s, self._expr[s]) for s in self._needed(exprs)]

    def expand(self, expr):
        """``expr`` with every intermediate substituted back: a sympy expression in the joint symbols."""
        expr = sp.sympify(expr)
        for s in self._needed([expr]):
            if s not in self._expanded:
                self._expanded[s] = self._expr[s].xreplace(
                    {t: self._expanded[t] for t in self._expr[s].free_symbols if t in self._expr})
        return expr.xreplace({s: self._expanded[s] for s in expr.free_symbols if s in self._expr})


def newton_euler_shares(program, mass, inertia, vc, omega, g):
    """One body's shares of h_i and C_i from its Jacobians in its own frame, as intermediates.

    With v = Σ_k vc_k q̇_k and ω = Σ_k ω_k q̇_k the velocity of its centre of mass and its angular
    velocity (frame components), its Newton–Euler force and moment at q̈ = 0 without gravity
    are ``F = m (v̇ + ω × v)`` and ``N = I ω̇ + ω × I ω`` (v̇, ω̇ the rates of the frame components,
    :meth:`Program.rate`). Joint i receives their work per unit q̇_i, ``h_i = vc_i·F + ω_i·N``,
    and the gravity share ``C_i = −m g·vc_i`` (g in this frame, m/s²).

    Parameters
    ----------
    program : Program
    mass : sympy expression
        kg.
    inertia : sympy.Matrix, (3, 3)
        About the centre of mass, frame axes, kg·m².
    vc, omega : list of sympy.Matrix (3, 1), one per joint up to this body's
        Jacobian columns of the centre of mass's velocity (m/s per unit rate) and of the
        angular velocity (rad/s per unit rate), frame components.
    g : sympy.Matrix, (3, 1)
        Gravity in this frame, m/s².

    Returns
    -------
    list of (sympy expression, sympy expression)
        (h_i, C_i) for each joint position i up to this body's, N·m (N for prismatic joints).

    Examples
    --------
    A point mass m on a rod of length l about a vertical axis z, gravity along −z: no torque.

    >>> q1, qd1, m, l = sp.symbols("q1 qd1 m l", real=True)
    >>> p = Program((q1,), (qd1,))
    >>> newton_euler_shares(p, m, sp.zeros(3), [vec(0, l, 0)], [vec(0, 0, 1)], vec(0, 0, -9.81))
    [(0, 0)]
    """
    qd, define = program.qd, program.define
    v = vec(*(define(sp.Add(*(vc[k][r] * qd[k] for k in range(len(vc))))) for r in range(3)))
    w = vec(*(define(sp.Add(*(omega[k][r] * qd[k] for k in range(len(vc))))) for r in range(3)))
    force = (mass * (v.applyfunc(program.rate) + cross(w, v))).applyfunc(define)
    moment = (matvec(inertia, w.applyfunc(program.rate)) + cross(w, matvec(inertia, w).applyfunc(define)))
    moment = moment.applyfunc(define)
    return [(define(dot(vc[i], force) + dot(omega[i], moment)), -define(mass * dot(g, vc[i])))
            for i in range(len(vc))]
