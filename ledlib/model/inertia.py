"""Pseudo-inertia matrices J_i (paper eq 5, corrected; eq 33) and simple link shapes.

The pseudo-inertia of a rigid body in frame i is the second-moment matrix
``J = ∫ r r^T dm`` with ``r = (x, y, z, 1)`` the homogeneous position of the mass element
in frame i. Pseudo-inertias of bodies fixed in one frame simply add, and a rigid change of
frame ``T`` maps ``J`` to ``T J T^T``; ledlib uses both facts (payloads, frozen joints).

Every function here uses plain arithmetic only, so it accepts floats and sympy
expressions alike: numeric inputs give ``numpy`` arrays, symbolic ones ``sympy.Matrix``.
"""

import numpy as np
import sympy as sp

AXES = {"x": 0, "y": 1, "z": 2}


def is_symbolic(*values):
    """True if any value (or any entry of a nested sequence) is a non-numeric sympy object.

    >>> is_symbolic(1.0, [2.0, 3.0])
    False
    >>> is_symbolic(1.0, sp.Symbol("m"))
    True
    """
    for value in values:
        if isinstance(value, sp.Basic):
            if not value.is_number:
                return True
        elif isinstance(value, (list, tuple, np.ndarray, sp.MatrixBase)):
            if is_symbolic(*np.asarray(value, dtype=object).ravel()):
                return True
    return False


def _wrap(rows):
    if is_symbolic(rows):
        return sp.Matrix(rows)
    return np.array(rows, dtype=float)


def pseudo_inertia(mass, com, inertia):
    """Pseudo-inertia J_i (4, 4) from mass, centre of mass and inertia about the centre of mass.

    The paper's eq 5 prints all three diagonal terms as ``(-Ixx + Iyy + Izz)/2``; the correct
    diagonal, used here, is ``((-Ixx+Iyy+Izz)/2, (Ixx-Iyy+Izz)/2, (Ixx+Iyy-Izz)/2)`` with the
    moments taken about frame i's origin, and the off-diagonal entries are *minus* the products
    of inertia (``J_xy = ∫ x y dm``).

    Parameters
    ----------
    mass : float or sympy expression
        Link mass m_i, kg.
    com : sequence of 3
        Centre of mass (x̄, ȳ, z̄) in frame i, m.
    inertia : (3, 3) array_like
        Inertia tensor about the centre of mass, frame-i axes, kg·m².

    Returns
    -------
    J : numpy.ndarray (4, 4) or sympy.Matrix (4, 4)
        ``J[:3, :3] = tr(I_o)/2·E − I_o`` with ``I_o`` the inertia about frame i's origin,
        ``J[:3, 3] = m·com``, ``J[3, 3] = m``; kg·m² and kg·m.

    Examples
    --------
    A 2 kg point mass 0.5 m along x: only ``∫x² dm = 0.5`` survives in the 3x3 block.

    >>> pseudo_inertia(2.0, (0.5, 0.0, 0.0), np.zeros((3, 3)))[[0, 0, 3], [0, 3, 3]]
    array([0.5, 1. , 2. ])
    """
    c = list(com)
    inertia = [[inertia[i][j] for j in range(3)] for i in range(3)]
    c2 = c[0] ** 2 + c[1] ** 2 + c[2] ** 2
    # parallel-axis theorem: inertia about the frame origin
    about_origin = [
        [inertia[i][j] + mass * ((c2 if i == j else 0) - c[i] * c[j]) for j in range(3)]
        for i in range(3)
    ]
    half_trace = (about_origin[0][0] + about_origin[1][1] + about_origin[2][2]) / 2
    rows = [
        [(half_trace if i == j else 0) - about_origin[i][j] for j in range(3)] + [mass * c[i]]
        for i in range(3)
    ]
    rows.append([mass * c[0], mass * c[1], mass * c[2], mass])
    return _wrap(rows)


def mass_properties(pseudo):
    """Mass, centre of mass and inertia about the centre of mass from a pseudo-inertia.

    The inverse of :func:`pseudo_inertia` for a body of non-zero mass.

    Parameters
    ----------
    pseudo : (4, 4) array_like
        Pseudo-inertia J, kg·m² / kg·m / kg.

    Returns
    -------
    mass : float, kg
    com : numpy.ndarray (3,), m
    inertia : numpy.ndarray (3, 3), kg·m², about the centre of mass

    Examples
    --------
    >>> J = pseudo_inertia(3.0, (0.1, 0.2, 0.0), np.diag([0.01, 0.02, 0.03]))
    >>> m, c, I = mass_properties(J)
    >>> float(m), c.round(6).tolist(), np.diag(I).round(6).tolist()
    (3.0, [0.1, 0.2, 0.0], [0.01, 0.02, 0.03])
    """
    J = np.asarray(pseudo, dtype=float)
    mass = J[3, 3]
    if mass <= 0:
        raise ValueError("mass_properties needs a body of positive mass")
    com = J[:3, 3] / mass
    sigma = J[:3, :3] - mass * np.outer(com, com)  # second moment about the centre of mass
    inertia = np.trace(sigma) * np.eye(3) - sigma
    return mass, com, inertia


def with_point_mass(mass, com, inertia, point_mass, position):
    """Mass properties of a body with a point mass added: the pseudo-inertias add.

    Plain arithmetic, so floats and sympy expressions alike (``mass + point_mass`` must not be 0).

    Parameters
    ----------
    mass : float, kg
    com : sequence of 3, m
    inertia : (3, 3) array_like, kg·m², about ``com``
    point_mass : float, kg
    position : sequence of 3, m, same frame

    Returns
    -------
    mass : float, kg
    com : list of 3, m
    inertia : list of 3 lists of 3, kg·m², about the new centre of mass

    Examples
    --------
    Two 1 kg points 1 m apart: the centre of mass half-way, 0.5 kg·m² about the transverse axes.

    >>> m, c, I = with_point_mass(1.0, (0, 0, 0), np.zeros((3, 3)), 1.0, (1.0, 0, 0))
    >>> m, c, [float(I[k][k]) for k in range(3)]
    (2.0, [0.5, 0.0, 0.0], [0.0, 0.5, 0.5])
    """
    total = mass + point_mass
    new_com = [(mass * c0 + point_mass * c1) / total for c0, c1 in zip(com, position, strict=True)]
    result = [[inertia[i][j] for j in range(3)] for i in range(3)]
    for body_mass, c in ((mass, list(com)), (point_mass, list(position))):
        r = [ci - ni for ci, ni in zip(c, new_com, strict=True)]
        r2 = sum(x * x for x in r)
        for i in range(3):
            for j in range(3):
                result[i][j] += body_mass * ((r2 if i == j else 0) - r[i] * r[j])
    return total, new_com, result


def point_mass_pseudo_inertia(mass, position):
    """Pseudo-inertia (4, 4) of a point mass, kg at ``position`` (3,) m: ``m r r^T``.

    >>> float(point_mass_pseudo_inertia(1.0, (0.0, 0.0, 2.0))[2, 2])
    4.0
    """
    return pseudo_inertia(mass, position, [[0, 0, 0]] * 3)


def _unit(axis):
    try:
        sign = -1 if axis[0] == "-" else 1
        index = AXES[axis.lstrip("+-")]
    except (KeyError, IndexError, TypeError):
        raise ValueError(f"axis {axis!r} is not one of +x, -x, +y, -y, +z, -z") from None
    return sign, index


def rod(mass, length, axis="-x"):
    """A uniform slender rod starting at the frame origin along ``axis`` (paper eq 33).

    With standard DH the frame of link i sits at the link's distal end, so a rod link runs
    from the origin back along ``-x`` and its centre of mass is at ``-l/2`` on x.

    Parameters
    ----------
    mass : float or sympy expression
        Rod mass, kg.
    length : float or sympy expression
        Rod length, m.
    axis : {"-x", "+x", "-y", "+y", "-z", "+z"}
        Direction from the frame origin along which the rod lies.

    Returns
    -------
    com : list of 3
        Centre of mass, m.
    inertia : list of 3 lists of 3
        Inertia about the centre of mass: ``m l²/12`` about both transverse axes, kg·m².

    Examples
    --------
    The paper's eq 33, J = [[m l²/3, ..., −m l/2], ..., [−m l/2, ..., m]]:

    >>> m, l = sp.symbols("m l", positive=True)
    >>> J = pseudo_inertia(m, *rod(m, l))
    >>> J[0, 0], J[0, 3], J[1, 1], J[3, 3]
    (l**2*m/3, -l*m/2, 0, m)
    """
    sign, index = _unit(axis)
    com = [0, 0, 0]
    com[index] = sign * length / 2
    transverse = mass * length * length / 12   # a float too large is inf (checked by the link), not OverflowError
    inertia = [[transverse if (i == j and i != index) else 0 for j in range(3)] for i in range(3)]
    return com, inertia


def box_section(length, width, height, wall, density, axis="-x"):
    """A hollow rectangular tube (paper Fig. 2) starting at the frame origin along ``axis``.

    The section is ``width`` by ``height`` outside with walls ``wall`` thick; ``width`` is
    measured along the next axis in x→y→z order after ``axis`` and ``height`` along the one
    after that (for ``axis="-x"``: width along y, height along z). The frame axes are parallel
    to the sides, so the products of inertia vanish.

    Parameters
    ----------
    length, width, height, wall : float
        Metres; ``0 < 2·wall <= min(width, height)`` (``2·wall`` equal to it is a solid bar).
    density : float
        kg/m³ (aluminium 6061: 2700; steel: 7850).
    axis : {"-x", "+x", "-y", "+y", "-z", "+z"}

    Returns
    -------
    mass : float, kg
    com : list of 3, m
    inertia : list of 3 lists of 3, kg·m², about the centre of mass

    Examples
    --------
    A 0.4 m aluminium tube, 80 x 80 mm, 5 mm wall: about 1.62 kg.

    >>> mass, com, inertia = box_section(0.4, 0.08, 0.08, 0.005, 2700.0)
    >>> round(mass, 3), com
    (1.62, [-0.2, 0, 0])
    """
    if not (0 < 2 * wall <= min(width, height)) or min(length, density) <= 0:
        raise ValueError(
            f"box section needs positive length, density and 0 < 2*wall <= min(width, height); "
            f"got length={length}, width={width}, height={height}, wall={wall}, density={density}"
        )
    sign, index = _unit(axis)
    w_axis, h_axis = (index + 1) % 3, (index + 2) % 3
    inner_w, inner_h = width - 2 * wall, height - 2 * wall
    outer_mass = density * length * width * height
    inner_mass = density * length * inner_w * inner_h
    mass = outer_mass - inner_mass
    moments = [0.0, 0.0, 0.0]
    moments[index] = (outer_mass * (width**2 + height**2) - inner_mass * (inner_w**2 + inner_h**2)) / 12
    moments[w_axis] = (outer_mass * (length**2 + height**2) - inner_mass * (length**2 + inner_h**2)) / 12
    moments[h_axis] = (outer_mass * (length**2 + width**2) - inner_mass * (length**2 + inner_w**2)) / 12
    com = [0, 0, 0]
    com[index] = sign * length / 2
    inertia = [[moments[i] if i == j else 0.0 for j in range(3)] for i in range(3)]
    return mass, com, inertia


def consistency_problems(mass, inertia, tol=1e-9):
    """Why a (mass, inertia about the centre of mass) pair is not a physical rigid body.

    J_i is positive semidefinite exactly when the mass is non-negative and the inertia
    tensor is symmetric with principal moments that are non-negative and obey the triangle
    inequality ``I_a + I_b >= I_c``. A body of zero mass must also have zero inertia (every
    moment is an integral over dm); its J would be semidefinite but describes no body, and
    Newton–Euler, which works from mass properties, would ignore that inertia.

    Parameters
    ----------
    mass : float, kg
    inertia : (3, 3) array_like, kg·m², about the centre of mass
    tol : float
        Relative tolerance on the largest moment (rounding in published data).

    Returns
    -------
    list of (field, message)
        Empty if the body is physically consistent.

    Examples
    --------
    >>> consistency_problems(1.0, np.diag([0.1, 0.1, 0.3]))
    [('inertia', 'principal moments (0.1, 0.1, 0.3) kg·m² break the triangle inequality: 0.1 + 0.1 < 0.3')]
    """
    problems = []
    if mass < 0:
        problems.append(("mass", f"{mass} kg is negative"))
    inertia = np.asarray(inertia, dtype=float)
    scale = max(float(np.abs(inertia).max()), 1e-300)
    asym = float(np.abs(inertia - inertia.T).max())
    if asym > tol * scale:
        problems.append(("inertia", f"tensor is not symmetric (largest |I_ij - I_ji| = {asym:.3g} kg·m²)"))
        return problems
    moments = np.sort(np.linalg.eigvalsh(inertia))
    shown = ", ".join(f"{m:.6g}" for m in moments)
    if mass == 0 and np.any(inertia != 0):
        # every moment is an integral over dm: a body without mass has no inertia
        problems.append(("inertia", f"principal moments ({shown}) kg·m² on a body of zero mass"))
    elif moments[0] < -tol * scale:
        problems.append(("inertia", f"principal moments ({shown}) kg·m² include a negative one"))
    elif moments[0] + moments[1] < moments[2] - tol * scale:
        problems.append((
            "inertia",
            f"principal moments ({shown}) kg·m² break the triangle inequality: "
            f"{moments[0]:.6g} + {moments[1]:.6g} < {moments[2]:.6g}",
        ))
    return problems
