"""The panel machinery: sliders and :class:`Panel`, which wires controls to a compute and a plot
function and runs its callback once with the defaults.
"""

import ipywidgets

from ..errors import LedlibError


def slider(description, value, low, high, step, unit=""):
    """A float slider that updates on release (``continuous_update=False``).

    Parameters
    ----------
    description : str
        The name shown beside it, e.g. ``"q2"``; the unit is appended in brackets.
    value, low, high, step : float
        Initial value, range and step, in ``unit``.
    unit : str

    Returns
    -------
    ipywidgets.FloatSlider

    Examples
    --------
    >>> s = slider("m2", 5.0, 0.5, 20.0, 0.5, "kg")
    >>> s.description, s.value, s.continuous_update
    ('m2 (kg)', 5.0, False)
    """
    if not low <= value <= high:
        raise LedlibError(f"slider {description!r}: value {value} {unit} is outside [{low}, {high}]")
    return ipywidgets.FloatSlider(value=value, min=low, max=high, step=step, continuous_update=False,
                                  description=f"{description} ({unit})" if unit else description,
                                  style={"description_width": "initial"}, readout_format=".3g")


class Panel(ipywidgets.VBox):
    """An ipywidgets box of explicit controls wired to a compute function and a render function.

    Whenever a control's value changes, ``compute(**values)`` runs and its result is kept in
    :attr:`result`; ``render(result)`` turns it into a text and figures, kept in :attr:`text`
    and :attr:`figures` and, inside a Jupyter kernel, shown in :attr:`output`. The callback
    runs once with the defaults when the panel is built. The panel *is* the widget: end a
    notebook cell with it to display it.

    Parameters
    ----------
    controls : dict of str to ipywidgets.ValueWidget
        Keyword name of ``compute``'s argument → its control.
    compute : callable
        ``compute(**values) -> result``: pure, no display.
    render : callable
        ``render(result) -> (text, figures)``: a str and a list of
        ``matplotlib.figure.Figure`` drawn with :mod:`ledlib.viz`.
    columns : int
        The controls are laid out in this many columns.
    title : str, optional
        A line of text above the controls.

    Attributes
    ----------
    controls : dict of str to ipywidgets.ValueWidget
    output : ipywidgets.Output
    result : object
        The last ``compute`` result.
    text : str
    figures : list of matplotlib.figure.Figure
        The last rendering.

    Examples
    --------
    >>> panel = Panel({"x": slider("x", 1.0, 0.0, 2.0, 0.1)}, compute=lambda x: 2 * x,
    ...               render=lambda r: (f"2x = {r}", []))
    >>> panel.result, panel.text
    (2.0, '2x = 2.0')
    >>> panel.controls["x"].value = 1.5
    >>> panel.result, panel.text
    (3.0, '2x = 3.0')
    """

    def __init__(self, controls, compute, render, columns=1, title=None):
        items = list(dict(controls).values())
        per_column = -(-len(items) // max(1, columns))
        grid = ipywidgets.HBox([ipywidgets.VBox(items[k:k + per_column]) for k in range(0, len(items), per_column)])
        output = ipywidgets.Output()
        head = [ipywidgets.HTML(f"<b>{title}</b>")] if title else []
        super().__init__([*head, grid, output])
        self.controls = dict(controls)
        self.compute, self.render = compute, render
        self.output = output
        self.result, self.text, self.figures = None, "", []
        for control in items:
            control.observe(self.refresh, names="value")
        self.refresh()

    def values(self):
        """The controls' current values, ``{name: value}`` (in the controls' units).

        >>> Panel({"m": slider("m", 2.0, 0.0, 5.0, 0.5, "kg")}, lambda m: m, lambda r: ("", [])).values()
        {'m': 2.0}
        """
        return {name: control.value for name, control in self.controls.items()}

    def refresh(self, change=None):
        """Recompute, re-render and, in a kernel, redisplay (every control's observer).

        >>> calls = []
        >>> panel = Panel({"x": slider("x", 1.0, 0.0, 2.0, 0.1)}, lambda x: calls.append(x), lambda r: ("", []))
        >>> panel.refresh()
        >>> calls
        [1.0, 1.0]
        """
        self.result = self.compute(**self.values())
        self.text, self.figures = self.render(self.result)
        if _in_kernel():
            from IPython.display import clear_output, display
            with self.output:
                clear_output(wait=True)
                print(self.text)
                for fig in self.figures:
                    display(fig)


def _in_kernel():
    """True inside a Jupyter kernel (a notebook, nbval), False in plain Python and pytest."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython comes with ipywidgets
        return False
    shell = get_ipython()
    return shell is not None and getattr(shell, "kernel", None) is not None


def _figure(ncols, width, height, projection=None):
    from matplotlib.figure import Figure
    fig = Figure(figsize=(width, height), layout="constrained")
    kinds = projection or [None] * ncols
    axes = [fig.add_subplot(1, ncols, k + 1, projection=kinds[k]) for k in range(ncols)]
    return fig, axes
