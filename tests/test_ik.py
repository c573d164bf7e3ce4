"""Closed-form IK of the paper arm: round trips through forward kinematics, rates, errors."""

import numpy as np
import pytest

from ledlib import LedlibError, paper_arm
from ledlib.paper.ik import arm_geometry, solve_locked, solve_oriented, tool_pitch

ROBOT = paper_arm()
RNG = np.random.default_rng(4)


def random_oriented_configs(n):
    """Random elbow-up configurations (q3 < 0) and their tool points and pitches."""
    q = np.column_stack([RNG.uniform(-np.pi, np.pi, n), RNG.uniform(-0.5, 1.2, n),
                         RNG.uniform(-2.8, -0.2, n), RNG.uniform(-2.0, 2.0, n)])
    return q, ROBOT.fkine(q)[:, -1, :3, 3], tool_pitch(q)


def test_oriented_round_trip_batched():
    q, _, _ = random_oriented_configs(300)
    for phi in (-np.pi / 2, -1.0, 0.3):  # one pitch per call; draw the matching points
        qs = q.copy()
        qs[:, 3] = phi - qs[:, 1] - qs[:, 2]
        ps = ROBOT.fkine(qs)[:, -1, :3, 3]
        q_ik, _, _ = solve_oriented(ROBOT, ps, phi)
        assert np.allclose(ROBOT.fkine(q_ik)[:, -1, :3, 3], ps, atol=1e-10)
        assert np.allclose(tool_pitch(q_ik), phi, atol=1e-12)
        assert np.allclose(np.angle(np.exp(1j * (q_ik - qs))), 0, atol=1e-8)  # the same (elbow-up) posture


def test_elbow_down_branch_mirrors():
    p = [0.5, 0.1, 0.1]
    up, _, _ = solve_oriented(ROBOT, p, -np.pi / 2, elbow="up")
    down, _, _ = solve_oriented(ROBOT, p, -np.pi / 2, elbow="down")
    assert up[2] < 0 < down[2]
    assert np.allclose(ROBOT.fkine(down)[-1][:3, 3], p)


def test_locked_round_trip_batched():
    q = np.column_stack([RNG.uniform(-np.pi, np.pi, 300), np.full(300, 0.35),
                         RNG.uniform(-2.5, 1.0, 300), RNG.uniform(-2.8, -0.2, 300)])
    p = ROBOT.fkine(q)[:, -1, :3, 3]
    q_ik, qd, qdd = solve_locked(ROBOT, p, 0.35, wrist="down")
    assert np.allclose(ROBOT.fkine(q_ik)[:, -1, :3, 3], p, atol=1e-10)
    assert np.all(q_ik[:, 1] == 0.35) and np.all(qd[:, 1] == 0) and np.all(qdd[:, 1] == 0)
    assert np.allclose(np.angle(np.exp(1j * (q_ik - q))), 0, atol=1e-8)


@pytest.mark.parametrize("kind", ["oriented", "locked"])
def test_rates_match_finite_differences(kind):
    """q̇ and q̈ from the Jacobians agree with differentiating the IK along a curve."""
    t = np.linspace(0, 1, 2001)
    dt = t[1] - t[0]
    p = np.column_stack([0.5 + 0.1 * np.sin(2 * t), -0.3 + 0.5 * t**2, 0.1 + 0.05 * np.cos(3 * t)])
    pd = np.column_stack([0.2 * np.cos(2 * t), t, -0.15 * np.sin(3 * t)])
    pdd = np.column_stack([-0.4 * np.sin(2 * t), np.ones_like(t), -0.45 * np.cos(3 * t)])
    if kind == "oriented":
        q, qd, qdd = solve_oriented(ROBOT, p, -np.pi / 2, pd, pdd)
    else:
        q, qd, qdd = solve_locked(ROBOT, p, 0.2, pd, pdd)
    assert np.allclose(np.gradient(q, dt, axis=0)[5:-5], qd[5:-5], rtol=1e-5, atol=1e-5)
    assert np.allclose(np.gradient(qd, dt, axis=0)[5:-5], qdd[5:-5], rtol=1e-4, atol=1e-4)


def test_unreachable_point_is_named_too_far():
    with pytest.raises(LedlibError, match=r"point 5 at \(0.9000, 0.0000, 0.1000\) m is out of reach: .*too far"):
        solve_oriented(ROBOT, [0.9, 0.0, 0.1], -np.pi / 2, names="point 5")


def test_an_absurd_link_length_is_named_in_three_digits():
    """With a 1e150 m forearm every point is too near; the message gives its lengths short, not 150 digits."""
    robot = paper_arm(lengths=(0.4, 0.4, 1e150, 0.15))
    with pytest.raises(LedlibError, match=r"too near: 0\.\d{4} m < 1e\+150 m$"):
        solve_oriented(robot, [0.5, 0.0, 0.1], -np.pi / 2, names="point 5")


def test_unreachable_sample_in_batch_is_named_too_near():
    p = np.array([[0.5, 0, 0.1], [0.5, 0, 0.1], [0.15, 0.0, 0.42]])
    with pytest.raises(LedlibError, match=r"sample 2 at .* too near"):
        solve_oriented(ROBOT, p, 0.0)
    with pytest.raises(LedlibError, match=r"ik \(joint 2 locked\): t = 3 s .* too far"):
        solve_locked(ROBOT, [[0.5, 0, 0.1], [0.5, 0, 0.1], [1.0, 0, 0.1]], 0.2,
                     names=["t = 1 s", "t = 2 s", "t = 3 s"])


def test_point_on_the_axis_is_an_error():
    with pytest.raises(LedlibError, match="joint-1 axis"):
        solve_oriented(ROBOT, [0.0, 0.0, 0.3], 0.0)


def test_wrong_structure_and_branch_are_errors():
    from ledlib import Link, Manipulator
    other = Manipulator([Link(a=0.3, mass=1.0)] * 4)
    with pytest.raises(LedlibError, match=r"link 1: field 'a' is 0\.3"):
        arm_geometry(other)
    with pytest.raises(LedlibError, match="elbow 'sideways'"):
        solve_oriented(ROBOT, [0.5, 0, 0.1], 0.0, elbow="sideways")


def test_stretched_and_folded_postures_are_singular():
    d1, a2, a3, a4 = 0.4, 0.4, 0.35, 0.15  # data/robots/paper_arm.toml
    # tool down at z = 0.1: the wrist is (r, 0.1 - d1 + a4) from joint 2; full stretch at a2 + a3
    r = np.sqrt((a2 + a3) ** 2 - (0.1 - d1 + a4) ** 2)
    with pytest.raises(LedlibError, match=r"point P at \(0\.7348, .* is singular: the arm is fully stretched "
                                          r"\(links 2 and 3 in line"):
        solve_oriented(ROBOT, [r, 0.0, 0.1], -np.pi / 2, names="point P")
    # tool level at the shoulder height: the wrist is r - a4 from joint 2; folded at |a2 - a3|
    with pytest.raises(LedlibError, match="is singular: the arm is fully folded"):
        solve_oriented(ROBOT, [a4 + abs(a2 - a3), 0.0, d1], 0.0, pd=[0.0, 0.1, 0.0])
    # joint 2 locked level: the tool is a3 + a4 from the elbow when links 3 and 4 are in line
    with pytest.raises(LedlibError, match=r"sample 1 .* is singular: .*links 3 and 4 in line"):
        solve_locked(ROBOT, [[a2 + 0.3, 0.0, d1 - 0.1], [a2 + a3 + a4, 0.0, d1]], 0.0)
    # just short of the stretch the rates are finite and agree with finite differences of the IK
    p, v = np.array([r - 1e-3, 0.0, 0.1]), np.array([-0.01, 0.02, 0.0])
    _, qd, _ = solve_oriented(ROBOT, p, -np.pi / 2, pd=v)
    h = 1e-7
    fd = (solve_oriented(ROBOT, p + h * v, -np.pi / 2)[0] - solve_oriented(ROBOT, p - h * v, -np.pi / 2)[0]) / (2 * h)
    assert np.all(np.isfinite(qd)) and np.allclose(qd, fd, rtol=1e-5, atol=1e-6)
