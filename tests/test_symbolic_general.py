"""Closed forms of general arms: numbers with no simple exact form stay floats, the
unsimplified derivation (simplify=False) gives the same values as the simplified one, and a
general six-joint arm derives, compiles and agrees with the numeric kernels."""

import numpy as np
import pytest
import sympy as sp
from strategies import assert_close_rel, random_link, random_states, relative_error

from ledlib import Manipulator
from ledlib.bench import random_chain
from ledlib.symbolic import closed_form, exact


def test_numbers_without_a_simple_exact_form_stay_floats():
    assert exact(0.4) == sp.Rational(2, 5) and exact(np.pi / 3, angle=True) == sp.pi / 3
    assert isinstance(exact(0.123456789123), sp.Float)
    twist = exact(0.7, angle=True)  # not a simple multiple of π: cos of it must evaluate at once
    assert isinstance(twist, sp.Float) and isinstance(sp.cos(twist), sp.Float)


@pytest.mark.parametrize("simplify", [True, False])
def test_a_general_three_joint_chain_matches_the_numeric_dynamics(simplify):
    robot = random_chain(3)  # random twists, offsets, centres of mass and full inertia tensors
    f = closed_form(robot, simplify=simplify).numeric()
    rng = np.random.default_rng(3)
    q, qd, qdd = (rng.uniform(-np.pi, np.pi, (20, 3)) for _ in range(3))
    expected = robot.inverse_dynamics(q, qd, qdd)
    assert np.abs(f.inverse_dynamics(q, qd, qdd) - expected).max() <= 1e-10 * np.abs(expected).max()


def test_simplify_false_keeps_the_values_of_the_paper_arm():
    from ledlib import paper_arm

    robot = paper_arm()
    plain, tidy = closed_form(robot, simplify=False), closed_form(robot)
    q = [0.3, -0.2, 0.5, 0.1]
    subs = dict(zip(tidy.q, q, strict=True))
    for a, b in zip(plain.D, tidy.D, strict=True):
        assert abs(float(a.subs(subs)) - float(b.subs(subs))) < 1e-12
    assert sp.count_ops(plain.D[0, 0]) >= sp.count_ops(tidy.D[0, 0])


def _general_arm(seed, kinds):
    rng = np.random.default_rng(seed)
    return Manipulator([random_link(rng, kind) for kind in kinds], gravity=rng.uniform(-10.0, 10.0, 3)), rng


@pytest.mark.parametrize("kinds", [("revolute",) * 6,
                                   ("revolute", "prismatic", "revolute", "fixed", "revolute", "revolute", "prismatic")])
def test_a_general_six_joint_arm_derives_compiles_and_matches_the_numeric_kernels(kinds):
    # random a, α, d, θ offsets (no right angles), masses, centres of mass and full inertia tensors
    robot, rng = _general_arm(560, kinds)
    assert robot.n == 6
    f = closed_form(robot, simplify=False).numeric()
    q, qd, qdd = random_states(rng, 6, 25)
    tau = f.inverse_dynamics(q, qd, qdd)
    for method in ("lagrange-euler", "newton-euler"):
        assert_close_rel(tau, robot.inverse_dynamics(q, qd, qdd, method=method), 1e-9, what=f"T vs {method}")
    assert_close_rel(f.inertia_matrix(q), robot.inertia_matrix(q), 1e-9, what="D")
    assert_close_rel(f.velocity_terms(q, qd), robot.velocity_terms(q, qd), 1e-9, what="h")
    assert_close_rel(f.gravity_terms(q), robot.gravity_terms(q), 1e-9, what="C")
    # relative to the largest value, no floor: 1e-6 more mass on the last link would fail it
    last = robot.links[-1]
    heavier = Manipulator([*robot.links[:-1], last.replace(mass=last.mass * (1 + 1e-6))], gravity=robot.gravity)
    assert relative_error(tau, heavier.inverse_dynamics(q, qd, qdd)) > 1e-9


def test_the_unsimplified_closed_form_reads_as_its_numeric_code():
    robot, rng = _general_arm(7, ("revolute", "prismatic", "revolute"))
    cf = closed_form(robot, simplify=False)
    f = cf.numeric()
    q, qd, _ = (x[0] for x in random_states(rng, 3, 1))
    point = dict(zip(cf.q, q, strict=True)) | dict(zip(cf.qd, qd, strict=True))

    def value(e):
        return float(e.xreplace(point))

    np.testing.assert_allclose(np.vectorize(value)(np.array(cf.D)), f.inertia_matrix(q), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose([value(e) for e in cf.h], robot.velocity_terms(q, qd), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose([value(e) for e in cf.C], robot.gravity_terms(q), rtol=1e-10, atol=1e-12)
    H = robot.christoffel(q)
    for i, k, m in [(1, 2, 3), (3, 1, 1), (2, 3, 3), (1, 1, 2)]:
        assert value(cf.christoffel(i, k, m)) == pytest.approx(H[i - 1, k - 1, m - 1], abs=1e-12)
    assert sum(value(cf.gravity_term(j, 1)) for j in (1, 2, 3)) == pytest.approx(robot.gravity_terms(q)[0], abs=1e-12)
    assert sum(value(cf.trace_term(j, 1, 2)) for j in (1, 2, 3)) == pytest.approx(f.inertia_matrix(q)[0, 1], abs=1e-12)
