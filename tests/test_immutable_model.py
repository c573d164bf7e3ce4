"""The model is an immutable value: nothing changes it in place, so cached arrays are never stale."""

import numpy as np
import pytest
import sympy as sp

from ledlib import LedlibError, Link, Manipulator, paper_arm

Q = np.array([0.3, 0.4, -0.6, 0.2])


@pytest.fixture
def used_arm():
    """The paper arm after one computation, so its numeric arrays are cached."""
    robot = paper_arm()
    robot.gravity_terms(Q)
    return robot


@pytest.mark.parametrize("field, value", [("mass", 50.0), ("a", 1.0), ("com", np.zeros(3)), ("joint", "fixed"),
                                          ("is_symbolic", True)])
def test_a_link_refuses_assignment_and_points_to_replace(used_arm, field, value):
    with pytest.raises(LedlibError, match=rf"cannot be changed in place \(tried to set '{field}'\).*replace"):
        setattr(used_arm.links[1], field, value)


@pytest.mark.parametrize("field", ["links", "gravity", "n", "joint_numbers", "_chain"])
def test_a_manipulator_refuses_assignment_and_deletion(used_arm, field):
    with pytest.raises(LedlibError, match=r"replace_link.*with_payload.*lock"):
        setattr(used_arm, field, None)
    with pytest.raises(LedlibError, match="cannot be changed in place"):
        delattr(used_arm, field)


def test_arrays_of_the_model_are_read_only(used_arm):
    link = used_arm.links[1]
    for array in (link.com, link.inertia, used_arm.gravity, used_arm.chain().J, used_arm.chain().mass):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 1.0
    assert isinstance(used_arm.links, tuple)


def test_symbolic_links_hold_immutable_matrices():
    m = sp.Symbol("m", positive=True)
    link = Link(a=1, mass=m, com=(-0.5, 0, 0))
    with pytest.raises(TypeError):
        link.com[0] = 0


def test_the_old_in_place_change_now_fails_loudly_instead_of_giving_stale_torques(used_arm):
    before = used_arm.gravity_terms(Q)
    with pytest.raises(LedlibError):
        used_arm.links[1].mass = 50.0
    np.testing.assert_array_equal(used_arm.gravity_terms(Q), before)


@pytest.mark.parametrize("change", [
    lambda r: r.replace_link(2, mass=50.0),
    lambda r: r.replace_link(3, a=0.6),
    lambda r: r.with_payload(3.0),
    lambda r: Manipulator(r.links, gravity=(0.0, 0.0, -1.62)),
])
def test_a_changed_model_never_returns_a_stale_result(used_arm, change):
    changed = change(used_arm)
    fresh = Manipulator([Link(**_arguments(link)) for link in changed.links], gravity=list(changed.gravity))
    for method in ("gravity_terms", "inertia_matrix"):
        np.testing.assert_allclose(getattr(changed, method)(Q), getattr(fresh, method)(Q), rtol=1e-12, atol=1e-12)
    expected = fresh.inverse_dynamics(Q, Q, Q)
    np.testing.assert_allclose(changed.inverse_dynamics(Q, Q, Q), expected, rtol=1e-12)
    assert not np.allclose(used_arm.inverse_dynamics(Q, Q, Q), expected)  # the change mattered


def _arguments(link):
    return dict(a=link.a, alpha=link.alpha, d=link.d, theta=link.theta, joint=link.joint, mass=link.mass,
                com=link.com.tolist(), inertia=link.inertia.tolist())


def test_replace_link_checks_the_number(used_arm):
    for bad in (0, 5, True, 2.0, "2"):
        with pytest.raises(LedlibError, match=r"replace_link: link .* is out of range: this robot has links 1\.\.4"):
            used_arm.replace_link(bad, mass=1.0)


def test_a_zero_payload_returns_the_same_model(used_arm):
    assert used_arm.with_payload(0.0) is used_arm
