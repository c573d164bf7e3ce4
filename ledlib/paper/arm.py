"""The paper's arm: six joints with 5 and 6 frozen, so four moving rod links (eq 33).

Joint 1's axis is vertical, parallel to gravity; joints 2, 3 and 4 are parallel horizontal
(pitch) axes. The DH table (standard DH, frame i at the distal end of link i)::

    link   a_i   alpha_i   d_i   theta_i
    1      0     +90°      l1    q1        column, a rod along -y1 (down to the base)
    2      l2    0         0     q2        upper arm, a rod along -x2
    3      l3    0         0     q3        forearm, a rod along -x3
    4      l4    0         0     q4        wrist and tool, a rod along -x4

Joints 5 and 6 are frozen at 0 so the wrist continues straight along x4; their links, the
flange and the tool are lumped into link 4: its mass is the sum and its length runs to the
tool point. ``data/robots/paper_arm.toml`` holds the default numbers and where they come from.
"""

import functools

import sympy as sp

from ..errors import LedlibError
from ..files import DATA_DIR, read_toml
from ..model.inertia import rod
from ..model.link import Link
from ..model.manipulator import Manipulator
from ..symbolic import closed_form
from ..validate import real_number

PAPER_ARM_FILE = DATA_DIR / "robots" / "paper_arm.toml"


def _negative_or_zero(value, allow_zero=False):
    """True for a number below zero (or at zero); False for a symbol that cannot be decided."""
    value = sp.sympify(value)
    if not value.is_number:
        return bool(value.is_negative) or (not allow_zero and bool(value.is_zero))
    return float(value) < 0 or (not allow_zero and float(value) == 0)


def _parameter(value, name):
    """A sympy expression as it is, else a finite real number (:func:`ledlib.validate.real_number`)."""
    return value if isinstance(value, sp.Basic) else real_number(value, name, "paper_arm")


def _four(values, name):
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
        raise LedlibError(f"paper_arm: {name} must be a sequence of 4 numbers, got {values!r}")
    return [_parameter(v, f"{name}, link {i}") for i, v in enumerate(values, start=1)]


_AXES = ("-y", "-x", "-x", "-x")


def paper_arm(masses=None, lengths=None, payload=0.0, gravity=9.81):
    """The paper's 4-DOF arm with uniform rod links.

    Parameters
    ----------
    masses : sequence of 4, optional
        m_1..m_4, kg (floats or sympy symbols). Defaults from ``data/robots/paper_arm.toml``.
    lengths : sequence of 4, optional
        l_1..l_4, m: l_1 is the column height d_1, l_2..l_4 are the DH a_i. Defaults from
        the same file.
    payload : float
        Point mass at the tool point (frame 4 origin), kg, ≥ 0.
    gravity : float or sympy expression
        g, m/s²; gravity is (0, 0, −g) in the base frame.

    Returns
    -------
    Manipulator

    Examples
    --------
    >>> from ledlib import load_robot
    >>> import numpy as np
    >>> q = [0.1, 0.2, -0.3, 0.4]
    >>> bool(np.allclose(paper_arm().inertia_matrix(q), load_robot(PAPER_ARM_FILE).inertia_matrix(q)))
    True
    >>> m = sp.symbols("m1:5", positive=True); l = sp.symbols("l1:5", positive=True)
    >>> paper_arm(masses=m, lengths=l).pseudo_inertia(3)[0, 3]
    -l3*m3/2
    """
    if masses is None or lengths is None:
        doc, _ = read_toml(PAPER_ARM_FILE)
        masses = masses if masses is not None else [link["mass_kg"] for link in doc["links"]]
        lengths = lengths if lengths is not None else [link["length_m"] for link in doc["links"]]
    masses, lengths = _four(masses, "masses"), _four(lengths, "lengths")
    if len(masses) != 4 or len(lengths) != 4:
        raise LedlibError(f"paper_arm: needs 4 masses and 4 lengths, got {len(masses)} and {len(lengths)}")
    payload, gravity = _parameter(payload, "payload"), _parameter(gravity, "gravity")
    if _negative_or_zero(gravity, allow_zero=True):
        raise LedlibError(f"paper_arm: gravity g = {gravity} m/s² is negative: gravity is (0, 0, -g), g >= 0")
    links = []
    for i, (mass, length, axis) in enumerate(zip(masses, lengths, _AXES, strict=True), start=1):
        if _negative_or_zero(length):
            raise LedlibError(f"paper_arm: link {i}: field 'length': {length} m is not positive")
        com, inertia = rod(mass, length, axis)
        dh = dict(a=0, alpha=sp.pi / 2, d=length) if i == 1 else dict(a=length, alpha=0, d=0)
        links.append(Link(**dh, theta=0, mass=mass, com=com, inertia=inertia, name=f"paper_arm: link {i}"))
    robot = Manipulator(links, gravity=(0, 0, -gravity))
    return robot.with_payload(payload) if payload else robot


def paper_arm_parameters(robot):
    """The masses m_1..m_4 (kg) and lengths l_1..l_4 (m) a :func:`paper_arm` robot was built from.

    l_1 is the column height d_1, l_2..l_4 the DH a_i (see the module docstring). A payload
    added with ``with_payload`` is counted in m_4.

    Examples
    --------
    >>> paper_arm_parameters(paper_arm())
    ([8.0, 5.0, 3.0, 1.5], [0.4, 0.4, 0.35, 0.15])
    """
    return [link.mass for link in robot.links], [robot.links[0].d] + [link.a for link in robot.links[1:]]


@functools.cache
def paper_arm_numeric():
    """The compiled numeric closed form of the paper's arm, symbolic in m_i, l_i and g (cached).

    For ``python -m ledlib bench``: the returned :class:`NumericClosedForm` takes keyword
    parameters ``g`` (m/s²), ``l1..l4`` (m) and ``m1..m4`` (kg); l1 and m1 may be left out, as
    they do not enter the dynamics (link 1 is a rod on the vertical axis of joint 1).

    Examples
    --------
    >>> import numpy as np
    >>> f = paper_arm_numeric()
    >>> f.parameters
    ('g', 'l1', 'l2', 'l3', 'l4', 'm1', 'm2', 'm3', 'm4')
    >>> T = f.inverse_dynamics(np.zeros(4), np.zeros(4), np.zeros(4),
    ...                        g=9.81, l2=0.4, l3=0.35, l4=0.15, m2=4.0, m3=3.0, m4=1.5)
    >>> T.round(3).tolist()   # N·m, arm stretched out horizontally
    [0.0, 36.91, 11.404, 1.104]
    """
    masses = sp.symbols("m1:5", positive=True)
    lengths = sp.symbols("l1:5", positive=True)
    g = sp.Symbol("g", positive=True)
    return closed_form(paper_arm(masses=masses, lengths=lengths, gravity=g)).numeric()
