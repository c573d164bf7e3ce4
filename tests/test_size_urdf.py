"""``python -m ledlib size --robot ARM.urdf --task FILE``: drives selected for a task, the URDF's limits against it.

The torques each joint needs are checked against pinocchio's own URDF loader (its rnea along
the task's q, q̇, q̈, the payload appended at the tip link's frame); the limits against the
URDF's own ``<limit>`` elements, read here with the standard library's XML parser.
"""

import argparse
import re
import xml.etree.ElementTree as ET

import numpy as np
import pandas as pd
import pinocchio as pin
import pytest
from test_urdf_pinocchio import CASES, ROBOTS

from ledlib import LedlibError, load_robot
from ledlib.files import DATA_DIR
from ledlib.sizing import command
from ledlib.workcell.task import load_task, task_motion

NEED = re.compile(r"^  joint (\d) \(([\w ]+)\): needs (\S+) N·m( \(over\))?, its effort limit is (\S+) N·m")


def parse(*argv):
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    return parser.parse_args(list(argv))


def pinocchio_peaks(path, tip, motion, payload_kg):
    """Peak |τ| per joint of pinocchio's model of the URDF (joints off the chain locked at 0) along ``motion``, N·m."""
    model = pin.buildModelFromUrdf(str(path))
    frame = model.frames[model.getFrameId(tip, pin.BODY)]
    model.appendBodyToJoint(frame.parentJoint, pin.Inertia(payload_kg, frame.placement.translation,
                                                           np.zeros((3, 3))), pin.SE3.Identity())
    robot = load_robot(path, tip=tip)
    locked = [model.getJointId(name) for name in model.names[1:] if name not in robot.joint_names]
    reduced = pin.buildReducedModel(model, locked, pin.neutral(model)) if locked else model
    assert tuple(reduced.names[1:]) == robot.joint_names
    data = reduced.createData()
    tau = np.array([pin.rnea(reduced, data, *sample) for sample in zip(motion.q, motion.qd, motion.qdd, strict=True)])
    return np.abs(tau).max(axis=0)


def urdf_limits(path, names):
    """(effort, velocity) per joint from the URDF's ``<limit>`` elements."""
    joints = {j.get("name"): j.find("limit") for j in ET.parse(path).getroot().findall("joint")}
    return np.array([[float(joints[name].get(key)) for name in names] for key in ("effort", "velocity")])


@pytest.mark.parametrize(("arm", "task", "payload_kg", "can"), [
    ("so101", "data/tasks/so101_pick_and_place.toml", 0.2, True),
    ("ur5", "data/tasks/ur5_pick_and_place.toml", 20.0, False),   # 20 kg: four times the UR5's rating
])
def test_size_selects_drives_and_reports_the_urdfs_limits_against_the_task(arm, task, payload_kg, can, tmp_path,
                                                                           capsys):
    file, tip = CASES[arm]
    path = ROBOTS / file
    status = command.run(parse("--robot", str(path), "--tip", tip, "--task", task, "--payload", f"{payload_kg:g}",
                               "--csv", str(tmp_path / "selection.csv")))
    out = capsys.readouterr().out
    table = pd.read_csv(tmp_path / "selection.csv")
    feasible = table["feasible"].to_numpy()
    assert status == (0 if feasible.all() else command.EXIT_INFEASIBLE)
    margins = table.loc[feasible, [c for c in table.columns if c.startswith("margin_")]].to_numpy(dtype=float)
    assert np.isfinite(margins).all() and (margins >= 0).all()   # every selected pair passes every check
    assert "the URDF's link masses and inertias as given" in out and "not added on top" in out

    motion = task_motion(load_task(task), load_robot(path, tip=tip))
    expected = pinocchio_peaks(path, tip, motion, payload_kg)
    effort, velocity = urdf_limits(path, load_robot(path, tip=tip).joint_names)
    lines = out.splitlines()
    verdict = lines.index(f"the stock {path.stem} carrying {payload_kg:g} kg {'can' if can else 'cannot'} do this "
                          f"task within its joint limits")
    joints = [NEED.match(line) for line in lines[verdict + 1:verdict + 1 + len(expected)]]
    assert all(joints), lines[verdict + 1:verdict + 1 + len(expected)]
    need = np.array([float(m[3]) for m in joints])
    np.testing.assert_allclose(need, expected, rtol=1e-6)
    np.testing.assert_allclose([float(m[5]) for m in joints], effort, rtol=1e-6)
    assert [bool(m[4]) for m in joints] == (expected > effort).tolist()
    assert can == bool((expected <= effort).all() and (np.abs(motion.qd).max(axis=0) <= velocity).all())
    if not can:   # the shoulder lift holds the arm and 20 kg out: over its 150 N·m, as the line says
        assert joints[1][4] and expected[1] > 150.0 == effort[1]


def test_task_on_a_robot_file_with_a_sizing_table_checks_the_arm_carrying_its_drives(tmp_path, capsys):
    text = (DATA_DIR / "robots" / "paper_arm.toml").read_text()
    links, frozen = text.split("\n[frozen]\n")
    robot = tmp_path / "arm.toml"   # the paper arm with an effort limit of 30 N·m on every joint
    robot.write_text(links.replace('joint = "revolute"\n', 'joint = "revolute"\neffort_limit_Nm = 30.0\n') +
                     "\n[frozen]\n" + frozen)
    task = tmp_path / "swing.toml"
    task.write_text('space = "joint"\n[time_law]\nkind = "quintic"\nmax_speed_rad_s = 1.0\n'
                    'max_acceleration_rad_s2 = 2.0\nmin_segment_s = 0.5\nrate_hz = 100\n'
                    '[[waypoints]]\nq = [0.0, 0.3, -0.6, 0.3]\n'
                    '[[waypoints]]\nq = [0.8, 0.6, -1.0, 0.4]\ndwell_s = 0.5\n'
                    '[[waypoints]]\nq = [0.0, 0.3, -0.6, 0.3]\n')
    csv = tmp_path / "selection.csv"
    assert command.run(parse("--robot", str(robot), "--task", str(task), "--payload", "1", "--csv", str(csv))) == 0
    lines = capsys.readouterr().out.splitlines()
    assert any(re.match(r"sizing of .*arm.toml against task: converged in \d rounds", line) for line in lines)
    verdict = lines.index("arm carrying 1 kg cannot do this task within its joint limits")
    joints = [NEED.match(line) for line in lines[verdict + 1:verdict + 5]]
    # the limit check's arm (the structure's model with the drives selected) has the sizing's own torques
    # (its per-body load columns): the CSV's peaks, written to 6 digits
    np.testing.assert_allclose([float(m[3]) for m in joints], pd.read_csv(csv)["peak_torque_Nm"], rtol=1e-5)
    assert [bool(m[4]) for m in joints] == [False, True, False, False]   # the shoulder: over 30 N·m


UR5 = str(ROBOTS / CASES["ur5"][0])


@pytest.mark.parametrize(("argv", "message"), [
    (["--robot", UR5, "--tip", "tool0", "--task", "t.toml", "--material", "steel"],
     r"^--material steel: a URDF has no \[sizing\] table"),
    (["--task", "data/tasks/ur5_pick_and_place.toml", "--trajectory", "a.csv"], r"^--task and --trajectory: give"),
    (["--task", "data/tasks/ur5_pick_and_place.toml", "--move-time", "3"], r"^--move-time is the paper's cases'"),
    (["--task", "data/tasks/ur5_pick_and_place.toml", "--workcell", "w.toml"], r"^--workcell is for the paper's"),
    (["--tip", "tool0"], r"^--base and --tip are for a URDF --robot"),
    (["--robot", UR5, "--tip", "tool0"], r"give the duty cycle, --task FILE.toml or --trajectory CSV"),
    (["--robot", UR5, "--task", "data/tasks/ur5_pick_and_place.toml"], r"3 leaf links .* say which is the tip"),
    (["--robot", UR5, "--tip", "tool0", "--task", "/no/such.toml"], r"^--task /no/such.toml: file not found"),
    (["--robot", UR5, "--tip", "tool0", "--task", "data/tasks/so101_pick_and_place.toml"],
     r"so101_pick_and_place.toml: field 'seed_q': 5 values for a robot of 6 joints"),
])
def test_bad_combinations_are_one_line_errors(argv, message):
    with pytest.raises(LedlibError, match=message) as info:
        command.run(parse(*argv))
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(("content", "message"), [
    (b"", r"empty.toml: missing field 'space'"),
    (b"\xff\xfe\x00space", r"empty.toml: not UTF-8 text \(byte 0xff at position 0\)"),
    (b'space = "joint"\n', r"empty.toml: missing table \[time_law\]"),
])
def test_a_bad_task_file_is_one_line_naming_it(content, message, tmp_path):
    task = tmp_path / "empty.toml"
    task.write_bytes(content)
    with pytest.raises(LedlibError, match=message) as info:
        command.run(parse("--robot", UR5, "--tip", "tool0", "--task", str(task)))
    assert "\n" not in str(info.value)
