"""The figures of a sizing: the report's (:func:`report_figures`) and the live ones that notebook
08's panel and the sizing app move from one sizing to the next (:class:`LiveSizingFigures`).

Both draw through :mod:`ledlib.viz.sizing`: per joint the motor's operating points in its catalog
envelope and the gear's load against its limits. The report's carry the values in their legends
and are laid out by matplotlib; the live ones sit on a fixed grid, their legends only name the
lines, and what follows the sliders is drawn over a kept background (:mod:`ledlib.ui.canvas`).
"""

import math
from typing import NamedTuple

from matplotlib.figure import Figure

from ..errors import LedlibError
from ..viz.drive import plot_current_voltage, plot_torque_speed_envelope, plot_winding_temperatures
from ..viz.sizing import plot_gear_load, plot_margins, plot_mass_history, plot_operating_points
from ..viz.sizing_in_place import gear_load_extent, operating_points_extent, update_gear_load, update_operating_points
from .canvas import set_moving
from .limits import fixed_grid, kept_limits, set_limits
from .panel import _axis_labels_at, _title_at_top

#: The torque–speed figure's caption, in the report and in the sizing app.
OPERATING_POINTS_CAPTION = ("Operating points: motor torque against speed along each cycle, in the motor's "
                            "catalog envelope")


def report_figures(result):
    """The figures of a sizing report: torque–speed envelopes, gear loads, current and voltage, winding
    temperatures, margins, the mass loop.

    Returns
    -------
    list of (str, matplotlib.figure.Figure)

    Examples
    --------
    >>> from ledlib.ui.sizing_panels import sizing_response
    >>> r = sizing_response("aluminium_6061", 0.40, 0.35).result
    >>> [caption.split(":")[0] for caption, _ in report_figures(r)]
    ['Operating points', 'Gear load', 'Current and voltage', 'Winding temperature', 'Margins', 'Mass loop']
    """
    n, drive = len(result.selections), result.rules.drive
    joints = list(zip(result.series, result.selections, strict=True))
    envelopes = Figure(figsize=(3.4 * n, 4.8), layout="constrained")
    for ax, (series, sel) in zip(envelopes.subplots(1, n, squeeze=False)[0], joints, strict=True):
        plot_torque_speed_envelope(ax, series, sel, drive)
    [(loads, _)] = _joint_figures(result, kinds=_KINDS[1:])
    electric = Figure(figsize=(3.4 * n, 5.0))  # fixed margins: labels of known size (a layout engine doubles its cost)
    electric.subplots_adjust(left=0.75 / (3.4 * n), right=1 - 0.15 / (3.4 * n), bottom=0.1, top=0.94, wspace=0.3,
                             hspace=0.12)
    for column, (series, sel) in zip(electric.subplots(2, n, squeeze=False, sharex="col").T, joints, strict=True):
        plot_current_voltage(*column, series, sel, drive)
    winding = Figure(figsize=(max(5.0, 1.8 * n), 3.4), layout="constrained")
    plot_winding_temperatures(winding.subplots(), result.selections, drive)
    margins = Figure(figsize=(9, 2.8), layout="constrained")
    if any(sel.checks for sel in result.selections):
        plot_margins(margins.subplots(), result.selections)
    loop = Figure(figsize=(5, 3), layout="constrained")
    plot_mass_history(loop.subplots(), result.history)
    return [("Operating points: motor torque against speed along each cycle, in the motor's torque–speed envelope "
             "(peak, continuous rating, thermal and voltage lines where the catalog has their figures)", envelopes),
            ("Gear load: torque at each gear's output along each cycle, against its limits", loads),
            ("Current and voltage: the motor's current I = T_m/k_t + I_0 sgn ω and terminal voltage "
             "U = R(T_w) I + k_e ω + L dI/dt along each cycle, against the current limit and the supply", electric),
            ("Winding temperature: the steady temperature of each cycle's RMS current (the hotter cycle), "
             "against the maximum", winding),
            ("Margins: limit / required − 1 of every check (safety factors included)", margins),
            ("Mass loop: the drive masses the arm carried, round by round", loop)]


class _Kind(NamedTuple):
    """One of the panel's figures, an axes per joint: how it is drawn, moved and bounded."""

    plot: object      #: draws a joint's axes (ledlib.viz.sizing)
    update: object    #: moves that drawing to another sizing (ledlib.viz.sizing_in_place)
    extent: object    #: how far the drawing reaches
    height_in: float
    margins: tuple    #: of the x and y limits (kept_limits); the gear load's x is a cycle's time
    rooms: tuple      #: of the x and y limits: torques leave room for the next larger drive's limits
    grid_in: tuple    #: the live figure's fixed grid: left, right, bottom (its legends), top (its titles)


_KINDS = (_Kind(plot_operating_points, update_operating_points, operating_points_extent, 4.0, (0.05, 0.05),
                (1.0, 2.0), (0.75, 0.4, 1.15, 0.55)),
          _Kind(plot_gear_load, update_gear_load, gear_load_extent, 4.0, (0.0, 0.05), (1.0, 2.0),
                (0.75, 0.4, 1.3, 0.35)))
#: Inches between the live panel's axes: their y labels, and legends a little wider than the axes.
_GAP_IN = 0.85
#: Inches from the live panel's axes to their y label's right and x label's top: its axes show magnitudes, and
#: 10-pt tick labels up to "4000" (0.46 in with their tick and pad) fit.
_LABELS_IN = (0.5, 0.29)


def _joint_figures(result, live=False, kinds=_KINDS):
    """Figures of a sizing, one axes per joint: [(figure, artists per axes)], one per kind (:data:`_KINDS`).

    ``live``: the panel's, whose legends only name the lines (the numbers are in the report's)
    and are the figure's, and whose axes sit on a fixed grid, so a change redraws no legend and
    a widened axes alone, without its legend.
    """
    n = len(result.selections)
    drawn = []
    for kind in kinds:
        fig = Figure(figsize=(3.4 * n, kind.height_in), layout=None if live else "constrained")
        grid = {"gridspec_kw": fixed_grid(fig, 1, n, kind.grid_in, (_GAP_IN, 0.0))} if live else {}
        drawn.append((fig, [kind.plot(ax, series, sel, live=live) for ax, series, sel
                            in zip(fig.subplots(1, n, **grid), result.series, result.selections, strict=True)]))
        for ax in fig.axes if live else ():
            _title_at_top(ax)   # not searched for again at every redraw of its axes, nor its labels
            _axis_labels_at(ax, *_LABELS_IN)
    return drawn


class LiveSizingFigures:
    """A sizing's figures kept across sizings of one robot: moved in place over kept limits, or drawn anew.

    The figures of the first sizing set round axis limits; later sizings keep them, widening an
    axis only where their data leave it (:func:`ledlib.ui.limits.kept_limits`), so a change shows
    as curves that move, and is drawn fast: what follows the sliders (curves, lines, titles) is
    marked to move (:func:`ledlib.ui.canvas.set_moving`). A torque axis reaches at least twice
    the largest torque drawn (mostly a catalog limit): room for the next size's limits (in
    ``data/actuators`` a strain-wave gear's next size has 1.7–2.2 times its momentary peak, a
    motor's 1.2–2.6 times its peak torque), so a heavier payload that picks the next size shows
    on the same axes and does not redraw them. Notebook 08's panel shows both kinds, the sizing
    app (:mod:`ledlib.ui.sizing_app`) the operating points.

    Parameters
    ----------
    kinds : sequence of int
        Which figures: 0 the operating points, 1 the gear loads (:data:`_KINDS`).

    Examples
    --------
    >>> from ledlib.ui.sizing_panels import sizing_response
    >>> live = LiveSizingFigures()
    >>> first = live.figures(sizing_response("aluminium_6061", 0.40, 0.35).result)
    >>> live.figures(sizing_response("aluminium_6061", 0.40, 0.35, payload_kg=0.2).result) == first  # moved
    True
    """

    def __init__(self, kinds=(0, 1)):
        kinds = tuple(kinds) if isinstance(kinds, (tuple, list)) else ()
        if not kinds or not all(type(k) is int and 0 <= k < len(_KINDS) for k in kinds):
            raise LedlibError(f"LiveSizingFigures: kinds must be some of 0 (operating points) and 1 (gear loads), "
                              f"got {kinds or None!r}")
        self.kinds = tuple(_KINDS[k] for k in kinds)
        self._drawn, self._limits, self._joints = [], [], None

    def figures(self, result):
        """The figures moved to ``result`` (a :class:`~ledlib.sizing.arm.SizingResult` of the same robot).

        Returns
        -------
        list of matplotlib.figure.Figure
            The same figures as last time where their parts are the same (as many cycles, the
            same limit lines, a feasible pair per joint), else new ones.

        Raises
        ------
        LedlibError
            ``result`` is not a sizing, or not of as many joints as the first.
        """
        joints = len(getattr(result, "selections", None) or ()) if hasattr(result, "series") else 0
        if not joints or joints != (self._joints or joints):
            raise LedlibError(f"LiveSizingFigures.figures: expected a sizing result of {self._joints or 'some'} "
                              f"joints, got {type(result).__name__}" + (f" of {joints} joints" if joints else ""))
        self._joints = joints
        if not self._drawn or not self._update(result):
            self._drawn = _joint_figures(result, live=True, kinds=self.kinds)
            for fig, parts in self._drawn:
                set_moving(fig, [*(a for artists in parts for a in artists), *(ax.title for ax in fig.axes)])
            if not self._limits:  # the first figures set round limits to keep
                self._keep_limits(result, [[((math.inf, -math.inf),) * 2] * len(fig.axes) for fig, _ in self._drawn])
                self._limits = [[(ax.get_xlim(), ax.get_ylim()) for ax in fig.axes] for fig, _ in self._drawn]
        self._keep_limits(result, self._limits)
        return [fig for fig, _ in self._drawn]

    def forget(self):
        """Draw the next figures anew (their limits are kept): after a sizing that drew none."""
        self._drawn = []

    def _keep_limits(self, result, limits):
        """Each axes at its kept limits; one already there is left alone (a new limit redraws its axes)."""
        for (fig, _), kind, kept_axes in zip(self._drawn, self.kinds, limits, strict=True):
            for ax, series, sel, kept in zip(fig.axes, result.series, result.selections, kept_axes, strict=True):
                for axis, side, (low, high), margin, room in zip("xy", kept, kind.extent(series, sel), kind.margins,
                                                                 kind.rooms, strict=True):
                    set_limits(ax, axis, kept_limits(side, low, high, margin, room))

    def _update(self, result):
        """Move the figures to another sizing in place; False (a new drawing is needed) if a part differs."""
        return all(kind.update(ax, artists, series, sel, live=True)
                   for (fig, parts), kind in zip(self._drawn, self.kinds, strict=True)
                   for ax, artists, series, sel in zip(fig.axes, parts, result.series, result.selections,
                                                       strict=True))
