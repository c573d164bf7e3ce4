"""Panels a reader can see and read: the static image and text of a panel's display (item 5 of
the course issue), fixed axis limits and colour scales across redraws, the 7 → 9 peaks.
"""

import base64
import io
import math
import os
import subprocess
import sys

import nbformat
import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.layout_engine import PlaceHolderLayoutEngine
from nbconvert import HTMLExporter
from PIL import Image

from ledlib import LedlibError
from ledlib.cases import paper_case, torque_stats
from ledlib.ui import canvas, case_figures, case_panels, inertia_panels, kinematics_panels
from ledlib.ui import limits as axis_limits
from ledlib.ui.canvas import figure_png, figures_png, set_moving
from ledlib.ui.panel import Panel, slider, text_figure

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def _image(bundle):
    return Image.open(io.BytesIO(base64.b64decode(bundle["image/png"])))


# -- 1. the mime bundle ----------------------------------------------------------------------
def test_bundle_holds_the_widget_view_the_current_figure_and_a_short_text():
    panel = kinematics_panels.joint_angles_panel(q_deg=(0, 90, 0, 0))
    bundle = panel._repr_mimebundle_()
    assert set(bundle) == {WIDGET_VIEW, "image/png", "text/plain"}
    assert bundle[WIDGET_VIEW]["model_id"] == panel.model_id  # the live view is ipywidgets' own
    assert bundle["text/plain"] == "joint angles\ntool at x = 0.000 m, y = 0.000 m, z = 1.300 m"
    assert "children=" not in bundle["text/plain"]
    image = _image(bundle)
    figure_alone = Image.open(io.BytesIO(base64.b64decode(figures_png(panel.figures))))
    width, height = panel.figures[0].get_size_inches() * 100  # the figure at 100 dpi
    assert image.format == "PNG" and figure_alone.size == (round(width), round(height))
    assert image.width == figure_alone.width and image.height > figure_alone.height  # the text on top
    bottom = np.asarray(image.convert("RGB"))[-figure_alone.height:]
    alone = np.asarray(figure_alone.convert("RGB"))
    assert np.abs(bottom.astype(int) - alone).max() <= 2  # the panel's own figure (anti-aliasing may differ by 1)
    assert (bottom != 255).any()


def test_bundle_image_follows_the_sliders():
    panel = kinematics_panels.joint_angles_panel(q_deg=(0, 90, 0, 0))
    before = np.asarray(_image(panel._repr_mimebundle_()).convert("L"))
    panel.controls["q2"].value = 0.0
    after_bundle = panel._repr_mimebundle_()
    after = np.asarray(_image(after_bundle).convert("L"))
    assert before.shape == after.shape and np.abs(before.astype(int) - after).sum() > 0
    assert "x = 0.900 m" in after_bundle["text/plain"]


def test_bundle_image_is_the_text_over_the_figure_drawn():
    fig = Figure(figsize=(2, 1))
    fig.patch.set_facecolor("red")
    panel = Panel({"x": slider("x", 1.0, 0.0, 2.0, 0.1)}, lambda x: x, lambda r: (f"x = {r}", [fig]), title="demo")
    pixels = np.asarray(_image(panel._repr_mimebundle_()).convert("RGB"))
    header = text_figure("demo", "x = 1.0", 2.0)
    top = round(header.get_figheight() * 100)
    assert pixels.shape == (top + 100, 200, 3) and (pixels[top:] == [255, 0, 0]).all()
    text_pixels = pixels[:top]
    assert (text_pixels == 255).all(axis=-1).mean() > 0.8 and (text_pixels < 100).all(axis=-1).any()  # dark ink


def test_text_figure_wraps_long_lines_to_the_width():
    fig = text_figure(None, "a " * 200 + "\nshort", 4.0)
    lines = fig.texts[0].get_text().splitlines()
    assert len(lines) > 4 and lines[-1] == "short" and max(map(len, lines)) <= 4.0 * 72 / (0.62 * 9)
    assert len(fig.texts) == 1  # no title


def test_several_figures_are_stacked_in_one_image():
    png = figures_png([Figure(figsize=(2, 1)), Figure(figsize=(3, 0.5))])
    assert Image.open(io.BytesIO(base64.b64decode(png))).size == (300, 150)


def test_a_closed_panel_has_no_widget_view():
    panel = kinematics_panels.joint_angles_panel()
    panel.close()
    assert panel._repr_mimebundle_ is None  # ipywidgets' own signal: IPython falls back to repr


def _notebook_with(bundle, widget_state=None):
    nb = nbformat.v4.new_notebook()
    cell = nbformat.v4.new_code_cell("panel", execution_count=1)
    cell.outputs = [nbformat.v4.new_output("execute_result", data=bundle, execution_count=1)]
    nb.cells = [cell]
    if widget_state is not None:
        nb.metadata["widgets"] = {"application/vnd.jupyter.widget-state+json": widget_state}
    return nb


def test_nbconvert_html_shows_the_image_when_the_notebook_holds_no_widget_state():
    bundle = inertia_panels.link_inertia_panel()._repr_mimebundle_()
    html, _ = HTMLExporter().from_notebook_node(_notebook_with(bundle))
    assert f'src="data:image/png;base64,{bundle["image/png"]}"' in html and "<img" in html
    assert "children=" not in html


def test_nbconvert_html_keeps_the_widget_when_the_notebook_holds_its_state():
    panel = inertia_panels.link_inertia_panel()
    bundle = panel._repr_mimebundle_()
    state = {"version_major": 2, "version_minor": 0, "state": {panel.model_id: {"state": {}}}}
    html, _ = HTMLExporter().from_notebook_node(_notebook_with(bundle, state))
    assert f'<script type="{WIDGET_VIEW}">' in html and bundle["image/png"] not in html


def test_an_executed_notebook_read_without_its_widget_state_converts_to_html_with_the_image(tmp_path):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("from ledlib.ui.inertia_panels import link_inertia_panel\n"
                                          "link_inertia_panel()")]
    path = tmp_path / "tiny.ipynb"
    nbformat.write(nb, path)
    run = [sys.executable, "-m", "jupyter", "nbconvert"]
    env = os.environ | {"MPLBACKEND": "Agg"}
    subprocess.run([*run, "--to", "notebook", "--execute", "--inplace", str(path)], check=True, capture_output=True,
                   env=env)
    executed = nbformat.read(path, as_version=4)
    (output,) = executed.cells[0].outputs
    assert {WIDGET_VIEW, "image/png"} <= set(output.data) and "children=" not in output.data["text/plain"]
    executed.metadata.pop("widgets")  # what a reader without the kernel's widget state has
    nbformat.write(executed, path)
    subprocess.run([*run, "--to", "html", str(path)], check=True, capture_output=True, env=env)
    html = (tmp_path / "tiny.html").read_text()
    assert f'src="data:image/png;base64,{output.data["image/png"]}"' in html


# -- 2. fixed scales ------------------------------------------------------------------------
@pytest.fixture(scope="module")
def case_panel():
    return case_panels.case_torque_panel("1")


def _ylims(panel):
    return [ax.get_ylim() for ax in panel.figures[0].axes]


def test_case_panel_keeps_the_default_y_limits_when_the_curves_fit(case_panel):
    default = _ylims(case_panel)
    case_panel.controls["m4"].value = 1.4  # a lighter hand: every curve moves a little
    try:
        assert case_panel.result.error is None
        assert _ylims(case_panel) == default
        faint = [line for line in case_panel.figures[0].axes[1].get_lines() if line.get_label() == "default T"]
        assert len(faint) == 1 and faint[0].get_alpha() < 1
        base = case_panels.case_response("1", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15)
        np.testing.assert_allclose(faint[0].get_ydata(), base.T[:, 1], rtol=1e-3, atol=1e-3)
    finally:
        case_panel.controls["m4"].value = 1.5


def test_case_panel_widens_only_where_a_curve_leaves_the_default_limits(case_panel):
    default = _ylims(case_panel)
    case_panel.controls["payload_kg"].value = 3.0
    try:
        r = case_panel.result
        for k, ((lo, hi), (new_lo, new_hi)) in enumerate(zip(default, _ylims(case_panel), strict=True)):
            parts = np.stack([r.T[:, k], r.inertial[:, k], r.h[:, k], r.C[:, k]])
            assert new_lo <= parts.min() and new_hi >= parts.max()  # everything in view
            assert new_lo == lo or parts.min() < lo  # a side moves only if a curve left it
            assert new_hi == hi or parts.max() > hi
        widened = _ylims(case_panel)   # 3 kg at the tool triples joint 3's and 4's torques: their tops widen;
        assert widened[2][1] > default[2][1] and widened[3][1] > default[3][1]   # joint 2's 58 N·m fits the
        assert widened[1] == default[1] and r.stats.peak_Nm[1] > default[1][1] / case_figures.ROOM  # room left
    finally:
        case_panel.controls["payload_kg"].value = 0.0
    assert _ylims(case_panel) == default  # back at the defaults: the default figure again
    (faint,) = [line for line in case_panel.figures[0].axes[1].get_lines() if line.get_label() == "default T"]
    np.testing.assert_array_equal(faint.get_ydata(), case_panel.result.T[:, 1])  # under T, as at the start


def test_case_panel_default_limits_are_round_values_around_the_curves(case_panel):
    r = case_panel.result
    for k, (lo, hi) in enumerate(_ylims(case_panel)):
        parts = np.stack([r.T[:, k], r.inertial[:, k], r.h[:, k], r.C[:, k]])
        assert lo < parts.min() and parts.max() < hi
        for side in (lo, hi):  # 1, 1.5, 2, 3, 5 or 7.5 times a power of ten
            mantissa = abs(side) / 10 ** np.floor(np.log10(abs(side)))
            assert min(abs(mantissa - m) for m in (1, 1.5, 2, 3, 5, 7.5)) < 1e-9, side


@pytest.mark.parametrize("value, up, expected", [(38.2, True, 50.0), (38.2, False, 30.0), (-3.2, False, -5.0),
                                                 (-3.2, True, -3.0), (0.22, True, 0.3), (1000.0, True, 1000.0),
                                                 (0.0, True, 0.0), (7.6, True, 10.0)])
def test_round_limits_follow_the_1_1p5_2_3_5_7p5_ladder(value, up, expected):
    assert axis_limits.round_limit(value, up) == pytest.approx(expected)


def test_kept_limits_move_only_the_side_a_curve_leaves_and_never_collapse():
    assert axis_limits.kept_limits((-5.0, 50.0), -1.0, 49.0) == (-5.0, 50.0)
    assert axis_limits.kept_limits((-5.0, 50.0), -1.0, 52.0) == (-5.0, 75.0)  # 52 + 5 % of 53: up to 75
    assert axis_limits.kept_limits((-5.0, 50.0), -6.0, 10.0) == (-7.5, 50.0)
    lo, hi = axis_limits.kept_limits((math.inf, -math.inf), 0.0, 0.0)  # a flat zero curve
    assert lo < 0.0 < hi


def test_inertia_panel_colour_scale_is_fixed_over_the_sliders():
    panel = inertia_panels.link_inertia_panel(mass=5.0, length=0.4)
    clims = []
    for mass in (0.1, 5.0, 20.0):
        panel.controls["mass"].value = mass
        (image,) = panel.figures[0].axes[0].get_images()
        clims.append(image.get_clim())
    assert clims == [(-20.0, 20.0)] * 3  # ±max |J_i| at m = 20 kg, l = 1.5 m (the corner J_44 = m)
    bar = panel.figures[0].axes[-1]
    assert len(panel.figures[0].axes) == 2 and "kg·m²" in bar.get_ylabel()


def test_inertia_colour_limit_is_the_largest_entry_over_the_slider_box():
    m, length = slider("m", 1.0, 0.5, 2.0, 0.1), slider("l", 1.0, 1.0, 6.0, 0.1)
    assert inertia_panels.inertia_colour_limit(m, length) == pytest.approx(2.0 * 6.0**2 / 3)  # m l²/3 wins


def _label_collisions(fig):
    """Pairs of a figure's axis labels and tick labels (or a label and another axes) whose boxes overlap."""
    figure_png(fig)
    renderer = fig.canvas.get_renderer()
    found = []
    for k, ax in enumerate(fig.axes):
        ticks = [t for t in (*ax.get_xticklabels(), *ax.get_yticklabels()) if t.get_visible() and t.get_text()]
        for label in (ax.xaxis.label, ax.yaxis.label):
            box = label.get_window_extent(renderer)
            found += [(k, label.get_text(), t.get_text()) for t in ticks if box.overlaps(t.get_window_extent(renderer))]
            found += [(k, label.get_text(), f"axes {j}") for j, other in enumerate(fig.axes)
                      if other is not ax and box.overlaps(other.bbox)]
    return found


@pytest.mark.parametrize("case, values", [("2", {}), ("1", {"m4": 4.5, "payload_kg": 5.0, "move_time_s": 1.0}),
                                          ("2", {"l2": 0.8, "l3": 0.8, "payload_kg": 5.0})])
def test_case_panel_axis_labels_clear_their_tick_labels(case, values):
    """Case II's defaults put "−1.25" on joint 4's axis, which reached into its y label once; the extremes too."""
    panel = case_panels.case_torque_panel(case)
    for name, value in values.items():
        panel.controls[name].value = value
    assert panel.result.error is None, panel.result.error
    assert _label_collisions(panel.figures[0]) == []


def test_sizing_panel_axis_labels_clear_their_tick_labels():
    from ledlib.ui import sizing_panels

    panel = sizing_panels.sizing_panel()
    assert [_label_collisions(fig) for fig in panel.figures] == [[], []]


# -- 3. the 7 → 9 peaks -----------------------------------------------------------------------
@pytest.mark.parametrize("case", ["1", "2"])
def test_case_panel_text_gives_the_peaks_over_7_to_9(case):
    panel = case_panels.case_torque_panel(case)
    expected = torque_stats(paper_case(case, move_time_s=panel.values()["move_time_s"]), "case").peak_Nm
    np.testing.assert_allclose(panel.result.case_stats.peak_Nm, expected)
    line = panel.text.splitlines()[1]
    assert line == ("over 7→9 (where the cases differ): peak |T| "
                    + ", ".join(f"T{j} {p:.1f}" for j, p in enumerate(expected, 1)) + " N·m")


def test_the_7_to_9_peaks_tell_the_cases_apart_where_the_route_peaks_do_not():
    one, two = (case_panels.case_response(c, 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15) for c in "12")
    np.testing.assert_allclose(one.stats.peak_Nm[:2], two.stats.peak_Nm[:2], atol=0.05)  # T1, T2 over the route
    assert not np.allclose(one.case_stats.peak_Nm, two.case_stats.peak_Nm, atol=0.05)


# -- 4. responsiveness ------------------------------------------------------------------------
def _picture(fig):
    """What a figure shows: limits, line data, span extents, via-point positions, per axis."""
    return [(np.round(ax.get_xlim(), 9).tolist(), np.round(ax.get_ylim(), 9).tolist(),
             [np.asarray(line.get_xydata()).round(9).tolist() for line in ax.get_lines()],
             [(p.get_x(), p.get_width()) for p in ax.patches], [(t.xy, t.get_position()) for t in ax.texts])
            for ax in fig.axes]


@pytest.mark.parametrize("control, value", [("move_time_s", 5.0), ("payload_kg", 3.0), ("m2", 4.0)])
def test_case_panel_moves_its_artists_and_shows_what_a_new_figure_would(control, value):
    panel = case_panels.case_torque_panel("2")
    default = case_panels.case_response("2", **panel.values())
    fig = panel.figures[0]  # the defaults' figure, the faint default T already under T
    xlim, ylim = [ax.get_xlim() for ax in fig.axes], _ylims(panel)
    panel.controls["payload_kg"].value = 0.5
    panel.controls[control].value = value
    assert panel.figures[0] is fig  # moved in place, not rebuilt
    fresh = case_panels.render_response(panel.result, reference=default, xlim=xlim, ylim=ylim)[1][0]
    assert _picture(fig) == _picture(fresh)
    assert figure_png(fig) == figure_png(fresh)  # the moving artists over the kept background: the same image


@pytest.mark.parametrize("control, step", [("m2", 0.1), ("l3", -0.01), ("move_time_s", 0.05), ("payload_kg", 0.1)])
def test_case_panel_redraw_draws_only_what_moves_while_the_axes_hold(control, step, monkeypatch):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    panel = case_panels.case_torque_panel("1")
    fig = panel.figures[0]
    figure_png(fig)
    full_draws = []
    draw = FigureCanvasAgg.draw
    monkeypatch.setattr(FigureCanvasAgg, "draw", lambda canvas: (full_draws.append(1), draw(canvas))[1])
    limits = [(ax.get_xlim(), ax.get_ylim()) for ax in fig.axes]
    panel.controls[control].value += step
    quick = figure_png(fig)
    assert [(ax.get_xlim(), ax.get_ylim()) for ax in fig.axes] == limits and full_draws == []
    fig.stale = True  # a whole drawing of the same state
    assert figure_png(fig) == quick and full_draws == [1]


@pytest.mark.parametrize("control, step, moved", [("payload_kg", 0.1, False), ("move_time_s", 0.5, True)])
def test_case_panel_via_names_are_pasted_back_until_the_via_points_move(control, step, moved, monkeypatch):
    """The nine names over joint 1 are the costliest moving artists to draw: a change that keeps the via times
    pastes their kept pixels, one that moves them draws them anew, and either image is a whole drawing's."""
    from matplotlib.text import Annotation

    panel = case_panels.case_torque_panel("1")
    fig = panel.figures[0]
    names = list(fig.axes[0].texts)
    figure_png(fig)
    drawn = []
    draw = Annotation.draw
    monkeypatch.setattr(Annotation, "draw", lambda self, renderer: (drawn.append(self), draw(self, renderer))[1])
    panel.controls[control].value += step
    quick = figure_png(fig)
    assert len(names) == 9 and (set(drawn) == set(names)) == moved and (drawn == []) == (not moved)
    fig.stale = True
    assert figure_png(fig) == quick


def test_case_panel_widens_an_axes_alone_with_room_for_the_next_steps(monkeypatch):
    """A tool link three times as heavy (m4 1.5 → 4.5 kg) leaves joint 4's torque axis: that axes alone is redrawn
    (the grid is fixed), out to 1.5 times (ROOM) the torque past it, and the image is a new figure's at those limits."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    panel = case_panels.case_torque_panel("1")
    default = case_panels.case_response("1", **panel.values())
    fig = panel.figures[0]
    xlim, ylim = [ax.get_xlim() for ax in fig.axes], _ylims(panel)
    figure_png(fig)
    whole = []
    draw = FigureCanvasAgg.draw
    monkeypatch.setattr(FigureCanvasAgg, "draw", lambda canvas: (whole.append(1), draw(canvas))[1])
    panel.controls["m4"].value = 4.5
    shown = figure_png(fig)
    widened = [k for k, ax in enumerate(fig.axes) if ax.get_ylim() != ylim[k]]
    assert 3 in widened and whole == []
    for k in widened:
        values = np.concatenate([part[:, k] for part in (panel.result.T, panel.result.inertial, panel.result.h,
                                                         panel.result.C, default.T)])
        low, high = fig.axes[k].get_ylim()
        assert (low < ylim[k][0] and low <= 1.5 * values.min()) or \
            (high > ylim[k][1] and high >= 1.5 * values.max())
    monkeypatch.setattr(FigureCanvasAgg, "draw", draw)
    fresh = case_panels.render_response(panel.result, reference=default, xlim=xlim, ylim=ylim)[1][0]
    assert shown == figure_png(fresh)


def _titled(title, label, y):
    """A figure with a moving curve, title and legend below the axes (as the sizing panel draws them)."""
    fig = Figure(figsize=(3, 2.5), layout="constrained")
    ax = fig.subplots()
    (line,) = ax.plot([0, 1], y, label=label)
    ax.set_ylim(0, 2)
    ax.set_title(title)
    legend = ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15))
    set_moving(fig, [line, ax.title, legend])
    return fig


def test_a_text_that_looks_the_same_is_pasted_back_and_what_changed_is_drawn(monkeypatch):
    """Blitted texts and legends, pasted or drawn anew, give the bytes of a fresh drawing at every step."""
    from matplotlib.legend import Legend
    from matplotlib.text import Text

    drawn = []
    for kind in (Text, Legend):
        monkeypatch.setattr(kind, "draw", lambda self, renderer, draw=kind.draw: (drawn.append(self),
                                                                                  draw(self, renderer))[1])
    fig = _titled("first", "a", [0, 1])
    figure_png(fig)
    line, legend = fig.axes[0].get_lines()[0], fig.axes[0].get_legend()
    pasted = []
    for title, label, y in [("first", "a", [1, 0]), ("second", "a", [1, 0]), ("first", "a", [0.5, 1]),
                            ("first", "b", [0.5, 1])]:
        line.set_ydata(y)
        fig.axes[0].title.set_text(title)
        legend.get_texts()[0].set_text(label)
        drawn.clear()
        shown = figure_png(fig)
        pasted.append([artist in drawn for artist in (fig.axes[0].title, legend)] == [False, False])
        assert shown == figure_png(_titled(title, label, y)), f"{title}, {label}, {y}"
    assert pasted == [True, False, False, False]  # only the first step left both texts as they were


def test_an_unclipped_moving_artist_keeps_every_text_drawn():
    fig = _titled("first", "a", [0, 1])
    line = fig.axes[0].get_lines()[0]
    line.set_clip_on(False)  # it may now draw over the title or the legend
    figure_png(fig)
    figure_png(fig)
    assert not canvas._STAMPS[fig]


@pytest.mark.parametrize("face, mode", [("white", "RGB"), ((1.0, 1.0, 1.0, 0.5), "RGBA"), ("none", "RGBA")])
def test_an_opaque_figure_is_sent_as_rgb_and_a_transparent_one_keeps_its_alpha(face, mode):
    """The same picture in fewer bytes where every pixel is opaque; where not, the alpha stays."""
    import io

    import numpy as np
    from matplotlib.figure import Figure
    from PIL import Image

    fig = Figure(figsize=(2, 1), facecolor=face)
    fig.subplots().plot([0, 1], [0, 1])
    image = Image.open(io.BytesIO(figure_png(fig)))
    assert image.mode == mode
    drawn = np.asarray(fig.canvas.buffer_rgba())
    assert np.array_equal(np.asarray(image), drawn[..., :3] if mode == "RGB" else drawn)
    assert (drawn[..., 3] == 255).all() == (mode == "RGB")   # RGB only where no alpha is lost


def test_a_figure_with_moving_artists_is_not_kept_alive_by_them():
    import gc
    import weakref

    fig = _titled("first", "a", [0, 1])
    figure_png(fig)
    gone = weakref.ref(fig)
    del fig
    gc.collect()
    assert gone() is None


def _grid(ylim, layout=None):
    """Two axes on a fixed grid (or a layout engine), a moving curve in each; the second at ``ylim``."""
    fig = Figure(figsize=(6, 2.5), layout=layout)
    kw = {} if layout else {"gridspec_kw": axis_limits.fixed_grid(fig, 1, 2, (0.7, 0.2, 0.5, 0.3), (0.9, 0.0))}
    axes = fig.subplots(1, 2, **kw)
    lines = [ax.plot([0, 1], [0, 1])[0] for ax in axes]
    for ax in axes:
        ax.set(title="t", xlabel="x", ylabel="y")
    axes[1].set_ylim(*ylim)
    set_moving(fig, lines)
    return fig


@pytest.mark.parametrize("layout, title, alone", [(None, "t", True), ("constrained", "t", False),
                                                   (None, "a title that runs over the next axes " * 2, False)])
def test_an_axes_whose_limits_widen_is_redrawn_alone_where_nothing_else_can_move(layout, title, alone,
                                                                                  monkeypatch):
    """Alone or whole, the image is a fresh drawing's; alone only on a fixed grid, where no box reaches another."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = _grid((0, 2), layout=layout)
    fig.axes[0].set_title(title)
    figure_png(fig)
    whole = []
    draw = FigureCanvasAgg.draw
    monkeypatch.setattr(FigureCanvasAgg, "draw", lambda c: (whole.append(1), draw(c))[1])
    fig.axes[1].get_lines()[0].set_ydata([0, 5])
    fig.axes[1].set_ylim(0, 7.5)
    shown = figure_png(fig)
    assert (whole == []) == alone
    fresh = _grid((0, 7.5), layout=layout)
    fresh.axes[0].set_title(title)
    fresh.axes[1].get_lines()[0].set_ydata([0, 5])
    assert shown == figure_png(fresh)


def test_a_change_beside_the_axes_draws_the_figure_whole(monkeypatch):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = _grid((0, 2))
    figure_png(fig)
    whole = []
    draw = FigureCanvasAgg.draw
    monkeypatch.setattr(FigureCanvasAgg, "draw", lambda c: (whole.append(1), draw(c))[1])
    fig.axes[1].set_ylim(0, 7.5)
    fig.suptitle("new")   # not an axes: the partial drawing does not apply
    shown = figure_png(fig)
    fresh = _grid((0, 7.5))
    fresh.suptitle("new")
    assert whole == [1] and shown == figure_png(fresh)


def test_a_change_outside_the_moving_artists_draws_the_figure_whole():
    fig = Figure(figsize=(3, 2))
    ax = fig.subplots()
    (line,) = ax.plot([0, 1], [0, 1])
    set_moving(fig, [line])
    figure_png(fig)
    ax.set_ylim(0, 2)  # a static change: the kept background is stale
    changed = figure_png(fig)
    fresh = Figure(figsize=(3, 2))
    set_moving(fresh, fresh.subplots().plot([0, 1], [0, 1]))
    fresh.axes[0].set_ylim(0, 2)
    assert changed == figure_png(fresh)
    assert figure_png(fig, dpi=72) == figure_png(fresh, dpi=72) and figure_png(fig) == changed  # another dpi


def test_panel_coalesces_a_burst_of_changes_into_one_redisplay_in_a_kernel(tmp_path):
    from nbclient import NotebookClient

    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(source) for source in [
        "from ledlib.ui.inertia_panels import link_inertia_panel\npanel = link_inertia_panel()\npanel",
        "import time\ntime.sleep(2 * panel.show_delay_s)  # a quiet spell\n"
        "for m in [1.0, 2.0, 3.0, 4.0, 7.0]:\n    panel.controls['mass'].value = m\nshown = panel._shows",
        "import asyncio\nawait asyncio.sleep(0.5)\nprint(shown, panel._shows)\nprint(panel.output.outputs[0]['text'])",
    ]]
    NotebookClient(nb, timeout=120, kernel_name="python3").execute()
    text = nb.cells[2].outputs[0]["text"]
    # the defaults, and the first change after a quiet spell, shown at once; the four quick changes after it, once
    assert text.splitlines()[0] == "2 3"
    assert "7.0000" in text.rstrip().splitlines()[-1]  # with the last values (J_44 = m = 7 kg)
    (state,) = nb.metadata.widgets.values()
    outputs = [m["state"]["outputs"] for m in state["state"].values() if m["model_name"] == "OutputModel"]
    assert [o["output_type"] for o in outputs[0]] == ["stream", "display_data"]  # the saved widget holds the image
    assert "image/png" in outputs[0][1]["data"]


@pytest.mark.parametrize("views", [("side", "top"), ("side", "top", "3d")])
def test_joint_angles_panel_draws_the_arm_over_the_kept_axes_as_a_new_figure_would(views, monkeypatch):
    """A change of angle moves the arm's artists over the kept background: nothing else is drawn again (the
    limits and aspect left alone mark nothing changed), and the image is the one a new figure of the pose gives."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from ledlib import paper_arm

    panel = kinematics_panels.joint_angles_panel(views=views)
    fig = panel.figures[0]
    figure_png(fig)
    whole = []
    draw = FigureCanvasAgg.draw
    monkeypatch.setattr(FigureCanvasAgg, "draw", lambda c: (whole.append(1), draw(c))[1])
    panel.controls["q2"].value = 77.0
    assert panel.figures[0] is fig and not fig.stale
    moved = figure_png(fig)
    monkeypatch.setattr(FigureCanvasAgg, "draw", draw)
    assert whole == []
    frames, _ = kinematics_panels.arm_pose([0.0, 77.0, -60.0, 30.0])
    fresh, _ = kinematics_panels._arm_figure(frames, views, kinematics_panels.reach_m(paper_arm()))
    assert moved == figure_png(fresh)


def test_inertia_panel_updates_its_figure_in_place_as_a_new_one_would_look():
    panel = inertia_panels.link_inertia_panel(mass=5.0, length=0.4)
    fig = panel.figures[0]
    panel.controls["mass"].value = 17.5
    panel.controls["length"].value = 1.2
    assert panel.figures[0] is fig
    fresh = inertia_panels.link_inertia_panel(mass=17.5, length=1.2).figures[0]
    for ax, new in zip(fig.axes, fresh.axes, strict=True):
        assert [(t.get_text(), t.get_color()) for t in ax.texts] == [(t.get_text(), t.get_color()) for t in new.texts]
        for image, new_image in zip(ax.get_images(), new.get_images(), strict=True):
            np.testing.assert_array_equal(image.get_array(), new_image.get_array())
            assert image.get_clim() == new_image.get_clim()
    assert any(t.get_color() == "white" for t in fig.axes[0].texts)  # J_44 = 17.5 kg > 0.6 · 20
    (image,) = fig.axes[0].get_images()
    assert image.get_array()[3, 3] == 17.5 and image.get_array()[0, 0] == pytest.approx(17.5 * 1.2**2 / 3)  # m, m l²/3


def test_inertia_panel_is_laid_out_once_and_redrawn_as_a_new_panel_looks():
    panel = inertia_panels.link_inertia_panel(mass=5.0, length=0.4)
    fig = panel.figures[0]
    positions = [ax.get_position().bounds for ax in fig.axes]
    assert isinstance(fig.get_layout_engine(), PlaceHolderLayoutEngine)  # a redraw has no layout pass
    for mass, length in [(20.0, 1.5), (0.1, 0.05), (9.3, 0.77)]:
        panel.controls["mass"].value, panel.controls["length"].value = mass, length
        shown = np.asarray(Image.open(io.BytesIO(figure_png(fig))).convert("RGB")).astype(int)
        new = inertia_panels.link_inertia_panel(mass=mass, length=length).figures[0]
        assert np.abs(shown - np.asarray(Image.open(io.BytesIO(figure_png(new))).convert("RGB")).astype(int)).max() <= 2
    assert [ax.get_position().bounds for ax in fig.axes] == positions


def test_in_place_updates_refuse_a_drawing_of_another_size():
    from ledlib import LedlibError, paper_arm
    from ledlib.viz.arm import draw_arm_pose, move_arm
    from ledlib.viz.matrices import show_matrix, show_vector, update_matrix, update_vector

    ax = Figure().add_subplot()
    drawn = draw_arm_pose(ax, paper_arm().fkine(np.zeros(4)))
    with pytest.raises(LedlibError, match="move_arm: 4 frames given for a drawing of 5"):
        move_arm(drawn, paper_arm().fkine(np.zeros(4))[:4])  # a chain of three links
    image = show_matrix(Figure().add_subplot(), np.eye(2))
    with pytest.raises(LedlibError, match=r"update_matrix: a matrix of shape \(3, 3\) for a drawing of shape \(2, 2\)"):
        update_matrix(image, np.eye(3))
    bars = show_vector(Figure().add_subplot(), [1.0, 2.0])
    with pytest.raises(LedlibError, match="update_vector: 3 values for a drawing of 2 bars"):
        update_vector(bars, [1.0, 2.0, 3.0])


def test_control_panel_error_axes_do_not_magnify_rounding():
    """A perfect model tracks to rounding: its errors are drawn flat at the floor of the fixed log axes."""
    from ledlib.ui.control_panels import ERROR_AXIS_MRAD, ERROR_FLOOR_MRAD, control_panel

    panel = control_panel(strategy="computed-torque")
    assert np.abs(panel.result.error_mrad).max() < 0.1 * ERROR_FLOOR_MRAD  # 1e-5 mrad: integration error
    for ax in panel.figures[0].axes[:4]:
        assert ax.get_yscale() == "log" and ax.get_ylim() == ERROR_AXIS_MRAD
        assert np.all(ax.get_lines()[0].get_ydata() == ERROR_FLOOR_MRAD)


def test_control_panel_error_axes_stay_put_over_the_settings(monkeypatch):
    """Model masses −50 … +50 %, ω 5 … 30 rad/s and every strategy move only the curves: nothing redrawn but them."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from ledlib.control import ALL_STRATEGIES
    from ledlib.ui import canvas
    from ledlib.ui.control_panels import ERROR_AXIS_MRAD, ERROR_FLOOR_MRAD, control_panel

    panel = control_panel()
    fig = panel.figures[0]
    figure_png(fig)
    whole, alone = [], []
    draw, redraw_alone = FigureCanvasAgg.draw, canvas._redraw_axes_alone
    monkeypatch.setattr(FigureCanvasAgg, "draw", lambda c: (whole.append(1), draw(c))[1])
    monkeypatch.setattr(canvas, "_redraw_axes_alone", lambda c, f: (alone.append(1), redraw_alone(c, f))[1])
    peaks = []
    for control, values in (("mismatch_pct", (-50.0, -20.0, 10.0, 30.0, 50.0, 0.0)), ("omega_rad_s", (5.0, 30.0)),
                            ("strategy", ALL_STRATEGIES)):
        for value in values:
            panel.controls[control].value = value
            assert panel.result.error is None and panel.figures[0] is fig
            figure_png(fig)
            peaks.append(np.abs(panel.result.error_mrad).max())
            for ax, column in zip(fig.axes[:4], panel.result.error_mrad.T, strict=True):
                assert ax.get_ylim() == ERROR_AXIS_MRAD
                np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), np.maximum(abs(column), ERROR_FLOOR_MRAD))
    assert whole == [] and alone == []
    assert min(peaks) < ERROR_FLOOR_MRAD < 10 < max(peaks) < ERROR_AXIS_MRAD[1]  # four decades and more, on the axes


@pytest.mark.parametrize("control, value", [("omega_rad_s", 30.0), ("speed", 1.5), ("strategy", "pd")])
def test_control_panel_moves_its_curves_and_shows_what_a_new_figure_would(control, value):
    from ledlib.ui.control_panels import control_panel, render_control

    panel = control_panel()
    fig = panel.figures[0]
    axes = np.reshape(fig.axes, (2, -1))
    limits = {"x": axes[0, 0].get_xlim(), "error": [ax.get_ylim() for ax in axes[0]],
              "torque": [ax.get_ylim() for ax in axes[1]]}
    for ax, row in zip(fig.axes[4:], panel.result.torque_Nm.T, strict=True):
        lo, hi = ax.get_ylim()
        assert lo < row.min() and row.max() < hi and lo == axis_limits.round_limit(lo, up=False)  # round, around it
    panel.controls[control].value = value
    assert panel.figures[0] is fig and panel.result.error is None
    fresh = render_control(panel.result, limits=limits)[1][0]
    assert _picture(fig) == _picture(fresh) and figure_png(fig) == figure_png(fresh)


@pytest.mark.parametrize("control, value", [("payload_kg", 3.0), ("move_time_factor", 0.6), ("l2", 0.55)])
def test_sizing_panel_moves_its_figures_and_shows_what_new_ones_would(control, value):
    from ledlib.ui import sizing_figures, sizing_panels

    panel = sizing_panels.sizing_panel()
    figures = panel.figures
    for fig in figures:
        figure_png(fig)  # the background kept for the moving parts
    panel.controls[control].value = value
    assert panel.figures == figures and panel.result.error is None  # moved in place, not rebuilt
    fresh = sizing_figures.LiveSizingFigures()
    fresh.figures(sizing_panels.sizing_response("aluminium_6061", 0.40, 0.35).result)  # the defaults' limits
    fresh.forget()  # new figures at those limits
    for fig, new in zip(figures, fresh.figures(panel.result.result), strict=True):
        assert [ax.get_title() for ax in fig.axes] == [ax.get_title() for ax in new.axes]
        assert _legend_texts(fig) == _legend_texts(new)
        assert figure_png(fig) == figure_png(new)


def _legend_texts(fig):
    """The texts of a live sizing figure's legends, one list per axes (they are the figure's)."""
    return [[t.get_text() for t in legend.get_texts()] for legend in fig.legends]


def test_sizing_panel_legends_name_the_lines_and_a_widened_axes_is_redrawn_alone(monkeypatch):
    """The live legends hold no numbers (the report's do) and are the figure's, so a change redraws none and a
    widened axes is redrawn alone, without its legend; the report's legends are the axes', with numbers."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.legend import Legend

    from ledlib.ui import sizing_figures, sizing_panels

    panel = sizing_panels.sizing_panel()
    legends = [_legend_texts(fig) for fig in panel.figures]
    assert [len(fig_legends) for fig_legends in legends] == [4, 4]
    assert not any(ax.get_legend() for fig in panel.figures for ax in fig.axes)
    assert not any("N·m" in text for fig in legends for ax in fig for text in ax)
    for fig in panel.figures:
        figure_png(fig)
    whole, legends_drawn = [], []
    draw, draw_legend = FigureCanvasAgg.draw, Legend.draw
    monkeypatch.setattr(FigureCanvasAgg, "draw", lambda c: (whole.append(1), draw(c))[1])
    monkeypatch.setattr(Legend, "draw", lambda legend, r: (legends_drawn.append(legend), draw_legend(legend, r))[1])
    limits = [[ax.get_ylim() for ax in fig.axes] for fig in panel.figures]
    panel.controls["safety"].value = 3.0   # a joint's needs pass twice its drive's limits (payloads to 5 kg do not)
    assert [[ax.get_ylim() for ax in fig.axes] for fig in panel.figures] != limits  # an axes widened ...
    for fig in panel.figures:
        figure_png(fig)
    assert whole == [] and legends_drawn == []  # ... and were redrawn alone, without a legend
    assert [_legend_texts(fig) for fig in panel.figures] == legends
    report = sizing_figures.report_figures(panel.result.result)
    assert any("N·m" in t.get_text() for _, fig in report[:2] for ax in fig.axes for t in ax.get_legend().get_texts())


def test_sizing_panel_torque_axes_leave_room_for_the_next_drive():
    """Payloads to 5 kg pick bigger gears and motors, whose limit lines stay on the defaults' axes: none widens."""
    from ledlib.ui import sizing_panels

    panel = sizing_panels.sizing_panel()
    limits = [[(ax.get_xlim(), ax.get_ylim()) for ax in fig.axes] for fig in panel.figures]
    tops = [max(line.get_ydata()[0] for line in ax.get_lines()) for ax in panel.figures[1].axes]  # the gears' T_M
    assert all(ax.get_ylim()[1] >= 2 * top for ax, top in zip(panel.figures[1].axes, tops, strict=True))
    gears = panel.result.table["gear"].tolist()
    for payload in (0.5, 1.0, 1.6, 3.0, 5.0):
        panel.controls["payload_kg"].value = payload
        assert [[(ax.get_xlim(), ax.get_ylim()) for ax in fig.axes] for fig in panel.figures] == limits, payload
    sizes = [[int(gear.split("-")[1]) for gear in selection] for selection in (gears, panel.result.table["gear"])]
    assert all(b >= a for a, b in zip(*sizes, strict=True)) and sizes[1] != sizes[0]  # CSG-20-160 → CSG-25-160


def test_sizing_panel_through_a_design_nothing_can_drive_and_back():
    """Hostile: no pair for joint 2 (5 kg, safety 3, fast moves), then the defaults again, as a new panel shows them."""
    from ledlib.ui import sizing_panels

    panel = sizing_panels.sizing_panel()
    defaults = [figure_png(fig) for fig in panel.figures]
    for control, value in (("payload_kg", 5.0), ("safety", 3.0), ("move_time_factor", 0.5)):
        panel.controls[control].value = value
    assert "joint 2: no catalog pair can do joint 2" in panel.text
    assert panel.figures[0].axes[1].texts[0].get_text() == "joint 2: no feasible pair"
    assert all(figure_png(fig)[:4] == b"\x89PNG" for fig in panel.figures)
    for control, value in (("payload_kg", 0.0), ("safety", 1.5), ("move_time_factor", 1.0)):
        panel.controls[control].value = value
    assert [figure_png(fig) for fig in panel.figures] == defaults


@pytest.mark.parametrize("low, high", [(float("nan"), 1.0), (0.0, float("inf")), ("0", 1.0), (None, 1.0)])
def test_kept_limits_refuse_data_ends_that_are_not_finite_numbers(low, high):
    with pytest.raises(LedlibError, match="kept_limits: the data's ends must be finite numbers"):
        axis_limits.kept_limits((0.0, 1.0), low, high)


@pytest.mark.parametrize("kinds", [(), (2,), ("0",), (True,), 0])
def test_live_sizing_figures_refuse_kinds_that_are_not_theirs(kinds):
    from ledlib.ui.sizing_figures import LiveSizingFigures

    with pytest.raises(LedlibError, match=r"kinds must be some of 0 \(operating points\) and 1 \(gear loads\)"):
        LiveSizingFigures(kinds)


def test_live_sizing_figures_refuse_what_is_not_a_sizing_of_the_same_robot():
    from ledlib.ui.sizing_figures import LiveSizingFigures
    from ledlib.ui.sizing_panels import sizing_response

    live = LiveSizingFigures(kinds=(0,))
    with pytest.raises(LedlibError, match="expected a sizing result of some joints, got NoneType"):
        live.figures(None)
    result = sizing_response("aluminium_6061", 0.40, 0.35).result
    live.figures(result)
    three = type(result)(**{**vars(result), "selections": result.selections[:3], "series": result.series[:3]})
    with pytest.raises(LedlibError, match="expected a sizing result of 4 joints, got SizingResult of 3 joints"):
        live.figures(three)
