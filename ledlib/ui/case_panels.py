"""The interactive panel of notebooks 05 and 06: link masses and lengths, payload, move time → torques.

Three parts (STYLE.md point 7):

* **compute** — :func:`case_response`, a pure function of plain numbers: it builds the case
  (:func:`ledlib.cases.paper_case`) and returns its arrays and statistics, or the error text
  when the changed arm cannot reach the route (unit-tested);
* **plot** — :func:`render_response` draws them with :mod:`ledlib.viz.series`;
* **panel** — :func:`case_torque_panel` wires explicit sliders (``continuous_update=False``)
  to the two through :class:`ledlib.ui.panel.Panel`, which runs the callback once with the
  defaults, so a headless run (nbval, the tests) exercises it.
"""

from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from ..cases import CASE_TITLES, min_clearance, paper_case, tool_peaks, torque_stats
from ..cases.metrics import Clearance, FieldsByKey, ToolPeaks, TorqueStats
from ..errors import LedlibError
from ..paper.arm import paper_arm, paper_arm_parameters
from ..viz.series import plot_joint_series
from ..workcell.cell import CASES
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
                        stats=torque_stats(table), clearance=min_clearance(table), tool=tool_peaks(table))


def render_response(response):
    """Summary text and one figure (T and its parts per joint) of a :func:`case_response`.

    The text gives the duration, peak torques, minimum clearance and the peak tool speed and
    acceleration, with a ``WARNING:`` for every workcell tool limit the move time breaks.

    Parameters
    ----------
    response : CaseResponse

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
    """
    if response.error:
        return f"{response.title}: cannot build the route: {response.error}", []
    stats, where, tool = response.stats, response.clearance, response.tool
    text = (f"{response.title}: duration {stats.duration_s:.2f} s; peak |T| "
            + ", ".join(f"T{j + 1} {p:.1f}" for j, p in enumerate(stats.peak_Nm))
            + f" N·m; minimum clearance {where.clearance_m * 1000:.0f} mm (link {where.link}); "
            f"peak tool speed {tool.speed_m_s:.2f} m/s, acceleration {tool.acceleration_m_s2:.2f} m/s²"
            + "".join(f"\nWARNING: {warning}" for warning in tool.warnings))
    fig = Figure(figsize=(13, 3.2), layout="constrained")
    axes = fig.subplots(1, response.T.shape[1])
    plot_joint_series(
        axes, response.t, {"total T": response.T, "inertial D q̈": response.inertial,
                           "velocity h": response.h, "gravity C": response.C},
        "torque (N·m)", spans=response.spans, via=response.via)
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
    return Panel(controls, compute=lambda **values: case_response(case, **values), render=render_response,
                 columns=3, title=f"{CASE_TITLES[case]}: change the arm and watch the torques")
