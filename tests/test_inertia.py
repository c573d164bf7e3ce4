"""ledlib.model.inertia: pseudo-inertia J = ∫ r rᵀ dm, its inverse, link shapes and the physical check.

Expected values come from the definition (sums over point masses), from the paper's eq 33
(slender rod) and from textbook formulas for boxes and tubes — never from ledlib itself.
"""

import numpy as np
import pytest
import sympy as sp

from ledlib.model.inertia import (
    box_section,
    consistency_problems,
    is_symbolic,
    mass_properties,
    point_mass_pseudo_inertia,
    pseudo_inertia,
    rod,
)


def homogeneous(r):
    return np.append(np.asarray(r, dtype=float), 1.0)


def cloud_properties(masses, points):
    """Mass, centre of mass, inertia about it, and J = Σ m r rᵀ of a cloud of point masses."""
    masses, points = np.asarray(masses), np.asarray(points)
    mass = masses.sum()
    com = (masses[:, None] * points).sum(axis=0) / mass
    rel = points - com
    inertia = sum(m * (r @ r * np.eye(3) - np.outer(r, r)) for m, r in zip(masses, rel, strict=True))
    J = sum(m * np.outer(homogeneous(p), homogeneous(p)) for m, p in zip(masses, points, strict=True))
    return mass, com, inertia, J


# -- pseudo_inertia -------------------------------------------------------------------------
def test_point_mass_pseudo_inertia_is_m_r_rT():
    m, r = 2.5, np.array([0.3, -0.4, 1.2])
    expected = m * np.outer(homogeneous(r), homogeneous(r))
    np.testing.assert_allclose(point_mass_pseudo_inertia(m, r), expected, rtol=0, atol=1e-15)
    np.testing.assert_allclose(pseudo_inertia(m, r, np.zeros((3, 3))), expected, rtol=0, atol=1e-15)


def test_pseudo_inertia_of_a_point_cloud_equals_the_definition(rng):
    masses = rng.uniform(0.1, 2.0, 12)
    points = rng.uniform(-1.0, 1.0, (12, 3)) + np.array([0.5, -0.2, 0.3])
    mass, com, inertia, J = cloud_properties(masses, points)
    np.testing.assert_allclose(pseudo_inertia(mass, com, inertia), J, rtol=1e-13, atol=1e-13)


def test_pseudo_inertia_diagonal_is_the_corrected_eq_5():
    # about the frame origin (com at the origin): J_xx = ∫x² dm = (−Ixx + Iyy + Izz)/2, etc.
    Ixx, Iyy, Izz = 0.2, 0.3, 0.4
    J = pseudo_inertia(1.5, (0, 0, 0), np.diag([Ixx, Iyy, Izz]))
    np.testing.assert_allclose(np.diag(J), [(-Ixx + Iyy + Izz) / 2, (Ixx - Iyy + Izz) / 2,
                                            (Ixx + Iyy - Izz) / 2, 1.5], rtol=1e-15)
    assert np.count_nonzero(J - np.diag(np.diag(J))) == 0


def test_pseudo_inertia_off_diagonal_is_minus_product_of_inertia():
    # two unit masses at (1, 1, 0) and (−1, −1, 0): ∫ x y dm = 2, tensor I_xy = −2
    mass, com, inertia, _ = cloud_properties([1.0, 1.0], [[1, 1, 0], [-1, -1, 0]])
    assert inertia[0, 1] == pytest.approx(-2.0)
    assert pseudo_inertia(mass, com, inertia)[0, 1] == pytest.approx(2.0)


def test_solid_box_pseudo_inertia_from_integration():
    # uniform box a×b×c centred at p: ∫ x² dm = m (a²/12 + p_x²), ∫ x y dm = m p_x p_y
    m, (a, b, c), p = 3.0, (0.4, 0.2, 0.1), np.array([-0.2, 0.05, 0.1])
    inertia = m / 12 * np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2])
    expected = m * np.outer(homogeneous(p), homogeneous(p))
    expected[:3, :3] += m / 12 * np.diag([a**2, b**2, c**2])
    np.testing.assert_allclose(pseudo_inertia(m, p, inertia), expected, rtol=1e-14, atol=1e-16)


def test_pseudo_inertia_transforms_as_T_J_Tt(rng):
    # moving every point by a rigid T maps ∫ r rᵀ dm to T (∫ r rᵀ dm) Tᵀ
    masses, points = rng.uniform(0.1, 1.0, 6), rng.uniform(-1, 1, (6, 3))
    angle = 0.7
    T = np.eye(4)
    T[:3, :3] = [[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]]
    T[:3, 3] = [0.3, -0.1, 0.5]
    moved = points @ T[:3, :3].T + T[:3, 3]
    J = pseudo_inertia(*cloud_properties(masses, points)[:3])
    J_moved = pseudo_inertia(*cloud_properties(masses, moved)[:3])
    np.testing.assert_allclose(J_moved, T @ J @ T.T, rtol=1e-12, atol=1e-13)


def test_pseudo_inertia_symbolic_gives_sympy_matrix():
    m, x = sp.symbols("m x", positive=True)
    J = pseudo_inertia(m, (x, 0, 0), [[0, 0, 0]] * 3)
    assert isinstance(J, sp.MatrixBase)
    assert sp.simplify(J[0, 0] - m * x**2) == 0
    assert J[0, 3] == m * x and J[3, 3] == m


# -- mass_properties ------------------------------------------------------------------------
def test_mass_properties_recovers_the_cloud(rng):
    masses, points = rng.uniform(0.1, 2.0, 9), rng.uniform(-1, 1, (9, 3))
    mass, com, inertia, J = cloud_properties(masses, points)
    m, c, I = mass_properties(J)
    assert m == pytest.approx(mass, rel=1e-14)
    np.testing.assert_allclose(c, com, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(I, inertia, rtol=1e-11, atol=1e-13)


@pytest.mark.parametrize("mass", [0.0, -1.0])
def test_mass_properties_needs_positive_mass(mass):
    J = np.zeros((4, 4))
    J[3, 3] = mass
    with pytest.raises(ValueError, match="positive mass"):
        mass_properties(J)


# -- rod (paper eq 33) ----------------------------------------------------------------------
def test_rod_is_paper_eq_33():
    m, l = 4.0, 0.4
    expected = np.zeros((4, 4))
    expected[0, 0], expected[0, 3], expected[3, 0], expected[3, 3] = m * l**2 / 3, -m * l / 2, -m * l / 2, m
    np.testing.assert_allclose(pseudo_inertia(m, *rod(m, l)), expected, rtol=1e-15, atol=1e-15)


def test_rod_eq_33_symbolic():
    m, l = sp.symbols("m l", positive=True)
    J = pseudo_inertia(m, *rod(m, l))
    expected = sp.zeros(4, 4)
    expected[0, 0], expected[0, 3], expected[3, 0], expected[3, 3] = m * l**2 / 3, -m * l / 2, -m * l / 2, m
    assert sp.simplify(J - expected) == sp.zeros(4, 4)


@pytest.mark.parametrize("axis", ["-x", "+x", "-y", "+y", "-z", "+z", "x", "y", "z"])
def test_rod_along_any_axis(axis):
    m, l = 2.0, 0.6
    sign, index = (-1 if axis.startswith("-") else 1), "xyz".index(axis[-1])
    com, inertia = rod(m, l, axis)
    expected_com = np.zeros(3)
    expected_com[index] = sign * l / 2
    np.testing.assert_allclose(com, expected_com, rtol=1e-15)
    moments = np.full(3, m * l**2 / 12)
    moments[index] = 0.0  # a slender rod has no inertia about its own axis
    np.testing.assert_allclose(np.asarray(inertia, float), np.diag(moments), rtol=1e-15)
    J = pseudo_inertia(m, com, inertia)
    assert J[index, index] == pytest.approx(m * l**2 / 3)
    assert J[index, 3] == pytest.approx(sign * m * l / 2)


@pytest.mark.parametrize("axis", ["w", "x-", "", "-q", None, 3])
def test_rod_rejects_unknown_axis(axis):
    with pytest.raises(ValueError, match="axis"):
        rod(1.0, 1.0, axis)


# -- box_section (paper Fig. 2) ---------------------------------------------------------------
def test_box_section_hollow_tube_against_beam_formulas():
    l, w, h, t, rho = 0.4, 0.08, 0.06, 0.005, 2700.0
    wi, hi = w - 2 * t, h - 2 * t
    area = w * h - wi * hi
    mass = rho * l * area
    # textbook: polar term from the section's second moments of area, transverse from
    # ρ l I_area + m l²/12 (parallel axes through the centre of mass)
    I_area_y = (w * h**3 - wi * hi**3) / 12  # bending about the width direction (y): height along z
    I_area_z = (h * w**3 - hi * wi**3) / 12
    expected = np.diag([rho * l * (I_area_y + I_area_z),
                        rho * l * I_area_y + mass * l**2 / 12,
                        rho * l * I_area_z + mass * l**2 / 12])
    m, com, inertia = box_section(l, w, h, t, rho)
    assert m == pytest.approx(mass, rel=1e-14)
    assert m == pytest.approx(rho * l * 2 * t * (w + h - 2 * t), rel=1e-14)  # wall area by perimeter
    np.testing.assert_allclose(com, [-l / 2, 0, 0], rtol=1e-15)
    np.testing.assert_allclose(np.asarray(inertia), expected, rtol=1e-12)


def test_box_section_docstring_tube_is_about_1_62_kg():
    # 0.4 m, 80 × 80 mm, 5 mm wall, 2700 kg/m³: 2700 · 0.4 · (0.08² − 0.07²) = 1.62 kg
    assert box_section(0.4, 0.08, 0.08, 0.005, 2700.0)[0] == pytest.approx(1.62, rel=1e-12)


def test_box_section_solid_bar_when_walls_meet():
    l, w, h, rho = 0.3, 0.04, 0.1, 7850.0
    m, _, inertia = box_section(l, w, h, w / 2, rho)
    mass = rho * l * w * h
    assert m == pytest.approx(mass, rel=1e-14)
    np.testing.assert_allclose(np.asarray(inertia), mass / 12 * np.diag([w**2 + h**2, l**2 + h**2, l**2 + w**2]),
                               rtol=1e-12)


@pytest.mark.parametrize("axis, width_axis, height_axis", [("-y", 2, 0), ("+z", 0, 1), ("x", 1, 2)])
def test_box_section_axis_permutes_width_and_height(axis, width_axis, height_axis):
    l, w, h, rho = 0.5, 0.02, 0.06, 1000.0
    m, com, inertia = box_section(l, w, h, w / 2, rho, axis=axis)
    index = "xyz".index(axis[-1])
    sign = -1 if axis.startswith("-") else 1
    assert com[index] == pytest.approx(sign * l / 2) and sum(abs(c) for c in com) == pytest.approx(l / 2)
    moments = np.diag(np.asarray(inertia))
    assert moments[index] == pytest.approx(m * (w**2 + h**2) / 12)
    assert moments[width_axis] == pytest.approx(m * (l**2 + h**2) / 12)  # about the width direction
    assert moments[height_axis] == pytest.approx(m * (l**2 + w**2) / 12)


@pytest.mark.parametrize("args", [
    (0.4, 0.08, 0.08, 0.05, 2700.0),   # walls thicker than half the section
    (0.4, 0.08, 0.08, 0.0, 2700.0),    # no wall
    (0.0, 0.08, 0.08, 0.005, 2700.0),  # no length
    (0.4, 0.08, 0.08, 0.005, -1.0),    # negative density
])
def test_box_section_rejects_impossible_sections(args):
    with pytest.raises(ValueError, match="box section"):
        box_section(*args)


def test_box_section_rejects_unknown_axis():
    with pytest.raises(ValueError, match="axis"):
        box_section(0.4, 0.08, 0.08, 0.005, 2700.0, axis="u")


# -- consistency_problems -------------------------------------------------------------------
def test_consistent_bodies_have_no_problems(rng):
    assert consistency_problems(1.0, np.diag([0.1, 0.2, 0.3])) == []
    assert consistency_problems(1.0, np.diag([0.1, 0.1, 0.2])) == []  # flat plate: equality
    assert consistency_problems(0.0, np.zeros((3, 3))) == []  # a massless link
    A = rng.normal(size=(3, 3))
    S = A @ A.T
    assert consistency_problems(2.0, np.trace(S) * np.eye(3) - S) == []
    # rounding in published data is tolerated (relative 1e-9 of the largest moment)
    assert consistency_problems(1.0, np.diag([0.1, 0.1, 0.2 + 1e-12])) == []


def test_consistency_negative_mass():
    assert consistency_problems(-0.5, np.zeros((3, 3))) == [("mass", "-0.5 kg is negative")]


def test_consistency_non_symmetric():
    inertia = np.diag([0.1, 0.2, 0.3])
    inertia[0, 1] = 0.01
    [(field, message)] = consistency_problems(1.0, inertia)
    assert field == "inertia" and "not symmetric" in message


def test_consistency_negative_principal_moment():
    [(field, message)] = consistency_problems(1.0, np.diag([-0.1, 0.2, 0.3]))
    assert field == "inertia" and "negative" in message


def test_consistency_triangle_inequality_on_principal_moments():
    # diag(0.1, 0.1, 0.3) rotated about x: the same principal moments, off-diagonal entries
    c, s = np.cos(0.4), np.sin(0.4)
    R = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    [(field, message)] = consistency_problems(1.0, R @ np.diag([0.1, 0.1, 0.3]) @ R.T)
    assert field == "inertia" and "triangle inequality" in message


def test_consistency_massless_body_with_inertia():
    # ∫ (...) dm over zero mass is zero: inertia without mass is not a rigid body (and the
    # two dynamics algorithms would disagree on it: N-E takes inertia from the mass properties)
    [(field, message)] = consistency_problems(0.0, np.diag([0.1, 0.1, 0.1]))
    assert field == "inertia" and "mass" in message


def test_is_symbolic():
    x = sp.Symbol("x")
    assert not is_symbolic(1.0, [2.0, 3.0], np.eye(2), sp.pi, sp.Integer(3))
    assert is_symbolic(x)
    assert is_symbolic([1.0, [2.0, x]])
    assert is_symbolic(sp.Matrix([1, x]))


def test_a_rod_too_long_to_square_is_a_one_line_error_not_an_overflow():
    """1e300 m squared overflows a float: the rod's inertia is inf, which the link refuses in one line."""
    from ledlib import LedlibError, paper_arm

    assert rod(1.0, 1e300)[1][1][1] == np.inf
    with pytest.raises(LedlibError, match=r"paper_arm: link 2: field 'inertia': inf is not finite"):
        paper_arm(lengths=(0.4, 1e300, 0.35, 0.15))
