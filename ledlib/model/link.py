"""One link of the model: its DH row, joint kind and mass properties (:class:`Link`).

Parameters may be floats or sympy expressions (for :mod:`ledlib.symbolic`); numeric
methods need numbers and say so otherwise.
"""

import math
import warnings

import numpy as np
import sympy as sp

from ..errors import LedlibError
from ..validate import real_or_symbol
from . import inertia as _inertia

JOINT_KINDS = ("revolute", "prismatic", "fixed")
#: The longest DH offset or link a robot file may give, m: far past any arm built (the longest, in
#: space, are under 20 m), and where the dynamics' products of lengths stay finite floats.
MAX_LENGTH_M = 1000.0


def _scalar(value, where, field):
    """A float, or a sympy expression that can be real, kept as it is (:func:`real_or_symbol`)."""
    return real_or_symbol(value, f"field '{field}'", where)


def _frozen_array(values, shape, symbolic):
    """A read-only float array, or an immutable sympy Matrix for symbolic parameters."""
    if symbolic:
        return sp.ImmutableMatrix(*shape, values) if len(shape) == 2 else sp.ImmutableMatrix(values)
    array = np.array(values, dtype=float).reshape(shape)
    array.flags.writeable = False
    return array


class Immutable:
    """A value whose attributes cannot be set or deleted after ``__init__`` (which sets them
    through ``vars(self)``), so that whatever is derived from it and cached stays right.
    ``CHANGE`` says how to get a changed copy instead."""

    CHANGE = "make a changed copy"

    def __setattr__(self, name, value):
        raise LedlibError(f"a {type(self).__name__} cannot be changed in place (tried to set {name!r}): it is "
                          f"an immutable value, so results cached from it stay right; {self.CHANGE}")

    def __delattr__(self, name):
        self.__setattr__(name, None)


def _vector(values, where, field, shape):
    """A flat list of scalars from an array-like of the given shape."""
    array = np.array(values.tolist() if isinstance(values, sp.MatrixBase) else values, dtype=object)
    if array.shape != shape:
        raise LedlibError(f"{where}: field '{field}': expected shape {shape}, got shape {array.shape}: {values!r}")
    return [_scalar(x, where, field) for x in array.ravel()]


def _text(value, where, field):
    if value is not None and not isinstance(value, str):
        raise LedlibError(f"{where}: field '{field}': {value!r} is not a string")
    return value


def _limit(value, where, field):
    """A float that may be infinite (no limit known), never NaN, text or a boolean."""
    if isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_)):
        if not np.isnan(value):
            return float(value)
    raise LedlibError(f"{where}: field '{field}': {value!r} is not a number (inf: no limit known)")


def _joint_limits(position, velocity, effort, where):
    """The joint's limits checked: lower <= upper, speeds and forces > 0; read-only (2,) position array."""
    if isinstance(position, (str, bytes)) or np.shape(position) != (2,):
        raise LedlibError(f"{where}: field 'position_limits': expected (lower, upper), got {position!r}")
    lower, upper = (_limit(x, where, "position_limits") for x in position)
    if not lower <= upper:
        raise LedlibError(f"{where}: field 'position_limits': lower {lower:g} is above upper {upper:g}")
    limits = dict(position_limits=_frozen_array((lower, upper), (2,), False))
    for field, value in (("velocity_limit", velocity), ("effort_limit", effort)):
        limits[field] = _limit(value, where, field)
        if not limits[field] > 0:
            raise LedlibError(f"{where}: field '{field}': {value!r} is not > 0 (inf: no limit known)")
    return limits


class Link(Immutable):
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
    joint_name : str, optional
        The joint's own name (a URDF's ``shoulder_pan_joint``); :attr:`Manipulator.joint_names`.
    position_limits : (2,) of float
        Lower and upper joint value, rad (m for prismatic); ``(-inf, inf)``: no limit known.
    velocity_limit, effort_limit : float
        Largest joint speed (rad/s or m/s) and force (N·m or N), > 0; ``inf``: not known.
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

    A link is an immutable value: change a copy.

    >>> link.mass = 5.0  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: a Link cannot be changed in place (tried to set 'mass'): ...
    >>> link.replace(mass=5.0).mass
    5.0
    """

    CHANGE = "make a changed copy with link.replace(mass=...) or robot.replace_link(number, mass=...)"

    def __init__(self, a=0.0, alpha=0.0, d=0.0, theta=0.0, joint="revolute", mass=0.0,
                 com=(0.0, 0.0, 0.0), inertia=None, name=None, physical_check=True, joint_name=None,
                 position_limits=(-np.inf, np.inf), velocity_limit=np.inf, effort_limit=np.inf):
        if name is not None and not isinstance(name, str):
            raise LedlibError(f"link: name {name!r} is not a string")
        where = name or "link"
        if not isinstance(joint, str) or joint not in JOINT_KINDS:
            raise LedlibError(f"{where}: field 'joint': {joint!r} is not one of {', '.join(JOINT_KINDS)}")
        if not isinstance(physical_check, bool):
            raise LedlibError(f"{where}: physical_check {physical_check!r} is not True or False")
        fields = {f: _scalar(v, where, f) for f, v in (("a", a), ("alpha", alpha), ("d", d), ("theta", theta),
                                                        ("mass", mass))}
        com = _vector(com, where, "com", (3,))
        inertia = _vector(np.zeros((3, 3)) if inertia is None else inertia, where, "inertia", (3, 3))
        symbolic = _inertia.is_symbolic(com, inertia, fields["mass"])  # one kind of array for both
        vars(self).update(fields, name=name, joint=joint, physical_check=physical_check,
                          com=_frozen_array(com, (3,), symbolic), inertia=_frozen_array(inertia, (3, 3), symbolic),
                          is_symbolic=_inertia.is_symbolic(*fields.values(), com, inertia))
        vars(self).update(joint_name=_text(joint_name, where, "joint_name"),
                          **_joint_limits(position_limits, velocity_limit, effort_limit, where))
        self._check_physical(where)

    def _check_physical(self, where):
        if not self.is_symbolic:  # J's entries are sums of these (Python floats: inf, not a numpy warning)
            size = abs(self.mass) * sum(x * x for x in self.com.tolist()) + sum(map(abs, self.inertia.ravel().tolist()))
            if not math.isfinite(4 * size):
                raise LedlibError(f"{where}: field 'com': {self.com.tolist()} m at {self.mass:g} kg gives a "
                                  f"pseudo-inertia m r r^T beyond the floats (a centre of mass too far out)")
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
                    name=self.name, physical_check=self.physical_check, joint_name=self.joint_name,
                    position_limits=tuple(self.position_limits), velocity_limit=self.velocity_limit,
                    effort_limit=self.effort_limit)
        args.update(changes)
        return Link(**args)

    def __repr__(self):
        return (f"Link(a={self.a}, alpha={self.alpha}, d={self.d}, theta={self.theta}, "
                f"joint={self.joint!r}, mass={self.mass})")
