"""Drawings of the arm: its links and frames in side, top or 3-D view, and a link's section.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError

#: Views :func:`draw_arm` knows: base-frame coordinates shown on the horizontal and vertical axes.
VIEWS = {"side": (0, 2), "top": (0, 1), "3d": (0, 1, 2)}
_AXIS_NAMES = "xyz"


def _origins(frames):
    frames = np.asarray(frames, dtype=float)
    if frames.ndim != 3 or frames.shape[1:] != (4, 4) or frames.shape[0] < 2:
        raise LedlibError(f"draw_arm: frames has shape {frames.shape}: expected (L + 1, 4, 4) with L >= 1")
    return frames, frames[:, :3, 3]


@dataclass(frozen=True)
class ArmArtists:
    """The artists :func:`draw_arm_pose` drew for one pose, which :func:`move_arm` moves to another.

    Attributes
    ----------
    view : {"side", "top", "3d"}
    links : matplotlib.lines.Line2D
        The polyline of the links (in 3-D a ``Line3D``).
    joints, tool : matplotlib.lines.Line2D
        The joint circles (every frame origin but the last) and the tool square.
    frame_axes : tuple of tuple of matplotlib.lines.Line2D
        Per frame, its x, y and z axis; empty when drawn with ``frame_axes=0``.
    axis_length : float
        Length of those axes, m.
    labels : tuple of matplotlib.text.Text
        The frame numbers beside the origins; empty when drawn with ``annotate=False``.
    """

    view: str
    links: object
    joints: object
    tool: object
    frame_axes: tuple
    axis_length: float
    labels: tuple


def draw_arm(ax, frames, view="side", color="C0", label=None, frame_axes=0.0, annotate=True, alpha=1.0):
    """Draw one pose of an open chain: links as lines from frame origin to frame origin.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        A 2-D Axes for ``view="side"`` or ``"top"``, a 3-D one (``projection="3d"``) for
        ``view="3d"``.
    frames : array_like, (L + 1, 4, 4)
        T_0^i for i = 0..L, as returned by ``Manipulator.fkine(q)``: index 0 is the base.
    view : {"side", "top", "3d"}
        ``"side"`` projects on the base x–z plane (x right, z up), ``"top"`` on the x–y plane
        (looking down the joint-1 axis), ``"3d"`` draws x, y, z.
    color : str
        Colour of the links and joints.
    label : str, optional
        Legend label for the links.
    frame_axes : float
        Length, m, of the x (red), y (green) and z (blue) axes drawn at each frame;
        0 draws none.
    annotate : bool
        Write the frame number beside each frame origin and set titles and axis labels
        (m) and, in 2-D, an equal aspect ratio.
    alpha : float
        Opacity, for drawing several poses on one Axes.

    Returns
    -------
    matplotlib.lines.Line2D
        The polyline of the links (in 3-D a ``Line3D``); :func:`draw_arm_pose` returns every
        artist drawn.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from ledlib import paper_arm
    >>> frames = paper_arm().fkine([0.0, 0.5, -0.5, 0.0])
    >>> ax = Figure().add_subplot()
    >>> line = draw_arm(ax, frames, view="side")
    >>> np.round(line.get_xydata()[-1], 3).tolist()  # the tool point, (x, z) in m
    [0.851, 0.592]
    """
    return draw_arm_pose(ax, frames, view, color, label, frame_axes, annotate, alpha).links


def draw_arm_pose(ax, frames, view="side", color="C0", label=None, frame_axes=0.0, annotate=True, alpha=1.0):
    """:func:`draw_arm`, returning every artist drawn, so that :func:`move_arm` can move them.

    Parameters
    ----------
    ax, frames, view, color, label, frame_axes, annotate, alpha
        As in :func:`draw_arm`.

    Returns
    -------
    ArmArtists

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from ledlib import paper_arm
    >>> drawn = draw_arm_pose(Figure().add_subplot(), paper_arm().fkine([0.0, 0.5, -0.5, 0.0]), frame_axes=0.05)
    >>> len(drawn.frame_axes), [label.get_text() for label in drawn.labels]
    (5, [' 0', ' 1', ' 2', ' 3', ' 4'])
    """
    frames, points = _origins(frames)
    if view not in VIEWS:
        raise LedlibError(f"draw_arm: view {view!r} is not one of {', '.join(map(repr, VIEWS))}")
    is_3d = getattr(ax, "name", "") == "3d"
    if (view == "3d") != is_3d:
        raise LedlibError(f"draw_arm: view {view!r} needs a {'3-D' if view == '3d' else '2-D'} Axes, "
                          f"got a {'3-D' if is_3d else '2-D'} one")
    dims = VIEWS[view]
    coords = [points[:, d] for d in dims]
    (links,) = ax.plot(*coords, "-", color=color, lw=3, alpha=alpha, label=label, solid_capstyle="round")
    (joints,) = ax.plot(*(c[:-1] for c in coords), "o", color="white", mec=color, mew=2, ms=7, alpha=alpha)
    (tool,) = ax.plot(*(c[-1:] for c in coords), "s", color=color, ms=6, alpha=alpha)
    axes = ()
    if frame_axes:
        axes = tuple(tuple(ax.plot(*segment, "-", color=axis_color, lw=1, alpha=alpha)[0]
                           for segment, axis_color in zip(frame, ("tab:red", "tab:green", "tab:blue"), strict=True))
                     for frame in _frame_axes(frames, dims, frame_axes))
    labels = ()
    if annotate:
        labels = tuple(ax.text(*(point[d] for d in dims), f" {i}", fontsize=8, color="0.3")
                       for i, point in enumerate(points))
        ax.set_xlabel(f"{_AXIS_NAMES[dims[0]]}$_0$ (m)")
        ax.set_ylabel(f"{_AXIS_NAMES[dims[1]]}$_0$ (m)")
        if is_3d:
            ax.set_zlabel("z$_0$ (m)")
            ax.set_box_aspect((1, 1, 1))
            _reach_limits(ax, points)
        else:
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(True, lw=0.3)
        ax.set_title({"side": "side view (x–z)", "top": "top view (x–y)", "3d": "3-D view"}[view])
    return ArmArtists(view, links, joints, tool, axes, float(frame_axes), labels)


def move_arm(drawn, frames, keep_limits=False):
    """Move a drawn pose (:func:`draw_arm_pose`) to new frames in place: ``set_data``, no new artists.

    Everything else drawn stays. The limits follow as for a new drawing: a 2-D Axes autoscales
    to all its data again (unless its limits were set by hand), an annotated 3-D one is set to
    ±reach again; a 3-D one drawn without ``annotate`` keeps its limits.

    Parameters
    ----------
    drawn : ArmArtists
    frames : array_like, (L + 1, 4, 4)
        T_0^i of the new pose, as many frames as drawn.
    keep_limits : bool
        True: the limits stay as they are, in every view (a caller that fixes its own, as the
        joint-angles panel does: limits set again mark the figure changed).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from ledlib import paper_arm
    >>> drawn = draw_arm_pose(Figure().add_subplot(), paper_arm().fkine([0.0, 0.5, -0.5, 0.0]))
    >>> move_arm(drawn, paper_arm().fkine([0.0, np.pi / 2, 0.0, 0.0]))   # straight up
    >>> np.round(drawn.links.get_xydata()[-1], 3).tolist(), np.round(drawn.labels[-1].get_position(), 3).tolist()
    ([0.0, 1.3], [0.0, 1.3])
    """
    frames, points = _origins(frames)
    dims = VIEWS[drawn.view]
    is_3d = len(dims) == 3
    shown = len(drawn.links.get_data_3d()[0] if is_3d else drawn.links.get_xdata())
    if len(points) != shown:
        raise LedlibError(f"move_arm: {len(points)} frames given for a drawing of {shown}")
    coords = [points[:, d] for d in dims]
    _set_data(drawn.links, coords)
    _set_data(drawn.joints, [c[:-1] for c in coords])
    _set_data(drawn.tool, [c[-1:] for c in coords])
    if drawn.frame_axes:
        for lines, frame in zip(drawn.frame_axes, _frame_axes(frames, dims, drawn.axis_length), strict=True):
            for line, segment in zip(lines, frame, strict=True):
                _set_data(line, segment)
    if drawn.labels:
        for label, point in zip(drawn.labels, points[:, dims], strict=True):
            if is_3d:
                label.set_position_3d(point)
            else:
                label.set_position(point)
    ax = drawn.links.axes
    if keep_limits:
        return
    if not is_3d:
        ax.relim()
        ax.autoscale_view()
    elif drawn.labels:
        _reach_limits(ax, points)


def _frame_axes(frames, dims, length):
    """Per frame, its x, y and z axis as ``[[from, to] per shown coordinate]``, m."""
    return [[[[T[d, 3], T[d, 3] + length * T[d, column]] for d in dims] for column in range(3)] for T in frames]


def _reach_limits(ax, points):
    reach = float(np.abs(points).max()) or 1.0
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_zlim(0, reach)


def _set_data(line, coords):
    if len(coords) == 3:
        line.set_data_3d(*coords)
    else:
        line.set_data(*coords)


def draw_box_section(ax, width, height, wall, color="0.6"):
    """The cross-section of a box-section link (paper Fig. 2), with the frame's y and z axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    width, height, wall : float
        Outside width (along y), outside height (along z) and wall thickness, m.
    color : str
        Fill colour of the walls.

    Returns
    -------
    matplotlib.patches.PathPatch
        The walls (outer rectangle minus inner rectangle).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> patch = draw_box_section(ax, 0.1, 0.1, 0.006)
    >>> patch.get_path().vertices.shape
    (10, 2)
    """
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path

    if not 0 < 2 * wall <= min(width, height):
        raise LedlibError(f"draw_box_section: need 0 < 2·wall <= min(width, height), got "
                          f"width={width}, height={height}, wall={wall} (m)")

    def rectangle(w, h, reverse=False):
        corners = [(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)]
        return (corners[::-1] if reverse else corners) + [corners[-1] if reverse else corners[0]]

    outer, inner = rectangle(width, height), rectangle(width - 2 * wall, height - 2 * wall, reverse=True)
    codes = [Path.MOVETO, Path.LINETO, Path.LINETO, Path.LINETO, Path.CLOSEPOLY] * 2
    patch = PathPatch(Path(outer + inner, codes), facecolor=color, edgecolor="black")
    ax.add_patch(patch)
    arrow = 0.35 * max(width, height)
    ax.annotate("", xy=(width / 2 + arrow, 0), xytext=(0, 0), arrowprops=dict(arrowstyle="->"))
    ax.annotate("", xy=(0, height / 2 + arrow), xytext=(0, 0), arrowprops=dict(arrowstyle="->"))
    ax.text(width / 2 + arrow, 0, " y", va="center")
    ax.text(0, height / 2 + arrow, "z", ha="center", va="bottom")
    ax.plot([0], [0], "k+")
    span = max(width, height) / 2 + 1.3 * arrow
    ax.set_xlim(-span, span)
    ax.set_ylim(-span, span)
    ax.set_aspect("equal")
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(f"section {width * 1e3:.0f} × {height * 1e3:.0f} mm, wall {wall * 1e3:.0f} mm (x along the link)")
    return patch
