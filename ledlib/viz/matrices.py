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


def show_matrix(ax, M, labels=None, fmt="{:.3g}", title=None, unit=None, cmap="RdBu_r", zero_tol=1e-12, limit=None):
    """Show a matrix as a colour map with its values written in the cells.

    The colour scale is symmetric about zero, so zero entries are white and a sign
    change is a colour change. :func:`update_matrix` shows another matrix of the same shape
    on what it drew.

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
    limit : float, optional
        The colour scale is ±limit (in the unit of M), e.g. fixed over a panel's sliders; the
        largest |entry| by default. A number is written in white where its colour is dark,
        beyond 0.6 · limit.

    Returns
    -------
    matplotlib.image.AxesImage
        The colour map; the numbers are the Axes' texts, one per entry, row by row.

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
    image = ax.imshow(M, cmap=cmap)
    _write_matrix(image, [ax.text(c, r, "", ha="center", va="center", fontsize=8) for (r, c), _ in np.ndenumerate(M)],
                  M, fmt, zero_tol, limit)
    ax.set_xticks(range(M.shape[1]), cols)
    ax.set_yticks(range(M.shape[0]), rows)
    if title or unit:
        ax.set_title(f"{title or ''}{f' [{unit}]' if unit else ''}")
    return image


def update_matrix(image, M, fmt="{:.3g}", zero_tol=1e-12, limit=None):
    """Show a new matrix of the same shape on a :func:`show_matrix` drawing, in place.

    The colours, the colour scale and the numbers change; the Axes, its labels and title stay.

    Parameters
    ----------
    image : matplotlib.image.AxesImage
        What :func:`show_matrix` returned; its Axes' texts are the numbers it wrote.
    M : array_like, (r, c)
        The new matrix, as many rows and columns as the drawn one.
    fmt, zero_tol, limit
        As in :func:`show_matrix`.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> image = show_matrix(ax, [[2.0, -1.0], [-1.0, 2.0]])
    >>> update_matrix(image, [[4.0, 0.5], [0.5, 1.0]], limit=5.0)
    >>> image.get_clim(), [(t.get_text(), t.get_color()) for t in ax.texts][:2]
    ((-5.0, 5.0), [('4', 'white'), ('0.5', 'black')])
    """
    M = np.asarray(M, dtype=float)
    texts = image.axes.texts
    if M.shape != image.get_array().shape or len(texts) != M.size:
        raise LedlibError(f"update_matrix: a matrix of shape {M.shape} for a drawing of shape "
                          f"{image.get_array().shape} with {len(texts)} numbers")
    _write_matrix(image, texts, M, fmt, zero_tol, limit)


def _write_matrix(image, texts, M, fmt, zero_tol, limit):
    scale = float(np.abs(M).max()) or 1.0
    limit = scale if limit is None else float(limit)
    image.set_data(M)
    image.set_clim(-limit, limit)
    for text, value in zip(texts, M.flat, strict=True):
        value = 0.0 if abs(value) <= zero_tol * scale else value  # no "-0", no 1e-17
        text.set_text(fmt.format(value))
        text.set_color("white" if abs(value) > 0.6 * limit else "black")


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
        The bars; the numbers are the Axes' texts, one per bar. :func:`update_vector` shows
        other values on them.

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
    _write_vector(bars, [ax.text(k, 0.0, "", ha="center", fontsize=8) for k in range(values.size)], values, fmt,
                  zero_tol)
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.set_xticks(range(values.size), names)
    if unit:
        ax.set_ylabel(unit)
    if title:
        ax.set_title(title)
    return bars


def update_vector(bars, values, fmt="{:.3g}", zero_tol=1e-12):
    """Show new values on a :func:`show_vector` drawing, in place: bar heights, numbers, y limits.

    The vertical axis autoscales to the new bars (unless its limits were set by hand), as a
    new drawing would.

    Parameters
    ----------
    bars : matplotlib.container.BarContainer
        What :func:`show_vector` returned; its Axes' texts are the numbers it wrote.
    values : array_like, (n,)
        As many values as bars.
    fmt, zero_tol
        As in :func:`show_vector`.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> bars = show_vector(ax, [0.0, 21.6, 6.1, 0.9])
    >>> update_vector(bars, [0.0, -3.5, 6.1, 0.9])
    >>> float(bars[1].get_height()), ax.texts[1].get_text(), ax.texts[1].get_va()
    (-3.5, '-3.5', 'top')
    """
    values = np.asarray(values, dtype=float)
    if values.shape != (len(bars),):
        raise LedlibError(f"update_vector: {values.size} values for a drawing of {len(bars)} bars")
    if not values.size:
        return
    ax = bars.patches[0].axes
    if len(ax.texts) != len(bars):
        raise LedlibError(f"update_vector: {len(ax.texts)} numbers on the Axes of {len(bars)} bars")
    _write_vector(bars, ax.texts, values, fmt, zero_tol)
    ax.relim()
    ax.autoscale_view()


def _write_vector(bars, texts, values, fmt, zero_tol):
    limit = float(np.abs(values).max()) if values.size else 0.0
    for bar, text, value in zip(bars, texts, values, strict=True):
        bar.set_height(value)
        value = 0.0 if abs(value) <= zero_tol * limit else value
        text.set_y(value)
        text.set_text(fmt.format(value))
        text.set_verticalalignment("bottom" if value >= 0 else "top")
