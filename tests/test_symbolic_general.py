"""Closed forms of general arms: numbers with no simple exact form stay floats, and the
unsimplified derivation (simplify=False) gives the same values as the simplified one."""

import numpy as np
import pytest
import sympy as sp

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
