"""Closed-form coefficients (ledlib.symbolic) against the numeric L-E and N-E, and the paper."""

import numpy as np
import pytest
import sympy as sp

from ledlib import LedlibError, Link, Manipulator, paper_arm
from ledlib.inertia import rod
from ledlib.symbolic import closed_form, exact, paper_arm_numeric, paper_notation

MASSES = sp.symbols("m1:5", positive=True)
LENGTHS = sp.symbols("l1:5", positive=True)
G = sp.Symbol("g", positive=True)
Q2_0 = sp.Symbol("q2_0", real=True)


@pytest.fixture(scope="module")
def full():
    return closed_form(paper_arm(masses=MASSES, lengths=LENGTHS, gravity=G))


@pytest.fixture(scope="module")
def locked():
    return closed_form(paper_arm(masses=MASSES, lengths=LENGTHS, gravity=G).lock(2, at=Q2_0))


def _random_parameters(rng):
    masses = rng.uniform(0.5, 6.0, 4)
    lengths = rng.uniform(0.1, 0.8, 4)
    values = {f"m{i}": masses[i - 1] for i in range(1, 5)}
    values.update({f"l{i}": lengths[i - 1] for i in range(1, 5)})
    values["g"] = rng.uniform(1.0, 20.0)
    return masses, lengths, values


def _rel(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_paper_arm_matches_numeric_lagrange_euler_and_newton_euler(full, seed):
    rng = np.random.default_rng(seed)
    masses, lengths, values = _random_parameters(rng)
    robot = paper_arm(masses=masses, lengths=lengths, gravity=values["g"])
    q, qd, qdd = (rng.uniform(-np.pi, np.pi, (20, 4)) for _ in range(3))
    f = full.numeric()
    tau = f.inverse_dynamics(q, qd, qdd, **values)
    assert _rel(tau, robot.inverse_dynamics(q, qd, qdd)) < 1e-10
    assert _rel(tau, robot.inverse_dynamics(q, qd, qdd, method="newton-euler")) < 1e-10
    assert _rel(f.inertia_matrix(q, **values), robot.inertia_matrix(q)) < 1e-10
    assert _rel(f.velocity_terms(q, qd, **values), robot.velocity_terms(q, qd)) < 1e-10
    assert _rel(f.gravity_terms(q, **values), robot.gravity_terms(q)) < 1e-10


def test_christoffel_and_trace_terms_match_the_trace_formulas(full):
    rng = np.random.default_rng(7)
    masses, lengths, values = _random_parameters(rng)
    robot = paper_arm(masses=masses, lengths=lengths, gravity=values["g"])
    q = rng.uniform(-np.pi, np.pi, 4)
    subs = {s: values[s.name] for s in full.parameters} | dict(zip(full.q, q, strict=True))
    H = robot.christoffel(q)
    U, J = robot.u_matrices(q), robot.chain().J
    for i in range(1, 5):
        for k in range(1, 5):
            for m in range(1, 5):
                assert float(full.christoffel(i, k, m).subs(subs)) == pytest.approx(H[i - 1, k - 1, m - 1], abs=1e-12)
            for j in range(1, 5):
                trace = np.trace(U[j - 1, i - 1] @ J[j - 1] @ U[j - 1, k - 1].T)
                assert float(full.trace_term(j, i, k).subs(subs)) == pytest.approx(trace, abs=1e-12)
    for j in range(1, 5):
        for i in range(1, 5):
            Gv = np.append(robot.gravity, 0.0)
            term = -Gv @ U[j - 1, i - 1] @ J[j - 1][:, 3]
            assert float(full.gravity_term(j, i).subs(subs)) == pytest.approx(term, abs=1e-10)


def test_locked_model_equals_full_model_with_joint_2_held(full, locked):
    keep = [0, 2, 3]
    hold = {full.q[1]: Q2_0, full.qd[1]: 0}
    assert locked.q == sp.symbols("q1 q3 q4", real=True)
    for a, i in enumerate(keep):
        for b, k in enumerate(keep):
            assert sp.simplify(sp.expand_trig(locked.D[a, b] - full.D[i, k].subs(hold))) == 0
        assert sp.simplify(sp.expand_trig(locked.C[a] - full.C[i].subs(hold))) == 0
        assert sp.simplify(sp.expand_trig(sp.expand(locked.h[a] - full.h[i].subs(hold)))) == 0


def test_locked_numeric_model_matches_numeric_lagrange_euler():
    robot = paper_arm().lock(2, at=0.3)
    f = closed_form(robot).numeric()
    rng = np.random.default_rng(3)
    q, qd, qdd = (rng.uniform(-2, 2, (10, 3)) for _ in range(3))
    assert _rel(f.inverse_dynamics(q, qd, qdd), robot.inverse_dynamics(q, qd, qdd)) < 1e-10


def test_general_robot_with_prismatic_fixed_links_and_products_of_inertia():
    rng = np.random.default_rng(11)

    def body():
        A = rng.normal(size=(3, 3)).round(1)
        return dict(mass=round(rng.uniform(0.5, 2), 1), com=(rng.normal(size=3) * 0.1).round(2),
                    inertia=A @ A.T * 0.01 + np.eye(3) * 0.05)

    links = [
        Link(a=0.1, alpha=np.pi / 2, d=0.3, theta=0.2, **body()),
        Link(a=0.05, alpha=-0.4, d=0.1, theta=0.3, joint="prismatic", **body()),
        Link(a=0.2, alpha=0.0, d=0.0, theta=0.5, joint="fixed", **body()),
        Link(a=0.3, alpha=np.pi / 2, d=0.05, theta=0.0, **body()),
    ]
    robot = Manipulator(links, gravity=(0.5, -1.0, -9.81))
    f = closed_form(robot).numeric()
    q, qd, qdd = (rng.uniform(-1, 1, (8, 3)) for _ in range(3))
    assert _rel(f.inverse_dynamics(q, qd, qdd), robot.inverse_dynamics(q, qd, qdd, method="newton-euler")) < 1e-10
    assert _rel(f.inertia_matrix(q), robot.inertia_matrix(q)) < 1e-10


def test_fu_gonzalez_lee_two_link_arm_exactly():
    m1, m2, l1, l2, g = sp.symbols("m1 m2 l1 l2 g", positive=True)
    links = [Link(a=l, alpha=0, mass=m, com=rod(m, l)[0], inertia=rod(m, l)[1]) for m, l in ((m1, l1), (m2, l2))]
    cf = closed_form(Manipulator(links, gravity=(0, -g, 0)))
    q1, q2 = cf.q
    qd1, qd2 = cf.qd
    c1, c2, s2, c12 = sp.cos(q1), sp.cos(q2), sp.sin(q2), sp.cos(q1 + q2)
    textbook_D = sp.Matrix([
        [m1 * l1**2 / 3 + m2 * l1**2 + m2 * l2**2 / 3 + m2 * l1 * l2 * c2, m2 * l2**2 / 3 + m2 * l1 * l2 * c2 / 2],
        [m2 * l2**2 / 3 + m2 * l1 * l2 * c2 / 2, m2 * l2**2 / 3],
    ])
    textbook_h = sp.Matrix([-m2 * l1 * l2 * s2 * qd2**2 / 2 - m2 * l1 * l2 * s2 * qd1 * qd2,
                            m2 * l1 * l2 * s2 * qd1**2 / 2])
    textbook_C = sp.Matrix([m1 * g * l1 * c1 / 2 + m2 * g * l2 * c12 / 2 + m2 * g * l1 * c1, m2 * g * l2 * c12 / 2])
    assert sp.simplify(cf.D - textbook_D) == sp.zeros(2, 2)
    assert sp.simplify(cf.h - textbook_h) == sp.zeros(2, 1)
    assert sp.simplify(cf.C - textbook_C) == sp.zeros(2, 1)


def test_d11_reads_as_squared_horizontal_reaches(full):
    q2, q3, q4 = full.q[1:]
    l2, l3, l4 = LENGTHS[1:]
    m2, m3, m4 = MASSES[1:]
    reach3 = l2 * sp.cos(q2) + l3 * sp.cos(q2 + q3) / 2
    assert sp.Pow(reach3, 2) in full.D[0, 0].atoms(sp.Pow)
    expected = (m2 * l2**2 * sp.cos(q2) ** 2 / 3 + m3 * reach3**2 + m3 * l3**2 * sp.cos(q2 + q3) ** 2 / 12
                + m4 * (l2 * sp.cos(q2) + l3 * sp.cos(q2 + q3) + l4 * sp.cos(q2 + q3 + q4) / 2) ** 2
                + m4 * l4**2 * sp.cos(q2 + q3 + q4) ** 2 / 12)
    assert sp.expand(full.D[0, 0] - expected) == 0
    assert not full.D[0, 0].has(sp.sin)


def test_paper_notation_and_exact_numbers():
    q2, q3 = sp.symbols("q2 q3", real=True)
    assert str(paper_notation(sp.cos(q2 + q3) * sp.sin(q3))) == "c_{23}*s_{3}"
    assert exact(1.5707963267948966, angle=True) == sp.pi / 2
    assert exact(0.25) == sp.Rational(1, 4)


def test_errors_name_what_is_wrong(full):
    with pytest.raises(LedlibError, match="christoffel: index k=5"):
        full.christoffel(1, 5, 1)
    with pytest.raises(LedlibError, match="missing"):
        full.numeric().gravity_terms(np.zeros(4), m2=1.0)
    with pytest.raises(LedlibError, match="shape"):
        full.numeric().inertia_matrix(np.zeros(3))
    q1 = sp.Symbol("q1")
    with pytest.raises(LedlibError, match="clash"):
        closed_form(Manipulator([Link(a=q1, mass=1.0)]))


def test_paper_arm_numeric_is_cached_and_batched():
    f = paper_arm_numeric()
    assert f is paper_arm_numeric()
    values = dict(g=9.81, l2=0.4, l3=0.35, l4=0.15, m2=4.0, m3=3.0, m4=1.5)
    q = np.zeros((10_000, 4))
    tau = f.inverse_dynamics(q, q, q, **values)
    assert tau.shape == (10_000, 4)
    masses = np.full(10_000, 4.0)
    assert np.allclose(f.inverse_dynamics(q, q, q, **(values | {"m2": masses})), tau)


def test_paper_equation_verdicts():
    from ledlib.paper_equations import verdicts

    found = {(v.eq, v.name): v for v in verdicts()}
    different = {key for key, v in found.items() if not v.equal}
    assert different == {
        ("2", "L"), ("5", "J_i"), ("6", "T_1"), ("7", "T_2"), ("8", "T_3"), ("9", "T_4"),
        ("16", "C_1^*"), ("18", "C_3^*"), ("21", "D_11^*"),
        ("27", "h_1^*"), ("31", "T_3^*"), ("32", "T_4^*"), ("33", "J_i (rod)"),
    }
    c = sp.Symbol
    l2, l3, l4 = LENGTHS[1:]
    m1, m2, m3, m4 = MASSES
    g = G
    assert found["18", "C_3^*"].difference == sp.expand(
        g * l3 * m4 * c("c_{3}") + g * l4 * m4 * c("c_{34}") / 2 - g * l4 * m3 * c("c_{44}") / 2)
    d21 = found["21", "D_11^*"].difference
    assert d21.coeff(c("c_{2}") * c("c_{3}")) == sp.expand(l2 * l3 * (m3 + 2 * m4 - m2))
    assert d21.coeff(c("c_{2}") ** 2) == sp.expand(-l2**2 * (m1 + 2 * m2 / 3))
    assert "J(4,1)" in found["33", "J_i (rod)"].line
    # eqs 6-9 list each velocity pair once: the double sum of eq 3 counts it twice
    from ledlib.paper_equations import D, h, qd, qdd
    assert found["6", "T_1"].difference == sp.expand(
        sum(h(1, k, m) * qd(k) * qd(m) for k in range(1, 5) for m in range(k + 1, 5)))
    assert found["7", "T_2"].difference == sp.expand(
        D(1, 2) * qdd(1) + sum(h(2, k, m) * qd(k) * qd(m) for k in range(1, 5) for m in range(k + 1, 5)))
    assert found["9", "T_4"].details[0] == "left-hand side printed T_3, the row is T_4"
    for eq in ("22", "23", "24", "25", "26", "28", "29", "30"):
        assert all(v.equal for key, v in found.items() if key[0] == eq)
