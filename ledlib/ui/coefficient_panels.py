"""Notebook 03's panel: masses, lengths and payload → D, h, C (:func:`coefficients_panel`).
"""

import numpy as np

from ..paper.arm import paper_arm, paper_arm_parameters
from ..viz.matrices import show_matrix, show_vector, update_matrix, update_vector
from .panel import Panel, _figure, _title_at_top, slider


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
    D, h, C = robot.coefficients(q, qd)
    return {"D": D, "h": h, "C": C}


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

    drawn = {}

    def render(result):
        with np.printoptions(precision=4, suppress=True, floatmode="fixed"):
            text = (f"D (kg·m²) =\n{np.round(result['D'], 4) + 0.0}\n"
                    f"h (N·m)   = {np.round(result['h'], 4) + 0.0}\n"
                    f"C (N·m)   = {np.round(result['C'], 4) + 0.0}   (C is gravity in the paper's notation)")
        if drawn:  # the same figure, its colours, bars and numbers updated (faster than a new one)
            update_matrix(drawn["D"], result["D"], limit=drawn["D limit"])
            update_vector(drawn["h"], result["h"])
            update_vector(drawn["C"], result["C"])
        else:
            drawn.update(_figure_coefficients(result))
        return text, [drawn["fig"]]

    return Panel(controls, compute, render, columns=3, title="paper arm: masses, lengths, payload")


def _figure_coefficients(result):
    """The panel's figure of D, h and C, and what is drawn for each (``"fig"``, ``"D"``, ``"h"``, ``"C"``).

    The first result (the panel's defaults) stays as the reference: D's colour scale is fixed
    at its largest entry (``"D limit"``, kg·m²; a darker cell is larger than any default
    entry), and h and C keep its bars as dashed outlines behind the new ones, so a change of
    mass or payload shows as bars growing past their outlines, not as tick labels moving.
    """
    fig, (ax_d, ax_h, ax_c) = _figure(3, 11.0, 3.4)
    limit = float(np.abs(result["D"]).max()) or 1.0
    drawn = {"fig": fig, "D limit": limit,
             "D": show_matrix(ax_d, result["D"], title="D(q)", unit="kg·m²", limit=limit),
             "h": show_vector(ax_h, result["h"], title="h(q, q̇) Coriolis + centrifugal", unit="N·m", color="C1"),
             "C": show_vector(ax_c, result["C"], title="C(q) gravity", unit="N·m", color="C2")}
    for ax, key in ((ax_h, "h"), (ax_c, "C")):
        ax.bar(range(len(result[key])), result[key], fill=False, edgecolor="0.35", linestyle="--", lw=1,
               label="defaults", zorder=3)
        ax.legend(loc="best", fontsize=7, frameon=False)
        ax.set_xlabel("joint")
    for ax in fig.axes:
        _title_at_top(ax)
    return drawn
