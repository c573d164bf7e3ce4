"""Notebook 01's panel: joint angles → the arm drawn (:func:`joint_angles_panel`).
"""

import numpy as np

from ..errors import LedlibError
from ..paper.arm import paper_arm
from ..viz.arm import draw_arm_pose, move_arm
from .canvas import set_moving
from .panel import Panel, _figure, _title_at_top, slider


def arm_pose(q_deg, robot=None):
    """Frames and tool position of a robot for joint angles given in degrees.

    Parameters
    ----------
    q_deg : array_like, (n,)
        Joint angles, degrees (revolute joints; a prismatic joint's value is taken in m).
    robot : Manipulator, optional
        The paper's arm (:func:`ledlib.paper_arm`) by default.

    Returns
    -------
    frames : numpy.ndarray, (L + 1, 4, 4)
        T_0^i, i = 0..L; index 0 is the base frame.
    tool : numpy.ndarray, (3,)
        Origin of the last frame in base coordinates, m.

    Examples
    --------
    >>> frames, tool = arm_pose([0, 90, 0, 0])   # arm straight up
    >>> frames.shape, np.round(tool, 3).tolist()
    ((5, 4, 4), [0.0, 0.0, 1.3])
    """
    robot = paper_arm() if robot is None else robot
    q = np.asarray(q_deg, dtype=float).copy()
    revolute = np.array([link.joint == "revolute" for link in robot.links if link.moves])
    if q.shape != revolute.shape:
        raise LedlibError(f"arm_pose: q_deg has shape {q.shape}: expected ({robot.n},)")
    q[revolute] = np.radians(q[revolute])
    frames = robot.fkine(q)
    return frames, frames[-1, :3, 3].copy()


def joint_angles_panel(robot=None, q_deg=(0.0, 30.0, -60.0, 30.0), views=("side", "top")):
    """Sliders q1..qn in degrees → the arm redrawn and the tool position printed.

    Parameters
    ----------
    robot : Manipulator, optional
        Revolute joints only; the paper's arm by default.
    q_deg : sequence of n floats
        Initial angles, degrees, each within ±180.
    views : sequence of {"side", "top", "3d"}
        One drawing per view (:func:`ledlib.draw_arm`).

    Returns
    -------
    Panel
        The widget; ``panel.result`` is ``(frames, tool)``
        from :func:`arm_pose`.

    Examples
    --------
    >>> panel = joint_angles_panel(q_deg=(0, 90, 0, 0))   # arm straight up
    >>> sorted(panel.controls), panel.text
    (['q1', 'q2', 'q3', 'q4'], 'tool at x = 0.000 m, y = 0.000 m, z = 1.300 m')
    >>> panel.controls["q2"].value = 0.0                 # what moving the slider does
    >>> panel.text
    'tool at x = 0.900 m, y = 0.000 m, z = 0.400 m'
    """
    robot = paper_arm() if robot is None else robot
    if any(link.joint == "prismatic" for link in robot.links):
        raise LedlibError("joint_angles_panel: angle sliders need a robot with revolute joints only")
    if len(q_deg) != robot.n:
        raise LedlibError(f"joint_angles_panel: {len(q_deg)} angles given for {robot.n} joints")
    names = [f"q{j}" for j in robot.joint_numbers]
    controls = {name: slider(name, float(v), -180.0, 180.0, 1.0, "°") for name, v in zip(names, q_deg, strict=True)}

    def compute(**values):
        return arm_pose([values[name] for name in names], robot)

    drawn = {}

    def render(result):
        frames, tool = result
        x, y, z = (0.0 if abs(v) < 5e-4 else v for v in tool)
        if drawn:  # the same figure and limits, the arm moved in it (faster than a new one)
            for arm in drawn["arms"]:
                move_arm(arm, frames, keep_limits=True)   # at ±reach, set with the figure
        else:
            drawn["fig"], drawn["arms"] = _arm_figure(frames, views, reach_m(robot))
        return f"tool at x = {x:.3f} m, y = {y:.3f} m, z = {z:.3f} m", [drawn["fig"]]

    return Panel(controls, compute, render, columns=min(2, len(names)), title="joint angles")


def reach_m(robot):
    """A bound on how far any frame origin can be from the base origin, m: Σ (|a_i| + |d_i|).

    Examples
    --------
    >>> round(reach_m(paper_arm()), 3)   # column 0.4 m, then 0.4 + 0.35 + 0.15 m of arm
    1.3
    """
    return float(sum(abs(link.a) + abs(link.d) for link in robot.links))


def _fix_limits(arm, reach):
    """±``reach`` (m) on every axis of a new drawing (z from −reach too: the arm can point down)."""
    ax = arm.links.axes
    for axis in ("x", "y", "z") if arm.view == "3d" else ("x", "y"):
        getattr(ax, f"set_{axis}lim")(-1.05 * reach, 1.05 * reach)
    if arm.view != "3d":
        ax.set_aspect("equal", adjustable="box")   # both limits fixed: the box keeps the scale true


def _arm_figure(frames, views, reach):
    """The panel's figure, one drawing of the pose per view, and the artists of each drawing.

    Every view shows ±``reach`` (m) on each axis, whatever the pose, so a change of angle is a
    change of the drawing, not of the scale; with the limits fixed the layout cannot change
    either, so it is computed once and kept (a redraw without the layout pass is about twice as
    fast); the arm is drawn over the kept rest (:func:`ledlib.ui.canvas.set_moving`), in a 3-D view
    too: its lines and labels project themselves with the view's kept projection.
    """
    fig, axes = _figure(len(views), 4.2 * len(views), 3.8, [("3d" if v == "3d" else None) for v in views])
    arms = []
    for ax, view in zip(axes, views, strict=True):
        arms.append(draw_arm_pose(ax, frames, view=view))
        if view != "3d":
            _title_at_top(ax)
        _fix_limits(arms[-1], reach)
    fig.draw_without_rendering()
    fig.set_layout_engine("none")
    set_moving(fig, [part for arm in arms for part in _parts(arm)])
    return fig, arms


def _parts(arm):
    """Every artist of a drawn pose: the links, joints, tool, frame axes and frame numbers."""
    return [arm.links, arm.joints, arm.tool, *(line for lines in arm.frame_axes for line in lines), *arm.labels]
