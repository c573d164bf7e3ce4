"""Exact sympy numbers from floats, so that e.g. ``cos(π/2)`` is exactly 0 in a closed form.
"""

import math

import sympy as sp


def _exact_float(x, angle):
    """A float as an exact sympy number where it has a simple one, else as a sympy Float.

    Angles: a simple multiple of π. Other values: a rational of denominator ≤ 10⁶. A value with
    neither (a measured length, a random twist) stays a Float: an exact rational of it would
    carry 17-digit integers through every product, and cos of a rational angle would stay
    unevaluated, which makes the derivation of a general arm take minutes instead of seconds.
    """
    x = float(x)
    if x == 0:
        return sp.Integer(0)
    if angle:
        r = sp.Rational(x / math.pi).limit_denominator(720)
        if abs(float(r) * math.pi - x) <= 1e-12 * max(1.0, abs(x)):
            return r * sp.pi
        return sp.Float(x)
    r = sp.Rational(x).limit_denominator(10**6)
    if abs(float(r) - x) <= 1e-15 * abs(x):
        return r
    return sp.Float(x)


def exact(value, angle=False):
    """A parameter value as an exact sympy expression, so that e.g. ``cos(π/2)`` is exactly 0.

    :class:`~ledlib.model.link.Link` stores numbers as floats (α = 90° becomes 1.5707963…); the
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
