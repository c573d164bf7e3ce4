"""Notebook 02's panel: link mass and length → J_i (:func:`link_inertia_panel`).
"""

import numpy as np

from ..model.inertia import pseudo_inertia, rod
from ..viz.matrices import show_matrix, update_matrix
from .panel import Panel, _figure, slider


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


def link_inertia_panel(mass=5.0, length=0.40, axis="-x"):
    """Sliders for a rod link's mass and length → its pseudo-inertia J_i (paper eq 33).

    Parameters
    ----------
    mass : float
        Initial m_i, kg, in [0.1, 20].
    length : float
        Initial l_i, m, in [0.05, 1.5].
    axis : str
        Direction of the rod from frame i's origin (see :func:`ledlib.model.inertia.rod`).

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
    limit = inertia_colour_limit(controls["mass"], controls["length"], axis)

    def compute(mass, length):
        return rod_link_inertia(mass, length, axis)

    drawn = {}

    def render(J):
        rows = [" ".join(f"{v:9.4f}" for v in row) for row in np.round(J, 4) + 0.0]
        if drawn:  # the same figure, its colours and numbers updated (faster than a new one)
            update_matrix(drawn["image"], J, limit=limit)
        else:
            drawn["fig"], drawn["image"] = _inertia_figure(J, limit)
        return "J_i (kg·m², kg·m, kg) =\n" + "\n".join(rows), [drawn["fig"]]

    return Panel(controls, compute, render, columns=2, title="rod link: mass and length")


def _inertia_figure(J, limit):
    """The panel's figure of J_i, its colour scale ±limit for every slider position, and its image.

    Its layout is computed once and kept: what changes later (colours, numbers inside the
    cells) cannot change it, and a redraw without the layout pass takes half the time.
    """
    fig, (ax,) = _figure(1, 4.8, 3.6)
    image = show_matrix(ax, J, labels=["x", "y", "z", "1"], fmt="{:.3g}", title="J_i (rod, eq 33)", limit=limit)
    bar = fig.colorbar(image, ax=ax, shrink=0.9)
    bar.set_label("kg·m² (3×3 block), kg·m (row, column 4), kg (corner)", fontsize=8)
    fig.draw_without_rendering()
    fig.set_layout_engine("none")
    return fig, image


def inertia_colour_limit(mass_slider, length_slider, axis="-x"):
    """The largest |J_i| entry over the sliders' whole ranges: the panel's fixed colour scale.

    J_i of a rod is monotone in m and l, so the extreme is at a corner of the slider box; all
    four corners are evaluated.

    Parameters
    ----------
    mass_slider, length_slider : ipywidgets.FloatSlider
        m_i (kg) and l_i (m); their ``min`` and ``max`` are used.
    axis : str
        As in :func:`rod_link_inertia`.

    Returns
    -------
    float
        In the unit of that entry (kg·m², kg·m or kg); the colour scale is ±this.

    Examples
    --------
    >>> inertia_colour_limit(slider("m", 1.0, 0.1, 20.0, 0.1), slider("l", 0.4, 0.05, 1.5, 0.01))
    20.0
    """
    corners = [rod_link_inertia(m, length, axis) for m in (mass_slider.min, mass_slider.max)
               for length in (length_slider.min, length_slider.max)]
    return float(np.abs(corners).max())
