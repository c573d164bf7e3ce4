"""The figure of notebooks 05 and 06's panel: a case's torque and its parts per joint, moved in place.

:func:`draw_response` draws a :class:`ledlib.ui.case_panels.CaseResponse` on a fixed grid of
axes (one per joint) with a faint reference behind it; :func:`update_response_figure` moves
that drawing to another response, keeping the axes' limits and widening an axis only where a
curve leaves it (with room for the next steps), so a change redraws the curves, or a widened
axes alone (:mod:`ledlib.ui.canvas`).
"""


import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ..viz.series import plot_joint_series
from .canvas import set_moving
from .limits import fixed_grid, kept_limits, set_limits
from .panel import _axis_labels_at

#: The figure's margins around its axes, inches (left, right: the legend, bottom, top: titles and via points).
MARGINS_IN = (0.85, 1.55, 0.5, 0.42)
#: Inches between the axes (the next one's tick labels and y label) and from an axes to its y label's right
#: and x label's top: 10-pt tick labels up to "−1000" (0.57 in with their tick and pad) fit.
GAP_IN, LABELS_IN = 0.85, (0.6, 0.29)
#: At most this many intervals between a torque axis's ticks (matplotlib's choice here is 7 to 9): ticks and
#: their labels are most of what redrawing a widened axes costs, and 4 to 6 ticks read as well.
TORQUE_TICKS = 5
#: A torque axis reaches at least this times the torques it shows, the defaults' and a widened one's:
#: the next steps of a slider (a heavier payload or link, a faster move) stay on it, and redraw
#: nothing but the curves.
ROOM = 1.5


def _parts(response):
    return {"total T": response.T, "inertial D q̈": response.inertial, "velocity h": response.h,
            "gravity C": response.C}


def draw_response(response, reference=None):
    """A new figure of a response (and a reference's total T, faint) and the artists that move.

    The artists that follow the sliders (the curves, the locked span, the via-point marks and
    names) are the figure's moving artists (:func:`ledlib.ui.canvas.set_moving`): a redraw that
    keeps the axes draws only them. The axes sit on a fixed grid (:func:`ledlib.ui.limits.fixed_grid`,
    the legend in the right margin, the axis labels at fixed offsets), so an axes whose limits
    widen is redrawn alone.

    Parameters
    ----------
    response : ledlib.ui.case_panels.CaseResponse
        Not an error.
    reference : ledlib.ui.case_panels.CaseResponse, optional
        Its T is drawn faintly ("default T"), behind everything that moves.

    Returns
    -------
    fig : matplotlib.figure.Figure
    artists : dict
        For :func:`update_response_figure`: ``"lines"`` ((label, joint) → Line2D), the
        via-point ``"via"`` markers and names per axis and the drawing's ``"shape"``.

    Examples
    --------
    >>> from ledlib.ui.case_panels import case_response
    >>> fig, artists = draw_response(case_response("1", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15))
    >>> len(fig.axes), len(artists["lines"]), artists["shape"]
    (4, 16, (False, 0, 9))
    """
    fig = Figure(figsize=(13, 3.2))
    axes = fig.subplots(1, response.T.shape[1], gridspec_kw=fixed_grid(fig, 1, response.T.shape[1], MARGINS_IN,
                                                                       (GAP_IN, 0.0)))
    drawn = reference is not None and not reference.error
    if drawn:
        for ax, column in zip(axes, reference.T.T, strict=True):
            ax.plot(reference.t, column, color="0.55", lw=2.5, alpha=0.45, label="default T", zorder=1)
    lines = plot_joint_series(axes, response.t, _parts(response), "torque (N·m)", spans=response.spans,
                              via=response.via)
    for ax in axes:  # fixed above the via points' names, not searched for at every draw
        ax.set_title(ax.get_title(), fontsize=10, pad=14, y=1.0)
        _axis_labels_at(ax, *LABELS_IN)
        ax.yaxis.set_major_locator(MaxNLocator(nbins=TORQUE_TICKS, steps=[1, 2, 2.5, 5, 10]))
    axes[0].get_legend().remove()  # beside the axes, where no curve can run under it
    fig.legend(*axes[0].get_legend_handles_labels(), loc="upper left", fontsize=8,
               bbox_to_anchor=(1 - (MARGINS_IN[1] - 0.1) / fig.get_figwidth(), 1 - MARGINS_IN[3] / fig.get_figheight()))
    for ax in axes[1:]:  # the via points' names once, over joint 1; their dotted lines run through all
        for name in list(ax.texts):
            name.remove()
    data = list(lines.values())  # in the order drawn: total T under its parts
    via = [([line for line in ax.get_lines()[int(drawn):] if line not in data], list(ax.texts))  # past the faint T
           for ax in axes]
    set_moving(fig, [*data, *(artist for ax, (marks, names) in zip(axes, via, strict=True)
                              for artist in (*ax.patches, *marks, *names))])
    return fig, {"lines": lines, "via": via, "shape": (drawn, len(response.spans), len(response.via[0]))}


def keep_limits(axes, response, reference, xlim, ylim):
    """Set each axis's limits to the kept ones; an axis already there is not touched (not stale).

    Each side stays unless a curve (of the response or the reference) leaves it
    (:func:`ledlib.ui.limits.kept_limits`); a torque side then moves out with :data:`ROOM`.
    Torque limits kept nowhere (``(inf, -inf)``) become round limits with that room around the
    curves: the defaults' figure, whose curves leave space for a heavier arm.

    Parameters
    ----------
    axes : sequence of matplotlib.axes.Axes
        One per joint.
    response : ledlib.ui.case_panels.CaseResponse
    reference : ledlib.ui.case_panels.CaseResponse or None
    xlim, ylim : sequence of (float, float), or None
        Per joint, the time limits, s, and the torque limits, N·m, to keep; None leaves them.

    Examples
    --------
    >>> from ledlib.ui.case_panels import case_response
    >>> response = case_response("1", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15)
    >>> fig, _ = draw_response(response)
    >>> keep_limits(fig.axes, response, None, None, [(-1.0, 1.0)] * 4)
    >>> [float(ax.get_ylim()[1]) for ax in fig.axes]   # joint 4's 0.2 N·m fits; the others widen with room
    [10.0, 75.0, 15.0, 1.0]
    """
    shown = [*_parts(response).values(), *([reference.T] if reference is not None and not reference.error else [])]
    low = np.min([np.min(values, axis=0) for values in shown], axis=0)
    high = np.max([np.max(values, axis=0) for values in shown], axis=0)
    times = [response.t, *([reference.t] if len(shown) > 4 else [])]
    start, end = min(float(t[0]) for t in times), max(float(t[-1]) for t in times)
    for k, ax in enumerate(axes):
        if xlim is not None:
            set_limits(ax, "x", kept_limits(tuple(xlim[k]), start, end))
        if ylim is not None:
            kept = tuple(ylim[k])
            set_limits(ax, "y", kept_limits(kept, low[k], high[k], room=ROOM))


def update_response_figure(fig, artists, response, reference=None, xlim=None, ylim=None):
    """Redraw a :func:`draw_response` figure for a new response in place (``set_data``).

    The lines, the locked spans and the via-point markers move; the axes, titles, legend and
    layout stay, and the limits change only where a curve leaves them, so the next PNG draws
    only the moving artists (:mod:`ledlib.ui.canvas`). Only possible when the new drawing has
    the same parts as the old (the reference shown or not, as many spans and via points).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    artists : dict
        What :func:`draw_response` returned with ``fig``.
    response, reference, xlim, ylim
        As in :func:`ledlib.ui.case_panels.render_response`.

    Returns
    -------
    bool
        True if ``fig`` now shows ``response``; False (``fig`` untouched) if it needs a new figure.

    Examples
    --------
    >>> from ledlib.ui.case_panels import case_response
    >>> base = case_response("2", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15)
    >>> fig, artists = draw_response(base, None)
    >>> slow = case_response("2", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15, move_time_s=5.0)
    >>> update_response_figure(fig, artists, slow), round(fig.axes[0].patches[0].get_width(), 6)
    (True, 5.0)
    >>> update_response_figure(fig, artists, slow, reference=base)  # the faint curve is new
    False
    """
    drawn = reference is not None and not reference.error
    if response.error or artists["shape"] != (drawn, len(response.spans), len(response.via[0])):
        return False
    parts = _parts(response)
    for (label, joint), line in artists["lines"].items():
        line.set_data(response.t, parts[label][:, joint - 1])
    for ax, (marks, names) in zip(fig.axes, artists["via"], strict=True):
        for rectangle, (start, end) in zip(ax.patches, response.spans, strict=True):
            rectangle.set_x(start)
            rectangle.set_width(end - start)
        for line, time in zip(marks, response.via[0], strict=True):
            line.set_xdata([time, time])
        for name, time in zip(names, response.via[0][:len(names)], strict=True):  # names over joint 1 only
            name.xy = (time, 1.0)  # its text follows, 2 pt above
    keep_limits(fig.axes, response, reference, xlim, ylim)
    return True
