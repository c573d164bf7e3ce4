"""Tasks for any arm: the numerical IK on the UR5 and the SO-101 (round trips, limits, refusals) and the
task file's samples (the tool on its straight lines, the rates against the Jacobian)."""

import numpy as np
import pytest
from test_urdf_pinocchio import CASES, ROBOTS

from ledlib import LedlibError, Link, Manipulator
from ledlib.model.urdf import import_urdf
from ledlib.workcell.ik import solve_ik, tool_jacobian
from ledlib.workcell.task import load_task, task_from_dict, task_motion
from ledlib.workcell.trajectory import cartesian_path


def arm(case):
    file, tip = CASES[case]
    return import_urdf(ROBOTS / file, tip=tip).robot


@pytest.mark.parametrize("case", ["ur5", "so101"])
@pytest.mark.parametrize("oriented", [False, True])
def test_ik_round_trip_at_random_reachable_poses_within_the_limits(case, oriented):
    robot = arm(case)
    rng = np.random.default_rng(7)
    low, high = np.maximum(robot.position_limits[:, 0], -np.pi), np.minimum(robot.position_limits[:, 1], np.pi)
    for _ in range(15):
        q_true = rng.uniform(low, high)
        pose = robot.tool_pose(q_true)                   # a reachable pose: the arm was there
        seed = np.clip(q_true + rng.normal(0.0, 0.3, robot.n), low, high)
        q = solve_ik(robot, pose[:3, 3], pose[:3, :3] if oriented else None, seed=seed)
        reached = robot.tool_pose(q)
        assert np.linalg.norm(reached[:3, 3] - pose[:3, 3]) < 1e-9
        if oriented:
            assert np.abs(reached[:3, :3] - pose[:3, :3]).max() < 1e-9
        assert np.all(q >= robot.position_limits[:, 0]) and np.all(q <= robot.position_limits[:, 1])


def test_an_unreachable_point_is_refused_with_how_far_off_it_stays():
    robot = arm("so101")
    with pytest.raises(LedlibError) as error:
        solve_ik(robot, [1.0, 0.0, 0.1], where="waypoint 'far'")
    message = str(error.value)
    assert "\n" not in message and message.startswith("waypoint 'far': out of reach: the tool stays ")
    distance = float(message.split("stays ")[1].split(" m")[0])
    reach = max(np.linalg.norm(robot.tool_pose(q)[:3, 3] - [1.0, 0.0, 0.1])
                for q in np.random.default_rng(0).uniform(*robot.position_limits.T, (200, robot.n)))
    assert 0.4 < distance < reach      # the SO-101 reaches about 0.4 m: it stays more than 0.4 m off


def planar_arm(q1_limits):
    """Two 0.5 m links in the xy plane, joint 1 limited: a target at r = 0.8 m, angle φ, has the two solutions
    q1 = φ ∓ β, cos β = r / (2 · 0.5) = 0.8 (the isosceles triangle of the two links)."""
    return Manipulator([Link(a=0.5, mass=1.0, com=(-0.25, 0, 0), position_limits=q1_limits),
                        Link(a=0.5, mass=1.0, com=(-0.25, 0, 0))])


def test_the_ik_keeps_the_limits_finds_the_solution_within_them_and_refuses_one_past_them():
    robot, beta = planar_arm((0.0, 0.5)), np.arccos(0.8)
    within = 0.8 * np.array([np.cos(1.0), np.sin(1.0), 0.0])       # q1 = 1 − β = 0.357 (in) or 1 + β (out)
    q = solve_ik(robot, within, seed=[0.5, -1.0])                   # seeded towards the other branch
    np.testing.assert_allclose(q[0], 1.0 - beta, atol=1e-9)
    assert np.linalg.norm(robot.tool_pose(q)[:3, 3] - within) < 1e-9
    past = 0.8 * np.array([np.cos(1.2), np.sin(1.2), 0.0])         # q1 = 1.2 ∓ β: 0.557 and 1.84, both > 0.5
    with pytest.raises(LedlibError, match=r"^point 'past': out of reach: the tool stays "):
        solve_ik(robot, past, seed=[0.3, 1.0], where="point 'past'")
    assert np.linalg.norm(solve_ik(planar_arm((0.0, 0.6)), past, seed=[0.3, 1.0])[0] - (1.2 - beta)) < 1e-9


@pytest.mark.parametrize("case", ["ur5", "so101"])
def test_a_cartesian_task_keeps_the_tool_on_its_lines_and_its_rates_match_the_jacobian(case):
    robot, task = arm(case), load_task(f"data/tasks/{case}_pick_and_place.toml")
    motion = task_motion(task, robot)
    points = np.array([w.position_m for w in task.waypoints])
    assert np.abs(robot.tool_pose(motion.q[[0, -1]])[:, :3, 3] - points[[0, -1]]).max() < 1e-9
    # the samples' tool positions, against the straight lines sampled independently of the IK
    lines = cartesian_path(points[[0, 1]], [motion.starts_s[1]], task.rate_hz)
    k = len(lines.t)
    assert np.abs(robot.tool_pose(motion.q[:k])[:, :3, 3] - lines.x).max() < 1e-9
    # J q̇ = ẋ: the differenced rates against the tool's own speed, to the O(h²) of the differences
    J = np.array([tool_jacobian(robot, q)[:3] for q in motion.q[:k]])
    speed = np.einsum("kij,kj->ki", J, motion.qd[:k])
    assert np.abs(speed - lines.xd).max() < 2e-3 * np.abs(lines.xd).max()
    assert np.all(motion.q >= robot.position_limits[:, 0]) and np.all(motion.q <= robot.position_limits[:, 1])


def test_a_joint_task_is_exact_and_its_bad_waypoints_are_named():
    robot = arm("so101")
    law = {"kind": "quintic", "max_speed_rad_s": 1.0, "max_acceleration_rad_s2": 4.0, "min_segment_s": 0.2,
           "rate_hz": 200}
    doc = {"space": "joint", "time_law": law,
           "waypoints": [{"name": "a", "q": [0.0] * 5, "dwell_s": 0.25}, {"name": "b", "q": [0.6, 0, 0, 0, 0]}]}
    motion = task_motion(task_from_dict(doc, "t.toml"), robot)
    T = 15 / 8 * 0.6 / 1.0                              # the speed bound: 1.125 s (acceleration: 0.62 s)
    np.testing.assert_allclose(motion.starts_s, [0.0, 0.25, 0.25 + T])
    tau = 112 / 225                                     # 225 periods: the sample next to mid-move
    np.testing.assert_allclose(np.abs(motion.qd[:, 0]).max(), 30 * tau**2 * (1 - tau) ** 2 * 0.6 / T, rtol=1e-12)
    assert np.all(motion.q[motion.t_s <= 0.25] == 0.0)
    doc["waypoints"][1]["q"] = [0.0, 3.0, 0, 0, 0]
    with pytest.raises(LedlibError, match=r"^t.toml: waypoint 'b': joint 2 at 3 is outside its limits "
                                          r"\[-1.745, 1.745\]$"):
        task_motion(task_from_dict(doc, "t.toml"), robot)
    doc["waypoints"][1]["q"] = [0.0, 0.0]
    with pytest.raises(LedlibError, match="waypoint 'b': field 'q': 2 values for a robot of 5 joints"):
        task_motion(task_from_dict(doc, "t.toml"), robot)


def test_a_cartesian_task_too_long_to_solve_is_refused_before_its_path_is_solved():
    doc = {"space": "cartesian", "time_law": {"kind": "quintic", "max_speed_m_s": 0.2, "max_acceleration_m_s2": 1.0,
                                              "min_segment_s": 0.4, "rate_hz": 100},
           "waypoints": [{"xyz_m": [0.2, 0.0, 0.15], "dwell_s": 3600}, {"xyz_m": [0.2, 0.0, 0.1]}]}
    # 0.05 m: √(10/√3 · 0.05 / 1) = 0.537 s, 54 periods; with the dwell's 360000, 360055 samples
    with pytest.raises(LedlibError, match=r"^t.toml: 3601 s at 100 Hz is 360055 samples, more than the 200000 "
                                          r"allowed here: lower the rate or the durations$"):
        task_motion(task_from_dict(doc, "t.toml"), arm("so101"))


def test_an_unreachable_cartesian_waypoint_is_named():
    doc = {"space": "cartesian", "seed_q": [0.0, 0.0, 0.5, 1.0, 0.0],
           "time_law": {"kind": "quintic", "max_speed_m_s": 0.2, "max_acceleration_m_s2": 1.0, "min_segment_s": 0.4,
                        "rate_hz": 100},
           "waypoints": [{"name": "home", "xyz_m": [0.2, 0.0, 0.15]}, {"name": "shelf", "xyz_m": [0.9, 0.0, 0.15]}]}
    with pytest.raises(LedlibError, match=r"^t.toml: waypoint 'shelf': out of reach: the tool stays 0.\d+ m from "
                                          r"\[0.9, 0, 0.15\] m at best$"):
        task_motion(task_from_dict(doc, "t.toml"), arm("so101"))


@pytest.mark.parametrize(("change", "message"), [
    ({"space": "polar"}, "field 'space': 'polar' is not 'joint' or 'cartesian'"),
    ({"waypoints": [{"xyz_m": [0, 0, 0]}]}, "needs two or more [[waypoints]] tables"),
    ({"waypoints": [{"xyz_m": [0, 0, 0], "rpy_deg": [0, 0, 0]}, {"xyz_m": [0, 0, 1]}]},
     "give an orientation (rpy_deg or rotation) on every waypoint or on none"),
    ({"waypoints": [{"xyz_m": [0, 0, float("nan")]}, {"xyz_m": [0, 0, 1]}]},
     "t.toml: waypoint '1': field 'xyz_m': nan is not finite"),
    ({"waypoints": [{"xyz_m": [0, 0, 0], "speed": 1}, {"xyz_m": [0, 0, 1]}]}, "unknown field 'speed'"),
    ({"waypoints": [{"xyz_m": [1e300, 0, 0]}, {"xyz_m": [0, 0, 1]}]},
     "t.toml: waypoint '1': field 'xyz_m': 1e+300 must be <= 1000"),
    ({"name": "two\nlines"}, "field 'name': expected a short printable text, got 'two\\nlines'"),
    ({"waypoints": [{"xyz_m": [0, 0, 0], "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}, {"xyz_m": [0, 0, 1]}]},
     "field 'rotation': not a rotation"),
])
def test_bad_task_files_are_one_line_errors(change, message):
    doc = {"space": "cartesian",
           "time_law": {"kind": "quintic", "max_speed_m_s": 0.2, "max_acceleration_m_s2": 1.0, "min_segment_s": 0.4,
                        "rate_hz": 100},
           "waypoints": [{"xyz_m": [0, 0, 0]}, {"xyz_m": [0, 0, 1]}]}
    with pytest.raises(LedlibError) as error:
        task_from_dict({**doc, **change}, "t.toml")
    assert message in str(error.value) and "\n" not in str(error.value)


@pytest.mark.parametrize(("change", "message"), [
    ({"duration_s": 0.001}, r"waypoint 'b': the move there lasts 0.01 s, 1 sample period at 100 Hz, fewer than the "
                            r"10 a move needs \(its peak speed and acceleration fall between samples\): a duration_s "
                            r"of 0.1 s or more, or rate_hz >= 1e\+04$"),
    ({"rate": 1e-300}, r"waypoint 'b': the move there lasts 1e\+300 s, 1 sample period at 1e-300 Hz, fewer than "
                       r"the 10"),
])
def test_a_move_too_short_to_sample_is_refused_not_sized_on_its_end_points(change, message):
    # one period: the samples are the move's two ends, at rest, so its speed would read 0
    law = {"kind": "quintic", "max_speed_rad_s": 1.0, "max_acceleration_rad_s2": 4.0, "min_segment_s": 0.0,
           "rate_hz": change.get("rate", 100)}
    end = {"name": "b", "q": [0.6, 0, 0, 0, 0], **{k: v for k, v in change.items() if k == "duration_s"}}
    doc = {"space": "joint", "time_law": law, "waypoints": [{"name": "a", "q": [0.0] * 5, "dwell_s": 0.001}, end]}
    with pytest.raises(LedlibError, match=r"^t.toml: " + message):
        task_motion(task_from_dict(doc, "t.toml"), arm("so101"))
