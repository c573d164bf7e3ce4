"""Interactive panels for the notebooks, each in three parts (STYLE.md point 7).

* **compute** — pure functions of plain numbers returning numpy arrays
  (:func:`arm_pose`, :func:`rod_link_inertia`, :func:`arm_coefficients`), unit-tested;
* **plot** — the :mod:`ledlib.plots` functions, drawing given arrays on given Axes;
* **panel** — :func:`joint_angles_panel`, :func:`link_inertia_panel`,
  :func:`coefficients_panel`: explicit ipywidgets sliders (``continuous_update=False``:
  the figure is redrawn when a slider is released) wired to compute + plot by a
  :class:`Panel`, which runs its callback once with the defaults when it is built, so a
  headless run (nbval, the tests) exercises it.

Angles on sliders are in degrees, everything else in SI units.
"""

import ipywidgets
import numpy as np

from . import plots
from .errors import LedlibError
from .inertia import pseudo_inertia, rod
from .paper import paper_arm, paper_arm_parameters


# -- compute -------------------------------------------------------------------------------
def arm_pose(q_deg, robot=None):
    """Frames and tool position of a robot for joint angles given in degrees.

    Parameters
    ----------
    q_deg : array_like, (n,)
        Joint angles, degrees (revolute joints; a prismatic joint's value is taken in m).
    robot : Manipulator, optional
        The paper's arm (:func:`ledlib.paper_arm`) by default.

    Returns
    -------
    frames : numpy.ndarray, (L + 1, 4, 4)
        T_0^i, i = 0..L; index 0 is the base frame.
    tool : numpy.ndarray, (3,)
        Origin of the last frame in base coordinates, m.

    Examples
    --------
    >>> frames, tool = arm_pose([0, 90, 0, 0])   # arm straight up
    >>> frames.shape, np.round(tool, 3).tolist()
    ((5, 4, 4), [0.0, 0.0, 1.3])
    """
    robot = paper_arm() if robot is None else robot
    q = np.asarray(q_deg, dtype=float).copy()
    revolute = np.array([link.joint == "revolute" for link in robot.links if link.moves])
    if q.shape != revolute.shape:
        raise LedlibError(f"arm_pose: q_deg has shape {q.shape}: expected ({robot.n},)")
    q[revolute] = np.radians(q[revolute])
    frames = robot.fkine(q)
    return frames, frames[-1, :3, 3].copy()


def rod_link_inertia(mass, length, axis="-x"):
    """J_i (4, 4) of a uniform slender rod link, paper eq 33 (with J(4,1) = −½ m l).

    Parameters
    ----------
    mass : float
        Link mass m_i, kg.
    length : float
        Link length l_i, m.
    axis : {"-x", "+x", "-y", "+y", "-z", "+z"}
        Direction of the rod from frame i's origin; ``"-x"`` for a DH link whose frame sits at
        its distal end.

    Returns
    -------
    numpy.ndarray, (4, 4)
        kg·m² (3×3 block), kg·m (last row and column), kg (corner).

    Examples
    --------
    >>> rod_link_inertia(3.0, 1.0)[[0, 0, 3, 3], [0, 3, 0, 3]].tolist()
    [1.0, -1.5, -1.5, 3.0]
    """
    return pseudo_inertia(mass, *rod(mass, length, axis))


def arm_coefficients(q, qd, masses=None, lengths=None, payload=0.0):
    """D(q), h(q, q̇) and C(q) of the paper's arm (eq 4: T = D q̈ + h + C; C is gravity).

    Parameters
    ----------
    q : array_like, (4,)
        Joint angles, rad.
    qd : array_like, (4,)
        Joint rates, rad/s.
    masses : sequence of 4, optional
        m_1..m_4, kg; the values of ``data/robots/paper_arm.toml`` by default.
    lengths : sequence of 4, optional
        l_1..l_4, m; the values of the same file by default.
    payload : float
        Point mass at the tool point, kg.

    Returns
    -------
    dict
        ``"D"`` (4, 4) kg·m², ``"h"`` (4,) N·m, ``"C"`` (4,) N·m.

    Examples
    --------
    >>> c = arm_coefficients([0, 0, 0, 0], [0, 0, 0, 0], masses=(0, 1, 0, 0), lengths=(0.5, 1, 1, 1))
    >>> (np.round(c["C"], 3) + 0.0).tolist(), round(float(c["D"][1, 1]), 4)   # m g l/2, m l²/3
    ([0.0, 4.905, 0.0, 0.0], 0.3333)
    """
    robot = paper_arm(masses=masses, lengths=lengths, payload=payload)
    return {"D": robot.inertia_matrix(q), "h": robot.velocity_terms(q, qd), "C": robot.gravity_terms(q)}


# -- panel ----------------------------------------------------------------------------------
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
        ``matplotlib.figure.Figure`` drawn with :mod:`ledlib.plots`.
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


def joint_angles_panel(robot=None, q_deg=(0.0, 30.0, -60.0, 30.0), views=("side", "top")):
    """Sliders q1..qn in degrees → the arm redrawn and the tool position printed.

    Parameters
    ----------
    robot : Manipulator, optional
        Revolute joints only; the paper's arm by default.
    q_deg : sequence of n floats
        Initial angles, degrees, each within ±180.
    views : sequence of {"side", "top", "3d"}
        One drawing per view (:func:`ledlib.plots.draw_arm`).

    Returns
    -------
    Panel
        The widget; ``panel.result`` is ``(frames, tool)``
        from :func:`arm_pose`.

    Examples
    --------
    >>> panel = joint_angles_panel(q_deg=(0, 90, 0, 0))   # arm straight up
    >>> sorted(panel.controls), panel.text
    (['q1', 'q2', 'q3', 'q4'], 'tool at x = 0.000 m, y = 0.000 m, z = 1.300 m')
    >>> panel.controls["q2"].value = 0.0                 # what moving the slider does
    >>> panel.text
    'tool at x = 0.900 m, y = 0.000 m, z = 0.400 m'
    """
    robot = paper_arm() if robot is None else robot
    if any(link.joint == "prismatic" for link in robot.links):
        raise LedlibError("joint_angles_panel: angle sliders need a robot with revolute joints only")
    if len(q_deg) != robot.n:
        raise LedlibError(f"joint_angles_panel: {len(q_deg)} angles given for {robot.n} joints")
    names = [f"q{j}" for j in robot.joint_numbers]
    controls = {name: slider(name, float(v), -180.0, 180.0, 1.0, "°") for name, v in zip(names, q_deg, strict=True)}

    def compute(**values):
        return arm_pose([values[name] for name in names], robot)

    def render(result):
        frames, tool = result
        x, y, z = (0.0 if abs(v) < 5e-4 else v for v in tool)
        fig, axes = _figure(len(views), 4.2 * len(views), 3.8, [("3d" if v == "3d" else None) for v in views])
        for ax, view in zip(axes, views, strict=True):
            plots.draw_arm(ax, frames, view=view)
        return f"tool at x = {x:.3f} m, y = {y:.3f} m, z = {z:.3f} m", [fig]

    return Panel(controls, compute, render, columns=min(2, len(names)), title="joint angles")


def link_inertia_panel(mass=5.0, length=0.40, axis="-x"):
    """Sliders for a rod link's mass and length → its pseudo-inertia J_i (paper eq 33).

    Parameters
    ----------
    mass : float
        Initial m_i, kg, in [0.1, 20].
    length : float
        Initial l_i, m, in [0.05, 1.5].
    axis : str
        Direction of the rod from frame i's origin (see :func:`ledlib.inertia.rod`).

    Returns
    -------
    Panel
        ``panel.result`` is J_i (4, 4) from :func:`rod_link_inertia`.

    Examples
    --------
    >>> panel = link_inertia_panel(mass=3.0, length=1.0)
    >>> print(panel.text)
    J_i (kg·m², kg·m, kg) =
       1.0000    0.0000    0.0000   -1.5000
       0.0000    0.0000    0.0000    0.0000
       0.0000    0.0000    0.0000    0.0000
      -1.5000    0.0000    0.0000    3.0000
    """
    controls = {"mass": slider("m_i", mass, 0.1, 20.0, 0.1, "kg"),
                "length": slider("l_i", length, 0.05, 1.5, 0.01, "m")}

    def compute(mass, length):
        return rod_link_inertia(mass, length, axis)

    def render(J):
        rows = [" ".join(f"{v:9.4f}" for v in row) for row in np.round(J, 4) + 0.0]
        fig, (ax,) = _figure(1, 4.2, 3.6)
        plots.show_matrix(ax, J, labels=["x", "y", "z", "1"], fmt="{:.3g}", title="J_i (rod, eq 33)")
        return "J_i (kg·m², kg·m, kg) =\n" + "\n".join(rows), [fig]

    return Panel(controls, compute, render, columns=2, title="rod link: mass and length")


def coefficients_panel(q, qd, masses=None, lengths=None, payload=0.0):
    """Sliders for the paper's arm (link masses and lengths, payload) → D, h and C at (q, q̇).

    Parameters
    ----------
    q, qd : array_like, (4,)
        The configuration, rad, and joint rates, rad/s, held fixed.
    masses, lengths : sequence of 4, optional
        Initial m_1..m_4 (kg, in [0, 20]) and l_1..l_4 (m, in [0.05, 1.5]); the values of
        ``data/robots/paper_arm.toml`` by default.
    payload : float
        Initial payload at the tool point, kg, in [0, 10].

    Returns
    -------
    Panel
        ``panel.result`` is the dict of :func:`arm_coefficients`.

    Examples
    --------
    >>> panel = coefficients_panel([0, 0, 0, 0], [0, 0, 0, 0])
    >>> abs(float(panel.result["C"][0]))   # joint 1 is vertical: no gravity torque
    0.0
    >>> panel.controls["payload"].value = 2.0
    >>> round(float(panel.result["C"][1]), 2)   # joint 2 gravity torque with 2 kg at the tool, N·m
    56.53
    """
    q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
    defaults = paper_arm()
    masses = [link.mass for link in defaults.links] if masses is None else list(masses)
    lengths = paper_arm_parameters(defaults)[1] if lengths is None else list(lengths)
    controls = {f"m{j}": slider(f"m{j}", float(v), 0.0, 20.0, 0.1, "kg") for j, v in enumerate(masses, start=1)}
    controls |= {f"l{j}": slider(f"l{j}", float(v), 0.05, 1.5, 0.01, "m") for j, v in enumerate(lengths, start=1)}
    controls["payload"] = slider("payload", float(payload), 0.0, 10.0, 0.1, "kg")

    def compute(payload, **values):
        return arm_coefficients(q, qd, masses=[values[f"m{j}"] for j in range(1, 5)],
                                lengths=[values[f"l{j}"] for j in range(1, 5)], payload=payload)

    def render(result):
        with np.printoptions(precision=4, suppress=True, floatmode="fixed"):
            text = (f"D (kg·m²) =\n{np.round(result['D'], 4) + 0.0}\n"
                    f"h (N·m)   = {np.round(result['h'], 4) + 0.0}\n"
                    f"C (N·m)   = {np.round(result['C'], 4) + 0.0}   (C is gravity in the paper's notation)")
        return text, [_figure_coefficients(result)]

    return Panel(controls, compute, render, columns=3, title="paper arm: masses, lengths, payload")



def _figure_coefficients(result):
    fig, (ax_d, ax_h, ax_c) = _figure(3, 11.0, 3.4)
    plots.show_matrix(ax_d, result["D"], title="D(q)", unit="kg·m²")
    plots.show_vector(ax_h, result["h"], title="h(q, q̇) Coriolis + centrifugal", unit="N·m", color="C1")
    plots.show_vector(ax_c, result["C"], title="C(q) gravity", unit="N·m", color="C2")
    ax_h.set_xlabel("joint")
    ax_c.set_xlabel("joint")
    return fig
