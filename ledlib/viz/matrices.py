"""Matrices and vectors as annotated heat maps and bars (D, J_i, h, C).
"""

import numpy as np

from ..errors import LedlibError


def _labels(labels, size):
    if labels is None:
        return [str(k) for k in range(1, size + 1)]
    labels = [str(x) for x in labels]
    if len(labels) != size:
        raise LedlibError(f"{len(labels)} labels given for {size} entries")
    return labels


def show_matrix(ax, M, labels=None, fmt="{:.3g}", title=None, unit=None, cmap="RdBu_r", zero_tol=1e-12):
    """Show a matrix as a colour map with its values written in the cells.

    The colour scale is symmetric about zero, so zero entries are white and a sign
    change is a colour change.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    M : array_like, (r, c)
        The matrix, e.g. D(q) (kg·m²) or J_i.
    labels : sequence of str, or (row_labels, col_labels), optional
        Tick labels; by default 1..r and 1..c (joints and links are numbered from 1).
    fmt : str
        Format of the numbers written in the cells.
    title, unit : str, optional
        Axes title; the unit is appended in brackets.
    cmap : str
        A diverging colour map.
    zero_tol : float
        Entries smaller than this fraction of the largest are written as 0 (rounding
        residue such as 1e-17 is not information).

    Returns
    -------
    matplotlib.image.AxesImage

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> image = show_matrix(ax, [[2.0, -1.0], [-1.0, 2.0]], labels=["q1", "q2"], title="D", unit="kg·m²")
    >>> image.get_clim(), [t.get_text() for t in ax.texts]
    ((-2.0, 2.0), ['2', '-1', '-1', '2'])
    """
    M = np.asarray(M, dtype=float)
    if M.ndim != 2:
        raise LedlibError(f"show_matrix: expected a 2-D matrix, got shape {M.shape}")
    if labels is not None and len(labels) == 2 and not isinstance(labels[0], str):
        rows, cols = _labels(labels[0], M.shape[0]), _labels(labels[1], M.shape[1])
    else:
        rows = _labels(labels, M.shape[0])
        cols = rows if M.shape[0] == M.shape[1] else _labels(None, M.shape[1])
    limit = float(np.abs(M).max()) or 1.0
    image = ax.imshow(M, cmap=cmap, vmin=-limit, vmax=limit)
    for (r, c), value in np.ndenumerate(M):
        value = 0.0 if abs(value) <= zero_tol * limit else value  # no "-0", no 1e-17
        ax.text(c, r, fmt.format(value), ha="center", va="center", fontsize=8,
                color="white" if abs(value) > 0.6 * limit else "black")
    ax.set_xticks(range(M.shape[1]), cols)
    ax.set_yticks(range(M.shape[0]), rows)
    if title or unit:
        ax.set_title(f"{title or ''}{f' [{unit}]' if unit else ''}")
    return image


def show_vector(ax, values, labels=None, title=None, unit=None, color="C0", fmt="{:.3g}", zero_tol=1e-12):
    """Bar chart of one value per joint, e.g. h(q, q̇) or C(q), with the values written on it.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    values : array_like, (n,)
    labels : sequence of str, optional
        One per bar; ``"1".."n"`` by default.
    title, unit : str, optional
        Axes title; the unit labels the vertical axis.
    color : str
    fmt : str
        Format of the numbers written on the bars.
    zero_tol : float
        Values smaller than this fraction of the largest are written as 0.

    Returns
    -------
    matplotlib.container.BarContainer

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> bars = show_vector(ax, [0.0, 21.6, 6.1, 0.9], title="C(q)", unit="N·m")
    >>> [round(float(b.get_height()), 1) for b in bars], [t.get_text() for t in ax.texts]
    ([0.0, 21.6, 6.1, 0.9], ['0', '21.6', '6.1', '0.9'])
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 1:
        raise LedlibError(f"show_vector: expected a 1-D array, got shape {values.shape}")
    names = _labels(labels, values.size)
    bars = ax.bar(range(values.size), values, color=color)
    limit = float(np.abs(values).max()) if values.size else 0.0
    for k, value in enumerate(values):
        value = 0.0 if abs(value) <= zero_tol * limit else value
        ax.text(k, value, fmt.format(value), ha="center", va="bottom" if value >= 0 else "top", fontsize=8)
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.set_xticks(range(values.size), names)
    if unit:
        ax.set_ylabel(unit)
    if title:
        ax.set_title(title)
    return bars
