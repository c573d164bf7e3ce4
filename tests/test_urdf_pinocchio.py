"""Imported URDFs against pinocchio's own URDF loader, on real robots of ``example-robot-data``.

pinocchio builds its model from the URDF itself (``buildModelFromUrdf``: its own tree, joint
placements and inertias, nothing from ledlib), and ``buildReducedModel`` locks every joint off
ledlib's chain at zero: the same arm as ledlib's import with its side branches held at 0. D, h,
C (ledlib's C is GRAVITY, paper notation), T and the tool pose (pinocchio's frame of the tip
link) agree to 1e-9 of each quantity's size at random states.
"""

import importlib.metadata

import numpy as np
import pinocchio as pin
import pytest
from strategies import assert_close_rel

from ledlib import LedlibError
from ledlib.model.urdf import import_urdf

ROBOTS = importlib.metadata.distribution("example-robot-data").locate_file(
    "cmeel.prefix/share/example-robot-data/robots")
#: (file, tip link) of each robot tried.
CASES = {
    "ur5": ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    "panda": ("panda_description/urdf/panda.urdf", "panda_link8"),
    "so101": ("so_arm_description/urdf/so101.urdf", "gripper_frame_link"),
    "so101 to the jaw": ("so_arm_description/urdf/so101.urdf", "moving_jaw_so101_v1_link"),
    "kinova": ("kinova_description/robots/kinova.urdf", "j2s6s200_end_effector"),
    "xarm7": ("xarm_description/urdf/xarm7.urdf", None),
    "z1": ("z1_description/urdf/z1.urdf", "link06"),
}
SAMPLES, RTOL = 20, 1e-9


def reference(path, robot, tip):
    """pinocchio's model of the URDF with the joints off ledlib's chain locked at zero, and its tip frame id."""
    model = pin.buildModelFromUrdf(str(path))
    locked = [model.getJointId(name) for name in model.names[1:] if name not in robot.joint_names]
    reduced = pin.buildReducedModel(model, locked, pin.neutral(model))
    assert tuple(reduced.names[1:]) == robot.joint_names and reduced.nv == robot.n
    return reduced, reduced.getFrameId(tip, pin.BODY)


def configuration(model, q):
    """pinocchio's configuration vector for joint values q (n,): a continuous joint is (cos q, sin q)."""
    config = np.empty(model.nq)
    for joint, value in zip(model.joints[1:], q, strict=True):
        config[joint.idx_q:joint.idx_q + joint.nq] = (np.cos(value), np.sin(value)) if joint.nq == 2 else value
    return config


def pinocchio_terms(model, tip_frame, q, qd, qdd):
    data = model.createData()
    out = {key: [] for key in ("D", "h", "C", "T", "tool")}
    zero = np.zeros(model.nv)
    for a, b, c in zip(q, qd, qdd, strict=True):
        a = configuration(model, a)
        M = pin.crba(model, data, a)
        out["D"].append(np.triu(M) + np.triu(M, 1).T)
        gravity = pin.rnea(model, data, a, zero, zero).copy()
        out["C"].append(gravity)
        out["h"].append(pin.rnea(model, data, a, b, zero) - gravity)
        out["T"].append(pin.rnea(model, data, a, b, c).copy())
        pin.framesForwardKinematics(model, data, a)
        out["tool"].append(data.oMf[tip_frame].homogeneous.copy())
    return {key: np.array(value) for key, value in out.items()}


@pytest.mark.parametrize("case", CASES)
def test_an_imported_urdf_has_pinocchios_dynamics_and_tool_pose(case):
    file, tip = CASES[case]
    imported = import_urdf(ROBOTS / file, tip=tip)
    robot = imported.robot
    tip = imported.chain[-1]
    model, tip_frame = reference(ROBOTS / file, robot, tip)
    rng = np.random.default_rng(len(case))
    lower, upper = np.clip(robot.position_limits, -np.pi, np.pi).T    # rad, within the URDF's limits
    q = rng.uniform(lower, upper, (SAMPLES, robot.n))
    qd, qdd = rng.uniform(-2, 2, (SAMPLES, robot.n)), rng.uniform(-5, 5, (SAMPLES, robot.n))
    theirs = pinocchio_terms(model, tip_frame, q, qd, qdd)
    D, h, C = robot.coefficients(q, qd)
    mine = {"D": D, "h": h, "C": C, "T": robot.inverse_dynamics(q, qd, qdd), "tool": robot.tool_pose(q)}
    for key, value in mine.items():
        assert_close_rel(value, theirs[key], RTOL, what=f"{case}: {key}")
    assert_close_rel(robot.inverse_dynamics(q, qd, qdd, method="newton-euler"), theirs["T"], RTOL, what="N-E")


def test_the_robots_tried_have_five_to_seven_joints_some_continuous():
    imported = {case: import_urdf(ROBOTS / file, tip=tip) for case, (file, tip) in CASES.items()}
    counts = {case: result.robot.n for case, result in imported.items()}
    assert counts == {"ur5": 6, "panda": 7, "so101": 5, "so101 to the jaw": 6, "kinova": 6, "xarm7": 7, "z1": 6}
    assert np.isinf(imported["kinova"].robot.position_limits).sum() == 6     # three continuous joints
    assert imported["panda"].held == ("panda_finger_joint1", "panda_finger_joint2")


def test_the_so101_has_two_leaves_and_the_error_lists_them():
    with pytest.raises(LedlibError, match=r"2 leaf links below 'base_link': .*gripper_frame_link.*say which"):
        import_urdf(ROBOTS / CASES["so101"][0])


def test_a_chain_from_a_link_above_the_root_with_gravity_told_in_its_frame():
    """The SO-101 from its (upside-down) shoulder link: gravity given in that link's frame; the joint
    above it locked at 0 in pinocchio, whose world is the root link."""
    file, tip = CASES["so101 to the jaw"]
    model = pin.buildModelFromUrdf(str(ROBOTS / file))
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    shoulder = data.oMf[model.getFrameId("shoulder_link", pin.BODY)].homogeneous
    gravity = shoulder[:3, :3].T @ [0.0, 0.0, -9.81]          # m/s², the world's, in the shoulder link's axes
    imported = import_urdf(ROBOTS / file, base="shoulder_link", tip=tip, gravity=gravity)
    robot = imported.robot
    assert imported.chain[0] == "shoulder_link" and robot.joint_names[0] == "shoulder_lift" and robot.n == 5
    reduced, tip_frame = reference(ROBOTS / file, robot, tip)
    rng = np.random.default_rng(9)
    q, qd, qdd = (rng.uniform(-bound, bound, (SAMPLES, 5)) for bound in (1.5, 2.0, 5.0))   # rad, rad/s, rad/s²
    theirs = pinocchio_terms(reduced, tip_frame, q, qd, qdd)
    D, h, C = robot.coefficients(q, qd)
    for key, value in {"D": D, "h": h, "C": C, "T": robot.inverse_dynamics(q, qd, qdd),
                       "tool": shoulder @ robot.tool_pose(q)}.items():    # pinocchio's poses are in the root's frame
        assert_close_rel(value, theirs[key], RTOL, what=key)
