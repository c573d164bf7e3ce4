"""The PUMA 560 of data/robots/puma560.toml: the classic course robot, with its published (and
physically inconsistent) parameters, against the published gravity load and against pinocchio."""

import warnings

import numpy as np
import pytest

from ledlib import load_robot

PUMA = "data/robots/puma560.toml"


@pytest.fixture(scope="module")
def puma():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return load_robot(PUMA)


def test_loading_warns_about_the_two_inconsistent_links():
    with pytest.warns(UserWarning) as caught:
        load_robot(PUMA)
    messages = [str(w.message) for w in caught]
    assert len(messages) == 2
    assert "link 1" in messages[0] and "on a body of zero mass" in messages[0]
    assert "link 3" in messages[1] and "break the triangle inequality" in messages[1]


def test_gravity_load_at_the_zero_pose_is_the_published_one(puma):
    # Robotics Toolbox, p560.gravload(qz) with the same parameters: [0 37.4837 0.2489 0 0 0] N·m
    np.testing.assert_allclose(puma.gravity_terms(np.zeros(6)), [0, 37.4837, 0.2489, 0, 0, 0], atol=5e-5)


def test_inverse_dynamics_agrees_with_pinocchio(puma):
    from ledlib.dynamics.pinocchio_bridge import pinocchio_inverse_dynamics, to_pinocchio

    rng = np.random.default_rng(560)
    q, qd, qdd = (rng.uniform(-np.pi, np.pi, (50, 6)) for _ in range(3))
    reference = pinocchio_inverse_dynamics(to_pinocchio(puma), q, qd, qdd)
    scale = np.abs(reference).max()
    for method in ("lagrange-euler", "newton-euler"):
        assert np.abs(puma.inverse_dynamics(q, qd, qdd, method=method) - reference).max() <= 1e-10 * scale


def test_the_inertia_matrix_stays_positive_definite(puma):
    rng = np.random.default_rng(1)
    D = puma.inertia_matrix(rng.uniform(-np.pi, np.pi, (200, 6)))
    assert np.linalg.eigvalsh(D)[:, 0].min() > 0


@pytest.mark.parametrize("simplify", [True, False])
def test_the_six_joint_closed_form_equals_the_numeric_dynamics(puma, simplify):
    from ledlib.symbolic import closed_form

    f = closed_form(puma, simplify=simplify).numeric()
    rng = np.random.default_rng(6)
    q, qd, qdd = (rng.uniform(-np.pi, np.pi, (20, 6)) for _ in range(3))
    expected = puma.inverse_dynamics(q, qd, qdd)
    assert np.abs(f.inverse_dynamics(q, qd, qdd) - expected).max() <= 1e-10 * np.abs(expected).max()
    np.testing.assert_allclose(f.inertia_matrix(q), puma.inertia_matrix(q), rtol=0, atol=1e-12)
