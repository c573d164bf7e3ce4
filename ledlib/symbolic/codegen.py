"""Fast numpy code generated from a closed form: :class:`NumericClosedForm`.

A simplified closed form has its common subexpressions eliminated once (sympy's cse); an
unsimplified one (``simplify=False``) already is a straight-line program of named intermediates
(:mod:`ledlib.symbolic.program`) and is printed line by line. The code is evaluated on blocks
of samples that stay in cache.
"""


import functools
import math
import re

import numpy as np
import sympy as sp
from sympy.printing.numpy import NumPyPrinter

from ..errors import LedlibError
from ..validate import joint_arrays, real_array

#: Samples per block in the generated numpy code: temporaries of this size stay in cache.
BLOCK = 4096


@functools.cache
def _upper_indices(n):
    """``numpy.triu_indices(n)``, made once per n (it takes longer than evaluating D for one sample)."""
    return np.triu_indices(n)


@functools.cache
def _square_order(n):
    """For each entry of an n × n symmetric matrix, row by row, its index in the upper triangle's list."""
    i, k = _upper_indices(n)
    index = {}
    for position, (row, column) in enumerate(zip(i.tolist(), k.tolist(), strict=True)):
        index[row, column] = index[column, row] = position
    return tuple(index[row, column] for row in range(n) for column in range(n))


class _Printer(NumPyPrinter):
    """numpy code with the symbols printed by the given names (no substitution needed).

    Sums, products, integer powers, numbers and cos/sin — all a closed form is made of — are
    printed directly; anything else by sympy's NumPyPrinter.
    """

    def __init__(self, names):
        super().__init__({"fully_qualified_modules": True, "allow_unknown_functions": False, "order": "none"})
        self.names = names

    def code(self, e):
        if e in self.names:
            return self.names[e]
        if e.is_Integer:
            return str(int(e))
        if e.is_Rational:
            return f"({e.p}/{e.q})"
        if e.is_Float:
            return repr(float(e))
        if e.is_Add:
            return "(" + " + ".join(self.code(a) for a in e.args) + ")"
        if e.is_Mul:
            return "*".join(self.code(a) for a in e.args)
        if e.is_Pow and e.exp.is_Integer and e.exp > 0:
            base = self.code(e.base) if e.base.is_Symbol else f"({self.code(e.base)})"
            return f"{base}**{int(e.exp)}"
        if isinstance(e, (sp.cos, sp.sin)):
            return f"numpy.{type(e).__name__}({self.code(e.args[0])})"
        return f"({self.doprint(e)})"

    def _print_Symbol(self, expr):
        return self.names.get(expr) or super()._print_Symbol(expr)

    def _print_Dummy(self, expr):
        return self.names.get(expr) or super()._print_Dummy(expr)


def _compile(name, outputs, arrays, parameters, program=None):
    """Python source for ``name(*arrays, params) -> list of outputs``, the function, and its one-sample twin.

    With a :class:`~ledlib.symbolic.program.Program` the outputs are in its intermediates and the
    code is the program's lines they need; without one, common subexpressions are found by cse.
    The twin runs the same lines on Python floats with :mod:`math` (for one sample numpy's
    per-call cost is most of the time: ~0.5 µs an operation, against ~0.05 µs); it takes each
    array as a sequence of floats, and is None when the code calls a function :mod:`math` lacks.
    """
    names = {}
    head = f"({', '.join(f'a{k}' for k in range(len(arrays)))}, p):"
    unpack, columns = [], []
    for k, symbols in enumerate(arrays):
        for j, s in enumerate(symbols):
            names[s] = f"a{k}_{j}"
            columns.append(f"    a{k}_{j} = a{k}[..., {j}]")
        unpack.append(f"    {', '.join(names[s] for s in symbols)}, = a{k}")
    params = [f"    p_{j} = p[{j}]" for j in range(len(parameters))]
    names.update((s, f"p_{j}") for j, s in enumerate(parameters))
    if program is None:
        temps, outputs = sp.cse(outputs, symbols=sp.numbered_symbols("x", cls=sp.Dummy), optimizations="basic")
    else:
        temps = program.lines(outputs)
    names.update((t, f"x{k}") for k, (t, _) in enumerate(temps))
    printer = _Printer(names)
    body = [f"    {names[t]} = {printer.code(e)}" for t, e in temps]
    body.append(f"    return [{', '.join(printer.code(sp.sympify(e)) for e in outputs)}]")
    source = "\n".join([f"def {name}{head}", *columns, *params, *body])
    namespace = {"numpy": np}
    exec(compile(source, f"<ledlib.symbolic {name}>", "exec"), namespace)  # our own generated code
    calls = set(re.findall(r"numpy\.(\w+)", "\n".join(body)))
    if not calls <= set(dir(math)):
        return namespace[name], source, None
    scalar = {"numpy": math}  # numpy.cos(x) in the lines is math.cos(x) here
    exec(compile("\n".join([f"def {name}_one{head}", *unpack, *params, *body]), f"<ledlib.symbolic {name}_one>",
                 "exec"), scalar)
    return namespace[name], source, scalar[f"{name}_one"]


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
    >>> from ledlib.symbolic import closed_form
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
        D, h, C = (cf._raw[name] for name in "DhC")  # in the program's intermediates, if it has one
        if kind == "inverse_dynamics":
            return list(D * sp.Matrix(cf.qdd) + h + C), (cf.q, cf.qd, cf.qdd)
        if kind == "inertia_matrix":
            return [D[i, k] for i in range(n) for k in range(i, n)], (cf.q,)
        if kind == "velocity_terms":
            return list(h), (cf.q, cf.qd)
        return list(C), (cf.q,)

    def _function(self, kind):
        """The generated function of one method and the parameter names it needs."""
        if kind not in self._functions:
            outputs, arrays = self._outputs(kind)
            program = self.cf._program
            steps = program.lines(outputs) if program else []
            inputs = set().union(*arrays, (s for s, _ in steps))
            used = set().union(*(sp.sympify(e).free_symbols for e in [*outputs, *(e for _, e in steps)])) - inputs
            used = sorted(used, key=lambda s: s.name)
            function, self.sources[kind], one = _compile(kind, outputs, arrays, used, program)
            self._functions[kind] = function, tuple(s.name for s in used), one
        return self._functions[kind]

    def _arrays(self, arrays, names):
        """The joint arrays checked as everywhere (:func:`ledlib.validate.joint_arrays`), (n,) kept (n,)."""
        checked, single = joint_arrays(arrays, names, self.n,
                                       columns=[f"joint {s.name[1:]}" if s.name[1:].isdigit() else s.name
                                                for s in self.cf.q])
        return [a[0] for a in checked] if single else checked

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
        arrays = {p: real_array(values[p], f"parameter {p}", kind) for p in values}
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
        return self._run(kind, self._arrays(arrays, names), values, width)

    def _run(self, kind, arrays, values, width):
        """One method's generated code on checked joint arrays (:meth:`_arrays`): (width,) or (N, width)."""
        function, needed, one = self._function(kind)
        params, shape = self._parameters(kind, needed, values, arrays[0].shape[:-1])
        if one is not None and shape in ((), (1,)) and all(p.size == 1 for p in params):
            floats = [x.reshape(-1).tolist() for x in arrays]  # one sample: Python floats and math
            try:
                return np.array(one(*floats, [float(p) for p in params]), dtype=float).reshape(*shape, width)
            except (OverflowError, ValueError):  # float overflow or cos(inf): numpy's inf and nan, below
                pass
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
        >>> from ledlib.symbolic import closed_form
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
        >>> from ledlib.symbolic import closed_form
        >>> from ledlib import paper_arm
        >>> f = closed_form(paper_arm(masses=(1, 1, 1, 1), lengths=(1, 1, 1, 1))).numeric()
        >>> f.inertia_matrix([0, 0, 0, 0])[3].round(4).tolist()
        [0.0, 1.3333, 0.8333, 0.3333]
        """
        return self._square(self._evaluate("inertia_matrix", (q,), ("q",), parameters, self.n * (self.n + 1) // 2))

    def _square(self, upper):
        """D (..., n, n) from its upper triangle (..., n (n + 1) / 2), row by row."""
        n = self.n
        D = np.empty((*upper.shape[:-1], n, n))
        i, k = _upper_indices(n)
        D[..., i, k] = upper
        D[..., k, i] = upper
        return D

    def coefficients(self, q, qd, **parameters):
        """D(q), h(q, q̇) and C(q) at once, the joint arrays checked once (a simulation step needs all three).

        Returns
        -------
        D : numpy.ndarray, (n, n) or (N, n, n)
            kg·m².
        h, C : numpy.ndarray, (n,) or (N, n)
            N·m.

        Examples
        --------
        >>> from ledlib.symbolic import closed_form
        >>> from ledlib import paper_arm
        >>> f = closed_form(paper_arm()).numeric()
        >>> q, qd = np.array([0.1, 0.2, 0.3, 0.4]), np.array([1.0, -1.0, 0.5, 2.0])
        >>> D, h, C = f.coefficients(q, qd)
        >>> bool(np.array_equal(D, f.inertia_matrix(q)) and np.array_equal(h, f.velocity_terms(q, qd)))
        True
        """
        one = None if parameters else self._one_sample(q, qd)
        if one is not None:
            return one
        q, qd = self._arrays((q, qd), ("q", "qd"))
        n = self.n
        return (self._square(self._run("inertia_matrix", [q], parameters, n * (n + 1) // 2)),
                self._run("velocity_terms", [q, qd], parameters, n), self._run("gravity_terms", [q], parameters, n))

    def _one_sample(self, q, qd):
        """:meth:`coefficients` of one finite float sample (n,) or (1, n) by the one-sample twins, else None.

        A simulation step of one scenario asks for exactly this, thousands of times: here the
        joint arrays are read once as Python floats, and the checks and the numpy bookkeeping
        of the general path (most of its time for one sample) are skipped. The numbers are the
        general path's: it runs the same twins on the same floats. Anything else (other shapes,
        types, a value not finite, a float overflow) is left to the general path and its messages.
        """
        n = self.n
        if not (type(q) is np.ndarray and type(qd) is np.ndarray and q.dtype == qd.dtype == np.float64
                and q.shape == qd.shape and q.shape in ((n,), (1, n))):
            return None
        values = q.ravel().tolist(), qd.ravel().tolist()
        twins = [self._function(kind) for kind in ("inertia_matrix", "velocity_terms", "gravity_terms")]
        if any(needed or one is None for _, needed, one in twins) or not all(map(math.isfinite, values[0] + values[1])):
            return None
        (_, _, inertia), (_, _, velocity), (_, _, gravity) = twins
        try:
            upper, h, C = inertia(values[0], ()), velocity(*values, ()), gravity(values[0], ())
        except (OverflowError, ValueError):
            return None
        D = np.array([upper[k] for k in _square_order(n)], dtype=float).reshape(*q.shape[:-1], n, n)
        return D, np.array(h, dtype=float).reshape(q.shape), np.array(C, dtype=float).reshape(q.shape)

    def velocity_terms(self, q, qd, **parameters):
        """h(q, q̇), paper eq 3 (Coriolis and centrifugal): (n,) or (N, n), N·m.

        (N, n) also for q (n,) with parameter arrays of N values (class docstring).

        Examples
        --------
        >>> from ledlib.symbolic import closed_form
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
        >>> from ledlib.symbolic import closed_form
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
