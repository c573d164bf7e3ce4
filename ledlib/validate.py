"""The one input validator: real numbers and arrays of samples (a data file's fields: :mod:`ledlib.fields`).

Every entry point (the model's methods, the compiled closed form, the inverse kinematics, the
file loaders, the command line) checks its inputs here, so the same input gets the same verdict
and the same message everywhere. The checks report positions as bare indices (``sample 3``,
``column 1``); a caller that knows what a column is passes ``columns`` (``"joint 2"``) and
``where`` (``"paper_arm.toml: link 2"``) to say it in the reader's words.

A data file's fields are checked by :mod:`ledlib.fields` with these same number rules.

What counts as a number: ``int``, ``float`` and numpy's real scalars, finite. Booleans, text
(even ``"1.5"``), ``None`` and complex numbers are refused: a ``True`` mass or a ``"0.4"`` length is
a mistake upstream, not a value.
"""

import math
import numbers

import numpy as np
import sympy

from .errors import LedlibError


def _prefix(where):
    return f"{where}: " if where else ""


def real_number(value, name, where=None):
    """A finite real number as a float, or a :class:`LedlibError` naming ``name``.

    Parameters
    ----------
    value : object
        The value to check.
    name : str
        What it is, as the reader knows it (``"mass"``, ``"--move-time"``).
    where : str, optional
        Where it comes from (a file and entry, a function), put before the name.

    Returns
    -------
    float

    Examples
    --------
    >>> real_number(2, "mass")
    2.0
    >>> real_number("1.5", "mass", where="link 2")
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: link 2: mass: '1.5' is not a number
    >>> real_number(10**400, "length")
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: length: 1000000000000000000000000000000000000000... (401 digits) is too large for a float
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise LedlibError(f"{_prefix(where)}{name}: {_shown(value)} is not a number")
    try:
        number = float(value)
    except OverflowError:
        raise LedlibError(f"{_prefix(where)}{name}: {_shown(value)} is too large for a float") from None
    if not math.isfinite(number):
        raise LedlibError(f"{_prefix(where)}{name}: {number} is not finite")
    return number


def real_or_symbol(value, name, where=None):
    """A finite real number as a float, or a sympy expression that can be real, kept as it is.

    ``sympy.I``, ``I*m`` or a symbol declared ``imaginary=True`` is refused: a closed form in
    such parameters would give complex "torques".

    >>> import sympy as sp
    >>> real_or_symbol(sp.Rational(1, 2), "mass"), real_or_symbol(sp.Symbol("m", positive=True), "mass")
    (0.5, m)
    >>> real_or_symbol(sp.I * sp.Symbol("m", positive=True), "mass")
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: mass: I*m is not real
    """
    if isinstance(value, sympy.Basic):
        if not value.is_number:
            if value.is_real is False:
                raise LedlibError(f"{_prefix(where)}{name}: {_shown(value)} is not real")
            return value
        try:
            value = complex(value)
        except TypeError:  # zoo, nan
            raise LedlibError(f"{_prefix(where)}{name}: {_shown(value)} is not a number") from None
        if value.imag:
            raise LedlibError(f"{_prefix(where)}{name}: {value} is not real")
        value = value.real
    return real_number(value, name, where)


def whole_number(value, name, minimum, maximum, where=None):
    """A whole number from ``minimum`` to ``maximum`` as an int (a count: workers, evaluations).

    >>> whole_number(4.0, "workers", 1, 8)
    4
    >>> whole_number(1e9, "workers", 1, 8)
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: workers: 1000000000.0 must be a whole number from 1 to 8
    """
    number = real_number(value, name, where)
    if not number.is_integer() or not minimum <= number <= maximum:
        raise LedlibError(f"{_prefix(where)}{name}: {_shown(value)} must be a whole number from {minimum} to {maximum}")
    return int(number)


def _shown(value):
    """``repr`` of a value, shortened: a 400-digit integer or a long string stays one short line."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**40:
        text = str(value)
        return f"{text[:40]}... ({len(text) - (text[0] == '-')} digits)"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def real_array(values, name, where=None):
    """Real numbers of any shape as a float array, or a :class:`LedlibError` naming ``name``.

    Parameters
    ----------
    values : array_like
        Numbers (not booleans, text or complex numbers), all finite.
    name : str
        The argument's name for messages.
    where : str, optional
        Who is asking, put before the message.

    Returns
    -------
    numpy.ndarray
        float64, the shape of ``values``.

    Examples
    --------
    >>> real_array([1, 2.5], "m4").tolist()
    [1.0, 2.5]
    >>> real_array([1.0, float("inf")], "m4", where="inertia_matrix")
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: inertia_matrix: m4 contains NaN or infinite values: entry 1 is inf
    """
    array = _float_array(values, name, where)
    finite = np.isfinite(array)
    if not finite.all():
        k = int(np.flatnonzero(~finite.ravel())[0])
        raise LedlibError(f"{_prefix(where)}{name} contains NaN or infinite values: entry {k} is {array.ravel()[k]}")
    return array


def _float_array(values, name, where):
    try:
        array = np.asarray(values)
        if array.dtype.kind == "O" and any(isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real)
                                           for x in array.ravel()):
            raise TypeError  # text, None, booleans or sympy symbols in a list
        if array.dtype.kind not in "iufO":  # booleans, complex numbers, times, text
            raise TypeError
        return array.astype(float, copy=False)
    except (TypeError, ValueError, OverflowError):
        raise LedlibError(f"{_prefix(where)}{name} is not an array of real numbers: {_shown(values)}") from None


def sample_array(values, width, name, columns=None, where=None):
    """An array of samples checked and made ``(N, width)`` float; also whether one sample was given.

    Parameters
    ----------
    values : array_like, (width,) or (N, width)
        Real numbers, finite; N may be 0.
    width : int
        Values per sample (the robot's n for joint arrays, 3 for points).
    name : str
        The argument's name for messages (``"q"``, ``"p"``).
    columns : sequence of str, optional
        What each column is (``["joint 1", "joint 3", "joint 4"]``); ``"column j"`` (0-based)
        by default.
    where : str, optional
        Who is asking (``"ik"``), put before the message.

    Returns
    -------
    array : numpy.ndarray, (N, width)
        float64; a copy only where the input was not already float.
    single : bool
        True for a (width,) input: the caller undoes the batching.

    Examples
    --------
    >>> sample_array([0.1, 0.2], 2, "q")[0].shape
    (1, 2)
    >>> sample_array([[0.0, 1.0], [0.0, float("nan")]], 2, "q", columns=["joint 1", "joint 2"])
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: q contains NaN or infinite values: sample 1, joint 2 is nan
    >>> sample_array([0.0, 0.0, 0.0], 2, "q")
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: q has shape (3,): expected (2,) or (N, 2)
    """
    array = _float_array(values, name, where)
    if array.ndim not in (1, 2) or array.shape[-1] != width:
        raise LedlibError(f"{_prefix(where)}{name} has shape {array.shape}: expected ({width},) or (N, {width})")
    single = array.ndim == 1
    array = np.atleast_2d(array)
    finite = np.isfinite(array)
    if not finite.all():
        k, j = (int(i) for i in np.argwhere(~finite)[0])
        column = columns[j] if columns is not None else f"column {j}"
        raise LedlibError(f"{_prefix(where)}{name} contains NaN or infinite values: sample {k}, {column} "
                          f"is {array[k, j]}")
    return array, single


def joint_arrays(values, names, n, columns=None, where=None):
    """Several joint arrays (q, q̇, q̈ or τ) checked alike and required to have the same shape.

    Parameters
    ----------
    values : sequence of array_like, each (n,) or (N, n)
    names : sequence of str
        Their names, for messages.
    n : int
        Number of moving joints.
    columns : sequence of str, optional
        Joint labels (``"joint 3"``), see :func:`sample_array`.
    where : str, optional

    Returns
    -------
    arrays : list of numpy.ndarray, each (N, n)
    single : bool
        True if they were given as one sample (n,).

    Examples
    --------
    >>> joint_arrays(([0.0, 1.0], [[0.0, 1.0]]), ("q", "qd"), 2)
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: mismatched shapes: q (2,), qd (1, 2); all must be (n,) or the same (N, n)
    """
    checked = [sample_array(x, n, name, columns, where) for x, name in zip(values, names, strict=True)]
    if len({(a.shape, single) for a, single in checked}) > 1:  # (n,) and (1, n) differ too
        given = ", ".join(f"{name} {np.shape(x)}" for x, name in zip(values, names, strict=True))
        raise LedlibError(f"{_prefix(where)}mismatched shapes: {given}; all must be (n,) or the same (N, n)")
    return [a for a, _ in checked], checked[0][1]


def available_memory_bytes(meminfo="/proc/meminfo"):
    """The memory available to a new allocation, bytes: ``MemAvailable`` of ``/proc/meminfo``.

    The size checks (a benchmark's ``--samples``, a route's sample count) refuse what would not
    fit before allocating it. Returns None where the file or the field does not exist (not Linux).

    >>> available_memory_bytes("/no/such/meminfo") is None
    True
    >>> import sys
    >>> sys.platform != "linux" or available_memory_bytes() > 0
    True
    """
    try:
        with open(meminfo, encoding="ascii", errors="replace") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024  # kB
    except (OSError, ValueError, IndexError):
        pass
    return None
