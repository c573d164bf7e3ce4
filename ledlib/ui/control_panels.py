"""The interactive panel of notebook 07: strategy, speed factor, bandwidth and model mismatch → tracking.

Three parts (STYLE.md point 7):

* **compute** — :func:`control_response`, a pure function of plain values: it simulates the
  case's 7..9 part with the paper arm's drives under one strategy (:mod:`ledlib.control`) and
  returns the arrays and statistics, or the error text when the simulation refuses the
  settings (gains too high for the step, say);
* **plot** — :func:`render_control` draws them with :mod:`ledlib.viz.series`;
* **panel** — :func:`control_panel` wires explicit controls (``continuous_update=False``) to
  the two through :class:`ledlib.ui.panel.Panel`, which runs the callback once with the
  defaults, so a headless run (nbval, the tests) exercises it.
"""

import functools
from dataclasses import dataclass

import ipywidgets
from matplotlib.figure import Figure

from ..cases import CASE_TITLES, build_case
from ..cases.metrics import FieldsByKey
from ..control import ALL_STRATEGIES, case_reference, load_drives, make_controller, mismatched_model, simulate
from ..control.results import tracking_stats
from ..errors import LedlibError
from ..model.robot_file import load_robot
from ..viz.series import plot_joint_series
from .panel import Panel, slider


@functools.cache
def _setup(case):
    robot = load_robot("data/robots/paper_arm.toml")
    return robot, load_drives(), build_case(case, robot)


@dataclass(frozen=True, eq=False)
class ControlResponse(FieldsByKey):
    """What :func:`control_response` computes for the panel: one closed-loop run, or why not.

    ``response.stats`` reads ``response.stats`` (for code written against the dict results).

    Attributes
    ----------
    error : str or None
        None, or the message (e.g. gains too high for the step); then the arrays are None.
    title : str
    t : numpy.ndarray, (K + 1,)
        s.
    error_mrad, torque_Nm : numpy.ndarray, (K + 1, n)
        Tracking error q_ref − q, mrad, and joint-side torque N η τ_m, N·m.
    limit_Nm : numpy.ndarray, (n,)
        Joint-side torque limits, N·m.
    stats : ledlib.control.results.TrackingStats
    """

    error: str | None
    title: str
    t: object = None
    error_mrad: object = None
    torque_Nm: object = None  # noqa: N815 (the unit's symbol)
    limit_Nm: object = None  # noqa: N815 (the unit's symbol)
    stats: object = None


def control_response(case, strategy, speed, omega_rad_s, mismatch_pct):
    """Simulate the part 7..9 of a case under one strategy; the arrays and statistics, or the error.

    Parameters
    ----------
    case : {"1", "2"}
    strategy : str
        One of :data:`ledlib.control.ALL_STRATEGIES`.
    speed : float
        Speed factor of the reference.
    omega_rad_s : float
        Closed-loop natural frequency, rad/s (damping ratio 1).
    mismatch_pct : float
        Link masses of the controller's model off by this many percent.

    Returns
    -------
    ControlResponse

    Examples
    --------
    >>> r = control_response("1", "pd-gravity", 1.0, 20.0, 0.0)
    >>> r.error is None, r.error_mrad.shape[1]
    (True, 4)
    >>> print(control_response("1", "pd", 1.0, 90.0, 0.0).error[:42])
    simulate: step dt_s = 0.005 s is too large
    >>> control_response("3", "pd", 1.0, 20.0, 0.0)
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: control_response: unknown case '3': choose 1 or 2
    """
    case = str(case)
    if case not in ("1", "2"):
        raise LedlibError(f"control_response: unknown case {case!r}: choose 1 or 2")
    robot, drives, table = _setup(case)
    title = f"{CASE_TITLES[case]}, 7..9, {strategy}, speed x{speed:g}, ω = {omega_rad_s:g} rad/s, " \
            f"model masses {mismatch_pct:+g} %"
    try:
        model = mismatched_model(robot, mismatch_pct)
        controller = make_controller(strategy, robot, drives, model, omega_rad_s, poses=table.q)
        run = simulate(robot, drives, [controller], case_reference(table, speed, part="case"), labels=[strategy])
    except LedlibError as err:
        return ControlResponse(error=str(err), title=title)
    return ControlResponse(error=None, title=title, t=run.t_s, error_mrad=1e3 * run.error_rad[:, 0],
                           torque_Nm=run.joint_torque_Nm[:, 0], limit_Nm=drives.joint_torque_limit_Nm,
                           stats=tracking_stats(run)[0])


def render_control(response):
    """Summary text and one figure (tracking error and joint torque per joint) of a :func:`control_response`.

    Returns
    -------
    text : str
    figures : list of matplotlib.figure.Figure
        Empty when the response is an error.

    Examples
    --------
    >>> render_control(ControlResponse(error="gains too high", title="case I"))
    ('case I: gains too high', [])
    """
    if response.error:
        return f"{response.title}: {response.error}", []
    stats = response.stats
    text = (f"{response.title}\npeak error (mrad): "
            + ", ".join(f"q{j + 1} {1e3 * e:.2f}" for j, e in enumerate(stats.peak_error_rad))
            + "\npeak |T| (N·m): " + ", ".join(f"T{j + 1} {p:.1f}" for j, p in enumerate(stats.peak_joint_torque_Nm))
            + "; at the torque limit: "
            + ", ".join(f"{100 * f:.0f} %" for f in stats.saturated_fraction) + " of the time")
    fig = Figure(figsize=(13, 5), layout="constrained")
    axes = fig.subplots(2, 4, sharex=True)
    plot_joint_series(axes[0], response.t, {"error q_ref − q": response.error_mrad}, "error (mrad)")
    plot_joint_series(axes[1], response.t, {"joint torque N η τ_m": response.torque_Nm}, "torque (N·m)",
                      titles=[""] * len(axes[1]))
    for ax, limit in zip(axes[1], response.limit_Nm, strict=True):
        ax.axhline(limit, color="r", lw=0.8, ls="--")
        ax.axhline(-limit, color="r", lw=0.8, ls="--")
    return text, [fig]


def control_panel(case="1", strategy="computed-torque-diagonal"):
    """Controls for case, strategy, speed factor, bandwidth and model mismatch; the tracking plots follow.

    Returns
    -------
    ledlib.ui.panel.Panel
        Display it by ending a cell with it; ``.result`` is the last :func:`control_response`.

    Examples
    --------
    >>> import numpy as np
    >>> panel = control_panel()
    >>> panel.result.error is None, sorted(panel.controls)
    (True, ['case', 'mismatch_pct', 'omega_rad_s', 'speed', 'strategy'])
    >>> panel.controls["strategy"].value = "computed-torque"
    >>> bool(np.abs(panel.result.error_mrad).max() < 0.01)
    True
    """
    controls = {
        "case": ipywidgets.ToggleButtons(options=[("case I", "1"), ("case II", "2")], value=str(case),
                                         description="case"),
        "strategy": ipywidgets.Dropdown(options=list(ALL_STRATEGIES), value=strategy, description="strategy"),
        "speed": slider("speed factor", 1.0, 0.25, 3.0, 0.05),
        "omega_rad_s": slider("ω", 20.0, 5.0, 40.0, 1.0, "rad/s"),
        "mismatch_pct": slider("model masses", 0.0, -50.0, 50.0, 5.0, "%"),
    }
    return Panel(controls, compute=control_response, render=render_control, columns=2,
                 title="the arm under control: strategy, speed, bandwidth and a wrong model")
