"""Time series of joint quantities, clearance and costs: one panel per joint, shaded locked spans.
"""

import numpy as np

from ..errors import LedlibError

PART_STYLES = {"total T": dict(color="k", lw=1.8), "inertial D q̈": dict(color="C0", ls="--"),
               "velocity h": dict(color="C1", ls=":"), "gravity C": dict(color="C2", ls="-.")}


def _check_series(t, values, name):
    t = np.asarray(t, dtype=float)
    values = np.asarray(values, dtype=float)
    if values.ndim == 1:
        values = values[:, None]
    if values.shape[0] != t.shape[0]:
        raise LedlibError(f"{name}: {values.shape[0]} rows for {t.shape[0]} sample times")
    return t, values


def shade_spans(ax, spans, label="joint 2 locked", color="0.85"):
    """Grey bands over time spans (e.g. while joint 2 is locked).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    spans : sequence of (float, float)
        Start and end, s.
    label : str
        Legend label of the first band.

    Returns
    -------
    list of matplotlib.patches.Polygon

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> len(shade_spans(Figure().subplots(), [(1.0, 2.0)]))
    1
    """
    return [ax.axvspan(a, b, color=color, alpha=0.6, lw=0, label=label if k == 0 else None)
            for k, (a, b) in enumerate(spans)]


def mark_points(ax, times, names):
    """Vertical dotted lines at the via points, labelled with the point names on top.

    >>> from matplotlib.figure import Figure
    >>> len(mark_points(Figure().subplots(), [0.0, 1.0], ["7", "9"]))
    2
    """
    lines = []
    for time, name in zip(times, names, strict=True):
        lines.append(ax.axvline(time, color="0.6", lw=0.6, ls=":"))
        ax.annotate(name, (time, 1.0), xycoords=("data", "axes fraction"), xytext=(0, 2), textcoords="offset points",
                    ha="center", va="bottom", fontsize=8)   # 2 pt above the axes: clear of what is drawn in them
    return lines


def plot_clearance(ax, t, clearances, spans=(), via=None):
    """Clearance to the obstacle over time, one line per route; zero is contact.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    t : dict of str to array_like (N,), or array_like (N,)
        Sample times, s, per label (or one array shared by all).
    clearances : dict of str to array_like (N,)
        Label → clearance, m (plotted in mm).
    spans : sequence of (float, float)
        Shaded time spans (joint 2 locked), s.
    via : tuple of (times, names), optional
        Via-point markers.

    Returns
    -------
    list of matplotlib.lines.Line2D

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> lines = plot_clearance(Figure().subplots(), [0, 1, 2], {"direct": [0.1, -0.02, 0.1]})
    >>> lines[0].get_ydata().tolist()
    [100.0, -20.0, 100.0]
    """
    lines = []
    shade_spans(ax, spans)
    for k, (label, c) in enumerate(clearances.items()):
        times = t[label] if isinstance(t, dict) else t
        times, c = _check_series(times, c, "plot_clearance")
        lines += ax.plot(times, 1000 * c[:, 0], color=f"C{k}", label=label)
    ax.axhline(0, color="r", lw=1, label="contact")
    if via is not None:
        mark_points(ax, *via)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("clearance (mm)")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    return lines


def plot_joint_series(axes, t, series, ylabel, spans=(), via=None, joints=None, titles=None):
    """One panel per joint; each panel may hold several labelled series (e.g. T and its parts).

    Parameters
    ----------
    axes : sequence of matplotlib.axes.Axes
        One per joint in ``joints``.
    t : array_like, (N,)
        s.
    series : dict of str to array_like (N, n)
        Label → values per joint (column j−1 is joint j), in the unit of ``ylabel``. A label
        in :data:`PART_STYLES` gets its style.
    ylabel : str
        With the unit, e.g. ``"torque (N·m)"``.
    spans : sequence of (float, float)
        Shaded time spans, s.
    via : tuple of (times, names), optional
        Via-point markers.
    joints : sequence of int, optional
        Which joints (numbered from 1) to draw; all n columns by default.
    titles : sequence of str, optional
        Panel titles; ``"joint j"`` by default.

    Returns
    -------
    dict of (str, int) to matplotlib.lines.Line2D
        (label, joint) → line.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> axes = Figure().subplots(1, 4)
    >>> lines = plot_joint_series(axes, [0, 1], {"total T": np.ones((2, 4))}, "torque (N·m)")
    >>> sorted(lines)[:2]
    [('total T', 1), ('total T', 2)]
    """
    if joints is None:
        first = next(iter(series.values()), np.zeros((0, len(axes))))
        joints = range(1, np.shape(first)[-1] + 1)
    if len(axes) != len(joints):
        raise LedlibError(f"plot_joint_series: {len(axes)} axes for {len(joints)} joints")
    lines = {}
    for ax, joint, k in zip(axes, joints, range(len(joints)), strict=True):
        shade_spans(ax, spans)
        for n, (label, values) in enumerate(series.items()):
            times, values = _check_series(t, values, "plot_joint_series")
            style = PART_STYLES.get(label, dict(color=f"C{n}"))
            lines[(label, joint)] = ax.plot(times, values[:, joint - 1], label=label, **style)[0]
        if via is not None:
            mark_points(ax, *via)
        ax.set_title(titles[k] if titles else f"joint {joint}", fontsize=10, pad=14)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    return lines


def _flat_axis(ax, values):
    """No offset notation ("1e−14+1.125e−2") on the y axis, and a constant series drawn flat mid-axis."""
    ax.ticklabel_format(axis="y", useOffset=False)
    values = np.asarray(values, dtype=float)
    if values.size and np.ptp(values) <= 1e-9 * max(float(np.abs(values).max()), 1e-300):
        middle = float(values.mean())
        half = 0.05 * abs(middle) or 1.0
        ax.set_ylim(middle - half, middle + half)


def plot_pairs(axes, t, values, pairs, ylabel, spans=(), via=None, symbol="$D_{{{i}{j}}}$"):
    r"""One panel per (i, j) pair of an (N, n, n) array: D_ij, or D_ij q̈_j, over time.

    Parameters
    ----------
    axes : sequence of matplotlib.axes.Axes
        One per pair.
    t : array_like, (N,)
        s.
    values : array_like, (N, n, n)
        E.g. ``D`` (kg·m²) or ``D * qdd[:, None, :]`` (N·m).
    pairs : sequence of (int, int)
        Row and column, numbered from 1.
    ylabel : str
    symbol : str
        Panel title as a mathtext template of ``i`` and ``j``, e.g. ``"$D_{{{i}{j}}}$"`` (the
        default) or ``r"$D_{{{i}{j}}}\,\ddot q_{{{j}}}$"``; a plain name (``"M"``) is written
        ``$M_{ij}$``.

    Returns
    -------
    list of matplotlib.lines.Line2D

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> axes = Figure().subplots(1, 2)
    >>> lines = plot_pairs(axes, [0, 1], np.ones((2, 4, 4)), [(1, 1), (2, 4)], "kg·m²")
    >>> axes[1].get_title()
    '$D_{24}$'
    >>> coupling = r"$D_{{{i}{j}}}\,\ddot q_{{{j}}}$"
    >>> _ = plot_pairs(axes, [0, 1], np.ones((2, 4, 4)), [(1, 1), (2, 3)], "N·m", symbol=coupling)
    >>> print(axes[1].get_title())
    $D_{23}\,\ddot q_{3}$
    """
    template = symbol if "{" in symbol else f"${symbol}_{{{{{{i}}{{j}}}}}}$"
    values = np.asarray(values, dtype=float)
    if len(axes) != len(pairs):
        raise LedlibError(f"plot_pairs: {len(axes)} axes for {len(pairs)} pairs")
    lines = []
    for ax, (i, j) in zip(axes, pairs, strict=True):
        shade_spans(ax, spans)
        series = values[:, i - 1, j - 1]
        lines += ax.plot(t, series, color="C4")
        _flat_axis(ax, series)
        if via is not None:
            mark_points(ax, *via)
        ax.set_title(template.format(i=i, j=j), fontsize=11, pad=14)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    return lines


def plot_comparison(axes, names, metrics):
    """Grouped bars per joint: one bar per case, one panel per metric.

    Parameters
    ----------
    axes : sequence of matplotlib.axes.Axes
        One per metric.
    names : sequence of str
        Case labels.
    metrics : dict of str to array_like (len(names), n)
        Metric title (with unit) → values per case and joint (column j−1 is joint j).

    Returns
    -------
    list of matplotlib.container.BarContainer

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> axes = Figure().subplots(1, 1, squeeze=False)[0]
    >>> bars = plot_comparison(axes, ["I", "II"], {"peak |T| (N·m)": np.ones((2, 4))})
    >>> len(bars)
    2
    """
    if len(axes) != len(metrics):
        raise LedlibError(f"plot_comparison: {len(axes)} axes for {len(metrics)} metrics")
    bars = []
    width = 0.8 / len(names)
    for ax, (title, values) in zip(axes, metrics.items(), strict=True):
        values = np.asarray(values, dtype=float)
        joints = np.arange(1, values.shape[-1] + 1)
        for k, name in enumerate(names):
            bars.append(ax.bar(joints + (k - (len(names) - 1) / 2) * width, values[k], width, label=name))
        ax.set_xticks(joints, [f"joint {j}" for j in joints])
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3, axis="y")
    axes[0].legend(fontsize=8)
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
