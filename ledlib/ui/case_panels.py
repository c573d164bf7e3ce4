"""The interactive panel of notebooks 05 and 06: link masses and lengths, payload, move time → torques.

Three parts (STYLE.md point 7):

* **compute** — :func:`case_response`, a pure function of plain numbers: it builds the case
  (:func:`ledlib.cases.paper_case`) and returns its arrays and statistics, or the error text
  when the changed arm cannot reach the route (unit-tested);
* **plot** — :func:`render_response` draws them with :mod:`ledlib.ui.case_figures`;
* **panel** — :func:`case_torque_panel` wires explicit sliders (``continuous_update=False``)
  to the two through :class:`ledlib.ui.panel.Panel`, which runs the callback once with the
  defaults, so a headless run (nbval, the tests) exercises it.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..amounts import amount
from ..cases import CASE_TITLES, min_clearance, paper_case, tool_peaks, torque_stats
from ..cases.metrics import Clearance, FieldsByKey, ToolPeaks, TorqueStats
from ..errors import LedlibError
from ..paper.arm import paper_arm, paper_arm_parameters
from ..workcell.cell import CASES
from .case_figures import draw_response, keep_limits, update_response_figure
from .panel import Panel, slider


def _check_case(case):
    case = str(case)
    if case not in CASES:
        raise LedlibError(f"case_widgets: unknown case {case!r}: choose from {', '.join(CASES)}")
    return case


@dataclass(frozen=True, eq=False)
class CaseResponse(FieldsByKey):
    """What :func:`case_response` computes for the panel: the torques of a case, or why not.

    ``response["T"]`` reads ``response.T`` (for code written against the dict results).

    Attributes
    ----------
    error : str or None
        None, or the message when the route cannot be built (e.g. a point out of reach after a
        length change); then every field below but ``title`` is None.
    title : str
        The case's title.
    t : numpy.ndarray, (N,)
        s.
    T, inertial, h, C : numpy.ndarray, (N, n)
        Torque, inertial torque D q̈, velocity and gravity terms, N·m.
    spans : list of tuple of (float, float)
        Locked spans, s.
    via : tuple of (numpy.ndarray, list of str)
        Via-point times, s, and names.
    stats : TorqueStats
        Of the whole route (:func:`ledlib.cases.torque_stats`).
    case_stats : TorqueStats
        Of the case-specific part 7 → 9 only (``torque_stats(table, "case")``), where the
        cases differ; the whole-route peaks are the same in both.
    clearance : Clearance
        :func:`ledlib.cases.min_clearance`.
    tool : ToolPeaks
        :func:`ledlib.cases.tool_peaks`.

    Examples
    --------
    >>> CaseResponse(error="point 7 is out of reach", title="case I").T is None
    True
    """

    error: object
    title: str
    t: np.ndarray = None
    T: np.ndarray = None
    inertial: np.ndarray = None
    h: np.ndarray = None
    C: np.ndarray = None
    spans: list = None
    via: tuple = None
    stats: TorqueStats = None
    case_stats: TorqueStats = None
    clearance: Clearance = None
    tool: ToolPeaks = None


def case_response(case, m1, m2, m3, m4, l1, l2, l3, l4, payload_kg=0.0, move_time_s=None):
    """Torques of a case for the paper arm with the given link masses, lengths and payload.

    Parameters
    ----------
    case : {"1", "2", "direct"}
    m1, m2, m3, m4 : float
        Link masses, kg.
    l1, l2, l3, l4 : float
        Link lengths, m.
    payload_kg : float
        Point mass at the tool, kg.
    move_time_s : float, optional
        Duration of the case-specific part (7 … 9), s; the workcell's time law if None. A
        what-if: the tool limits it breaks are in ``tool.warnings`` and the text.

    Returns
    -------
    CaseResponse
        ``error`` None and the arrays and results, or ``error`` the message when the route
        cannot be built (e.g. a point out of reach after a length change).

    Raises
    ------
    LedlibError
        ``case`` is not one of ``"1"``, ``"2"``, ``"direct"`` (a programming error, not a
        slider value, so it is raised rather than returned).

    Examples
    --------
    >>> r = case_response("2", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15, payload_kg=1.0)
    >>> r.error is None, r.T.shape[1], len(r.spans)
    (True, 4, 1)
    >>> error = case_response("1", 8, 5, 3, 1.5, 0.4, 0.2, 0.2, 0.15).error  # a shorter arm
    >>> "point '1'" in error, "too far" in error
    (True, True)
    >>> case_response("2", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15, move_time_s=1.0).tool.warnings[0][:40]
    'peak tool speed 1.706 m/s at t = 4.21 s '
    >>> case_response("3", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15)
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: case_widgets: unknown case '3': choose from 1, 2, direct
    """
    case = _check_case(case)
    try:
        table = paper_case(case, masses=(m1, m2, m3, m4), lengths=(l1, l2, l3, l4), payload=payload_kg,
                           move_time_s=move_time_s)
    except LedlibError as err:
        return CaseResponse(error=str(err), title=CASE_TITLES[case])
    spans = [(float(table.t[table.locked][0]), float(table.t[table.locked][-1]))] if table.locked.any() else []
    return CaseResponse(error=None, title=CASE_TITLES[table.case], t=table.t, T=table.T, inertial=table.inertial,
                        h=table.h, C=table.C, spans=spans, via=(table.starts, table.route),
                        stats=torque_stats(table), case_stats=torque_stats(table, "case"),
                        clearance=min_clearance(table), tool=tool_peaks(table))


def _peaks(stats):
    return ", ".join(f"T{j + 1} {amount(p)}" for j, p in enumerate(stats.peak_Nm)) + " N·m"


def response_text(response):
    """The panel's summary of a :func:`case_response`: peaks over the route and over 7 → 9.

    The first line gives the duration and the peak |T| of each joint over the whole route; the
    second the peak |T| over 7 → 9 alone, where the two cases differ; the third the minimum
    clearance and the peak tool speed and acceleration; then a ``WARNING:`` for every workcell
    tool limit the move time breaks. Each line is short enough (about 100 characters) not to be
    wrapped by a notebook's output area, which breaks a line anywhere, inside a word too.

    Parameters
    ----------
    response : CaseResponse

    Returns
    -------
    str

    Examples
    --------
    >>> print(response_text(case_response("2", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15)).splitlines()[1])
    over 7→9 (where the cases differ): peak |T| T1 1.4, T2 35.6, T3 8.3, T4 0.9 N·m
    """
    if response.error:
        return f"{response.title}: cannot build the route: {response.error}"
    stats, where, tool = response.stats, response.clearance, response.tool
    return (f"{response.title}: duration {stats.duration_s:.2f} s; peak |T| {_peaks(stats)}"
            f"\nover 7→9 (where the cases differ): peak |T| {_peaks(response.case_stats)}"
            f"\nminimum clearance {where.clearance_m * 1000:.0f} mm (link {where.link}); "
            f"peak tool speed {tool.speed_m_s:.2f} m/s, acceleration {tool.acceleration_m_s2:.2f} m/s²"
            + "".join(f"\nWARNING: {warning}" for warning in tool.warnings))


def render_response(response, reference=None, xlim=None, ylim=None):
    """Summary text and one figure (T and its parts per joint) of a :func:`case_response`.

    The text is :func:`response_text`. Given a ``reference`` (the panel's default response),
    its total T is drawn faintly behind the new curves, and given ``xlim`` and ``ylim`` (the
    default figure's limits) each axis keeps them, widened only on a side a curve leaves (to
    the next tick past it), so a change shows as a change of the curves and not of the axes.

    Parameters
    ----------
    response : CaseResponse
    reference : CaseResponse, optional
        Its total T is drawn as a faint grey "default T".
    xlim, ylim : sequence of (float, float), optional
        Per joint, the time limits, s, and the torque limits, N·m, to keep.

    Returns
    -------
    text : str
    figures : list of matplotlib.figure.Figure
        Empty when the response is an error.

    Examples
    --------
    >>> text, figures = render_response(CaseResponse(error="point 7 is out of reach", title="case I"))
    >>> text, figures
    ('case I: cannot build the route: point 7 is out of reach', [])
    >>> base = case_response("1", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15)
    >>> limits = [ax.get_ylim() for ax in render_response(base)[1][0].axes]
    >>> lighter = case_response("1", 8, 5, 3, 1.4, 0.4, 0.4, 0.35, 0.15)
    >>> fig = render_response(lighter, reference=base, ylim=limits)[1][0]
    >>> [ax.get_ylim() for ax in fig.axes] == limits, fig.axes[0].get_lines()[0].get_label()
    (True, 'default T')
    """
    text = response_text(response)
    if response.error:
        return text, []
    fig = draw_response(response, reference)[0]
    keep_limits(fig.axes, response, reference, xlim, ylim)
    return text, [fig]


def case_torque_panel(case, move_time_s=None):
    """Sliders for link masses and lengths, payload and move time; the torque plots follow.

    Parameters
    ----------
    case : {"1", "2", "direct"}
    move_time_s : float, optional
        Initial move time (the case-specific part), s; the workcell's time law by default. The
        slider can go below what the tool limits allow: the text then says which limit breaks.

    Returns
    -------
    ledlib.ui.panel.Panel
        Display it by ending a cell with it; ``.result`` is the last :func:`case_response`.

    Examples
    --------
    >>> panel = case_torque_panel("1")
    >>> panel.result.error is None, sorted(panel.controls)[:3]
    (True, ['l1', 'l2', 'l3'])
    >>> panel.controls["payload_kg"].value = 2.0
    >>> bool(panel.result.stats.peak_Nm[1] > 38)
    True
    """
    case = _check_case(case)
    masses, lengths = paper_arm_parameters(paper_arm())
    if move_time_s is None:
        table = paper_case(case)
        move_time_s = round(table.case_span[1] - table.case_span[0], 2)
    controls = {f"m{i}": slider(f"m{i}", m, 0.5, 3 * max(m, 1.0), 0.1, "kg") for i, m in enumerate(masses, 1)}
    controls |= {f"l{i}": slider(f"l{i}", length, 0.05, 0.8, 0.01, "m") for i, length in enumerate(lengths, 1)}
    controls["payload_kg"] = slider("payload", 0.0, 0.0, 5.0, 0.1, "kg")
    controls["move_time_s"] = slider("move time 7..9", float(move_time_s), 1.0, 10.0, 0.05, "s")
    default, drawn = {}, {}

    def render(response):
        if response.error:
            drawn.clear()
            return render_response(response)
        if "fig" not in drawn or not update_response_figure(drawn["fig"], drawn["artists"], response, **default):
            drawn["fig"], drawn["artists"] = draw_response(response, default.get("reference", response))
            axes = drawn["fig"].axes
            if not default:  # the defaults' figure sets the reference, its time axes and round torque limits
                default.update(reference=response, xlim=[ax.get_xlim() for ax in axes],
                               ylim=[(math.inf, -math.inf)] * len(axes))  # kept nowhere: round around the curves
                keep_limits(axes, response, **default)
                default["ylim"] = [ax.get_ylim() for ax in axes]
            keep_limits(axes, response, **default)
        return response_text(response), [drawn["fig"]]

    return Panel(controls, compute=lambda **values: case_response(case, **values), render=render,
                 columns=3, title=f"{CASE_TITLES[case]}: change the arm and watch the torques")
