"""Link and Manipulator on robots whose dynamics is known by hand.

* a uniform rod pendulum: ``T = (m l²/3) q̈ + m g (l/2) cos q``;
* a vertical slider: ``T = m (q̈ + g)``;
* the polar (R-P) arm: ``D = diag(I₁ + m₂ r², m₂)``, ``h = (2 m₂ r ṙ θ̇, −m₂ r θ̇²)``;
* the textbook two-link planar arm (closed forms in ``conftest.Planar2``);
* the paper's arm: gravity torques and D₁₁ from rod geometry.

No expected number comes from running ledlib.
"""

import numpy as np
import pytest
import sympy as sp

from ledlib import LedlibError, Link, Manipulator, paper_arm
from ledlib.dynamics.chain import NumericChain

G = 9.81


def rod_link(m, l, **kw):
    """A uniform rod of mass m and length l ending at its frame's origin, along −x."""
    return Link(a=l, mass=m, com=(-l / 2, 0, 0), inertia=np.diag([0, m * l**2 / 12, m * l**2 / 12]), **kw)


def pendulum(m=2.0, l=0.8):
    """Swings in the vertical x0-y0 plane (gravity −g along y0)."""
    return Manipulator([rod_link(m, l)], gravity=(0, -G, 0))


def polar_arm(m1=1.0, I1=0.3, m2=2.0, gravity=(0, -G, 0)):
    """Revolute joint about z0, then a slider along z1 = (−sin q1, cos q1, 0) carrying a point
    mass m2; link 1 is a disc whose axis y1 is −z0 (moment I1 about z0)."""
    return Manipulator([
        Link(alpha=-np.pi / 2, mass=m1, inertia=np.diag([I1 / 2, I1, I1 / 2])),
        Link(joint="prismatic", mass=m2),
    ], gravity=gravity)


# -- Link -----------------------------------------------------------------------------------
def test_link_attributes_and_defaults():
    link = Link()
    assert (link.a, link.alpha, link.d, link.theta, link.mass) == (0.0, 0.0, 0.0, 0.0, 0.0)
    assert link.joint == "revolute" and link.moves and link.name is None and link.physical_check
    np.testing.assert_array_equal(link.com, np.zeros(3))
    np.testing.assert_array_equal(link.inertia, np.zeros((3, 3)))
    assert not Link(joint="fixed").moves and Link(joint="prismatic").moves


def test_link_stores_parameters_as_floats():
    link = Link(a=1, alpha=sp.pi / 2, d=np.float32(0.5), theta=-1, joint="prismatic", mass=3,
                com=[1, 2, 3], inertia=np.diag([1, 2, 2]).tolist(), name="arm")
    assert link.alpha == pytest.approx(np.pi / 2, rel=1e-15) and isinstance(link.alpha, float)
    assert (link.a, link.d, link.theta, link.mass, link.name) == (1.0, 0.5, -1.0, 3.0, "arm")
    assert link.com.dtype == float and link.com.tolist() == [1.0, 2.0, 3.0]
    assert link.inertia.shape == (3, 3) and link.inertia[1, 1] == 2.0
    assert not link.is_symbolic


def test_link_pseudo_inertia_is_rod_eq_33():
    m, l = 4.0, 0.4
    J = rod_link(m, l).pseudo_inertia()
    expected = np.zeros((4, 4))
    expected[0, 0], expected[0, 3], expected[3, 0], expected[3, 3] = m * l**2 / 3, -m * l / 2, -m * l / 2, m
    np.testing.assert_allclose(J, expected, atol=1e-15)


def test_link_replace_copies_and_changes():
    link = rod_link(1.0, 0.5, name="upper", theta=0.2)
    heavier = link.replace(mass=2.0)
    assert heavier.mass == 2.0 and link.mass == 1.0
    assert (heavier.a, heavier.theta, heavier.name, heavier.joint) == (0.5, 0.2, "upper", "revolute")
    np.testing.assert_array_equal(heavier.com, link.com)
    np.testing.assert_array_equal(heavier.inertia, link.inertia)
    assert link.replace(joint="fixed").joint == "fixed"


def test_link_repr():
    assert repr(Link(a=0.4, joint="prismatic", mass=1.0)) == (
        "Link(a=0.4, alpha=0.0, d=0.0, theta=0.0, joint='prismatic', mass=1.0)")


def test_symbolic_link():
    m, l = sp.symbols("m l", positive=True)
    link = Link(a=l, mass=m, com=(-l / 2, 0, 0))
    assert link.is_symbolic and isinstance(link.com, sp.MatrixBase)
    assert link.pseudo_inertia()[0, 3] == -m * l / 2


# -- Manipulator basics ---------------------------------------------------------------------
def test_manipulator_attributes():
    links = [Link(), Link(joint="fixed"), Link(joint="prismatic")]
    robot = Manipulator(links, gravity=(1, 2, 3))
    assert robot.n == 2 and robot.links == tuple(links) and robot.joint_numbers == (1, 2)
    assert robot.gravity.tolist() == [1.0, 2.0, 3.0]
    np.testing.assert_array_equal(Manipulator([Link()]).gravity, [0, 0, -G])
    assert repr(robot) == "Manipulator(RFP, n=2, joints=(1, 2))"
    assert Manipulator(links, joint_numbers=(3, 5)).joint_numbers == (3, 5)
    assert isinstance(robot.chain(), NumericChain) and robot.chain() is robot.chain()


def test_robot_pseudo_inertia_counts_fixed_links():
    a, b, c = rod_link(1.0, 0.5), Link(joint="fixed", mass=2.0, com=(0.1, 0, 0)), rod_link(3.0, 0.2)
    robot = Manipulator([a, b, c])
    for i, link in enumerate((a, b, c), start=1):
        np.testing.assert_array_equal(robot.pseudo_inertia(i), link.pseudo_inertia())


# -- fkine ----------------------------------------------------------------------------------
def test_fkine_planar_arm_by_hand(planar2):
    q = np.array([0.4, -1.1])
    T = planar2.robot().fkine(q)
    assert T.shape == (3, 4, 4)
    np.testing.assert_array_equal(T[0], np.eye(4))
    tip = [planar2.l1 * np.cos(q[0]) + planar2.l2 * np.cos(q.sum()),
           planar2.l1 * np.sin(q[0]) + planar2.l2 * np.sin(q.sum()), 0]
    np.testing.assert_allclose(T[2][:3, 3], tip, atol=1e-15)
    np.testing.assert_allclose(T[2][:3, 0], [np.cos(q.sum()), np.sin(q.sum()), 0], atol=1e-15)


def test_fkine_batched_shape_and_values(planar2):
    robot = planar2.robot()
    q = np.array([[0.1, 0.2], [0.3, -0.4], [1.0, 2.0]])
    T = robot.fkine(q)
    assert T.shape == (3, 3, 4, 4)
    for s in range(3):
        np.testing.assert_allclose(T[s], robot.fkine(q[s]), atol=1e-15)


def test_fkine_includes_fixed_frames_and_prismatic_offset():
    robot = Manipulator([Link(joint="prismatic", d=0.2), Link(joint="fixed", a=0.3, theta=np.pi / 2)])
    T = robot.fkine([0.5])
    assert T.shape == (3, 4, 4)
    np.testing.assert_allclose(T[1][:3, 3], [0, 0, 0.7], atol=1e-15)  # d = offset + q
    np.testing.assert_allclose(T[2][:3, 3], [0, 0.3, 0.7], atol=1e-15)  # a along x rotated to y


def test_paper_arm_fkine_at_zero(paper):
    # column 0.4 m, then 0.4 + 0.35 + 0.15 m straight out along x0
    np.testing.assert_allclose(paper.fkine(np.zeros(4))[-1][:3, 3], [0.9, 0, 0.4], atol=1e-15)


# -- dynamics on hand-solved robots -----------------------------------------------------------
@pytest.mark.parametrize("method", ["lagrange-euler", "newton-euler"])
def test_rod_pendulum(method):
    m, l = 2.0, 0.8
    robot = pendulum(m, l)
    for q, qd, qdd in [(0.0, 0.0, 0.0), (0.7, 1.3, -2.0), (-2.1, -0.4, 0.9)]:
        expected = m * l**2 / 3 * qdd + m * G * l / 2 * np.cos(q)
        assert robot.inverse_dynamics([q], [qd], [qdd], method=method)[0] == pytest.approx(expected, rel=1e-12)
    q = np.array([0.7])
    assert robot.inertia_matrix(q)[0, 0] == pytest.approx(m * l**2 / 3, rel=1e-13)
    assert robot.gravity_terms(q)[0] == pytest.approx(m * G * l / 2 * np.cos(0.7), rel=1e-13)
    assert robot.velocity_terms(q, [3.0])[0] == pytest.approx(0.0, abs=1e-13)


def test_rod_pendulum_forward_dynamics():
    m, l, q, tau = 2.0, 0.8, 0.3, 5.0
    qdd = (tau - m * G * l / 2 * np.cos(q)) / (m * l**2 / 3)
    assert pendulum(m, l).forward_dynamics([q], [1.5], [tau])[0] == pytest.approx(qdd, rel=1e-12)


def test_pendulum_u_matrices_are_derivatives_of_the_dh_transform():
    l, q = 0.8, 0.6
    c, s = np.cos(q), np.sin(q)
    U = pendulum(l=l).u_matrices([q])
    U2 = pendulum(l=l).u2_matrices([q])
    assert U.shape == (1, 1, 4, 4) and U2.shape == (1, 1, 1, 4, 4)
    dA = np.array([[-s, -c, 0, -l * s], [c, -s, 0, l * c], [0, 0, 0, 0], [0, 0, 0, 0]])
    d2A = np.array([[-c, s, 0, -l * c], [-s, -c, 0, -l * s], [0, 0, 0, 0], [0, 0, 0, 0]])
    np.testing.assert_allclose(U[0, 0], dA, atol=1e-15)
    np.testing.assert_allclose(U2[0, 0, 0], d2A, atol=1e-15)


@pytest.mark.parametrize("method", ["lagrange-euler", "newton-euler"])
def test_vertical_slider(method):
    m = 3.0
    robot = Manipulator([Link(joint="prismatic", d=0.2, mass=m, com=(0, 0, -0.1),
                              inertia=np.diag([0.01, 0.01, 0.002]))])
    for q, qd, qdd in [(0.0, 0.0, 0.0), (0.4, -1.0, 2.5)]:
        assert robot.inverse_dynamics([q], [qd], [qdd], method=method)[0] == pytest.approx(m * (qdd + G), rel=1e-13)
    assert robot.inertia_matrix([0.3])[0, 0] == pytest.approx(m, rel=1e-14)
    assert robot.gravity_terms([0.3])[0] == pytest.approx(m * G, rel=1e-14)
    # U_11 = ∂T/∂d: only the translation column moves, along z0
    expected = np.zeros((4, 4))
    expected[2, 3] = 1.0
    np.testing.assert_allclose(robot.u_matrices([0.3])[0, 0], expected, atol=1e-15)


def test_polar_arm_coefficients():
    m1, I1, m2 = 1.0, 0.3, 2.0
    robot = polar_arm(m1, I1, m2)
    q, qd, qdd = np.array([0.5, 0.7]), np.array([1.2, -0.8]), np.array([0.3, 2.0])
    r = q[1]
    np.testing.assert_allclose(robot.fkine(q)[2][:3, 3], [-r * np.sin(q[0]), r * np.cos(q[0]), 0], atol=1e-15)
    np.testing.assert_allclose(robot.inertia_matrix(q), np.diag([I1 + m2 * r**2, m2]), atol=1e-14)
    h = [2 * m2 * r * qd[0] * qd[1], -m2 * r * qd[0] ** 2]
    np.testing.assert_allclose(robot.velocity_terms(q, qd), h, atol=1e-14)
    H = np.zeros((2, 2, 2))
    H[0, 0, 1] = H[0, 1, 0] = m2 * r
    H[1, 0, 0] = -m2 * r
    np.testing.assert_allclose(robot.christoffel(q), H, atol=1e-14)
    C = [-m2 * G * r * np.sin(q[0]), m2 * G * np.cos(q[0])]  # P = m2 g y2, y2 = r cos q1
    np.testing.assert_allclose(robot.gravity_terms(q), C, atol=1e-13)
    T = np.diag([I1 + m2 * r**2, m2]) @ qdd + h + C
    for method in ("lagrange-euler", "newton-euler"):
        np.testing.assert_allclose(robot.inverse_dynamics(q, qd, qdd, method=method), T, rtol=1e-13, atol=1e-13)


def test_planar2_against_textbook(planar2):
    robot = planar2.robot()
    rng = np.random.default_rng(7)
    for q, qd, qdd in rng.uniform(-3, 3, (5, 3, 2)):
        np.testing.assert_allclose(robot.inertia_matrix(q), planar2.D(q), rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(robot.velocity_terms(q, qd), planar2.h(q, qd), rtol=1e-12, atol=1e-13)
        np.testing.assert_allclose(robot.christoffel(q), planar2.christoffel(q), atol=1e-13)
        np.testing.assert_allclose(robot.gravity_terms(q), planar2.C(q), rtol=1e-12, atol=1e-12)
        T = planar2.D(q) @ qdd + planar2.h(q, qd) + planar2.C(q)
        for method in ("lagrange-euler", "newton-euler"):
            np.testing.assert_allclose(robot.inverse_dynamics(q, qd, qdd, method=method), T, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(robot.forward_dynamics(q, qd, T), qdd, rtol=1e-10, atol=1e-10)


def test_planar2_u_matrices_vanish_above_the_diagonal(planar2):
    U = planar2.robot().u_matrices([0.3, 0.4])
    U2 = planar2.robot().u2_matrices([0.3, 0.4])
    assert not U[0, 1].any()
    assert not U2[0, 1].any() and not U2[0, 0, 1].any()
    # joint 1 turns the whole arm: U_21 is ∂T_0^2/∂q1 = Q T_0^2
    Q = np.array([[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]])
    np.testing.assert_allclose(U[1, 0], Q @ planar2.robot().fkine([0.3, 0.4])[2], atol=1e-15)


def test_fixed_links_are_lumped_into_the_moving_link_before():
    # two halves of a uniform rod, the second on a fixed link, are one rod pendulum
    m, l = 2.0, 0.8
    half = rod_link(m / 2, l / 2)
    robot = Manipulator([half, half.replace(joint="fixed")], gravity=(0, -G, 0))
    assert robot.n == 1
    for method in ("lagrange-euler", "newton-euler"):
        T = robot.inverse_dynamics([0.7], [1.3], [-2.0], method=method)[0]
        assert T == pytest.approx(m * l**2 / 3 * -2.0 + m * G * l / 2 * np.cos(0.7), rel=1e-12)


def test_fixed_link_before_the_first_joint_moves_the_base():
    # a fixed base link turned by 90° about z0 (its own mass sits on the base and costs nothing)
    m, l, q = 2.0, 0.8, 0.4
    robot = Manipulator([Link(joint="fixed", theta=np.pi / 2, d=0.3, mass=5.0), rod_link(m, l)],
                        gravity=(0, -G, 0))
    expected = m * G * l / 2 * np.cos(q + np.pi / 2)
    for method in ("lagrange-euler", "newton-euler"):
        assert robot.inverse_dynamics([q], [0.0], [0.0], method=method)[0] == pytest.approx(expected, rel=1e-12)


# -- the paper's arm --------------------------------------------------------------------------
def paper_gravity(q, m, l, payload=0.0):
    """C₂..C₄ of the paper arm by hand: g × lever arms of the rod centres (and the payload)."""
    c2, c23, c234 = np.cos(q[1]), np.cos(q[1] + q[2]), np.cos(q[1] + q[2] + q[3])
    _, m2, m3, m4 = m
    _, l2, l3, l4 = l
    m4p = m4 + payload
    lever4 = (m4 / 2 + payload) * l4 * c234
    return G * np.array([
        0.0,
        m2 * l2 / 2 * c2 + m3 * (l2 * c2 + l3 / 2 * c23) + m4p * (l2 * c2 + l3 * c23) + lever4,
        m3 * l3 / 2 * c23 + m4p * l3 * c23 + lever4,
        lever4,
    ])


def paper_D11(q, m, l):
    """Moment of inertia about the vertical joint-1 axis: slender rods in a vertical plane
    through the axis, running from horizontal distance ρa to ρb: m (ρa² + ρa ρb + ρb²)/3."""
    rho = np.cumsum([0.0, l[1] * np.cos(q[1]), l[2] * np.cos(q[1] + q[2]), l[3] * np.cos(q[1:].sum())])
    return sum(mass * (a * a + a * b + b * b) / 3 for mass, a, b in zip(m[1:], rho[:-1], rho[1:], strict=True))


def test_paper_arm_defaults_come_from_the_data_file(paper):
    assert [link.mass for link in paper.links] == [8.0, 5.0, 3.0, 1.5]
    assert paper.links[0].d == 0.4 and [link.a for link in paper.links[1:]] == [0.4, 0.35, 0.15]
    assert paper.links[0].alpha == pytest.approx(np.pi / 2, rel=1e-15)
    assert paper.gravity.tolist() == [0.0, 0.0, -G]


def test_paper_arm_gravity_by_hand(rng, paper):
    m, l = (8.0, 5.0, 3.0, 1.5), (0.4, 0.4, 0.35, 0.15)
    for q in rng.uniform(-np.pi, np.pi, (10, 4)):
        C = paper.gravity_terms(q)
        assert C[0] == pytest.approx(0.0, abs=1e-12)  # joint 1's axis is parallel to gravity
        np.testing.assert_allclose(C, paper_gravity(q, m, l), rtol=1e-12, atol=1e-12)


def test_paper_arm_payload_gravity_by_hand(rng):
    m, l, payload = (2.0, 3.0, 2.0, 1.0), (0.5, 0.6, 0.5, 0.2), 1.7
    robot = paper_arm(masses=m, lengths=l, payload=payload)
    for q in rng.uniform(-np.pi, np.pi, (5, 4)):
        np.testing.assert_allclose(robot.gravity_terms(q), paper_gravity(q, m, l, payload), rtol=1e-12, atol=1e-12)


def test_paper_arm_D11_by_hand(rng):
    m, l = (8.0, 5.0, 3.0, 1.5), (0.4, 0.4, 0.35, 0.15)
    robot = paper_arm(masses=m, lengths=l)
    for q in rng.uniform(-np.pi, np.pi, (10, 4)):
        D = robot.inertia_matrix(q)
        assert D[0, 0] == pytest.approx(paper_D11(q, m, l), rel=1e-12)
        assert D[3, 3] == pytest.approx(m[3] * l[3] ** 2 / 3, rel=1e-12)  # the wrist rod about joint 4
        # the planar sub-arm: D₃₃ = m₃ l₃²/3 + m₄ (l₃² + l₄²/3 + l₃ l₄ cos q₄)
        assert D[2, 2] == pytest.approx(m[2] * l[2] ** 2 / 3 + m[3] * (l[2] ** 2 + l[3] ** 2 / 3
                                                                        + l[2] * l[3] * np.cos(q[3])), rel=1e-12)


def test_paper_arm_symbolic_parameters():
    m = sp.symbols("m1:5", positive=True)
    l = sp.symbols("l1:5", positive=True)
    robot = paper_arm(masses=m, lengths=l)
    assert robot.is_symbolic
    assert robot.pseudo_inertia(3)[0, 3] == -l[2] * m[2] / 2
    assert robot.pseudo_inertia(3)[0, 0] == l[2] ** 2 * m[2] / 3


def test_paper_arm_payload_equals_with_payload():
    q = [0.1, 0.2, -0.3, 0.4]
    expected = paper_arm().with_payload(2.0).inertia_matrix(q)
    np.testing.assert_allclose(paper_arm(payload=2.0).inertia_matrix(q), expected, rtol=1e-14)


# -- lock -----------------------------------------------------------------------------------
def test_lock_planar2_by_hand(planar2):
    robot = planar2.robot()
    outer = robot.lock(2, at=0.9)  # one rigid body turning about joint 1
    assert outer.n == 1 and outer.joint_numbers == (1,) and outer.links[1].joint == "fixed"
    assert outer.inertia_matrix([0.3])[0, 0] == pytest.approx(planar2.D([0.3, 0.9])[0, 0], rel=1e-13)
    assert outer.gravity_terms([0.3])[0] == pytest.approx(planar2.C([0.3, 0.9])[0], rel=1e-13)
    inner = robot.lock(1, at=-0.5)
    assert inner.n == 1 and inner.joint_numbers == (2,)
    assert inner.inertia_matrix([0.3])[0, 0] == pytest.approx(planar2.D([-0.5, 0.3])[1, 1], rel=1e-13)
    assert inner.gravity_terms([0.3])[0] == pytest.approx(planar2.C([-0.5, 0.3])[1], rel=1e-13)
    np.testing.assert_array_equal(robot.gravity, outer.gravity)


def test_lock_prismatic_joint():
    m1, I1, m2, r = 1.0, 0.3, 2.0, 0.6
    locked = polar_arm(m1, I1, m2, gravity=(0, 0, -G)).lock(2, at=r)
    assert locked.links[1].d == pytest.approx(r) and locked.links[1].joint == "fixed"
    assert locked.inertia_matrix([0.2])[0, 0] == pytest.approx(I1 + m2 * r**2, rel=1e-13)


def test_lock_keeps_original_joint_numbers(paper):
    locked = paper.lock(2, at=0.3)
    assert locked.n == 3 and locked.joint_numbers == (1, 3, 4)
    # ``joint`` is the number a person reads: after locking 2, joint 3 is still called 3
    with pytest.raises(LedlibError, match="out of range"):
        locked.lock(2, at=0.1)
    twice = locked.lock(3, at=0.1)
    assert twice.joint_numbers == (1, 4)
    assert twice.links[2].joint == "fixed" and twice.links[2].theta == pytest.approx(0.1)
    assert paper.n == 4  # the original is unchanged


def test_lock_accepts_numpy_integers(paper):
    assert paper.lock(np.int64(4), at=0.0).joint_numbers == (1, 2, 3)


# -- with_payload ---------------------------------------------------------------------------
def test_with_payload_on_the_pendulum_by_hand():
    m, l, mp, q, qdd = 2.0, 0.8, 1.5, 0.7, -1.2
    at_tip = pendulum(m, l).with_payload(mp)
    expected = (m * l**2 / 3 + mp * l**2) * qdd + (m / 2 + mp) * G * l * np.cos(q)
    assert at_tip.inverse_dynamics([q], [0.4], [qdd])[0] == pytest.approx(expected, rel=1e-12)
    inboard = pendulum(m, l).with_payload(mp, com=(-0.1, 0, 0))  # 0.7 m from the joint
    r = l - 0.1
    expected = (m * l**2 / 3 + mp * r**2) * qdd + (m * l / 2 + mp * r) * G * np.cos(q)
    assert inboard.inverse_dynamics([q], [0.4], [qdd])[0] == pytest.approx(expected, rel=1e-12)


def test_with_payload_adds_a_point_mass_to_the_last_link():
    robot = Manipulator([rod_link(1.0, 0.5), rod_link(2.0, 0.4, name="tool")], joint_numbers=(1, 3))
    c = np.array([0.05, 0.1, -0.02])
    loaded = robot.with_payload(0.5, com=c)
    last = loaded.links[-1]
    assert last.mass == pytest.approx(2.5) and last.name == "tool"
    np.testing.assert_allclose(last.com, (2.0 * np.array([-0.2, 0, 0]) + 0.5 * c) / 2.5, rtol=1e-14)
    ch = np.append(c, 1.0)
    np.testing.assert_allclose(last.pseudo_inertia(), robot.links[-1].pseudo_inertia() + 0.5 * np.outer(ch, ch),
                               atol=1e-15)
    assert loaded.links[0].mass == 1.0 and loaded.joint_numbers == (1, 3)
    np.testing.assert_array_equal(loaded.gravity, robot.gravity)


def test_zero_payload_changes_nothing(planar2):
    robot = planar2.robot()
    same = robot.with_payload(0.0)
    np.testing.assert_array_equal(same.inertia_matrix([0.1, 0.2]), robot.inertia_matrix([0.1, 0.2]))
    massless = Manipulator([Link(a=0.3)]).with_payload(0.0)
    assert massless.links[-1].mass == 0.0


def test_payload_on_a_massless_last_link():
    robot = Manipulator([Link(a=0.5)], gravity=(0, -G, 0)).with_payload(2.0)
    assert robot.links[0].mass == 2.0 and robot.links[0].com.tolist() == [0.0, 0.0, 0.0]
    assert robot.gravity_terms([0.0])[0] == pytest.approx(2.0 * G * 0.5, rel=1e-14)


# -- input conventions ----------------------------------------------------------------------
def test_single_and_batched_shapes(planar2):
    robot = planar2.robot()
    q = np.zeros((4, 2))
    assert robot.inertia_matrix(q).shape == (4, 2, 2)
    assert robot.velocity_terms(q, q).shape == (4, 2) and robot.gravity_terms(q).shape == (4, 2)
    assert robot.u_matrices(q).shape == (4, 2, 2, 4, 4) and robot.u2_matrices(q).shape == (4, 2, 2, 2, 4, 4)
    assert robot.christoffel(q).shape == (4, 2, 2, 2)
    assert robot.inverse_dynamics(q, q, q).shape == (4, 2) and robot.forward_dynamics(q, q, q).shape == (4, 2)
    assert robot.inertia_matrix([0, 0]).shape == (2, 2) and robot.inverse_dynamics([0, 0], [0, 0], [0, 0]).shape == (2,)


def test_inputs_may_be_lists_tuples_and_ints(planar2):
    robot = planar2.robot()
    np.testing.assert_array_equal(robot.inertia_matrix((0, 1)), robot.inertia_matrix(np.array([0.0, 1.0])))


def test_numeric_methods_refuse_symbolic_models():
    robot = paper_arm(masses=sp.symbols("m1:5"), lengths=(0.4, 0.4, 0.35, 0.15))
    with pytest.raises(LedlibError, match="symbolic"):
        robot.inertia_matrix(np.zeros(4))


def test_batches_larger_than_one_sample_block(paper):
    # ledlib works through long trajectories in blocks of samples: results must not depend on them
    from ledlib.model.manipulator import SAMPLE_BLOCK

    rng = np.random.default_rng(3)
    N = SAMPLE_BLOCK + 5
    q, qd, qdd = rng.uniform(-2, 2, (3, N, 4))
    for name, f in [("D", lambda *x: paper.inertia_matrix(x[0])), ("T L-E", paper.inverse_dynamics),
                    ("T N-E", lambda *x: paper.inverse_dynamics(*x, method="newton-euler")),
                    ("FD", paper.forward_dynamics), ("christoffel", lambda *x: paper.christoffel(x[0]))]:
        whole = f(q, qd, qdd)
        assert whole.shape[0] == N, name
        for part in (slice(0, 3), slice(SAMPLE_BLOCK - 2, N)):
            np.testing.assert_allclose(whole[part], f(q[part], qd[part], qdd[part]), rtol=1e-13, atol=1e-12,
                                       err_msg=name)


# -- empty batches, singular D, opt-out bodies ---------------------------------------------------
def test_empty_batches_keep_their_shapes(paper):
    empty = np.zeros((0, 4))
    assert paper.fkine(empty).shape == (0, 5, 4, 4)
    assert paper.inertia_matrix(empty).shape == (0, 4, 4)
    assert paper.christoffel(empty).shape == (0, 4, 4, 4)
    for method in ("lagrange-euler", "newton-euler"):
        assert paper.inverse_dynamics(empty, empty, empty, method=method).shape == (0, 4)
    assert paper.velocity_terms(empty, empty).shape == (0, 4)
    assert paper.forward_dynamics(empty, empty, empty).shape == (0, 4)


def test_forward_dynamics_refuses_a_singular_inertia_matrix(paper):
    # rods pointing straight up all lie on joint 1's axis: nothing resists joint 1, D_11 = 0
    upright = np.radians([[10.0, 20.0, 30.0, 40.0], [0.0, 90.0, 0.0, 0.0], [0.0, 90.0, 0.0, 0.0]])
    with pytest.raises(LedlibError, match=r"singular at 2 sample\(s\), the first at index 1, q = \[0.0, 1.570796"):
        paper.forward_dynamics(upright, np.zeros((3, 4)), np.ones((3, 4)))
    q = upright[0]
    assert np.allclose(paper.forward_dynamics(q, np.zeros(4), paper.gravity_terms(q)), 0.0)


def test_singular_sample_is_named_by_its_place_in_a_long_batch(paper):
    q = np.tile(np.radians([10.0, 20.0, 30.0, 40.0]), (5000, 1))
    q[4500] = np.radians([0.0, 90.0, 0.0, 0.0])  # beyond the first block of samples
    with pytest.raises(LedlibError, match="the first at index 4500"):
        paper.forward_dynamics(q, np.zeros_like(q), np.zeros_like(q))


@pytest.mark.parametrize("mass", [0.0, -1.5])
def test_both_methods_agree_on_opt_out_bodies(mass):
    # published data may break physical consistency; both methods must still model the same J
    with pytest.warns(UserWarning, match="physical_check=False"):
        odd = Link(a=0.3, alpha=0.4, mass=mass, com=(0.1, 0.0, 0.05), inertia=np.diag([0.02, 0.03, 0.04]),
                   physical_check=False)
    robot = Manipulator([Link(a=0.5, mass=2.0, com=(-0.25, 0, 0), inertia=np.diag([0.001, 0.04, 0.04])), odd])
    rng = np.random.default_rng(5)
    q, qd, qdd = rng.normal(size=(3, 20, 2))
    le = robot.inverse_dynamics(q, qd, qdd)
    ne = robot.inverse_dynamics(q, qd, qdd, method="newton-euler")
    assert np.allclose(le, ne, rtol=1e-12, atol=1e-12 * np.abs(le).max())


@pytest.mark.parametrize("robot", [paper_arm(), paper_arm(frozen=False), polar_arm()])
def test_coefficients_at_once_are_the_three_methods_exactly(robot):
    """One evaluation of the frames and U_ij for D, h and C gives the numbers of the three methods, in blocks too."""
    rng = np.random.default_rng(7)
    q, qd = rng.uniform(-2, 2, (5000, robot.n)), rng.uniform(-3, 3, (5000, robot.n))   # more than one block
    D, h, C = robot.coefficients(q, qd)
    assert np.array_equal(D, robot.inertia_matrix(q)) and np.array_equal(h, robot.velocity_terms(q, qd))
    assert np.array_equal(C, robot.gravity_terms(q))
    one = robot.coefficients(q[0], qd[0])
    assert [x.shape for x in one] == [(robot.n, robot.n), (robot.n,), (robot.n,)]
