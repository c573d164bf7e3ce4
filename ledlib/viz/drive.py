"""Figures of a selected drive as an electrical and thermal machine: its torque–speed envelope with
the cycle's operating points, current and voltage against time, the winding temperatures.

Axes in, artists out. The lines come from :mod:`ledlib.sizing` alone: the envelope from
:func:`~ledlib.sizing.envelope.torque_speed_envelope` (the continuous rating as the sizing's check
read it), current and voltage from :func:`~ledlib.sizing.motor_model.electrical_series` (what the
drive checks sum up), the temperatures from the selection. A line the catalog lacks the figures
for is not drawn: the axes say which figures are missing.
"""

import textwrap

import numpy as np
import pandas as pd
from matplotlib.transforms import offset_copy

from ..sizing.drive_checks import ELECTRICAL
from ..sizing.envelope import torque_speed_envelope
from ..sizing.motor_model import electrical_series
from .sizing import CYCLE_COLORS, _checks, _motor_title, plot_cycle_points
from .text import plain_text

RPM_PER_RAD_S = 30.0 / np.pi
#: Catalog figures each envelope line needs (besides k_t).
_NEEDS = {"thermal line": ("R_ohm", "R_th1_K_per_W", "R_th2_K_per_W", "I_0_A"),
          "voltage line": ("R_ohm", "I_0_A", "voltage_V")}


def _missing(record, names):
    return [name for name in ("k_t_Nm_per_A", *names) if not np.isfinite(float(record.get(name, np.nan)))]


def _unknown_text(lines, more=(), why="unknown"):
    """What is not drawn and which catalog figures it lacks, wrapped ('' when all is drawn).

    ``lines``: {what: missing catalog columns}, lines missing the same columns in one sentence;
    ``more``: sentences of their own (a check's "unknown: ..." basis, up to its first ";").
    """
    grouped = {}
    for what, names in lines.items():
        if names:
            grouped.setdefault(tuple(names), []).append(what)
    sentences = [f"{' and '.join(whats)} {why}: no {', '.join(names)} in the catalog" for names, whats in
                 grouped.items()] + [sentence.split(";")[0] for sentence in more]
    return plain_text("\n".join(textwrap.fill(s, 44) for s in sentences))


def _no_pair(ax, selection):
    ax.text(0.5, 0.5, f"joint {selection.joint}: no feasible pair", ha="center", transform=ax.transAxes)
    return []


def plot_torque_speed_envelope(ax, series, selection, drive_rules):
    """|T_m| against |n_m| along each cycle, in the motor's torque–speed envelope.

    Lines: the peak rating; the continuous rating as the sizing's check used it (derated along
    the speed as its definition says, else as printed, flat); the thermal model's continuous
    line ``k_t (I_cont − I_0)``; the supply's voltage line (R at T_max); the speed limit; the
    cycle's RMS torque (dashed). Each drawn only where the catalog has its figures.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    series : sequence of dict
        ``SizingResult.series[j]``: per cycle ``motor_speed_rpm``, ``motor_torque_Nm`` (N,).
    selection : JointSelection
    drive_rules : ledlib.sizing.drive_limits.DriveRules
        T_max, T_amb and the supply (``SizingResult.rules.drive``).

    Returns
    -------
    list of matplotlib artists

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> r = size_arm(s, case_trajectories(s.robot), load_catalog())
    >>> [a.get_label() for a in plot_torque_speed_envelope(Figure().subplots(), r.series[1], r.selections[1],
    ...                                                    r.rules.drive)][2:4]
    ['peak 1.37 N·m', 'continuous 0.413 N·m, as printed']
    """
    if not selection.checks or not selection.motor_record:
        return _no_pair(ax, selection)
    checks = _checks(selection)
    rating = checks["motor_rms_torque"].limit  # the continuous torque the check read (MGDB: k_t (I_cont − I_0))
    motor = pd.Series(dict(selection.motor_record, continuous_torque_Nm=rating))
    line = torque_speed_envelope(motor, drive_rules)
    top_rpm = checks["motor_speed"].limit
    artists = plot_cycle_points(ax, series)
    derated = not checks["motor_continuous_derated"].basis.startswith("fallback")
    speeds = line.speed_rad_s * RPM_PER_RAD_S
    # derated as the check does; else the rating as printed, flat up to the speed limit
    rated = (speeds, line.rated_Nm) if derated else (np.array([0.0, top_rpm]), np.array([rating, rating]))
    drawn = {"peak": (speeds, line.peak_Nm, dict(color="C3", lw=1.5)),
             "continuous rating": (*rated, dict(color="k", lw=1.5)),
             "thermal": (speeds, line.thermal_Nm, dict(color="C8", lw=1.2)),
             f"voltage line {line.supply_V:.3g} V, R at {drive_rules.max_winding_temperature_C:g} °C":
             (speeds, line.voltage_Nm, dict(color="C4", lw=1.2))}
    for name, (x, y, style) in drawn.items():
        if np.isfinite(y).any():
            label = {"peak": f"peak {np.nanmax(y):.3g} N·m",
                     "continuous rating": f"continuous {rating:.3g} N·m, " + ("derated" if derated else "as printed"),
                     "thermal": f"thermal {y[0]:.3g} N·m at {drive_rules.max_winding_temperature_C:g} °C"
                     }.get(name, name)
            artists += ax.plot(x, y, **style, label=label)
    if np.isfinite(top_rpm):
        artists.append(ax.axvline(top_rpm, color="0.5", lw=1, ls="-.", label=f"speed limit {top_rpm:.0f} rpm"))
    artists.append(ax.axhline(selection.motor_rms_torque_Nm, color="k", ls="--", lw=0.8,
                              label=f"RMS {selection.motor_rms_torque_Nm:.3g} N·m"))
    unknown = _unknown_text({what: _missing(selection.motor_record, names) for what, names in _NEEDS.items()},
                            [f"{what} {checks[key].basis}" for key, what in (("motor_peak_torque", "peak"),
                             ("motor_rms_torque", "continuous rating"), ("motor_speed", "speed limit"))
                             if not np.isfinite(checks[key].limit)])
    reach = [np.nanmax(np.abs(c["motor_torque_Nm"])) for c in series] + [
        np.nanmax(y) for y in (line.peak_Nm, rated[1], line.thermal_Nm) if np.isfinite(y).any()]
    ax.set(xlabel="motor speed |n_m| (rpm)", ylabel="motor torque |T_m| (N·m)", title=_motor_title(selection))
    ax.set_xlim(0, 1.05 * max([top_rpm if np.isfinite(top_rpm) else 0.0, speeds.max(initial=0.0),
                               *(np.abs(c["motor_speed_rpm"]).max() for c in series)]) or 1.0)
    ax.set_ylim(0, 1.3 * max(reach) or 1.0)  # the voltage line may run far above: the part that binds shows
    below = offset_copy(ax.transAxes, ax.figure, y=-30, units="points")  # under the x label, whatever the height
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, 0), bbox_transform=below, markerscale=3,
              title=unknown or None, title_fontsize=6.5)
    return artists


def plot_current_voltage(ax_current, ax_voltage, series, selection, drive_rules):
    """|I| and |U| against time along each cycle, with the current limit and the supply voltage.

    ``I = T_m/k_t + I_0 sgn ω``, ``U = R(T_w) I + k_e ω + L dI/dt``
    (:func:`~ledlib.sizing.motor_model.electrical_series`), where the sizing could compute them
    (the catalog gives k_t, R, R_th and I_0); else the axes say which figures are missing.

    Returns
    -------
    list of matplotlib artists

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> r = size_arm(s, case_trajectories(s.robot), load_catalog())
    >>> ax = Figure().subplots(2, 1)
    >>> [a.get_label() for a in plot_current_voltage(*ax, r.series[1], r.selections[1], r.rules.drive)]
    ['current limit 14.8 A', 'supply 48 V']
    """
    if not selection.checks or not selection.motor_record:
        return _no_pair(ax_current, selection) + _no_pair(ax_voltage, selection)
    artists = []
    missing = _missing(selection.motor_record, ELECTRICAL[1:])
    if np.isfinite(selection.peak_current_A):  # the sizing ran the motor model
        motor = pd.DataFrame([selection.motor_record])
        for k, cycle in enumerate(series):
            current, voltage, *_ = electrical_series(cycle["motor_torque_Nm"][:, None],
                                                     cycle["motor_speed_rpm"][:, None] / RPM_PER_RAD_S, cycle["t_s"],
                                                     motor, drive_rules.max_winding_temperature_C,
                                                     drive_rules.ambient_temperature_C)
            for ax, values in ((ax_current, current), (ax_voltage, voltage)):
                artists += ax.plot(cycle["t_s"], np.abs(values[:, 0]), color=CYCLE_COLORS[k % 4], lw=1,
                                   label=plain_text(cycle["cycle"]))
    limit, supply = selection.current_limit_A, selection.supply_voltage_V
    for ax, value, label in ((ax_current, limit, f"current limit {limit:.3g} A"),
                             (ax_voltage, supply, f"supply {supply:.3g} V")):
        if np.isfinite(value):
            artists.append(ax.axhline(value, color="C3", lw=1.2, label=label))
        drawn = [np.nanmax(a.get_ydata()) for a in artists if a.axes is ax and len(a.get_ydata())]
        ax.set_ylim(0, 1.4 * max([*drawn, value if np.isfinite(value) else 0.0]) or 1.0)  # room for the legend
        ax.legend(fontsize=6.5, loc="upper center", ncol=3, handlelength=1.2, columnspacing=0.8)
        ax.set_xlim(0, max(c["t_s"][-1] for c in series))
        if missing:
            ax.text(0.5, 0.5, _unknown_text({"current" if ax is ax_current else "voltage": missing},
                                            why="not computed (the motor model needs k_t, R, R_th1, R_th2, I_0)"),
                    transform=ax.transAxes, ha="center", va="center", fontsize=7, color="0.25").set_in_layout(False)
    ax_current.set(ylabel="motor current |I| (A)", title=plain_text(f"joint {selection.joint}: {selection.motor}"))
    ax_voltage.set(xlabel="t (s)", ylabel="terminal voltage |U| (V)")
    return artists


def plot_winding_temperatures(ax, selections, drive_rules):
    """Per joint the steady winding temperature of the cycle's RMS current, against T_max and T_amb.

    A joint whose catalog lacks the thermal figures (k_t, R, R_th1, R_th2, I_0) shows "unknown"
    and what is missing, one in thermal runaway "runaway"; none draws a bar.

    Returns
    -------
    matplotlib.container.BarContainer

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> r = size_arm(s, case_trajectories(s.robot), load_catalog())
    >>> ax = Figure().subplots()
    >>> bars = plot_winding_temperatures(ax, r.selections, r.rules.drive)  # frameless motors: no R_th2
    >>> [float(bar.get_height()) for bar in bars], ax.texts[0].get_text().splitlines()[:2]
    ([0.0, 0.0, 0.0, 0.0], ['unknown: no k_t_Nm_per_A,', 'R_ohm, R_th1_K_per_W,'])
    """
    temperatures = np.array([sel.winding_temperature_C for sel in selections], dtype=float)
    joints = np.arange(len(selections))
    bars = ax.bar(joints, np.nan_to_num(temperatures), 0.6, color="C1", label="steady winding temperature")
    top = drive_rules.max_winding_temperature_C
    ax.axhline(top, color="C3", lw=1.2, label=f"T_max {top:g} °C")
    ax.axhline(drive_rules.ambient_temperature_C, color="0.4", lw=1, ls="--",
               label=f"T_amb {drive_rules.ambient_temperature_C:g} °C")
    middle = (drive_rules.ambient_temperature_C + top) / 2  # clear of both lines
    for j, (sel, value) in enumerate(zip(selections, temperatures, strict=True)):
        if np.isfinite(value):
            text, y, va = f"{value:.3g} °C\nI_rms {sel.rms_current_A:.3g} A", value + 0.02 * top, "bottom"
        else:
            text = ("no pair" if not sel.motor_record else "runaway" if np.isfinite(sel.rms_current_A)  # no steady T
                    else textwrap.fill("unknown: no " + ", ".join(_missing(sel.motor_record, ELECTRICAL[1:])), 28))
            y, va = middle, "center"
        ax.text(j, y, plain_text(text), ha="center", va=va, fontsize=7)
    ax.set_xticks(joints, [plain_text(f"joint {sel.joint}\n{sel.motor}") for sel in selections], fontsize=7)
    ax.set(ylabel="winding temperature (°C)", title="steady winding temperature of the cycle's RMS current")
    ax.set_ylim(0, 1.25 * top)
    ax.legend(fontsize=7, loc="upper left", ncol=3)
    return bars
