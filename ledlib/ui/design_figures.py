"""The design command's report figures (:mod:`ledlib.viz.design` draws them), and the command run with them.

:mod:`ledlib.cli` imports :func:`run_command` at start: matplotlib is imported only when a report is drawn.
"""


def design_figures(drawing, front=None):
    """The report's figures: the design to scale, and the mass – deflection front when given (its rows, as
    :func:`ledlib.design.fronts.front_rows` gives them; the design's ``drawing["moving_mass_kg"]`` marked on it);
    list of (caption, Figure).

    >>> drawing = {"lengths_m": [0.4, 0.4, 0.35, 0.15], "outer_m": [0.04] * 4, "labels": ["steel"] * 4,
    ...            "placements": ["joint", "joint", "base", "base"], "moving_mass_kg": 7.1}
    >>> front = [{"point": 1, "moving_mass_kg": 7.1, "tool_deflection_m": 0.0026},
    ...          {"point": 2, "moving_mass_kg": 7.3, "tool_deflection_m": 0.0022}]   # the front CSV's rows
    >>> figures = design_figures(drawing, front)
    >>> [caption[:22] for caption, _ in figures], figures[1][1].axes[0].lines[0].get_ydata().round(3).tolist()
    (['The chosen design to s', 'The Pareto front'], [2.6, 2.2])
    """
    from matplotlib.figure import Figure

    from ..viz.design import plot_design, plot_front

    fig = Figure(figsize=(9, 5.2), layout="constrained")
    plot_design(fig.subplots(), drawing)
    out = [("The chosen design to scale: tubes' outer size and length; drives at their joint or on the base", fig)]
    if front:
        figure = Figure(figsize=(6, 4), layout="constrained")
        plot_front(figure.subplots(), [p["moving_mass_kg"] for p in front],
                   [1000 * p["tool_deflection_m"] for p in front], "tool deflection, mm", drawing.get("moving_mass_kg"))
        out.append(("The Pareto front", figure))
    return out


def run_command(args):
    """``python -m ledlib design`` (:func:`ledlib.design.command.run`) with the report's figures drawn here
    (drawing sits above the design layer; matplotlib is imported only when a report is drawn).

    >>> import argparse
    >>> from ledlib.design.command import add_arguments
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> run_command(parser.parse_args(["--task", "a.toml", "--trajectory", "b.csv"]))
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --task and --trajectory: give the duty cycle one way, not both
    """
    from ..design.command import run

    return run(args, figures=design_figures)
