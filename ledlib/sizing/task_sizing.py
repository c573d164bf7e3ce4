"""Sizing any arm against a task file, and the arm's own joint limits against the same task.

``python -m ledlib size --robot ARM.urdf --task FILE.toml`` and notebook 10's panel come here.
A task (:mod:`ledlib.workcell.task`) sampled for the arm becomes a sizing duty cycle
(:func:`task_trajectory`), optionally run faster or slower; the arm then carries a payload at
its tool point (:func:`with_tool_payload`), and its joint torques along the cycle are checked
against the model's own effort and velocity limits (:func:`task_limit_check`): "the stock UR5
can / cannot do this task: joint 2 needs … N·m, its effort limit is 150 N·m".

**The model an imported arm is sized as** (:data:`URDF_MASSES_NOTE`): a URDF has no ``[sizing]``
table, and its links' masses and inertias already hold the arm's own (stock) drives. The
drives are therefore selected for the arm as built, its masses taken as given, and the
selected drives' masses are *not* added on top (there is no mass feedback): each selected
drive stands in for the stock one. Where a selected drive is heavier than the stock one, the
real arm would need more torque than sized here.
"""

from dataclasses import replace

import numpy as np

from ..errors import LedlibError
from ..model.joint_limits import check_joint_limits
from .command import DEFAULT_WORKCELL
from .trajectory import Trajectory

URDF_MASSES_NOTE = ("model: the URDF's link masses and inertias as given (they already hold its stock drives): the "
                    "drives selected stand in for the stock ones, their masses are not added on top (no mass "
                    "feedback); a selected drive heavier than the stock one makes this sizing optimistic")


def task_trajectory(motion, name, speed=1.0):
    """A sampled task (:func:`ledlib.workcell.task.task_motion`) as a sizing duty cycle, run ``speed`` times faster.

    The same path in ``1 / speed`` of the time: ``t / speed``, ``q̇ × speed``, ``q̈ × speed²`` (exact
    for a time-scaled motion). No joint is held by a brake.

    Parameters
    ----------
    motion : ledlib.workcell.task.TaskMotion
        ``t_s`` (K,), s; ``q``, ``qd``, ``qdd`` (K, n), rad, rad/s, rad/s² (m, m/s, m/s² for a prismatic joint).
    name : str
        The cycle's name (the task's).
    speed : float
        Speed factor, > 0 (1: the task's own timing).

    Returns
    -------
    ledlib.sizing.trajectory.Trajectory

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.workcell.task import task_from_dict, task_motion
    >>> task = task_from_dict({"space": "joint", "time_law": {"kind": "quintic", "max_speed_rad_s": 1.0,
    ...     "max_acceleration_rad_s2": 2.0, "min_segment_s": 0.5, "rate_hz": 100},
    ...     "waypoints": [{"q": [0, 0, 0, 0]}, {"q": [0.5, 0, 0, -0.5]}]})
    >>> motion = task_motion(task, paper_arm())
    >>> cycle = task_trajectory(motion, "a move", speed=2.0)
    >>> cycle.duration_s, bool(np.allclose(cycle.qd, 2 * motion.qd)), bool(cycle.holding.any())
    (0.605, True, False)
    """
    speed = float(speed)
    return Trajectory(name, motion.t_s / speed, motion.q, motion.qd * speed, motion.qdd * speed**2,
                      np.zeros(motion.q.shape, dtype=bool))


def as_imported(result, source):
    """A sizing of an imported arm (``structure=None``), named after its file, with :data:`URDF_MASSES_NOTE`
    among its assumptions (the command's summary and the HTML report list them).

    Examples
    --------
    >>> from ledlib.sizing.arm import SizingResult
    >>> from dataclasses import fields
    >>> result = SizingResult(**{f.name: None for f in fields(SizingResult)} | {"notes": ("safety 1.5",)})
    >>> noted = as_imported(result, "ur5.urdf")
    >>> noted.source, noted.notes[-1][:40]
    ('ur5.urdf', "model: the URDF's link masses and inerti")
    """
    return replace(result, source=str(source), notes=(*result.notes, URDF_MASSES_NOTE))


def with_tool_payload(robot, payload_kg):
    """``robot`` carrying a point mass of ``payload_kg`` at its tool point (the tool transform's origin).

    For an arm without a tool transform the tool point is the last DH frame's origin.

    Examples
    --------
    >>> from ledlib import Link, Manipulator
    >>> tool = np.eye(4); tool[:3, 3] = (0.1, 0.0, 0.0)   # m, in the last frame
    >>> arm = Manipulator([Link(a=0.5, mass=2.0, com=(-0.25, 0, 0))], tool=tool)
    >>> carrying = with_tool_payload(arm, 2.0)
    >>> carrying.links[0].mass, carrying.links[0].com.round(6).tolist()
    (4.0, [-0.075, 0.0, 0.0])
    """
    return robot.with_payload(payload_kg, robot.tool[:3, 3])


def task_limit_check(model, cycles, torques=None):
    """What ``cycles`` ask of ``model``'s joints against its own limits (an imported URDF's effort and velocity).

    Parameters
    ----------
    model : Manipulator
        The arm as sized: carrying the payload (and, for a ``[sizing]`` structure, the selected drives).
    cycles : sequence of Trajectory
        The duty cycles; the peaks are over all of them.
    torques : sequence of numpy.ndarray (N, n), optional
        The joint torques along each cycle, N·m; by default ``model``'s inverse dynamics (Newton–Euler).

    Returns
    -------
    ledlib.model.joint_limits.LimitCheck

    Examples
    --------
    >>> from ledlib import Link, Manipulator
    >>> arm = Manipulator([Link(a=0.5, mass=2.0, com=(-0.25, 0, 0), effort_limit=5.0)], gravity=(0, -9.81, 0))
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> cycle = Trajectory("hold", t, np.zeros((11, 1)), np.zeros((11, 1)), np.zeros((11, 1)),
    ...                    np.zeros((11, 1), dtype=bool))
    >>> check = task_limit_check(arm, [cycle])   # 2 kg held 0.25 m out across gravity: 4.905 N·m
    >>> round(float(check.peak_effort[0]), 6), check.within.tolist()
    (4.905, [True])
    """
    if torques is None:
        torques = [model.inverse_dynamics(c.q, c.qd, c.qdd, method="newton-euler") for c in cycles]
    return check_joint_limits(model, *(np.concatenate(a) for a in ([c.q for c in cycles], [c.qd for c in cycles],
                                                                    torques)))


def check_task_options(args, urdf):
    """The option combinations ``python -m ledlib size`` refuses with a task or a URDF, each in one line.

    Parameters
    ----------
    args : argparse.Namespace
        From :func:`ledlib.sizing.command.add_arguments`.
    urdf : bool
        ``--robot`` is a URDF.

    Examples
    --------
    >>> from argparse import Namespace
    >>> check_task_options(Namespace(robot="ur5.urdf", task="t.toml", trajectory=["a.csv"], move_time=None,
    ...                              workcell=DEFAULT_WORKCELL, base=None, tip=None, material=None), True)
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: --task and --trajectory: give the duty cycle one way, not both
    """
    task = getattr(args, "task", None)
    if task is not None and args.trajectory:
        raise LedlibError("--task and --trajectory: give the duty cycle one way, not both")
    if task is not None and args.move_time is not None:
        raise LedlibError("--move-time is the paper's cases' move time: a --task file times its own moves")
    if task is not None and args.workcell != DEFAULT_WORKCELL:
        raise LedlibError("--workcell is for the paper's cases: a --task file gives the motion")
    if (getattr(args, "base", None) or getattr(args, "tip", None)) and not urdf:
        raise LedlibError("--base and --tip are for a URDF --robot (.urdf)")
    if urdf and args.material:
        raise LedlibError(f"--material {args.material}: a URDF has no [sizing] table (link sections) to make of "
                          f"another material")
    if urdf and task is None and not args.trajectory:
        raise LedlibError(f"--robot {args.robot}: give the duty cycle, --task FILE.toml or --trajectory CSV (the "
                          f"paper's cases are the paper arm's)")
