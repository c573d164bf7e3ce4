"""3-vectors of sympy expressions: the few operations the derivation needs, each entry one sum;
and the rotation of a DH link transform.
"""

import sympy as sp


def vec(*entries):
    """A column sympy Matrix (3, 1) of the entries.

    >>> vec(1, 2, 3).T
    Matrix([[1, 2, 3]])
    """
    return sp.Matrix(entries)


def cross(a, b):
    """a × b.

    >>> x, y = sp.symbols("x y")
    >>> cross(vec(x, 0, 0), vec(0, y, 0)).T
    Matrix([[0, 0, x*y]])
    """
    return vec(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def matvec(M, v):
    """M v for a 3×3 M, each entry one sum of products (no matrix-domain machinery: faster).

    >>> matvec(sp.eye(3) * 2, vec(1, 2, 3)).T
    Matrix([[2, 4, 6]])
    """
    return vec(*(sp.Add(*(M[r, c] * v[c] for c in range(3))) for r in range(3)))


def dot(a, b):
    """a · b.

    >>> dot(vec(1, 2, 3), vec(1, 1, 1))
    6
    """
    return sum((a[i] * b[i] for i in range(3)), sp.Integer(0))


def dh_rotation(ct, st, ca, sa):
    """R of the DH transform ``Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)``, from cos/sin of θ and α.

    >>> dh_rotation(1, 0, 0, 1)   # θ = 0, α = 90°
    Matrix([
    [1, 0,  0],
    [0, 0, -1],
    [0, 1,  0]])
    """
    return sp.Matrix([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0, sa, ca]])
