"""Figures of the control study: figures against the speed factor, strategies side by side,
the drives' inertia against the arm's.

Each function takes its Axes and plain numbers (arrays or the tables of
:mod:`ledlib.control.studies`) and returns the artists it drew; joints are labelled from 1.
"""

import numpy as np

from ..errors import LedlibError


def plot_versus_speed(axes, speeds, curves, ylabel, limit=None, thresholds=None, log=True):
    """One panel per joint: each curve against the speed factor, with a limit and where it is crossed.

    Parameters
    ----------
    axes : sequence of matplotlib.axes.Axes
        One per joint.
    speeds : array_like, (M,)
        Speed factors.
    curves : dict of str to array_like (M, n)
        Label → value per speed and joint (column j−1 is joint j), in the unit of ``ylabel``;
        NaN is not drawn.
    ylabel : str
        With the unit.
    limit : float, optional
        A horizontal line: the criterion.
    thresholds : dict of str to array_like (n,), optional
        Label → the speed factor at which that curve crosses the limit, per joint (``inf`` or
        0 where it never does, not drawn).
    log : bool
        Log–log axes.

    Returns
    -------
    list of matplotlib.lines.Line2D
        The curves, joint by joint.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> axes = Figure().subplots(1, 2)
    >>> lines = plot_versus_speed(axes, [1, 2], {"a": [[1, 2], [4, 8]]}, "error (%)", limit=5,
    ...                           thresholds={"a": [1.5, 0]})
    >>> len(lines), axes[0].get_xscale()
    (2, 'log')
    """
    speeds = np.asarray(speeds, dtype=float)
    lines = []
    for k, (label, values) in enumerate(curves.items()):
        values = np.asarray(values, dtype=float)
        if values.ndim != 2 or values.shape[0] != speeds.size or values.shape[1] != len(axes):
            raise LedlibError(f"plot_versus_speed: curve {label!r} has shape {values.shape}, expected "
                              f"({speeds.size}, {len(axes)})")
        for j, ax in enumerate(axes):
            lines += ax.plot(speeds, values[:, j], "o-", ms=3, color=f"C{k}", label=label)
            crossing = (thresholds or {}).get(label)
            if crossing is not None and 0 < crossing[j] < np.inf:
                ax.axvline(crossing[j], color=f"C{k}", ls=":", lw=1)
    for j, ax in enumerate(axes):
        if limit is not None:
            ax.axhline(limit, color="r", lw=1, label="limit")
        if log:
            from matplotlib.ticker import NullFormatter, NullLocator

            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.yaxis.set_minor_formatter(NullFormatter())
            if speeds.size <= 8:   # a few swept speeds: label those, not the decades
                ax.set_xticks(speeds, [f"{s:g}" for s in speeds])
                ax.xaxis.set_minor_locator(NullLocator())
        ax.set_title(f"joint {j + 1}", fontsize=10)
        ax.set_xlabel("speed factor")
        ax.grid(True, which="both", lw=0.3)
    axes[0].set_ylabel(ylabel)
    axes[0].legend(fontsize=7)
    return lines


def plot_strategy_bars(ax, strategies, values, ylabel, log=False):
    """Grouped bars: one group per joint, one bar per strategy.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    strategies : sequence of str
    values : array_like, (len(strategies), n)
        In the unit of ``ylabel``.
    ylabel : str
    log : bool
        Logarithmic value axis (zeros are drawn at the bottom).

    Returns
    -------
    list of matplotlib.container.BarContainer

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> bars = plot_strategy_bars(Figure().add_subplot(), ["pd", "ct"], np.ones((2, 4)), "peak error (mrad)")
    >>> len(bars)
    2
    """
    values = np.asarray(values, dtype=float)
    if values.shape[0] != len(strategies):
        raise LedlibError(f"plot_strategy_bars: {values.shape[0]} rows of values for {len(strategies)} strategies")
    joints = np.arange(1, values.shape[1] + 1)
    width = 0.8 / len(strategies)
    bars = [ax.bar(joints + (k - (len(strategies) - 1) / 2) * width, values[k], width, label=name, color=f"C{k}")
            for k, name in enumerate(strategies)]
    if log:
        ax.set_yscale("log")
    ax.set_xticks(joints, [f"joint {j}" for j in joints])
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))   # beside the bars, never over them
    return bars


def plot_drive_inertia(ax, reflected, diagonal_min, diagonal_max):
    """The drives' N² J_m beside the range of the arm's D_jj along the path, per joint.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    reflected : array_like, (n,)
        N² J_m, kg·m².
    diagonal_min, diagonal_max : array_like, (n,)
        Smallest and largest D_jj on the path, kg·m².

    Returns
    -------
    list
        The two bar containers and the error-bar container.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> artists = plot_drive_inertia(Figure().add_subplot(), [0.3, 1.0], [1.4, 1.6], [2.0, 2.1])
    >>> len(artists), artists[0].get_label()
    (3, 'drive N² J_m')
    """
    reflected, low, high = (np.asarray(x, dtype=float) for x in (reflected, diagonal_min, diagonal_max))
    joints = np.arange(1, reflected.size + 1)
    drive = ax.bar(joints - 0.2, reflected, 0.4, label="drive N² J_m", color="C1")
    arm = ax.bar(joints + 0.2, high, 0.4, label="arm D_jj (largest on the path)", color="C0", alpha=0.7)
    span = ax.errorbar(joints + 0.2, (low + high) / 2, yerr=(high - low) / 2, fmt="none", color="k", capsize=4,
                       label="D_jj range on the path")
    ax.set_yscale("log")
    ax.set_xticks(joints, [f"joint {j}" for j in joints])
    ax.set_ylabel("inertia at the joint (kg·m²)")
    ax.grid(alpha=0.3, axis="y", which="both")
    ax.legend(fontsize=7)
    return [drive, arm, span]
