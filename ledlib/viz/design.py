"""A designed arm drawn to scale, and a Pareto front: the design command's report figures
(:mod:`ledlib.ui.design_figures` makes the Figures).

:func:`plot_design` draws the side view: link 1 the column on the base, the pitch chain (links
2..n) stretched out level from its top, each tube a rectangle of its length and outer size to
scale (equal axes); a drive at its joint is a filled square there, one moved to the base a square
on the base with its belt drawn dashed to the joint. :func:`plot_front` draws a front's points.
"""

from matplotlib.patches import Rectangle

from .text import plain_text

DRIVE_M = 0.05   # the side of a drive's mark, m (a mark, not the drive's size)


def plot_design(ax, drawing):
    """Draw ``drawing`` (:func:`ledlib.design.report.design_drawing`'s dict) on ``ax``; returns the artists.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> fig = Figure()
    >>> drawing = {"lengths_m": [0.2, 0.4, 0.35, 0.1], "outer_m": [0.08, 0.06, 0.05, 0.04],
    ...            "labels": ["steel, box 80 x 80 x 4 mm"] * 4, "placements": ["joint", "joint", "base", "base"]}
    >>> artists = plot_design(fig.subplots(), drawing)
    >>> len([a for a in artists if isinstance(a, Rectangle)])   # 4 tubes, 4 drives
    8
    """
    lengths, outer = drawing["lengths_m"], drawing["outer_m"]
    artists = [ax.add_patch(Rectangle((-outer[0] / 2, 0.0), outer[0], lengths[0], facecolor="#b8c8d8",
                                      edgecolor="k", label="tube (outer size, length to scale)"))]
    joints, x = [(0.0, 0.0), (0.0, lengths[0])], 0.0
    for length, size in zip(lengths[1:], outer[1:], strict=True):
        artists.append(ax.add_patch(Rectangle((x, lengths[0] - size / 2), length, size, facecolor="#b8c8d8",
                                              edgecolor="k")))
        x += length
        joints.append((x, lengths[0]))
    for k, (jx, jy) in enumerate(joints[1:]):   # each tube named beside it, described under the axes
        middle = (0.0, lengths[0] / 2) if k == 0 else ((joints[k][0] + jx) / 2, jy + outer[k] / 2)
        artists.append(ax.annotate(f"link {k + 1}", middle, xytext=(8, 0) if k == 0 else (0, 3),
                                   textcoords="offset points", ha="left" if k == 0 else "center",
                                   va="center" if k == 0 else "bottom", fontsize=7))
    described = [f"link {k + 1}: {label}, {length:g} m" for k, (label, length) in enumerate(zip(
        drawing["labels"], lengths, strict=True))]
    artists.append(ax.text(0.0, -0.16, plain_text("\n".join(described)), transform=ax.transAxes, va="top",
                           fontsize=7))
    base_x = -outer[0] / 2 - DRIVE_M
    for j, place in enumerate(drawing["placements"]):
        jx, jy = joints[j]
        at = (jx, jy) if place == "joint" else (base_x - 1.2 * DRIVE_M * j, DRIVE_M / 2)
        artists.append(ax.add_patch(Rectangle((at[0] - DRIVE_M / 2, at[1] - DRIVE_M / 2), DRIVE_M, DRIVE_M,
                                              facecolor="#d95f02" if place == "joint" else "#1b9e77", alpha=0.85,
                                              label="drive at its joint" if place == "joint" else
                                              "drive on the base (belt)")))
        if place == "base":
            artists += ax.plot([at[0], jx], [at[1], jy], "--", color="#1b9e77", lw=1)
        artists.append(ax.annotate(f"{j + 1}", at, ha="center", va="center", fontsize=7, color="w"))
    artists += ax.plot([base_x - 1.2 * DRIVE_M * len(lengths), outer[0] / 2 + DRIVE_M], [0, 0], color="k", lw=2)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set(xlabel="m", ylabel="m", title="the design to scale (pitch chain stretched out)")
    handles = {h.get_label(): h for h in artists if isinstance(h, Rectangle) and h.get_label()[:1] not in ("", "_")}
    ax.legend(handles.values(), handles.keys(), fontsize=7, loc="lower right")
    return artists


def plot_front(ax, masses_kg, values, label, chosen_kg=None):
    """A front's points, moving mass kg against ``values`` (``label``: what they are, with the unit), and the
    chosen design's mass.

    >>> from matplotlib.figure import Figure
    >>> fig = Figure()
    >>> artists = plot_front(fig.subplots(), [3.0, 4.0], [2.0, 1.0], "tool deflection, mm", 3.0)
    >>> fig.axes[0].get_ylabel(), fig.axes[0].lines[0].get_ydata().tolist(), len(artists)
    ('tool deflection, mm', [2.0, 1.0], 2)
    """
    artists = ax.plot(masses_kg, values, "o-", drawstyle="steps-post", label="front")
    if chosen_kg is not None:
        artists.append(ax.axvline(chosen_kg, color="k", ls=":", label="the design"))
    ax.set(xlabel="moving mass, kg", ylabel=plain_text(label), title="Pareto front")
    ax.legend(fontsize=7)
    return artists
