"""One link of the model: its DH row, joint kind and mass properties (:class:`Link`).

Parameters may be floats or sympy expressions (for :mod:`ledlib.symbolic`); numeric
methods need numbers and say so otherwise.
"""

import math
import warnings

import numpy as np
import sympy as sp

from ..errors import LedlibError
from . import inertia as _inertia

JOINT_KINDS = ("revolute", "prismatic", "fixed")


def _scalar(value, where, field):
    """A float, or a sympy expression kept as it is; anything else is an error."""
    if isinstance(value, sp.Basic):
        if value.is_number:
            value = complex(value)
            if value.imag:
                raise LedlibError(f"{where}: field '{field}': {value} is not real")
            value = value.real
        else:
            return value
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise LedlibError(f"{where}: field '{field}': {value!r} is not a number") from None
    if not math.isfinite(value):
        raise LedlibError(f"{where}: field '{field}': {value} is not finite")
    return value


def _vector(values, where, field, shape):
    """A flat list of scalars from an array-like of the given shape."""
    array = np.array(values.tolist() if isinstance(values, sp.MatrixBase) else values, dtype=object)
    if array.shape != shape:
        raise LedlibError(f"{where}: field '{field}': expected shape {shape}, got shape {array.shape}: {values!r}")
    return [_scalar(x, where, field) for x in array.ravel()]


class Link:
    """One link: its DH parameters, joint kind and mass properties (SI units, radians).

    Parameters
    ----------
    a : float
        DH link length a_i, m.
    alpha : float
        DH link twist α_i, rad.
    d : float
        DH link offset d_i, m; for a prismatic joint the offset added to q_i.
    theta : float
        DH joint angle θ_i, rad; for a revolute joint the offset added to q_i.
    joint : {"revolute", "prismatic", "fixed"}
        ``"fixed"`` links move with the previous link and add no joint.
    mass : float
        m_i, kg.
    com : sequence of 3
        Centre of mass r̄_i in frame i, m.
    inertia : (3, 3) array_like, optional
        Inertia tensor about the centre of mass, frame-i axes, kg·m²; zeros if omitted.
    name : str, optional
        Used in error messages (e.g. ``"paper_arm.toml: link 2"``).
    physical_check : bool
        Check that J_i is positive semidefinite (non-negative mass, symmetric inertia,
        principal moments obeying the triangle inequality) and raise :class:`LedlibError`
        if not. ``False`` is the explicit opt-out for published parameter sets that break
        it: a :class:`UserWarning` says what is wrong instead. Checks that cannot be
        decided for symbolic parameters are skipped.

    Examples
    --------
    >>> link = Link(a=0.4, mass=4.0, com=(-0.2, 0, 0), inertia=np.diag([0, 0.0533, 0.0533]))
    >>> link.mass, link.joint, link.com.tolist()
    (4.0, 'revolute', [-0.2, 0.0, 0.0])
    >>> Link(mass=-1.0)
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: link: field 'mass': -1.0 kg is negative
    """

    def __init__(self, a=0.0, alpha=0.0, d=0.0, theta=0.0, joint="revolute", mass=0.0,
                 com=(0.0, 0.0, 0.0), inertia=None, name=None, physical_check=True):
        where = name or "link"
        if joint not in JOINT_KINDS:
            raise LedlibError(f"{where}: field 'joint': {joint!r} is not one of {', '.join(JOINT_KINDS)}")
        self.name = name
        self.joint = joint
        self.physical_check = physical_check
        self.a = _scalar(a, where, "a")
        self.alpha = _scalar(alpha, where, "alpha")
        self.d = _scalar(d, where, "d")
        self.theta = _scalar(theta, where, "theta")
        self.mass = _scalar(mass, where, "mass")
        com = _vector(com, where, "com", (3,))
        inertia = _vector(np.zeros((3, 3)) if inertia is None else inertia, where, "inertia", (3, 3))
        self.is_symbolic = _inertia.is_symbolic(
            self.a, self.alpha, self.d, self.theta, self.mass, com, inertia)
        if _inertia.is_symbolic(com, inertia, self.mass):
            self.com = sp.Matrix(com)
            self.inertia = sp.Matrix(3, 3, inertia)
        else:
            self.com = np.array(com, dtype=float)
            self.inertia = np.array(inertia, dtype=float).reshape(3, 3)
        self._check_physical(where)

    def _check_physical(self, where):
        if isinstance(self.inertia, np.ndarray) and not isinstance(self.mass, sp.Basic):
            problems = _inertia.consistency_problems(self.mass, self.inertia)
        elif isinstance(self.mass, sp.Basic) and self.mass.is_negative:
            problems = [("mass", f"{self.mass} kg is negative")]
        else:
            problems = []  # undecidable for symbolic parameters
        for field, message in problems:
            text = f"{where}: field '{field}': {message}"
            if self.physical_check:
                raise LedlibError(text)
            warnings.warn(text + " (physical_check=False)", UserWarning, stacklevel=3)  # the Link(...) call

    @property
    def moves(self):
        """True for a revolute or prismatic joint."""
        return self.joint != "fixed"

    def pseudo_inertia(self):
        """J_i (4, 4) in frame i: numpy array, or sympy Matrix for symbolic parameters."""
        return _inertia.pseudo_inertia(self.mass, list(self.com), self.inertia.tolist())

    def replace(self, **changes):
        """A copy of this link with some constructor arguments changed.

        >>> Link(a=0.4, mass=1.0).replace(mass=2.0).mass
        2.0
        """
        args = dict(a=self.a, alpha=self.alpha, d=self.d, theta=self.theta, joint=self.joint,
                    mass=self.mass, com=list(self.com), inertia=self.inertia.tolist(),
                    name=self.name, physical_check=self.physical_check)
        args.update(changes)
        return Link(**args)

    def __repr__(self):
        return (f"Link(a={self.a}, alpha={self.alpha}, d={self.d}, theta={self.theta}, "
                f"joint={self.joint!r}, mass={self.mass})")
