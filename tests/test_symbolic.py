"""Closed-form coefficients (ledlib.symbolic) against the numeric L-E and N-E, and the paper."""

import re

import numpy as np
import pytest
import sympy as sp

from ledlib import LedlibError, Link, Manipulator, paper_arm
from ledlib.model.inertia import rod
from ledlib.paper.arm import paper_arm_numeric
from ledlib.symbolic import closed_form, exact, paper_notation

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
    from ledlib.paper.verdicts import verdicts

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
    from ledlib.paper.equations import D, h, qd, qdd
    assert found["6", "T_1"].difference == sp.expand(
        sum(h(1, k, m) * qd(k) * qd(m) for k in range(1, 5) for m in range(k + 1, 5)))
    assert found["7", "T_2"].difference == sp.expand(
        D(1, 2) * qdd(1) + sum(h(2, k, m) * qd(k) * qd(m) for k in range(1, 5) for m in range(k + 1, 5)))
    assert found["9", "T_4"].details[0] == "left-hand side printed T_3, the row is T_4"
    for eq in ("22", "23", "24", "25", "26", "28", "29", "30"):
        assert all(v.equal for key, v in found.items() if key[0] == eq)


# -- numeric(): samples and parameter shapes -----------------------------------------------------
def _per_sample_robot(masses, lengths, g, s):
    return paper_arm(masses=masses[s], lengths=lengths[s], gravity=g[s])


def test_per_sample_parameters_over_more_than_a_block_match_numeric_robots(full):
    from ledlib.symbolic.codegen import BLOCK

    rng = np.random.default_rng(21)
    N = BLOCK + 57
    masses, lengths, g = rng.uniform(0.5, 6.0, (N, 4)), rng.uniform(0.1, 0.8, (N, 4)), rng.uniform(1.0, 20.0, N)
    values = {f"m{i}": masses[:, i - 1] for i in range(1, 5)} | {f"l{i}": lengths[:, i - 1] for i in range(1, 5)}
    values["g"] = g
    q, qd, qdd = (rng.uniform(-np.pi, np.pi, (N, 4)) for _ in range(3))
    f = full.numeric()
    tau = f.inverse_dynamics(q, qd, qdd, **values)
    D, C = f.inertia_matrix(q, **values), f.gravity_terms(q, **values)
    assert tau.shape == (N, 4) and D.shape == (N, 4, 4)
    for s in [0, 1, BLOCK - 1, BLOCK, BLOCK + 1, N - 1, *rng.integers(0, N, 4)]:
        robot = _per_sample_robot(masses, lengths, g, s)
        assert _rel(tau[s], robot.inverse_dynamics(q[s], qd[s], qdd[s])) < 1e-10
        assert _rel(tau[s], robot.inverse_dynamics(q[s], qd[s], qdd[s], method="newton-euler")) < 1e-10
        assert _rel(D[s], robot.inertia_matrix(q[s])) < 1e-10
        assert _rel(C[s], robot.gravity_terms(q[s])) < 1e-10


def test_one_configuration_with_parameter_arrays_is_a_sweep():
    f = paper_arm_numeric()
    base = dict(g=9.81, l2=0.4, l3=0.35, l4=0.15, m2=4.0, m3=3.0)
    C = f.gravity_terms(np.zeros(4), **base, m4=np.array([1.0, 2.0]))  # raised IndexError before
    assert C.shape == (2, 4)
    for row, m4 in zip(C, (1.0, 2.0), strict=True):
        robot = paper_arm(masses=(1.0, 4.0, 3.0, m4), lengths=(0.5, 0.4, 0.35, 0.15), gravity=9.81)
        assert _rel(row, robot.gravity_terms(np.zeros(4))) < 1e-12
    rng = np.random.default_rng(8)
    K = 5
    masses, lengths, g = rng.uniform(0.5, 6.0, (K, 4)), rng.uniform(0.1, 0.8, (K, 4)), rng.uniform(1.0, 20.0, K)
    values = {f"m{i}": masses[:, i - 1] for i in range(1, 5)} | {f"l{i}": lengths[:, i - 1] for i in range(1, 5)}
    q, qd, qdd = (rng.uniform(-np.pi, np.pi, 4) for _ in range(3))
    tau = f.inverse_dynamics(q, qd, qdd, **values, g=g)
    D = f.inertia_matrix(q, **values, g=g)
    h = f.velocity_terms(q, qd, **values, g=g)
    assert tau.shape == (K, 4) and D.shape == (K, 4, 4) and h.shape == (K, 4)
    for s in range(K):
        robot = _per_sample_robot(masses, lengths, g, s)
        assert _rel(tau[s], robot.inverse_dynamics(q, qd, qdd, method="newton-euler")) < 1e-10
        assert _rel(D[s], robot.inertia_matrix(q)) < 1e-10
        assert _rel(h[s], robot.velocity_terms(q, qd)) < 1e-10
    with pytest.raises(LedlibError, match=r"parameter m3 has shape \(3,\).*\(5,\)"):
        f.gravity_terms(np.zeros(4), **(base | {"m3": np.ones(3)}), m4=np.ones(5))


@pytest.mark.parametrize("shape", [(6, 1), (5,), (7,), (6, 4), (1, 6)])
def test_parameter_shapes_other_than_scalar_one_or_per_sample_are_rejected(shape):
    f = paper_arm_numeric()
    values = dict(g=9.81, l2=0.4, l3=0.35, l4=0.15, m2=4.0, m3=3.0, m4=1.5)
    q = np.zeros((6, 4))
    pattern = rf"inverse_dynamics: parameter m4 has shape {re.escape(str(shape))}; allowed: \(\) or \(1,\).*\(6,\)"
    with pytest.raises(LedlibError, match=pattern):
        f.inverse_dynamics(q, q, q, **(values | {"m4": np.ones(shape)}))


def test_scalar_and_length_one_parameters_are_one_value_for_every_sample():
    f = paper_arm_numeric()
    values = dict(g=9.81, l2=0.4, l3=0.35, l4=0.15, m2=4.0, m3=3.0, m4=1.5)
    q = np.random.default_rng(2).uniform(-1, 1, (6, 4))
    robot = paper_arm(masses=(1.0, 4.0, 3.0, 1.5), lengths=(0.5, 0.4, 0.35, 0.15), gravity=9.81)
    expected = robot.gravity_terms(q)
    for m4 in (1.5, np.array(1.5), np.array([1.5]), np.full(6, 1.5)):
        assert _rel(f.gravity_terms(q, **(values | {"m4": m4})), expected) < 1e-12
    assert f.gravity_terms(q[0], **values).shape == (4,)


def test_numeric_input_errors_are_ledlib_errors():
    f = paper_arm_numeric()
    values = dict(g=9.81, l2=0.4, l3=0.35, l4=0.15, m2=4.0, m3=3.0, m4=1.5)
    z = np.zeros(4)
    with pytest.raises(LedlibError, match=r"unknown \['mass'\]"):
        f.gravity_terms(z, **values, mass=2.0)
    with pytest.raises(LedlibError, match=r"missing \['m4'\]"):
        f.gravity_terms(z, **{k: v for k, v in values.items() if k != "m4"})
    with pytest.raises(LedlibError, match=r"mismatched shapes: q \(2, 4\), qd \(4,\), qdd \(4,\)"):
        f.inverse_dynamics(np.zeros((2, 4)), z, z, **values)
    with pytest.raises(LedlibError, match=r"mismatched shapes: q \(3, 4\), qd \(3, 4\), qdd \(2, 4\)"):
        f.inverse_dynamics(np.zeros((3, 4)), np.zeros((3, 4)), np.zeros((2, 4)), **values)
    with pytest.raises(LedlibError, match=r"qd has shape \(3,\)"):
        f.velocity_terms(z, np.zeros(3), **values)
    # the one validator's wording (ledlib.validate), the same as Manipulator's
    with pytest.raises(LedlibError, match="q is not an array of real numbers"):
        f.gravity_terms(["a"] * 4, **values)
    with pytest.raises(LedlibError, match="parameter g is not an array of real numbers: 'x'"):
        f.gravity_terms(z, **(values | {"g": "x"}))


def test_locked_numeric_model_matches_newton_euler(locked):
    robot = paper_arm().lock(2, at=0.3)
    f = closed_form(robot).numeric()
    rng = np.random.default_rng(13)
    q, qd, qdd = (rng.uniform(-2, 2, (10, 3)) for _ in range(3))
    assert _rel(f.inverse_dynamics(q, qd, qdd), robot.inverse_dynamics(q, qd, qdd, method="newton-euler")) < 1e-10
    # the symbolic locked model with one lock angle q2_0 (rad) and one set of parameters per sample
    masses, lengths, g = rng.uniform(0.5, 6.0, (10, 4)), rng.uniform(0.1, 0.8, (10, 4)), rng.uniform(1.0, 20.0, 10)
    lock = rng.uniform(-1.5, 1.5, 10)
    values = {f"m{i}": masses[:, i - 1] for i in range(1, 5)} | {f"l{i}": lengths[:, i - 1] for i in range(1, 5)}
    tau = locked.numeric().inverse_dynamics(q, qd, qdd, **values, g=g, q2_0=lock)
    for s in range(10):
        robot = _per_sample_robot(masses, lengths, g, s).lock(2, at=lock[s])
        assert _rel(tau[s], robot.inverse_dynamics(q[s], qd[s], qdd[s], method="newton-euler")) < 1e-10


# -- the paper's printed equations: details the notebook cites -----------------------------------
@pytest.fixture(scope="module")
def found():
    from ledlib.paper.verdicts import verdicts

    return {(v.eq, v.name): v for v in verdicts()}


def test_eq2_upper_limit_l_is_harmless_not_a_difference(found):
    details = found["2", "L"].details
    assert not any("upper limit of k: printed l" in d for d in details)
    assert details[:2] == ("factor: printed 1, derived 1/2", "rates: printed i k, derived j k")
    assert any(d.startswith("upper limit l of k is defined nowhere, but harmless") for d in details)
    # independently, with ledlib's numeric U and J: k up to i and k up to n give the same sum
    robot = paper_arm(masses=(5.0, 4.0, 3.0, 1.5), lengths=(0.5, 0.4, 0.35, 0.15))
    rng = np.random.default_rng(5)
    q, qdot = rng.uniform(-np.pi, np.pi, 4), rng.uniform(-2, 2, 4)
    U, J = robot.u_matrices(q), robot.chain().J

    def printed(upper):
        return sum(np.trace(U[i - 1, j - 1] @ J[i - 1] @ U[i - 1, k - 1].T) * qdot[i - 1] * qdot[k - 1]
                   for i in range(1, 5) for j in range(1, i + 1) for k in range(1, upper(i) + 1))

    assert printed(lambda i: i) == pytest.approx(printed(lambda i: 4), rel=1e-14)
    assert printed(lambda i: i) != pytest.approx(0.5 * qdot @ robot.inertia_matrix(q) @ qdot)


def test_eq27_and_eq32_name_the_coefficient_that_is_meant(found):
    d27, d32 = found["27", "h_1^*"].details, found["32", "T_4^*"].details
    assert "printed h_122 ≡ 0 (zero coefficient) — h_112 meant" in d27
    assert "printed h_133 ≡ 0 (zero coefficient) — h_113 meant" in d27
    assert "read so, it equals the derivation (checked)" in d27
    assert "printed D_42 q̈_2: joint 2 is locked (q̈_2 = 0) — D_43 q̈_3 meant" in d32
    assert "printed h_422 q̇_2²: joint 2 is locked (q̇_2 = 0) — h_433 q̇_3² meant" in d32
    assert "read so, it equals the derivation (checked)" in d32
    assert "read so, it equals the derivation (checked)" not in found["31", "T_3^*"].details
    # independently: the numeric trace formulas of the locked arm (positions 1, 2, 3 = joints 1, 3, 4)
    robot = paper_arm().lock(2, at=0.3)
    q = np.random.default_rng(6).uniform(-np.pi, np.pi, 3)
    H, Dn = robot.christoffel(q), robot.inertia_matrix(q)
    assert H[0, 1, 1] == pytest.approx(0, abs=1e-12) and H[0, 2, 2] == pytest.approx(0, abs=1e-12)  # h_122, h_133
    assert abs(H[0, 0, 1]) > 1e-3 and abs(H[0, 0, 2]) > 1e-3                                      # h_112, h_113
    assert abs(Dn[2, 1]) > 1e-3 and abs(H[2, 1, 1]) > 1e-3                                          # D_43, h_433


def test_eq21_five_corrections_give_the_squared_reaches(found):
    from ledlib.paper.equations import EQ21_26, EQ21_CORRECTIONS

    details = found["21", "D_11^*"].details
    assert sum(d.startswith(("printed ", "term ")) for d in details) == 5
    assert "these 5 corrections account for derived − printed exactly (checked)" in details
    c2, c3, c34 = sp.symbols("c_{2} c_{3} c_{34}")
    l2, l3, l4 = LENGTHS[1:]
    m2, m3, m4 = MASSES[1:]
    reaches = (m2 * l2**2 * c2**2 / 3 + m3 * (l2 * c2 + l3 * c3 / 2) ** 2 + m3 * l3**2 * c3**2 / 12
               + m4 * (l2 * c2 + l3 * c3 + l4 * c34 / 2) ** 2 + m4 * l4**2 * c34**2 / 12)
    printed = EQ21_26["21"][2]
    assert sp.expand(printed + sum(d - p for p, d in EQ21_CORRECTIONS) - reaches) == 0


def test_eq16_value_is_right_because_joint_1_is_vertical(found):
    assert "its value is still right: G U_j1 = 0 for every link j (joint 1 is vertical; checked)" in \
        found["16", "C_1^*"].details
    robot = paper_arm().lock(2, at=0.3)
    U = robot.u_matrices(np.random.default_rng(9).uniform(-np.pi, np.pi, 3))
    G = np.append(robot.gravity, 0.0)
    assert all(np.allclose(G @ U[j, 0], 0.0, atol=1e-12) for j in range(3))


def test_eq15_table_is_the_printed_one_and_the_positions_reading_lists_eq27():
    import ast
    import inspect

    import ledlib.paper.equations as pe

    tree = ast.parse(inspect.getsource(pe))
    writes = [node for node in ast.walk(tree) if isinstance(node, ast.Assign)
              for t in node.targets if isinstance(t, ast.Subscript) and getattr(t.value, "id", "") == "EQ15"]
    assert writes == []  # no patch after the literal
    assert pe.EQ15[(3, 3)] == [(3, 3, 3), (4, 3, 3)]   # D33 = Tr(U33 J3 U33ᵀ) + Tr(U43 J4 U43ᵀ)
    assert pe.EQ15[(3, 4)] == [(4, 4, 3)]              # D34 = Tr(U44 J4 U43ᵀ)
    doc = pe.__doc__
    positions = doc[doc.index("* **positions**"):doc.index("* **joints**")]
    assert "Eqs 19–27 and\n  30" in positions
    assert {eq for eq, v in pe.EQ27_32.items() if v[1] == "positions"} == {"27", "30"}


# -- the one-sample twin of the generated code -------------------------------------------------
def test_one_sample_is_evaluated_with_floats_and_agrees_with_the_array_code():
    from ledlib import paper_arm

    f = closed_form(paper_arm()).numeric()
    rng = np.random.default_rng(7)
    for q, qd, qdd in rng.uniform(-2, 2, (20, 3, 4)):
        both = [np.stack([x, x]) for x in (q, qd, qdd)]  # two samples: the numpy code
        np.testing.assert_allclose(f.inverse_dynamics(q, qd, qdd), f.inverse_dynamics(*both)[0], rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(f.inertia_matrix(q[None]), f.inertia_matrix(both[0])[:1], rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(f.velocity_terms(q, qd), f.velocity_terms(*both[:2])[1], rtol=1e-13, atol=1e-13)
    assert f._function("velocity_terms")[2] is not None  # the twin exists: only cos and sin


def test_one_sample_with_parameters_agrees_with_the_array_code():
    from ledlib import paper_arm

    m, l = sp.symbols("m1:5", positive=True), sp.symbols("l1:5", positive=True)
    f = closed_form(paper_arm(masses=m, lengths=l)).numeric()
    values = dict(l1=0.5, l2=0.4, l3=0.35, l4=0.15, m1=5.0, m2=4.0, m3=3.0, m4=1.5)
    q, qd = np.array([0.1, -0.4, 0.8, 0.3]), np.array([1.0, -0.5, 0.2, 2.0])
    one = f.velocity_terms(q, qd, **values)
    two = f.velocity_terms(np.stack([q, q]), np.stack([qd, qd]), **values)[0]
    np.testing.assert_allclose(one, two, rtol=1e-13, atol=1e-14)
    assert one.shape == (4,) and f.gravity_terms(q[None], **values).shape == (1, 4)


def test_one_sample_that_overflows_floats_gives_what_numpy_gives():
    from ledlib import paper_arm

    f = closed_form(paper_arm()).numeric()
    q, qd = np.zeros(4), np.full(4, 1e200)  # qd² overflows: Python raises, numpy says inf
    with np.errstate(all="ignore"):
        batch = f.velocity_terms(np.stack([q, q]), np.stack([qd, qd]))[0]
        np.testing.assert_array_equal(f.velocity_terms(q, qd), batch)


def test_code_calling_what_math_lacks_has_no_one_sample_twin():
    from ledlib.symbolic.codegen import _compile

    x = sp.Symbol("x")
    function, source, one = _compile("f", [sp.sign(x) + sp.cos(x)], [(x,)], [])
    assert one is None and "numpy.sign" in source  # math has no sign: numpy's code evaluates one sample too
    assert function(np.array([[-2.0]]), [])[0].tolist() == [-1.0 + np.cos(-2.0)]


def test_coefficients_of_one_sample_are_the_single_methods_numbers_and_refuse_the_same_inputs():
    from ledlib import paper_arm

    f = closed_form(paper_arm()).numeric()
    rng = np.random.default_rng(11)
    for q, qd in rng.uniform(-3, 3, (10, 2, 4)):
        for shape in ((4,), (1, 4)):
            D, h, C = f.coefficients(q.reshape(shape), qd.reshape(shape))   # the one-sample path
            # each method alone takes the general path (checks, then the same twins): bit for bit the same
            np.testing.assert_array_equal(D, f.inertia_matrix(q.reshape(shape)))
            np.testing.assert_array_equal(h, f.velocity_terms(q.reshape(shape), qd.reshape(shape)))
            np.testing.assert_array_equal(C, f.gravity_terms(q.reshape(shape)))
            assert D.shape == (*shape[:-1], 4, 4) and h.shape == C.shape == shape
            np.testing.assert_array_equal(D, np.swapaxes(D, -1, -2))
    with pytest.raises(LedlibError, match="qd contains NaN or infinite values: sample 0, joint 3 is nan"):
        f.coefficients(np.zeros(4), np.array([0.0, 0.0, np.nan, 0.0]))
    with pytest.raises(LedlibError, match=r"mismatched shapes: q \(4,\), qd \(1, 4\)"):
        f.coefficients(np.zeros(4), np.zeros((1, 4)))
    with np.errstate(all="ignore"):   # a float overflow: numpy's inf, as the single methods give
        huge = np.full(4, 1e200)
        np.testing.assert_array_equal(f.coefficients(np.zeros(4), huge)[1], f.velocity_terms(np.zeros(4), huge))
    assert [x.shape for x in f.coefficients([0, 0, 0, 0], [0, 0, 0, 0])] == [(4, 4), (4,), (4,)]   # lists too
