"""``python -m ledlib control --robot FILE --task FILE.toml``: any arm under control on a task, its joints'
needs against the URDF's effort and velocity limits; ``size --robot x.urdf`` refused in one line."""

import re

import numpy as np
import pinocchio as pin
import pytest
from test_cli import one_line_error
from test_urdf_pinocchio import CASES, ROBOTS, reference

from ledlib import cli
from ledlib.control.task_run import task_reference
from ledlib.model.urdf import import_urdf
from ledlib.workcell.task import load_task

UR5_TASK = "data/tasks/ur5_pick_and_place.toml"


def ur5():
    file, tip = CASES["ur5"]
    return str(ROBOTS / file), tip


def summary_torques(out):
    """Peak |T| per joint from the summary table, N·m."""
    rows = re.findall(r"^\s+(\d)\s+[\d.]+\s+[\d.]+\s+([\d.]+)\s+[\d.]+\s+[\d.]+$", out, flags=re.M)
    return np.array([float(t) for _, t in rows])


def test_the_ur5_on_its_pick_and_place_needs_what_pinocchio_says_and_is_within_its_limits(capsys):
    path, tip = ur5()
    assert cli.main(["control", "--robot", path, "--tip", tip, "--task", UR5_TASK, "--strategy", "computed-torque",
                     "--speed", "2"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("drives: no --drives given: ideal direct drives")
    # pinocchio's own model of the URDF, on the same reference motion: the torques a perfect tracker needs
    robot = import_urdf(path, tip=tip).robot
    ref, _ = task_reference(load_task(UR5_TASK), robot, speed=2.0)
    model, _ = reference(path, robot, tip)
    data = model.createData()
    need = np.array([pin.rnea(model, data, q, qd, qdd) for q, qd, qdd in
                     zip(ref.q[::2, 0], ref.qd[::2, 0], ref.qdd[::2, 0], strict=True)])
    peak = np.abs(need).max(axis=0)
    np.testing.assert_allclose(summary_torques(out)[:4], peak[:4], rtol=2e-3, atol=0.006)
    assert "ur5_robot can do this task within its joint limits" in out
    line = next(x for x in out.splitlines() if x.startswith("  joint 2 (shoulder_lift_joint)"))
    assert re.match(r"  joint 2 \(shoulder_lift_joint\): needs [\d.]+ N·m, its effort limit is 150 N·m; "
                    r"needs [\d.]+ rad/s, its speed limit is 3.15 rad/s$", line)
    assert abs(float(line.split("needs ")[1].split(" ")[0]) - peak[1]) < 2e-3 * peak[1]


def test_three_times_faster_the_stock_ur5_cannot_do_the_task_and_names_the_joint(capsys):
    path, tip = ur5()
    assert cli.main(["control", "--robot", path, "--tip", tip, "--task", UR5_TASK, "--strategy", "computed-torque",
                     "--speed", "3"]) == 0
    out = capsys.readouterr().out
    assert "ur5_robot cannot do this task within its joint limits" in out
    line = next(x for x in out.splitlines() if x.startswith("  joint 1 (shoulder_pan_joint)"))
    speed = float(line.split("; needs ")[1].split(" ")[0])
    assert speed > 3.15 and "rad/s (over), its speed limit is 3.15 rad/s" in line


@pytest.mark.parametrize(("argv", "message"), [
    (["--strategy", "pd"], "give --case 1|2 (the paper's arm) or --task FILE.toml (any arm), one of them"),
    (["--strategy", "pd", "--case", "1", "--task", UR5_TASK], "one of them"),
    (["--strategy", "pd", "--case", "1", "--robot", "arm.urdf"], "--case runs the paper's arm in its workcell"),
    (["--strategy", "pd", "--case", "1", "--tip", "tool0"], "--base and --tip are for a URDF --robot (.urdf)"),
    (["--strategy", "pd", "--task", UR5_TASK], "field 'seed_q': 6 values for a robot of 4 joints"),
    (["--strategy", "pd", "--task", "/no/such.toml"], "--task /no/such.toml: file not found"),
    (["--strategy", "pd", "--task", UR5_TASK, "--robot", str(ROBOTS / CASES["ur5"][0]), "--tip", "tool0",
      "--drives", "data/drives/paper_arm_drives.toml"], "4 drives for a robot of 6 joints"),
])
def test_bad_control_arguments_are_one_line_errors(capsys, argv, message):
    assert cli.main(["control", *argv]) == 2
    assert message in one_line_error(capsys)


def test_the_paper_arm_on_a_joint_task_says_it_knows_no_limits_and_writes_its_csv(tmp_path, capsys):
    task = tmp_path / "reach.toml"
    task.write_text('name = "reach"\nspace = "joint"\n[time_law]\nkind = "quintic"\nmax_speed_rad_s = 1.0\n'
                    'max_acceleration_rad_s2 = 2.0\nmin_segment_s = 0.5\nrate_hz = 100\n[[waypoints]]\n'
                    'q = [0, 0.5, -1.0, 0.5]\n[[waypoints]]\nq = [0.5, 0.3, -0.8, 0.5]\n')
    assert cli.main(["control", "--task", str(task), "--strategy", "pd-gravity", "--csv", str(tmp_path / "r.csv")]) == 0
    out = capsys.readouterr().out
    assert out.startswith("reach on paper_arm, pd-gravity")      # its own drive file: no ideal-drives note
    assert "paper_arm gives no effort or speed limits: nothing to check the task against" in out
    assert (tmp_path / "r.csv").read_text().startswith("t_s,q1,q2,q3,q4,q_ref1")


def test_a_task_too_long_for_the_reference_grid_is_refused(tmp_path, capsys):
    task = tmp_path / "long.toml"
    task.write_text('space = "joint"\n[time_law]\nkind = "quintic"\nmax_speed_rad_s = 1.0\n'
                    'max_acceleration_rad_s2 = 2.0\nmin_segment_s = 0.5\nrate_hz = 100\n[[waypoints]]\n'
                    'q = [0, 0, 0, 0]\ndwell_s = 3600\n[[waypoints]]\nq = [0.5, 0, 0, 0]\n')
    assert cli.main(["control", "--task", str(task), "--strategy", "pd", "--step", "0.0001"]) == 2
    # the half-step grid of 1e-4 s: 20 kHz; 0.5 rad: √(10/√3 · 0.5 / 2) = 1.2014 s, 1.21 s on the task's own
    # 100 Hz, so 3600 s + 1.21 s = 72 024 200 periods of 1/20 kHz, + 1 sample; 20e6 values / 4 joints allowed
    assert "long.toml: 3601 s at 20000 Hz is 72024201 samples, more than the 5000000 allowed here" in \
        one_line_error(capsys)


def test_size_of_a_urdf_without_a_duty_cycle_is_one_line_saying_what_to_give(capsys):
    path, _ = ur5()   # the paper's cases are the paper arm's: a URDF is sized against a --task or --trajectory
    assert cli.main(["size", "--robot", path, "--tip", "tool0"]) == 2
    assert "give the duty cycle, --task FILE.toml or --trajectory CSV" in one_line_error(capsys)
