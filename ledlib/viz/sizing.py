"""Figures of actuator sizing: operating points against a motor's envelope, a gear's load cycle
against its limits, the margins of every check, design studies and sweeps.

Axes in, artists out: the numbers come from :mod:`ledlib.sizing` (a ``SizingResult``'s
``series`` and ``selections``, a study's table, a sweep); joints are labelled from 1.
"""

import numpy as np

from ..errors import LedlibError
from .text import plain_text

CYCLE_COLORS = ("C0", "C1", "C2", "C3")


def _checks(selection):
    return {c.key: c for c in selection.checks}


def plot_operating_points(ax, series, selection, live=False):
    """|T_m| against |n_m| along each cycle, with the motor's catalog envelope.

    The envelope is what the catalog gives (no speed–torque line): the continuous torque and
    the peak torque, both up to the speed limit (max speed, or the nominal speed where no max
    is printed). The dashed line is the cycle's RMS torque (the thermal point).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    series : sequence of dict
        Per cycle: ``motor_speed_rpm`` and ``motor_torque_Nm`` (N,) (``SizingResult.series[j]``).
    selection : JointSelection
        The joint's selected pair (its checks give the envelope).
    live : bool
        A live panel's drawing: the legend only names the lines (no "RMS 0.039 N·m"), so it
        stays the same from one sizing to the next, and it is the figure's, not the axes', so
        an axes redrawn alone (its limits widened) does not redraw it. Otherwise each line's
        value is in the legend, the axes'.

    Returns
    -------
    list of matplotlib artists

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> r = size_arm(s, case_trajectories(s.robot), load_catalog())
    >>> len(plot_operating_points(Figure().subplots(), r.series[1], r.selections[1])) > 3
    True
    """
    if not selection.feasible and not selection.checks:
        ax.text(0.5, 0.5, f"joint {selection.joint}: no feasible pair", ha="center", transform=ax.transAxes)
        return []
    checks = _checks(selection)
    speed = checks["motor_speed"].limit
    artists = plot_cycle_points(ax, series)
    for _, style, label, limit in _envelope(checks):
        artists += ax.plot([0, speed, speed], [limit, limit, 0], **style, label=_valued(label, limit, live))
    artists.append(ax.axhline(selection.motor_rms_torque_Nm, color="k", ls="--", lw=0.8,
                              label=_valued("RMS", selection.motor_rms_torque_Nm, live)))
    ax.set(xlabel="motor speed |n_m| (rpm)", ylabel="motor torque |T_m| (N·m)", title=_motor_title(selection))
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    _legend_below(ax, live)
    return artists


def plot_cycle_points(ax, series):
    """The operating points |T_m| against |n_m| (rpm) of each cycle, one colour per cycle: a line per cycle.

    >>> from matplotlib.figure import Figure
    >>> cycle = {"cycle": "c", "motor_speed_rpm": np.array([-10.0, 20.0]), "motor_torque_Nm": np.array([0.5, -1.0])}
    >>> [line.get_xydata().tolist() for line in plot_cycle_points(Figure().subplots(), [cycle])]
    [[[10.0, 0.5], [20.0, 1.0]]]
    """
    return [ax.plot(np.abs(cycle["motor_speed_rpm"]), np.abs(cycle["motor_torque_Nm"]), "o", ms=2, mew=0,
                    color=CYCLE_COLORS[k % 4], label=plain_text(cycle["cycle"]), alpha=0.6)[0]
            for k, cycle in enumerate(series)]  # points as a line's markers: drawn faster than a scatter's


def _legend_below(ax, live):
    """The axes' legend under its x label, where no line runs under it; ``live``: the figure's, clear of the label.

    Placed a fixed distance below the axes rather than a fraction of their height, so a layout
    engine that makes room for it reaches the same layout from any starting point. A live
    legend is the figure's, a little lower (34 pt, not 28): a redrawn axes wipes its box and
    the 2 px around it, which must not reach the legend.
    """
    from matplotlib.transforms import offset_copy
    owner = ax.figure if live else ax
    owner.legend(*ax.get_legend_handles_labels(), fontsize=7, loc="upper center", ncol=2, bbox_to_anchor=(0.5, 0),
                 markerscale=3,  # the cycles' points, 2 pt on the axes, legible in the legend
                 bbox_transform=offset_copy(ax.transAxes, ax.figure, y=-34 if live else -28, units="points"))


def _valued(label, value, live):
    """A legend label: with the value in N·m, or (``live``) without."""
    return label if live else f"{label} {value:.3g} N·m"


def gear_title(selection):
    """The gear-load axes' title: the joint and the gear's id (drawn as written)."""
    return plain_text(f"joint {selection.joint}: {selection.gear}")


def _motor_title(selection):
    return plain_text(f"joint {selection.joint}: {selection.motor}\nvia {selection.gear}")


def _envelope(checks):
    """The motor's envelope lines to draw: (key, style, label, limit) where limit and speed limit are finite."""
    speed = checks["motor_speed"].limit
    return [(key, style, label, checks[key].limit)
            for key, style, label in (("motor_peak_torque", dict(color="C3", lw=1.5), "peak torque"),
                                      ("motor_rms_torque", dict(color="k", lw=1.5), "continuous torque"))
            if np.isfinite(checks[key].limit) and np.isfinite(speed)]


def plot_gear_load(ax, series, selection, live=False):
    """|T| at the gear's output over time for each cycle, against the gear's torque limits.

    Solid lines: repeated peak T_R, momentary peak T_M and average-torque limit T_A (catalog);
    dotted: what the cycle needs of them, safety factor included.
    ``live`` as :func:`plot_operating_points`.

    Returns
    -------
    list of matplotlib artists

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> r = size_arm(s, case_trajectories(s.robot), load_catalog())
    >>> len(plot_gear_load(Figure().subplots(), r.series[2], r.selections[2])) >= 5
    True
    """
    if not selection.checks:
        ax.text(0.5, 0.5, f"joint {selection.joint}: no feasible pair", ha="center", transform=ax.transAxes)
        return []
    checks = _checks(selection)
    artists = []
    for k, cycle in enumerate(series):
        artists += ax.plot(cycle["t_s"], np.abs(cycle["gear_torque_Nm"]), color=CYCLE_COLORS[k % 4], lw=1,
                           label=plain_text(cycle["cycle"]))
    for value, label, style in _gear_lines(checks, live):
        artists.append(ax.axhline(value, label=label, **style))
    ax.set(xlabel="t (s)", ylabel="|T| at the gear (N·m)", title=gear_title(selection))
    ax.set_ylim(bottom=0)
    _legend_below(ax, live)
    return artists


def _gear_lines(checks, live=False):
    """The gear's lines, (value N·m, label, style): each finite limit (solid), then what is needed of it (dotted)."""
    lines = []
    for key, color, name in (("gear_repeated_peak", "C3", "T_R"), ("gear_momentary_peak", "C4", "T_M"),
                             ("gear_average_torque", "C2", "T_A")):
        check = checks[key]
        if np.isfinite(check.limit):
            lines.append((check.limit, _valued(name, check.limit, live), dict(color=color, lw=1.2)))
        lines.append((check.required, f"{name} needed" if live else f"needed {check.required:.3g} N·m",
                      dict(color=color, lw=1, ls=":")))
    return lines


def plot_margins(ax, selections, clip=3.0):
    """The margin of every check of every joint's pair as a colour map (red below 0), annotated.

    Returns
    -------
    matplotlib.image.AxesImage

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> image = plot_margins(Figure().subplots(), size_arm(s, case_trajectories(s.robot), load_catalog()).selections)
    >>> image.get_array().shape   # 4 joints x the 15 checks (10 of torque and speed, 5 of the drive)
    (4, 15)
    """
    rows = [sel for sel in selections if sel.checks]
    if not rows:
        raise LedlibError("plot_margins: no joint has a selected pair")
    keys = [c.key for c in rows[0].checks]
    margins = np.array([[c.margin for c in sel.checks] for sel in rows])
    image = ax.imshow(np.clip(margins, -1, clip), cmap="RdYlGn", vmin=-1, vmax=clip, aspect="auto")
    for i, sel in enumerate(rows):
        for k, check in enumerate(sel.checks):
            text = "?" if check.status == "unknown" else f"{check.margin:.2f}" if check.margin < 10 else ">10"
            ax.text(k, i, text, ha="center", va="center", fontsize=7)
    ax.set_xticks(range(len(keys)), [k.replace("_", " ") for k in keys], rotation=35, ha="right", fontsize=8)
    ax.set_yticks(range(len(rows)), [f"joint {sel.joint}" for sel in rows])
    ax.set_title("margin of every check (limit / required − 1)")
    return image


def plot_study_bars(ax, table, value="peak_torque_Nm", ylabel="peak |T| (N·m)"):
    """Grouped bars: one group per joint, one bar per variant of a study table.

    Examples
    --------
    >>> import pandas as pd
    >>> from matplotlib.figure import Figure
    >>> t = pd.DataFrame({"variant": ["a", "a", "b", "b"], "joint": [1, 2, 1, 2], "peak_torque_Nm": [1, 2, 3, 4]})
    >>> len(plot_study_bars(Figure().subplots(), t))
    2
    """
    table = table.dropna(subset=["joint"])
    variants = list(dict.fromkeys(table["variant"]))
    joints = sorted(table["joint"].astype(int).unique())
    width = 0.8 / max(1, len(variants))
    bars = []
    for k, variant in enumerate(variants):
        rows = table[table["variant"] == variant].set_index("joint")
        heights = [float(rows.loc[j, value]) if j in rows.index else np.nan for j in joints]
        bars.append(ax.bar(np.arange(len(joints)) + (k - (len(variants) - 1) / 2) * width, heights, width,
                           label=plain_text(variant)))
    ax.set_xticks(range(len(joints)), [f"joint {j}" for j in joints])
    ax.set(ylabel=ylabel)
    ax.legend(fontsize=8)
    return bars


def plot_sweep_lines(ax, x, values, xlabel, ylabel="peak |T| (N·m)", joints=None):
    """One line per joint of ``values`` (len(x), n) against the swept parameter ``x``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> len(plot_sweep_lines(Figure().subplots(), [0, 1], [[1, 2], [2, 3]], "payload (kg)"))
    2
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 2 or len(values) != len(x):
        raise LedlibError(f"plot_sweep_lines: values of shape {values.shape} for {len(x)} points")
    joints = joints or range(1, values.shape[1] + 1)
    lines = [ax.plot(x, values[:, k], marker="o", ms=3, label=f"joint {j}")[0] for k, j in enumerate(joints)]
    ax.set(xlabel=xlabel, ylabel=ylabel)
    ax.legend(fontsize=8)
    return lines


def plot_sweep_map(ax, x, y, values, xlabel, ylabel, label):
    """A colour map of ``values`` (len(x), len(y)) over a two-parameter grid, with a colour bar.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> fig = Figure()
    >>> mesh = plot_sweep_map(fig.subplots(), [1, 2, 3], [0, 1], np.ones((3, 2)), "x", "y", "z")
    >>> mesh.get_array().shape   # (len(y), len(x)): y runs up the plot
    (2, 3)
    """
    values = np.asarray(values, dtype=float)
    if values.shape != (len(x), len(y)):
        raise LedlibError(f"plot_sweep_map: values of shape {values.shape} for a {len(x)} x {len(y)} grid")
    mesh = ax.pcolormesh(np.asarray(x), np.asarray(y), values.T, shading="nearest", cmap="viridis")
    ax.figure.colorbar(mesh, ax=ax, label=label)
    ax.set(xlabel=xlabel, ylabel=ylabel)
    return mesh


def plot_mass_history(ax, history):
    """The drive mass each joint's drive had in each round of the mass loop (round 1: assumed).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> h = [{"round": 1, "drive_kg": np.array([0.0, 5.0])}, {"round": 2, "drive_kg": np.array([1.0, 1.5])}]
    >>> len(plot_mass_history(Figure().subplots(), h))
    2
    """
    rounds = [h["round"] for h in history]
    masses = np.array([h["drive_kg"] for h in history])
    lines = [ax.plot(rounds, masses[:, k], marker="o", label=f"joint {k + 1}")[0] for k in range(masses.shape[1])]
    ax.set(xlabel="round", ylabel="drive mass the arm carried (kg)", title="the mass loop")
    ax.set_xticks(rounds)
    ax.legend(fontsize=8)
    return lines
