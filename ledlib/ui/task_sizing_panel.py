"""Notebook 10's panel: any arm (a URDF) on a task, its drives sized from the catalog and its own limits checked.

Three parts (STYLE.md point 7): **compute** :func:`task_sizing_response` (pure: the arm with a
payload at its tool point runs the task ``speed`` times faster; the drives are selected by
:func:`ledlib.sizing.arm.size_arm` and the joint torques and speeds are checked against the
model's effort and velocity limits, :func:`ledlib.sizing.task_sizing.task_limit_check`),
**plot** :func:`limit_shares_figure` (each joint's need as a share of its limit, bars moved in
place), **panel** :func:`task_sizing_panel` (payload and speed sliders through
:class:`ledlib.ui.panel.Panel`, which runs the callback once with the defaults).

The arm is sized as ``python -m ledlib size --robot ARM.urdf --task FILE`` sizes it
(:data:`ledlib.sizing.task_sizing.URDF_MASSES_NOTE`: the URDF's masses as given, the selected
drives standing in for the stock ones). What does not change with payload or speed — the
imported arm, the task's IK solution at its own timing, the catalog and its selectable pairs —
is read once per version of the files (:func:`ledlib.files.file_stamp`).
"""

import functools
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from ..errors import LedlibError
from ..files import file_stamp
from ..model.robot_file import load_robot
from ..sizing.arm import selectable_pairs, size_arm
from ..sizing.catalogs import load_catalogs
from ..sizing.checks import Rules
from ..sizing.command import DEFAULT_CATALOG
from ..sizing.model import load_columns
from ..sizing.report import selection_table
from ..sizing.task_sizing import as_imported, task_limit_check, task_trajectory, with_tool_payload
from ..validate import real_number
from ..workcell.task import load_task, task_motion
from .panel import Panel, slider


@functools.lru_cache(maxsize=4)
def _task_motion(robot_file, task_file, base, tip, stamps):
    robot = load_robot(robot_file, base=base, tip=tip)
    task = load_task(task_file)
    motion = task_motion(task, robot)
    for array in (motion.t_s, motion.q, motion.qd, motion.qdd):
        array.flags.writeable = False   # shared by every response: kept as solved
    return robot, task, motion


@functools.lru_cache(maxsize=2)
def _catalog_pairs(catalog, stamp):
    records, rules = load_catalogs([catalog]), Rules()
    return records, rules, selectable_pairs(records, rules)


def task_sizing_inputs(robot_file, task_file, base=None, tip=None, catalog=DEFAULT_CATALOG):
    """The arm, the task, its motion at the task's own timing, the catalog, its rules and selectable pairs.

    The arm and the task's motion are read and solved once per version of the robot and task
    files, the catalog and its pairs once per version of the catalog (their
    :func:`~ledlib.files.file_stamp`).

    Returns
    -------
    tuple
        ``(robot, task, motion, catalog, rules, pairs)``.

    Examples
    --------
    >>> from ledlib.model.urdf import example_robot_data
    >>> so101 = example_robot_data("so_arm_description/urdf/so101.urdf")
    >>> robot, task, motion, *_ = task_sizing_inputs(so101, "data/tasks/so101_pick_and_place.toml",
    ...                                              tip="gripper_frame_link")
    >>> robot.n, task.name, motion.q.shape
    (5, 'SO-101 pick and place', (785, 5))
    """
    stamps = tuple(file_stamp(path) for path in (robot_file, task_file))
    return (*_task_motion(str(robot_file), str(task_file), base, tip, stamps),
            *_catalog_pairs(str(catalog), file_stamp(catalog)))


@dataclass(frozen=True, eq=False)
class TaskSizingResponse:
    """What :func:`task_sizing_response` computes: a selection and the limit check, or why not.

    Attributes
    ----------
    error : str or None
        None, or the one-line message; then the others are None.
    result : ledlib.sizing.arm.SizingResult
    check : ledlib.model.joint_limits.LimitCheck
        The arm carrying the payload, on the task at that speed, against its own limits.
    table : pandas.DataFrame
        The selection table, one row per joint (units in the column names).
    title : str
        The task, speed and payload in words.
    """

    error: str | None
    result: object = None
    check: object = None
    table: object = None
    title: str = ""


def task_sizing_response(payload_kg=0.0, speed=1.0, *, robot_file, task_file, base=None, tip=None,
                         catalog=DEFAULT_CATALOG):
    """Size an arm's drives for a task with a payload at ``speed`` times the task's pace, and check its limits.

    Parameters
    ----------
    payload_kg : float
        At the tool point, kg, >= 0.
    speed : float
        The task runs this many times faster (0.1 to 10; 1: its own timing).
    robot_file, task_file : str or pathlib.Path
        A URDF (or robot TOML) and a task file, as ``size --robot``, ``--task`` take them.
    base, tip : str, optional
        The URDF's chain (``--base``, ``--tip``).
    catalog : str
        A catalog folder (``--catalog``).

    Returns
    -------
    TaskSizingResponse

    Examples
    --------
    >>> from ledlib.model.urdf import example_robot_data
    >>> files = dict(robot_file=example_robot_data("so_arm_description/urdf/so101.urdf"),
    ...              task_file="data/tasks/so101_pick_and_place.toml", tip="gripper_frame_link")
    >>> r = task_sizing_response(0.2, 1.0, **files)
    >>> r.error, r.result.feasible, bool(r.check.within.all())
    (None, True, True)
    >>> task_sizing_response(0.2, -1.0, **files).error
    'task_sizing_response: speed -1.0 must be from 0.1 to 10'
    """
    try:
        speed = real_number(speed, "speed", "task_sizing_response")
        if not 0.1 <= speed <= 10.0:
            raise LedlibError(f"task_sizing_response: speed {speed} must be from 0.1 to 10")
        robot, task, motion, records, rules, pairs = task_sizing_inputs(robot_file, task_file, base, tip, catalog)
        carrying = with_tool_payload(robot, payload_kg)
        cycle = task_trajectory(motion, task.name, speed)
        columns = load_columns(None, cycle, carrying)
        result = size_arm(None, [cycle], records, rules, robot=carrying, columns=[columns], pairs=pairs)
        if str(robot_file).lower().endswith(".urdf"):
            result = as_imported(result, robot_file)
        check = task_limit_check(carrying, [cycle], [columns.torque_Nm[..., 0]])
    except LedlibError as err:
        return TaskSizingResponse(error=str(err))
    title = f"{task.name} at x{speed:g} speed ({cycle.duration_s:.2f} s), payload {payload_kg:g} kg"
    return TaskSizingResponse(None, result, check, selection_table(result), title)


def task_sizing_text(response):
    """The panel's text: per joint, the selected pair, and the need against the model's limit (lines under 100 chars).

    >>> task_sizing_text(TaskSizingResponse(error="waypoint 'pick' is out of reach"))
    "cannot size: waypoint 'pick' is out of reach"
    """
    if response.error:
        return f"cannot size: {response.error}"
    check, table = response.check, response.table
    over = ", ".join(str(j + 1) for j in np.flatnonzero(~check.within))
    limits = f"broken at joint(s) {over}" if over else "met on every joint"
    lines = [response.title, f"the arm's own limits: {limits}",
             f"{'joint':>5} {'need N·m':>9} {'limit':>7} {'need rad/s':>10} {'limit':>6}  {'gear':15} "
             f"{'motor':24} margin"]
    for k, row in table.iterrows():
        gear, motor, margin = (row["gear"], row["motor"], f"{row['tightest_margin']:.2f}") if row["feasible"] \
            else ("none feasible", "", "-")
        lines.append(f"{k + 1:>5} {check.peak_effort[k]:>9.3g} {check.effort_limits[k]:>7.3g} "
                     f"{check.peak_speed[k]:>10.3g} {check.velocity_limits[k]:>6.3g}  {gear[:15]:15} {motor[:24]:24} "
                     f"{margin}")
    return "\n".join(lines)


def limit_shares_figure(check, figure=None):
    """Each joint's peak torque and speed as a share of its effort and velocity limit (%), as bars.

    Parameters
    ----------
    check : ledlib.model.joint_limits.LimitCheck
    figure : matplotlib.figure.Figure, optional
        One this function drew before for as many joints: its bars are moved in place.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from ledlib import Link, Manipulator
    >>> from ledlib.model.joint_limits import check_joint_limits
    >>> arm = Manipulator([Link(a=0.5, mass=2.0, effort_limit=5.0, velocity_limit=2.0)])
    >>> fig = limit_shares_figure(check_joint_limits(arm, [[0.0]], [[1.0]], [[4.0]]))
    >>> [round(bar.get_width()) for bar in fig.axes[0].patches]   # % of 5 N·m, % of 2 rad/s
    [80, 50]
    """
    with np.errstate(divide="ignore", invalid="ignore"):   # an unknown limit (inf) shows no bar
        shares = 100 * np.stack([check.peak_effort / check.effort_limits, check.peak_speed / check.velocity_limits])
    shares = np.nan_to_num(shares, nan=0.0)
    n = len(check.joint_names)
    if figure is None:
        figure = Figure(figsize=(7.5, 0.5 + 0.45 * n))   # not pyplot's: a notebook shows it in the panel only
        ax = figure.subplots()
        y = np.arange(n)
        for row, (label, offset) in enumerate((("torque / effort limit", -0.2), ("speed / velocity limit", 0.2))):
            ax.barh(y + offset, shares[row], height=0.38, label=label, color=f"C{row}")
        ax.axvline(100.0, color="k", lw=1)
        ax.set_yticks(y, [f"{k + 1} {name}" for k, name in enumerate(check.joint_names)], fontsize=8)
        ax.invert_yaxis()
        ax.set_xlabel("% of the model's limit")
        ax.legend(fontsize=8, loc="lower right")
        figure.tight_layout()
    ax = figure.axes[0]
    for bar, share in zip(ax.patches, shares.ravel(), strict=True):
        bar.set_width(share)
    ax.set_xlim(0.0, max(110.0, 1.05 * float(shares.max())))
    return figure


def task_sizing_panel(robot_file, task_file, *, base=None, tip=None, payload_kg=0.0, max_payload_kg=5.0,
                      catalog=DEFAULT_CATALOG):
    """Payload and task-speed sliders; the drives selected and the arm's limits checked follow.

    Returns
    -------
    ledlib.ui.panel.Panel
        ``.result`` is the last :func:`task_sizing_response`.

    Examples
    --------
    >>> from ledlib.model.urdf import example_robot_data
    >>> panel = task_sizing_panel(example_robot_data("so_arm_description/urdf/so101.urdf"),
    ...                           "data/tasks/so101_pick_and_place.toml", tip="gripper_frame_link", max_payload_kg=1.0)
    >>> sorted(panel.controls), panel.result.error
    (['payload_kg', 'speed'], None)
    >>> panel.controls["payload_kg"].value = 0.5
    >>> bool(panel.result.check.peak_effort[1] > 0.8)
    True
    """
    files = dict(robot_file=robot_file, task_file=task_file, base=base, tip=tip, catalog=catalog)
    figures = {}

    def render(response):
        if response.error:
            return task_sizing_text(response), []
        figures["shares"] = limit_shares_figure(response.check, figures.get("shares"))
        return task_sizing_text(response), [figures["shares"]]

    controls = {"payload_kg": slider("payload", payload_kg, 0.0, max_payload_kg, max_payload_kg / 50, "kg"),
                "speed": slider("task speed (x its timing)", 1.0, 0.25, 3.0, 0.05)}
    return Panel(controls, compute=functools.partial(task_sizing_response, **files), render=render, columns=2,
                 title="the arm's drives for its task, and its own limits: change the payload and the speed")
