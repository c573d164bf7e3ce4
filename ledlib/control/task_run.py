"""Any arm under control on a task: ``python -m ledlib control --robot FILE --task FILE.toml``.

The arm (a robot TOML or a URDF, :func:`ledlib.load_robot`) follows a task file
(:mod:`ledlib.workcell.task`) under one control strategy; the joints' needs (the speeds of the
reference, the joint torques the drives delivered) are then set against the model's own joint
limits (a URDF's velocity and effort limits, :func:`ledlib.model.joint_limits.check_joint_limits`).

An arm with no drive file gets :func:`ideal_drives`, and the output says so: direct drives with
N = 1, η = 1, no rotor inertia and no friction, their torque limited at the joint's effort limit
(where the model knows none, at :data:`UNLIMITED_NM`: in effect unlimited). What the simulation
then shows is what the joints themselves must deliver.
"""

from pathlib import Path

import numpy as np

from ..errors import LedlibError
from .drives import Drive, Drives
from .reference import MAX_GRID_SAMPLES, Reference

#: The torque limit of an ideal drive whose joint has no known effort limit, N·m (N): far beyond any arm's.
UNLIMITED_NM = 1e9
IDEAL_DRIVES_NOTE = ("drives: no --drives given: ideal direct drives (N = 1, eta = 1, no rotor inertia or friction), "
                     "each limited at its joint's effort limit")


def ideal_drives(robot):
    """One ideal direct drive per joint, limited at the joint's effort limit (:data:`UNLIMITED_NM` if unknown).

    Examples
    --------
    >>> from ledlib import Link, Manipulator
    >>> arm = Manipulator([Link(a=0.5, mass=2.0, com=(-0.25, 0, 0), effort_limit=5.0), Link(a=0.3, mass=1.0)])
    >>> ideal_drives(arm).joint_torque_limit_Nm.tolist()
    [5.0, 1000000000.0]
    """
    limits = np.where(np.isfinite(robot.effort_limits), robot.effort_limits, UNLIMITED_NM)
    return Drives(tuple(Drive(gear_ratio=1.0, inertia_kg_m2=0.0, efficiency=1.0, viscous_Nms_per_rad=0.0,
                              coulomb_Nm=0.0, torque_limit_Nm=float(limit), name=name, source="ideal direct drive")
                        for limit, name in zip(limits, robot.joint_names, strict=True)), source="ideal")


def task_reference(task, robot, speed=1.0, dt_s=0.005):
    """A task's motion as the simulation's reference on the half-step grid, run ``speed`` times faster.

    The task is sampled at ``2 / (speed · dt_s)`` Hz of its own time (so its via points fall on
    half steps), and its rates scaled: ``q̇ × speed``, ``q̈ × speed²``. An odd number of
    periods gets one more sample at rest at the end pose (the task ends at rest).

    Returns
    -------
    Reference, and the :class:`~ledlib.workcell.task.TaskMotion` at the task's speed.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.workcell.task import task_from_dict
    >>> task = task_from_dict({"space": "joint", "time_law": {"kind": "quintic", "max_speed_rad_s": 1.0,
    ...     "max_acceleration_rad_s2": 2.0, "min_segment_s": 0.5, "rate_hz": 100},
    ...     "waypoints": [{"q": [0, 0, 0, 0]}, {"q": [0.5, 0, 0, -0.5]}]})
    >>> ref, motion = task_reference(task, paper_arm(), speed=2.0, dt_s=0.01)
    >>> ref.steps, ref.duration_s.tolist(), ref.q[-1, 0].tolist()
    (61, [0.605], [0.5, 0.0, 0.0, -0.5])
    """
    from ..workcell.task import task_motion

    motion = task_motion(task, robot, rate_hz=2.0 / (speed * dt_s), max_samples=MAX_GRID_SAMPLES // robot.n)
    q, qd, qdd = motion.q, motion.qd * speed, motion.qdd * speed**2
    if len(q) % 2 == 0:
        q, qd, qdd = (np.concatenate([a, a[-1:] * keep]) for a, keep in ((q, 1.0), (qd, 0.0), (qdd, 0.0)))
    t = np.arange(len(q)) * (dt_s / 2)
    return Reference(t, q[:, None], qd[:, None], qdd[:, None], dt_s, np.array([motion.starts_s[-1] / speed])), motion


def run_task(args, robot, drives, notes):
    """Simulate ``args.task`` on ``robot``; print the summary and the joint-limit check to ``notes``.

    Returns the :class:`~ledlib.control.simulate.Simulation`.
    """
    from ..model.joint_limits import check_joint_limits
    from ..workcell.task import load_task
    from .command import summary_lines
    from .controllers import make_controller
    from .model import mismatched_model
    from .results import tracking_stats
    from .simulate import simulate

    task = load_task(args.task)
    if drives is None:
        drives = ideal_drives(robot)
        print(IDEAL_DRIVES_NOTE, file=notes)
    drives.check_joints(robot.n, f"--drives {args.drives}")
    reference, motion = task_reference(task, robot, args.speed, args.step)
    model = mismatched_model(robot, args.mismatch)
    controller = make_controller(args.strategy, robot, drives, model, args.omega, poses=motion.q[::20])
    result = simulate(robot, drives, [controller], reference, labels=[args.strategy], fast=robot.n <= 4)
    arm = Path(args.robot or "paper_arm").stem
    title = f"{task.name} on {arm}, {args.strategy}, speed x{args.speed:g}, model masses {args.mismatch:+g} %"
    print("\n".join(summary_lines(title, tracking_stats(result)[0], result)), file=notes)
    check = check_joint_limits(robot, result.q_ref[:, 0], result.qd_ref[:, 0], result.joint_torque_Nm[:, 0])
    print("\n".join(check.lines(arm, motion="task")), file=notes)
    return result


def check_task_arguments(args):
    """``--case`` or ``--task``, not both; ``--base``/``--tip`` only with a URDF ``--robot``.

    >>> from argparse import Namespace
    >>> check_task_arguments(Namespace(case="1", task=None, robot="arm.urdf", base=None, tip=None))
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: --case runs the paper's arm in its workcell: for --robot give a --task FILE.toml
    """
    if (args.case is None) == (args.task is None):
        raise LedlibError("give --case 1|2 (the paper's arm) or --task FILE.toml (any arm), one of them")
    if args.case is not None and args.robot is not None:
        raise LedlibError("--case runs the paper's arm in its workcell: for --robot give a --task FILE.toml")
    if (args.base or args.tip) and not str(args.robot or "").lower().endswith(".urdf"):
        raise LedlibError("--base and --tip are for a URDF --robot (.urdf)")
