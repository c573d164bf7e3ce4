"""Figures for the workbook: functions that draw given arrays onto given matplotlib Axes.

Nothing here computes dynamics or creates a figure: the caller passes the numbers (from
:mod:`ledlib`) and an ``Axes`` (from ``plt.subplots`` in a notebook, or from
``matplotlib.figure.Figure`` in a widget callback or a test), and gets back the artist it
can restyle. Joints and links are labelled from 1, as a person reads them; array positions
stay 0-based.
"""

import numpy as np

from .errors import LedlibError

#: Views :func:`draw_arm` knows: base-frame coordinates shown on the horizontal and vertical axes.
VIEWS = {"side": (0, 2), "top": (0, 1), "3d": (0, 1, 2)}
_AXIS_NAMES = "xyz"


def _origins(frames):
    frames = np.asarray(frames, dtype=float)
    if frames.ndim != 3 or frames.shape[1:] != (4, 4) or frames.shape[0] < 2:
        raise LedlibError(f"draw_arm: frames has shape {frames.shape}: expected (L + 1, 4, 4) with L >= 1")
    return frames, frames[:, :3, 3]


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
        The polyline of the links (in 3-D a ``Line3D``).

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
    frames, points = _origins(frames)
    if view not in VIEWS:
        raise LedlibError(f"draw_arm: view {view!r} is not one of {', '.join(map(repr, VIEWS))}")
    is_3d = getattr(ax, "name", "") == "3d"
    if (view == "3d") != is_3d:
        raise LedlibError(f"draw_arm: view {view!r} needs a {'3-D' if view == '3d' else '2-D'} Axes, "
                          f"got a {'3-D' if is_3d else '2-D'} one")
    dims = VIEWS[view]
    coords = [points[:, d] for d in dims]
    (line,) = ax.plot(*coords, "-", color=color, lw=3, alpha=alpha, label=label, solid_capstyle="round")
    ax.plot(*(c[:-1] for c in coords), "o", color="white", mec=color, mew=2, ms=7, alpha=alpha)
    ax.plot(*(c[-1:] for c in coords), "s", color=color, ms=6, alpha=alpha)
    if frame_axes:
        for T in frames:
            for column, axis_color in enumerate(("tab:red", "tab:green", "tab:blue")):
                tip = T[:3, 3] + frame_axes * T[:3, column]
                ax.plot(*([T[d, 3], tip[d]] for d in dims), "-", color=axis_color, lw=1, alpha=alpha)
    if annotate:
        for i, point in enumerate(points):
            ax.text(*(point[d] for d in dims), f" {i}", fontsize=8, color="0.3")
        ax.set_xlabel(f"{_AXIS_NAMES[dims[0]]}$_0$ (m)")
        ax.set_ylabel(f"{_AXIS_NAMES[dims[1]]}$_0$ (m)")
        if is_3d:
            ax.set_zlabel("z$_0$ (m)")
            ax.set_box_aspect((1, 1, 1))
            reach = float(np.abs(points).max()) or 1.0
            ax.set_xlim(-reach, reach)
            ax.set_ylim(-reach, reach)
            ax.set_zlim(0, reach)
        else:
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(True, lw=0.3)
        ax.set_title({"side": "side view (x–z)", "top": "top view (x–y)", "3d": "3-D view"}[view])
    return line


def _labels(labels, size):
    if labels is None:
        return [str(k) for k in range(1, size + 1)]
    labels = [str(x) for x in labels]
    if len(labels) != size:
        raise LedlibError(f"{len(labels)} labels given for {size} entries")
    return labels


def show_matrix(ax, M, labels=None, fmt="{:.3g}", title=None, unit=None, cmap="RdBu_r", zero_tol=1e-12):
    """Show a matrix as a colour map with its values written in the cells.

    The colour scale is symmetric about zero, so zero entries are white and a sign
    change is a colour change.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    M : array_like, (r, c)
        The matrix, e.g. D(q) (kg·m²) or J_i.
    labels : sequence of str, or (row_labels, col_labels), optional
        Tick labels; by default 1..r and 1..c (joints and links are numbered from 1).
    fmt : str
        Format of the numbers written in the cells.
    title, unit : str, optional
        Axes title; the unit is appended in brackets.
    cmap : str
        A diverging colour map.
    zero_tol : float
        Entries smaller than this fraction of the largest are written as 0 (rounding
        residue such as 1e-17 is not information).

    Returns
    -------
    matplotlib.image.AxesImage

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> image = show_matrix(ax, [[2.0, -1.0], [-1.0, 2.0]], labels=["q1", "q2"], title="D", unit="kg·m²")
    >>> image.get_clim(), [t.get_text() for t in ax.texts]
    ((-2.0, 2.0), ['2', '-1', '-1', '2'])
    """
    M = np.asarray(M, dtype=float)
    if M.ndim != 2:
        raise LedlibError(f"show_matrix: expected a 2-D matrix, got shape {M.shape}")
    if labels is not None and len(labels) == 2 and not isinstance(labels[0], str):
        rows, cols = _labels(labels[0], M.shape[0]), _labels(labels[1], M.shape[1])
    else:
        rows = _labels(labels, M.shape[0])
        cols = rows if M.shape[0] == M.shape[1] else _labels(None, M.shape[1])
    limit = float(np.abs(M).max()) or 1.0
    image = ax.imshow(M, cmap=cmap, vmin=-limit, vmax=limit)
    for (r, c), value in np.ndenumerate(M):
        value = 0.0 if abs(value) <= zero_tol * limit else value  # no "-0", no 1e-17
        ax.text(c, r, fmt.format(value), ha="center", va="center", fontsize=8,
                color="white" if abs(value) > 0.6 * limit else "black")
    ax.set_xticks(range(M.shape[1]), cols)
    ax.set_yticks(range(M.shape[0]), rows)
    if title or unit:
        ax.set_title(f"{title or ''}{f' [{unit}]' if unit else ''}")
    return image


def show_vector(ax, values, labels=None, title=None, unit=None, color="C0", fmt="{:.3g}", zero_tol=1e-12):
    """Bar chart of one value per joint, e.g. h(q, q̇) or C(q), with the values written on it.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    values : array_like, (n,)
    labels : sequence of str, optional
        One per bar; ``"1".."n"`` by default.
    title, unit : str, optional
        Axes title; the unit labels the vertical axis.
    color : str
    fmt : str
        Format of the numbers written on the bars.
    zero_tol : float
        Values smaller than this fraction of the largest are written as 0.

    Returns
    -------
    matplotlib.container.BarContainer

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> bars = show_vector(ax, [0.0, 21.6, 6.1, 0.9], title="C(q)", unit="N·m")
    >>> [round(float(b.get_height()), 1) for b in bars], [t.get_text() for t in ax.texts]
    ([0.0, 21.6, 6.1, 0.9], ['0', '21.6', '6.1', '0.9'])
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 1:
        raise LedlibError(f"show_vector: expected a 1-D array, got shape {values.shape}")
    names = _labels(labels, values.size)
    bars = ax.bar(range(values.size), values, color=color)
    limit = float(np.abs(values).max()) if values.size else 0.0
    for k, value in enumerate(values):
        value = 0.0 if abs(value) <= zero_tol * limit else value
        ax.text(k, value, fmt.format(value), ha="center", va="bottom" if value >= 0 else "top", fontsize=8)
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.set_xticks(range(values.size), names)
    if unit:
        ax.set_ylabel(unit)
    if title:
        ax.set_title(title)
    return bars


def plot_cost_by_joints(ax, joints, series, fits=None):
    """Cost per sample against the number of joints, on log–log axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    joints : array_like of int, (k,)
        Numbers of joints n.
    series : dict of str to array_like (k,)
        One curve per method, e.g. ``{"Lagrange–Euler": le_us, "Newton–Euler": ne_us}``, µs.
    fits : dict of str to (float, float), optional
        For some of the same keys, ``(p, c)`` of a fitted power law ``c·n^p``, drawn dashed
        in the curve's colour and quoted in the legend.

    Returns
    -------
    list of matplotlib.lines.Line2D
        The measured curves, in the order of ``series``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> lines = plot_cost_by_joints(ax, [1, 2, 4], {"L-E": [10, 40, 160]}, fits={"L-E": (2.0, 10.0)})
    >>> len(lines), ax.get_xscale(), ax.get_legend().get_texts()[1].get_text()
    (1, 'log', 'L-E fit ∝ n^2.00')
    """
    joints = np.asarray(joints, dtype=float)
    fits = fits or {}
    lines = []
    for k, (name, values) in enumerate(series.items()):
        values = np.asarray(values, dtype=float)
        if values.shape != joints.shape:
            raise LedlibError(f"plot_cost_by_joints: series {name!r} has shape {values.shape}, "
                              f"joints has {joints.shape}")
        (line,) = ax.plot(joints, values, "o-", color=f"C{k}", label=name)
        lines.append(line)
        if name in fits:
            power, scale = fits[name]
            grid = np.geomspace(joints.min(), joints.max(), 50)
            ax.plot(grid, scale * grid**power, "--", color=f"C{k}", lw=1, label=f"{name} fit ∝ n^{power:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(joints, [f"{int(n)}" for n in joints])
    ax.minorticks_off()
    ax.set_xlabel("number of joints n")
    ax.set_ylabel("time per sample (µs)")
    ax.grid(True, which="both", lw=0.3)
    ax.legend()
    return lines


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
