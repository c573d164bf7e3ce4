"""One validator: the same bad input gets the same verdict and message at every entry point."""

import numpy as np
import pytest

from ledlib import LedlibError, paper_arm
from ledlib.paper.arm import paper_arm_numeric
from ledlib.paper.ik import solve_oriented

VALUES = dict(g=9.81, l2=0.4, l3=0.35, l4=0.15, m2=5.0, m3=3.0, m4=1.5)
ROBOT = paper_arm()
CLOSED = paper_arm_numeric()

BAD_Q = [
    ([0.0, np.nan, 0.0, 0.0], "q contains NaN or infinite values: sample 0, joint 2 is nan"),
    ([[0.0] * 4, [0.0, 0.0, 0.0, -np.inf]], "q contains NaN or infinite values: sample 1, joint 4 is -inf"),
    (["a"] * 4, "q is not an array of real numbers"),
    ([True, False, True, False], "q is not an array of real numbers"),
    ([0.0, 1.0, 2.0], "q has shape (3,): expected (4,) or (N, 4)"),
    (np.zeros(4, dtype=complex), "q is not an array of real numbers"),
    ([0, None, 0, 0], "q is not an array of real numbers"),
]


@pytest.mark.parametrize("q, message", BAD_Q)
def test_the_model_and_the_compiled_closed_form_say_the_same(q, message):
    verdicts = []
    for call in (lambda: ROBOT.gravity_terms(q), lambda: CLOSED.gravity_terms(q, **VALUES)):
        with pytest.raises(LedlibError) as info:
            call()
        verdicts.append(str(info.value))
    assert message in verdicts[0]
    assert verdicts[0] == verdicts[1]


@pytest.mark.parametrize("name, bad", [("m3", np.nan), ("g", np.inf), ("m4", "1.5"), ("l2", True)])
def test_a_bad_closed_form_parameter_is_refused_not_turned_into_nan(name, bad):
    with pytest.raises(LedlibError, match=rf"gravity_terms: parameter {name} (contains NaN|is not an array)"):
        CLOSED.gravity_terms(np.zeros(4), **(VALUES | {name: bad}))


@pytest.mark.parametrize("p, message", [
    ([0.5, np.nan, 0.1], "ik: p contains NaN or infinite values: sample 0, y is nan"),
    (["x", 0.0, 0.1], "ik: p is not an array of real numbers"),
    ([0.5, 0.0], "ik: p has shape (2,): expected (3,) or (N, 3)"),
])
def test_the_inverse_kinematics_uses_the_same_checks(p, message):
    with pytest.raises(LedlibError) as info:
        solve_oriented(ROBOT, p, -np.pi / 2)
    assert message in str(info.value)


@pytest.mark.parametrize("pitch", [np.nan, "down", True])
def test_the_inverse_kinematics_checks_its_angle(pitch):
    with pytest.raises(LedlibError, match="ik: pitch"):
        solve_oriented(ROBOT, [0.5, 0.0, 0.1], pitch)


@pytest.mark.parametrize("build, message", [
    (lambda: paper_arm(masses=(1, 1, 1, "a")), "paper_arm: masses, link 4: 'a' is not a number"),
    (lambda: paper_arm(lengths=(0.4, 0.4, None, 0.1)), "paper_arm: lengths, link 3: None is not a number"),
    (lambda: paper_arm(masses=5), "paper_arm: masses must be a sequence of 4 numbers"),
    (lambda: paper_arm(payload="1"), "paper_arm: payload: '1' is not a number"),
    (lambda: paper_arm(gravity=True), "paper_arm: gravity: True is not a number"),
    (lambda: paper_arm(payload=10**400), "paper_arm: payload: 1000"),
    (lambda: ROBOT.with_payload("2"), "with_payload: field 'mass': '2' is not a number"),
    (lambda: ROBOT.lock(2, at="0.3"), "lock: field 'at': '0.3' is not a number"),
    (lambda: ROBOT.lock(True, at=0.3), "lock: joint True is not a whole number"),
])
def test_types_at_the_api_are_named(build, message):
    with pytest.raises(LedlibError) as info:
        build()
    assert message in str(info.value)


def test_forward_dynamics_says_overflow_not_singular():
    with pytest.raises(LedlibError, match=r"q̈ overflows .* at 1 sample"):
        ROBOT.forward_dynamics([0.1, 0.2, 0.3, 0.4], [0.0] * 4, [1e308, 1e308, -1e308, 1e308])
    with pytest.raises(LedlibError, match="D\\(q\\) is singular"):
        ROBOT.forward_dynamics([0.0, np.pi / 2, 0.0, 0.0], [0.0] * 4, [0.0] * 4)
