"""``python -m ledlib control``: one case (or, for any arm, a task file) under one control strategy.

:func:`add_arguments` and :func:`run` are what :mod:`ledlib.cli` registers (``COMMANDS``);
:data:`HELP` is the plain-text description ``--help`` shows. Every argument is checked before
the simulation; a bad one is a one-line :class:`~ledlib.errors.LedlibError` (the command line
prints ``error: ...`` and exits with status 2).
"""

import io
import sys

from ..errors import LedlibError
from ..streams import is_standard_output
from .controllers import ALL_STRATEGIES, DEFAULT_OMEGA_RAD_S

HELP = """\
Simulate one of the paper's section-5 cases with the arm's drives under one control strategy
and print the tracking error (RMS and peak, mrad) and the peak joint and motor torques of every
joint, and how often the drives hit their torque limits.

The plant is (D(q) + N^2 J_m) q'' + h + C + friction = N eta tau_m with the drives of
data/drives/paper_arm_drives.toml, integrated with fixed-step RK4; the reference is the case's
own motion, run SPEED times faster.

strategies:
  pd                           independent-joint PD, no model
  pd-gravity                   PD + gravity compensation at the measured pose
  gravity-feedforward          PD + the model's gravity along the reference (D and h neglected)
  computed-torque-diagonal     computed torque with the off-diagonal D_ij set to zero
  computed-torque              computed torque with the full model
  computed-torque-drives-only  computed torque with the arm's D and h neglected (drives and C kept)

Any arm: --robot FILE (a robot TOML or a URDF, with --base/--tip) and --task FILE.toml (joint or
Cartesian waypoints, data/tasks/*.toml; Cartesian ones solved by a numerical IK) run the task
instead of a case, and the joints' speeds and torques are checked against the model's velocity
and effort limits, joint by joint. Without --drives such an arm gets ideal direct drives (N = 1,
eta = 1, no rotor inertia or friction) limited at its effort limits, and the output says so.

All strategies have the same closed-loop bandwidth (--omega). --mismatch PCT makes every link
mass of the controller's model PCT percent off (the plant stays the true arm). --csv writes
one row per integration step: t_s, q1..q4, q_ref1..q_ref4 (rad), T1..T4 (joint torques N eta
tau_m, N.m); a file is replaced atomically, '-' writes the CSV to standard output (the summary
then goes to standard error).
"""

#: The arm every run simulates (an input: no output may replace it).
ROBOT_FILE = "data/robots/paper_arm.toml"
#: Allowed ranges of the numeric options.
SPEED_RANGE = (0.1, 5.0)
MISMATCH_RANGE_PCT = (-50.0, 100.0)
OMEGA_RANGE_RAD_S = (1.0, 100.0)
STEP_RANGE_S = (1e-4, 0.05)


def add_arguments(parser):
    """Options of ``python -m ledlib control``.

    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> args = parser.parse_args(["--case", "2", "--strategy", "pd"])
    >>> args.case, args.strategy, args.speed, args.mismatch, args.csv, args.task
    ('2', 'pd', 1.0, 0.0, None, None)
    """
    from .drives import DEFAULT_DRIVES
    from .reference import DEFAULT_STEP_S

    parser.add_argument("--case", choices=("1", "2"),
                        help="1: case I, all joints round the obstacle through P; 2: case II, joint 2 held at "
                        "its angle of point 7 on the straight move to 9")
    parser.add_argument("--task", metavar="FILE", help="a task file (data/tasks/*.toml): joint or Cartesian "
                        "waypoints for any arm, instead of --case")
    parser.add_argument("--robot", metavar="FILE", help=f"the arm: a robot TOML or a URDF (default {ROBOT_FILE}); "
                        "needs --task")
    parser.add_argument("--base", metavar="LINK", help="a URDF's link the chain starts at (default: the root)")
    parser.add_argument("--tip", metavar="LINK", help="a URDF's link the chain ends at (default: the only leaf)")
    parser.add_argument("--strategy", required=True, choices=ALL_STRATEGIES, metavar="NAME",
                        help="control strategy, one of the names listed above")
    parser.add_argument("--speed", type=float, default=1.0, metavar="FACTOR",
                        help=f"run the reference FACTOR times faster, {SPEED_RANGE[0]:g} to {SPEED_RANGE[1]:g} "
                        "(default 1)")
    parser.add_argument("--mismatch", type=float, default=0.0, metavar="PCT",
                        help=f"link masses of the controller's model off by PCT percent, {MISMATCH_RANGE_PCT[0]:g} "
                        f"to {MISMATCH_RANGE_PCT[1]:g} (default 0)")
    parser.add_argument("--omega", type=float, default=DEFAULT_OMEGA_RAD_S, metavar="RAD_S",
                        help=f"closed-loop natural frequency, rad/s, {OMEGA_RANGE_RAD_S[0]:g} to "
                        f"{OMEGA_RANGE_RAD_S[1]:g} (default {DEFAULT_OMEGA_RAD_S:g}; damping ratio 1)")
    parser.add_argument("--step", type=float, default=DEFAULT_STEP_S, metavar="S",
                        help=f"integration step, s (default {DEFAULT_STEP_S:g}); refused if too large for "
                        "the closed loop's fastest mode")
    parser.add_argument("--drives", default=None, metavar="FILE",
                        help=f"drive file (default {DEFAULT_DRIVES} for the paper's arm; for a --robot, ideal "
                        "direct drives limited at its joints' effort limits)")
    parser.add_argument("--csv", default=None, metavar="PATH",
                        help="write the time series to this CSV file ('-' for standard output)")


def _in_range(option, value, bounds, unit=""):
    low, high = bounds
    if not low <= value <= high:  # nan fails too
        raise LedlibError(f"{option} {value:g}: must be from {low:g} to {high:g}{unit}")


def summary_lines(title, stats, run):
    """The text :func:`run` prints: a heading and one line per joint.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.control import PD, hold_reference, load_drives, pd_gains, simulate
    >>> from ledlib.control.results import tracking_stats
    >>> robot, drives = paper_arm(), load_drives()
    >>> run = simulate(robot, drives, [PD(drives, *pd_gains(robot, drives, [[0, 0, 0, 0]]))],
    ...                hold_reference([0, 0, 0, 0], 0.5))
    >>> print(summary_lines("hold", tracking_stats(run)[0], run)[1])
    joint  rms error (mrad)  peak error (mrad)  peak |T| (N.m)  peak |tau_m| (N.m)  saturated (%)
    """
    lines = [f"{title}: {len(run.t_s) - 1} steps of {run.dt_s * 1000:g} ms ({stats.duration_s:.2f} s)",
             "joint  rms error (mrad)  peak error (mrad)  peak |T| (N.m)  peak |tau_m| (N.m)  saturated (%)"]
    for j in range(run.n):
        lines.append(f"{j + 1:>5}  {1e3 * stats.rms_error_rad[j]:>16.3f}  {1e3 * stats.peak_error_rad[j]:>17.3f}  "
                     f"{stats.peak_joint_torque_Nm[j]:>14.2f}  {stats.peak_motor_torque_Nm[j]:>18.3f}  "
                     f"{100 * stats.saturated_fraction[j]:>13.1f}")
    return lines


def run(args):
    """Simulate, print the summary, write the CSV if asked; returns the exit status 0.

    Examples
    --------
    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> run(parser.parse_args(["--case", "1", "--strategy", "computed-torque", "--speed", "2"]))
    ... # doctest: +ELLIPSIS
    case I (non-redundant, 7-P-9), computed-torque, speed x2, model masses +0 %: 747 steps of 5 ms (3.73 s)
    joint  rms error (mrad)  peak error (mrad)  peak |T| (N.m)  peak |tau_m| (N.m)  saturated (%)
        1             0.000              0.000           ...
    0
    >>> run(parser.parse_args(["--case", "1", "--strategy", "pd", "--speed", "9"]))
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: --speed 9: must be from 0.1 to 5
    """
    from ..cases import CASE_TITLES, build_case
    from ..files import check_input_file
    from ..model.robot_file import load_robot
    from ..outputs import check_output_targets
    from .controllers import make_controller
    from .drives import DEFAULT_DRIVES, load_drives
    from .model import mismatched_model
    from .reference import case_reference
    from .results import tracking_stats
    from .simulate import simulate
    from .task_run import check_task_arguments, run_task

    _in_range("--speed", args.speed, SPEED_RANGE)
    _in_range("--mismatch", args.mismatch, MISMATCH_RANGE_PCT, " %")
    _in_range("--omega", args.omega, OMEGA_RANGE_RAD_S, " rad/s")
    _in_range("--step", args.step, STEP_RANGE_S, " s")
    check_task_arguments(args)
    robot_file = ROBOT_FILE if args.robot is None else args.robot
    drive_file = DEFAULT_DRIVES if args.drives is None and args.robot is None else args.drives
    inputs = [("--drives", drive_file), ("--robot", robot_file), ("--task", args.task)]
    for option, value in inputs:
        if value is not None:
            check_input_file(option, value, "URDF" if str(value).lower().endswith(".urdf") else "TOML")
    check_output_targets([("--csv", args.csv)], [(option, value) for option, value in inputs if value is not None])
    drives = None if drive_file is None else load_drives(drive_file)
    robot = load_robot(robot_file, base=args.base, tip=args.tip)
    to_stdout = is_standard_output(args.csv)
    notes = sys.stderr if to_stdout else sys.stdout
    if args.task is not None:
        result = run_task(args, robot, drives, notes)
        _write_csv(args, result, notes)
        return 0
    table = build_case(args.case, robot)
    model = mismatched_model(robot, args.mismatch)
    controller = make_controller(args.strategy, robot, drives, model, args.omega, poses=table.q)
    reference = case_reference(table, args.speed, args.step)
    result = simulate(robot, drives, [controller], reference, labels=[args.strategy])
    stats = tracking_stats(result)[0]
    title = (f"{CASE_TITLES[args.case]}, {args.strategy}, speed x{args.speed:g}, "
             f"model masses {args.mismatch:+g} %")
    print("\n".join(summary_lines(title, stats, result)), file=notes)
    _write_csv(args, result, notes)
    return 0


def _write_csv(args, result, notes):
    from ..outputs import write_outputs
    from .results import write_run_csv

    if args.csv is not None:
        (where,) = write_outputs([("--csv", args.csv, write_run_csv(result, io.StringIO()).getvalue())])
        print(f"wrote {len(result.t_s)} rows to {where}", file=notes)
