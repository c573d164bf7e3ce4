"""Agreement with pinocchio, an independent rigid-body library (RNEA, CRBA, ABA).

30 seeded random robots (1–6 links, revolute, prismatic and fixed mixed, fixed links first
and last among them, random gravity) × 20 random states. Every comparison is the largest
absolute difference relative to the largest absolute value of pinocchio's result.
``worst_disagreements()`` reports the worst ratios over the whole sample.
"""

import numpy as np
import pinocchio as pin
import pytest
from strategies import assert_close_rel, random_robot, random_states, relative_error

from ledlib import Link, Manipulator, paper_arm
from ledlib.dynamics.pinocchio_bridge import pinocchio_inertia_matrix, pinocchio_inverse_dynamics
from ledlib.dynamics.pinocchio_bridge import to_pinocchio as pinocchio_model

ROBOTS, SAMPLES, RTOL = 30, 20, 1e-9


def sample_robot(seed):
    """Robot ``seed`` of the sample: 1..6 links in turn; a fixed first link every 3rd robot and a
    fixed last link every 4th (where the robot has room for them besides a moving joint)."""
    rng = np.random.default_rng(1000 + seed)
    n_links = 1 + seed % 6
    first = "fixed" if seed % 3 == 1 and n_links > 1 else None
    last = "fixed" if seed % 4 == 2 and n_links > 1 + (first is not None) else None
    robot = random_robot(rng, n_links=n_links, first=first, last=last)
    return robot, random_states(rng, robot.n, SAMPLES)


def disagreements(seed):
    """Relative disagreements of ledlib with pinocchio for robot ``seed``, by quantity."""
    robot, (q, qd, qdd) = sample_robot(seed)
    model = pinocchio_model(robot)
    tau = pinocchio_inverse_dynamics(model, q, qd, qdd)
    return {
        "inverse dynamics (L-E)": relative_error(robot.inverse_dynamics(q, qd, qdd), tau),
        "inverse dynamics (N-E)": relative_error(robot.inverse_dynamics(q, qd, qdd, method="newton-euler"), tau),
        "D": relative_error(robot.inertia_matrix(q), pinocchio_inertia_matrix(model, q)),
    }


def worst_disagreements():
    """The worst of :func:`disagreements` over the whole sample of robots."""
    worst = {}
    for seed in range(ROBOTS):
        for name, value in disagreements(seed).items():
            worst[name] = max(worst.get(name, 0.0), value)
    return worst


def test_the_sample_mixes_joint_kinds():
    kinds = [[link.joint for link in sample_robot(seed)[0].links] for seed in range(ROBOTS)]
    assert sum(k[0] == "fixed" for k in kinds) >= 5 and sum(k[-1] == "fixed" for k in kinds) >= 5
    assert sum("prismatic" in k for k in kinds) >= 10 and sum("revolute" in k for k in kinds) >= 10
    assert {len(k) for k in kinds} == set(range(1, 7))


@pytest.mark.parametrize("seed", range(ROBOTS))
def test_inverse_dynamics_and_inertia_matrix(seed):
    for name, value in disagreements(seed).items():
        assert value <= RTOL, f"robot {seed}: {name} disagrees by {value:.3g} (relative)"


@pytest.mark.parametrize("seed", range(0, ROBOTS, 3))
def test_gravity_velocity_terms_and_forward_dynamics(seed):
    robot, (q, qd, qdd) = sample_robot(seed)
    model = pinocchio_model(robot)
    data = model.createData()
    gravity = np.array([pin.computeGeneralizedGravity(model, data, x).copy() for x in q])
    bias = np.array([pin.nonLinearEffects(model, data, x, v).copy() for x, v in zip(q, qd, strict=True)])
    tau = pinocchio_inverse_dynamics(model, q, qd, qdd)
    aba = np.array([pin.aba(model, data, x, v, t).copy() for x, v, t in zip(q, qd, tau, strict=True)])
    assert_close_rel(robot.gravity_terms(q), gravity, RTOL, what="C (gravity)")
    assert_close_rel(robot.velocity_terms(q, qd), bias - gravity, RTOL, floor=np.abs(bias).max(), what="h")
    christoffel = np.einsum("nikm,nk,nm->ni", robot.christoffel(q), qd, qd)
    assert_close_rel(christoffel, bias - gravity, RTOL, floor=np.abs(bias).max(), what="Σ h_ikm q̇_k q̇_m")
    # forward dynamics: ABA's q̈ for pinocchio's own torques; |Δq̈| ≤ ‖D⁻¹‖ |Δτ|
    assert_close_rel(robot.forward_dynamics(q, qd, tau), aba, 1e-7, what="forward dynamics")


MULTI_JOINT = [seed for seed in range(ROBOTS) if sample_robot(seed)[0].n >= 2]


@pytest.mark.parametrize("seed", MULTI_JOINT[::2])
def test_lock_equals_pinocchio_reduced_model(seed):
    robot, (q, qd, qdd) = sample_robot(seed)
    model = pinocchio_model(robot)
    for joint_id in range(1, model.njoints):  # buildReducedModel crashes (SIGSEGV) on a model without frames
        model.addJointFrame(joint_id)
    joint = 1 + seed % robot.n
    at = 0.7
    reference_q = np.zeros(robot.n)
    reference_q[joint - 1] = at
    reduced = pin.buildReducedModel(model, [joint], reference_q)  # pinocchio's joint ids are 1..n
    rest = [k for k in range(robot.n) if k != joint - 1]
    locked = robot.lock(joint, at)
    q, qd, qdd = q[:, rest], qd[:, rest], qdd[:, rest]
    tau = pinocchio_inverse_dynamics(reduced, q, qd, qdd)
    assert_close_rel(locked.inverse_dynamics(q, qd, qdd), tau, RTOL, what="locked T (L-E)")
    assert_close_rel(locked.inverse_dynamics(q, qd, qdd, method="newton-euler"), tau, RTOL, what="locked T (N-E)")
    assert_close_rel(locked.inertia_matrix(q), pinocchio_inertia_matrix(reduced, q), RTOL, what="locked D")


@pytest.mark.parametrize("seed", range(2, ROBOTS, 3))
def test_with_payload_equals_pinocchio_with_a_heavier_body(seed):
    robot, (q, qd, qdd) = sample_robot(seed)
    mass, com = 2.5, np.array([0.1, -0.2, 0.3])
    # pinocchio: the payload is one more body appended to the last joint, at its place
    heavier = pinocchio_model(Manipulator([*robot.links, Link(joint="fixed", mass=mass, com=com)],
                                          gravity=robot.gravity))
    loaded = robot.with_payload(mass, com)
    tau = pinocchio_inverse_dynamics(heavier, q, qd, qdd)
    assert_close_rel(loaded.inverse_dynamics(q, qd, qdd), tau, RTOL, what="payload T (L-E)")
    assert_close_rel(loaded.inverse_dynamics(q, qd, qdd, method="newton-euler"), tau, RTOL, what="payload T (N-E)")
    assert_close_rel(loaded.inertia_matrix(q), pinocchio_inertia_matrix(heavier, q), RTOL, what="payload D")
    # and the payload really changes the answer
    assert relative_error(robot.inverse_dynamics(q, qd, qdd), tau) > 1e-3


@pytest.mark.parametrize("payload", [0.0, 2.0])
def test_paper_arm(payload):
    robot = paper_arm(payload=payload)
    rng = np.random.default_rng(5)
    q, qd, qdd = random_states(rng, 4, SAMPLES)
    model = pinocchio_model(robot)
    tau = pinocchio_inverse_dynamics(model, q, qd, qdd)
    for method in ("lagrange-euler", "newton-euler"):
        assert_close_rel(robot.inverse_dynamics(q, qd, qdd, method=method), tau, RTOL, what=method)
    assert_close_rel(robot.inertia_matrix(q), pinocchio_inertia_matrix(model, q), RTOL, what="D")
