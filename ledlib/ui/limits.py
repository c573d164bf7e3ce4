"""Where a panel's axes sit and how far they reach, so that a redraw changes as little as it can.

:func:`fixed_grid` places a grid of axes by margins in inches, a layout no tick label can move
(an axes whose limits change is then redrawn alone, :func:`ledlib.ui.canvas.figure_png`);
:func:`kept_limits` keeps an axis's limits across redraws, widening a side only where the data
leave it, out to a round value (:func:`round_limit`); :func:`set_limits` sets them only where
they differ.
"""

import math
import numbers

from ..errors import LedlibError


def fixed_grid(fig, rows, columns, margins_in, gaps_in):
    """``gridspec_kw`` that place a grid of axes by margins and gaps in inches: a layout no data can move.

    A figure laid out so (no layout engine) keeps its axes where they are whatever their tick
    labels: an axes whose limits changed is redrawn alone (:func:`ledlib.ui.canvas.figure_png`),
    and the same figure always looks the same. The margins and gaps must hold the widest labels
    expected (where a label reaches another axes, the figure is drawn whole).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    rows, columns : int
    margins_in : tuple of (left, right, bottom, top)
        Inches between the grid and the figure's edges.
    gaps_in : tuple of (between columns, between rows)
        Inches.

    Returns
    -------
    dict
        For ``fig.subplots(rows, columns, gridspec_kw=...)``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> fig = Figure(figsize=(10, 4))
    >>> kw = fixed_grid(fig, 1, 2, (1.0, 1.0, 0.5, 0.5), (1.0, 0.0))
    >>> kw["left"], kw["right"], kw["wspace"]   # axes 3.5 in wide, 1 in apart
    (0.1, 0.9, 0.2857142857142857)
    """
    width, height = (float(size) for size in fig.get_size_inches())
    left, right, bottom, top = margins_in
    across, down = gaps_in
    axes_width = (width - left - right - (columns - 1) * across) / columns
    axes_height = (height - bottom - top - (rows - 1) * down) / rows
    return {"left": left / width, "right": 1 - right / width, "bottom": bottom / height, "top": 1 - top / height,
            "wspace": across / axes_width, "hspace": down / axes_height}


#: The round values an axis widens to, per decade: 1, 1.5, 2, 3, 5, 7.5 times a power of ten.
ROUND_VALUES = (1.0, 1.5, 2.0, 3.0, 5.0, 7.5, 10.0)


def round_limit(value, up):
    """The next round value (:data:`ROUND_VALUES` times a power of ten) at or past ``value``.

    Parameters
    ----------
    value : float
    up : bool
        Round towards +∞ if True, else towards −∞.

    Returns
    -------
    float

    Examples
    --------
    >>> round_limit(38.2, up=True), round_limit(38.2, up=False), round_limit(-3.2, up=False)
    (50.0, 30.0, -5.0)
    """
    if value == 0:
        return 0.0
    if value < 0:
        return -round_limit(-value, not up)
    decade = 10.0 ** math.floor(math.log10(value))
    rounded = [mantissa * decade for mantissa in ROUND_VALUES]
    return min(r for r in rounded if r >= value) if up else max(r for r in rounded if r <= value)


def kept_limits(kept, low, high, margin=0.05, room=1.0):
    """Axis limits ``kept``, a side moved only where the data leave it.

    The side moves past the data by ``margin`` of their range, out to a round value
    (:func:`round_limit`), so a slider moved on step by step widens the axis seldom (each
    widening redraws the axes, :func:`ledlib.ui.canvas.figure_png`), and the same data always give the same
    limits. ``kept = (inf, -inf)`` keeps nothing: round limits around the data.

    Parameters
    ----------
    kept : tuple of (float, float)
        The limits to keep, in the data's unit.
    low, high : float
        The data's smallest and largest value.
    margin : float
        Fraction of the data's range added past each end before rounding; 0 for an axis whose
        ends are the data's own (a time axis from the start to the end of a cycle).
    room : float
        A side that moves moves out to at least ``room`` times the data's end on that side (a
        positive top, a negative bottom): room for data that step up (a larger drive's catalog
        limits, a heavier payload's torques), so that the next step does not widen the axis again.

    Returns
    -------
    tuple of (float, float)

    Raises
    ------
    LedlibError
        ``low`` or ``high`` is not a finite number.

    Examples
    --------
    >>> kept_limits((-5.0, 50.0), -1.0, 49.0), kept_limits((-5.0, 50.0), -1.0, 52.0)
    ((-5.0, 50.0), (-5.0, 75.0))
    >>> kept_limits((math.inf, -math.inf), -3.2, 39.9)   # 5 % of the range past each end
    (-7.5, 50.0)
    >>> kept_limits((math.inf, -math.inf), 0.0, 7.5, margin=0)   # a cycle's time: from its start to its end
    (0.0, 7.5)
    >>> kept_limits((math.inf, -math.inf), 0.0, 191.0, room=2.0), kept_limits((0.0, 500.0), 0.0, 408.0, room=2.0)
    ((-10.0, 500.0), (0.0, 500.0))
    >>> kept_limits((-5.0, 5.0), -6.0, 4.0, room=1.5)   # the bottom moves, past 1.5 x -6
    (-10.0, 5.0)
    """
    if not all(isinstance(v, numbers.Real) and math.isfinite(v) for v in (low, high)):
        raise LedlibError(f"kept_limits: the data's ends must be finite numbers, got {low!r} and {high!r}")
    lo, hi = kept
    span = (high - low) or abs(high) or 20.0  # a flat curve still gets an axis of some height
    pad = margin * span or (0.0 if high > low else 0.05 * span)
    top, bottom = max(high + pad, room * high), min(low - pad, room * low)
    return (lo if lo <= low else round_limit(bottom if math.isfinite(bottom) else low - pad, up=False),
            hi if high <= hi else round_limit(top if math.isfinite(top) else high + pad, up=True))


def set_limits(ax, axis, limits):
    """Set an axis's limits, leaving an axis already there alone.

    Setting the same limits again marks the figure changed, and its next image would be drawn
    whole (or the axes alone) instead of only its moving artists (:mod:`ledlib.ui.canvas`).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    axis : {"x", "y", "z"}
    limits : tuple of (float, float)
        In the data's unit.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> _ = ax.set_xlim(0, 1); ax.stale = False
    >>> set_limits(ax, "x", (0.0, 1.0)); ax.stale
    False
    >>> set_limits(ax, "x", (0.0, 2.0)); ax.stale, ax.get_xlim()
    (True, (np.float64(0.0), np.float64(2.0)))
    """
    if tuple(getattr(ax, f"get_{axis}lim")()) != tuple(limits):
        getattr(ax, f"set_{axis}lim")(limits)
