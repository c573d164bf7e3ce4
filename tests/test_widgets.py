"""ledlib.ui: the compute functions, and the panels built headless (no kernel)."""

import io

import numpy as np
import pytest
import sympy as sp
from matplotlib.figure import Figure
from PIL import Image

from ledlib import LedlibError, Link, Manipulator, paper_arm
from ledlib.ui import coefficient_panels, inertia_panels, kinematics_panels
from ledlib.ui.canvas import figure_png
from ledlib.ui.panel import Panel, slider

RNG = np.random.default_rng(7)


def tool_closed_form(q, lengths=(0.40, 0.40, 0.35, 0.15)):
    """Tool point of the paper's arm by hand: reach r in the arm's vertical plane, height z."""
    l1, l2, l3, l4 = lengths
    q1, q2, q3, q4 = q
    r = l2 * np.cos(q2) + l3 * np.cos(q2 + q3) + l4 * np.cos(q2 + q3 + q4)
    z = l1 + l2 * np.sin(q2) + l3 * np.sin(q2 + q3) + l4 * np.sin(q2 + q3 + q4)
    return np.array([r * np.cos(q1), r * np.sin(q1), z])


# -- compute -------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", range(5))
def test_arm_pose_matches_the_closed_form(seed):
    q_deg = np.random.default_rng(seed).uniform(-180, 180, 4)
    frames, tool = kinematics_panels.arm_pose(q_deg)
    assert frames.shape == (5, 4, 4)
    np.testing.assert_allclose(tool, tool_closed_form(np.radians(q_deg)), atol=1e-12)
    np.testing.assert_allclose(frames[-1, :3, 3], tool)


def test_arm_pose_other_robot_and_prismatic_in_metres():
    robot = Manipulator([Link(a=0.5), Link(joint="prismatic", alpha=np.pi / 2)])
    _, tool = kinematics_panels.arm_pose([90.0, 0.2], robot)  # 90° then slide 0.2 m
    np.testing.assert_allclose(tool, [0.0, 0.5, 0.2], atol=1e-12)


def test_arm_pose_rejects_wrong_length():
    with pytest.raises(LedlibError, match=r"q_deg has shape \(3,\): expected \(4,\)"):
        kinematics_panels.arm_pose([0, 0, 0])


def test_rod_link_inertia_is_eq_33_with_the_corrected_entry():
    m, l = sp.symbols("m l", positive=True)
    J = inertia_panels.rod_link_inertia(m, l)
    eq33 = sp.Matrix([[m * l**2 / 3, 0, 0, -m * l / 2], [0, 0, 0, 0], [0, 0, 0, 0], [-m * l / 2, 0, 0, m]])
    assert sp.simplify(J - eq33) == sp.zeros(4, 4)
    np.testing.assert_allclose(inertia_panels.rod_link_inertia(3.0, 0.5), np.array(eq33.subs({m: 3.0, l: 0.5}), float))


def test_rod_link_inertia_along_other_axes():
    J = inertia_panels.rod_link_inertia(2.0, 1.0, axis="+z")
    assert J[2, 2] == pytest.approx(2.0 / 3) and J[2, 3] == pytest.approx(1.0)
    assert J[0, 0] == J[1, 1] == 0.0


def test_arm_coefficients_are_the_robot_methods():
    q, qd = RNG.uniform(-np.pi, np.pi, 4), RNG.uniform(-2, 2, 4)
    masses, lengths = (6.0, 4.0, 2.0, 1.0), (0.5, 0.45, 0.3, 0.1)
    result = coefficient_panels.arm_coefficients(q, qd, masses, lengths, payload=1.5)
    robot = paper_arm(masses=masses, lengths=lengths, payload=1.5)
    np.testing.assert_allclose(result["D"], robot.inertia_matrix(q))
    np.testing.assert_allclose(result["h"], robot.velocity_terms(q, qd))
    np.testing.assert_allclose(result["C"], robot.gravity_terms(q))
    assert abs(result["C"][0]) < 1e-12  # joint 1 is vertical


def test_arm_coefficients_payload_adds_inertia_and_gravity():
    q, qd = np.radians([10.0, 20.0, -30.0, 15.0]), np.zeros(4)
    bare, loaded = coefficient_panels.arm_coefficients(q, qd), coefficient_panels.arm_coefficients(q, qd, payload=2.0)
    assert np.all(np.linalg.eigvalsh(loaded["D"] - bare["D"]) >= -1e-12)
    assert np.all(loaded["C"][1:] > bare["C"][1:])
    np.testing.assert_allclose(bare["h"], 0.0, atol=1e-12)  # at rest there are no velocity terms


# -- panels ---------------------------------------------------------------------------------
def test_slider():
    s = slider("q1", 10.0, -180.0, 180.0, 1.0, "°")
    assert (s.description, s.value, s.min, s.max, s.continuous_update) == ("q1 (°)", 10.0, -180.0, 180.0, False)
    with pytest.raises(LedlibError, match=r"value 30.0 kg is outside \[0.0, 20.0\]"):
        slider("m", 30.0, 0.0, 20.0, 0.1, "kg")


def test_panel_runs_its_callback_once_with_the_defaults_then_on_every_change():
    calls = []

    def compute(a, b):
        calls.append((a, b))
        return a + b

    fig = Figure()
    panel = Panel({"a": slider("a", 1.0, 0.0, 5.0, 0.5), "b": slider("b", 2.0, 0.0, 5.0, 0.5)},
                          compute, lambda r: (f"sum {r}", [fig]), columns=2, title="demo")
    assert calls == [(1.0, 2.0)]
    assert (panel.result, panel.text, panel.figures) == (3.0, "sum 3.0", [fig])
    panel.controls["b"].value = 4.5
    assert calls[-1] == (1.0, 4.5) and panel.text == "sum 5.5"
    assert panel.values() == {"a": 1.0, "b": 4.5}
    assert panel.output in panel.children  # the panel is the widget the notebook displays


def test_joint_angles_panel():
    panel = kinematics_panels.joint_angles_panel(q_deg=(0.0, 30.0, -60.0, 30.0))
    assert list(panel.controls) == ["q1", "q2", "q3", "q4"]
    assert all(c.continuous_update is False for c in panel.controls.values())
    _, tool = panel.result
    np.testing.assert_allclose(tool, tool_closed_form(np.radians([0.0, 30.0, -60.0, 30.0])), atol=1e-12)
    assert len(panel.figures) == 1 and len(panel.figures[0].axes) == 2
    panel.controls["q1"].value = 90.0
    _, tool = panel.result
    np.testing.assert_allclose(tool, tool_closed_form(np.radians([90.0, 30.0, -60.0, 30.0])), atol=1e-12)
    _, y, z = tool
    assert panel.text == f"tool at x = 0.000 m, y = {y:.3f} m, z = {z:.3f} m"


def test_joint_angles_panel_3d_and_locked_robot():
    locked = paper_arm().lock(2, at=0.3)
    panel = kinematics_panels.joint_angles_panel(locked, q_deg=(0.0, 0.0, 0.0), views=("3d",))
    assert list(panel.controls) == ["q1", "q3", "q4"]  # joints keep their numbers
    assert panel.figures[0].axes[0].name == "3d"


def test_joint_angles_panel_rejects_bad_input():
    with pytest.raises(LedlibError, match="3 angles given for 4 joints"):
        kinematics_panels.joint_angles_panel(q_deg=(0.0, 0.0, 0.0))
    with pytest.raises(LedlibError, match="revolute joints only"):
        kinematics_panels.joint_angles_panel(Manipulator([Link(joint="prismatic")]), q_deg=(0.0,))


def test_link_inertia_panel():
    panel = inertia_panels.link_inertia_panel(mass=5.0, length=0.4)
    np.testing.assert_allclose(panel.result, inertia_panels.rod_link_inertia(5.0, 0.4))
    panel.controls["length"].value = 0.8
    np.testing.assert_allclose(panel.result, inertia_panels.rod_link_inertia(5.0, 0.8))
    assert panel.result[0, 0] == pytest.approx(5.0 * 0.8**2 / 3)
    assert "-0.0000" not in panel.text and panel.text.startswith("J_i (kg·m², kg·m, kg) =")


def test_coefficients_panel():
    q, qd = np.radians([30.0, 40.0, -70.0, 20.0]), np.array([0.5, -0.8, 1.2, 0.6])
    panel = coefficient_panels.coefficients_panel(q, qd)
    assert list(panel.controls) == ["m1", "m2", "m3", "m4", "l1", "l2", "l3", "l4", "payload"]
    assert all(c.continuous_update is False for c in panel.controls.values())
    expected = coefficient_panels.arm_coefficients(q, qd)
    for key in "DhC":
        np.testing.assert_allclose(panel.result[key], expected[key])
    panel.controls["payload"].value = 3.0
    panel.controls["l3"].value = 0.5
    expected = coefficient_panels.arm_coefficients(q, qd, lengths=(0.40, 0.40, 0.5, 0.15), payload=3.0)
    for key in "DhC":
        np.testing.assert_allclose(panel.result[key], expected[key])
    assert "C is gravity" in panel.text
    assert len(panel.figures[0].axes) == 3


# -- panels redraw in place ------------------------------------------------------------------
def _pixels(fig):
    """The figure as the panel shows it (its PNG), RGB, as int."""
    return np.asarray(Image.open(io.BytesIO(figure_png(fig))).convert("RGB")).astype(int)


def _arm_picture(fig):
    """What an arm figure shows, per axes: its limits, the points of every line, the frame numbers' places."""
    def points(artist):
        return np.round(np.stack(artist.get_data_3d(), axis=1) if hasattr(artist, "get_data_3d")
                        else artist.get_xydata(), 12).tolist()

    def place(text):
        return np.round(text.get_position_3d() if hasattr(text, "get_position_3d") else text.get_position(),
                        12).tolist()

    limits = ("get_xlim", "get_ylim", "get_zlim")
    return [([np.round(getattr(ax, name)(), 12).tolist() for name in limits if hasattr(ax, name)],
             [points(line) for line in ax.get_lines()], [place(text) for text in ax.texts]) for ax in fig.axes]


@pytest.mark.parametrize("views", [("side", "top"), ("3d",)])
def test_joint_angles_panel_moves_the_arm_in_its_figure_as_a_new_figure_would_draw_it(views):
    panel = kinematics_panels.joint_angles_panel(q_deg=(0.0, 30.0, -60.0, 30.0), views=views)
    fig = panel.figures[0]
    _pixels(fig)  # shown once with the defaults
    q_deg = (40.0, 75.0, -120.0, 100.0)
    for control, value in zip(panel.controls.values(), q_deg, strict=True):
        control.value = value
    assert panel.figures[0] is fig
    links = fig.axes[0].get_lines()[0]
    points = np.stack(links.get_data_3d(), axis=1) if views == ("3d",) else links.get_xydata()
    expected = tool_closed_form(np.radians(q_deg))
    np.testing.assert_allclose(points[-1], expected[[0, 2]] if views[0] == "side" else expected, atol=1e-12)
    fresh = kinematics_panels.joint_angles_panel(q_deg=q_deg, views=views).figures[0]
    shown, new = _pixels(fig), _pixels(fresh)  # both drawn once: as the panel shows them
    assert _arm_picture(fig) == _arm_picture(fresh)  # the limits (after the equal aspect), lines, frame numbers
    if "3d" not in views:  # a 3-D Axes is not drawn quite the same twice (matplotlib): its pixels are not compared
        assert np.abs(shown - new).max() <= 2


def test_coefficients_panel_updates_its_figure_as_the_payload_and_a_mass_change():
    q, qd = np.radians([30.0, 40.0, -70.0, 20.0]), np.array([0.5, -0.8, 1.2, 0.6])
    panel = coefficient_panels.coefficients_panel(q, qd)
    fig = panel.figures[0]
    _pixels(fig)
    before = panel.result
    panel.controls["payload"].value = 4.0
    assert panel.figures[0] is fig
    ax_d, ax_h, ax_c = fig.axes[:3]
    gravity = [bar.get_height() for bar in ax_c.patches[:4]]   # then the defaults' outlines
    reach = tool_closed_form(q)[:2] @ [np.cos(q[0]), np.sin(q[0])]  # horizontal tool distance from joint 1's axis
    assert gravity[1] - before["C"][1] == pytest.approx(4.0 * 9.81 * reach, rel=1e-9)  # C2 carries m g r more
    np.testing.assert_allclose(gravity, panel.result["C"])
    np.testing.assert_allclose([text.get_position()[1] for text in ax_c.texts], gravity, atol=1e-9)  # on the bars
    np.testing.assert_allclose([bar.get_height() for bar in ax_h.patches[:4]], panel.result["h"])
    (image,) = ax_d.get_images()
    np.testing.assert_allclose(image.get_array(), panel.result["D"])
    assert image.get_clim() == (-np.abs(before["D"]).max(), np.abs(before["D"]).max())  # the defaults' scale
    panel.controls["m3"].value = 12.0
    values = {name: control.value for name, control in panel.controls.items()}
    fresh = coefficient_panels.coefficients_panel(q, qd, masses=[values[f"m{j}"] for j in range(1, 5)],
                                                  lengths=[values[f"l{j}"] for j in range(1, 5)],
                                                  payload=values["payload"]).figures[0]
    for mine, new in zip(fig.axes[1:3], fresh.axes[1:3], strict=True):  # bars and numbers as a new figure's
        heights = [[bar.get_height() for bar in ax.patches[:4]] for ax in (mine, new)]
        np.testing.assert_allclose(*heights)
        assert [t.get_text() for t in mine.texts] == [t.get_text() for t in new.texts]


def test_png_draws_the_figure_as_savefig_does_and_keeps_its_dpi():
    panel = coefficient_panels.coefficients_panel(np.radians([30.0, 40.0, -70.0, 20.0]), np.zeros(4))
    fig = panel.figures[0]
    saved = io.BytesIO()
    fig.savefig(saved, format="png", dpi=100)
    shown = _pixels(fig)
    assert np.abs(shown - np.asarray(Image.open(saved).convert("RGB")).astype(int)).max() <= 2
    small, saved_small = Image.open(io.BytesIO(figure_png(fig, dpi=72))), io.BytesIO()
    fig.savefig(saved_small, format="png", dpi=72)
    assert small.size == Image.open(saved_small).size == (792, 244) and fig.dpi == 100
    assert np.array_equal(_pixels(fig), shown)  # a redraw of an unchanged figure is the same picture


@pytest.mark.parametrize("build", [
    lambda: kinematics_panels.joint_angles_panel(q_deg=(20.0, 60.0, -100.0, 45.0)),
    lambda: coefficient_panels.coefficients_panel(np.radians([30.0, 40.0, -70.0, 20.0]), np.ones(4))])
def test_titles_fixed_at_the_top_are_where_matplotlib_would_place_them(build):
    fig = build().figures[0]
    fixed = _pixels(fig)
    for ax in fig.axes:
        ax.set_title(ax.get_title())  # automatic again: searched for at every draw
        ax.set_subplotspec(ax.get_subplotspec())  # laid out from the start, as the first time
    fig.set_layout_engine("constrained")  # a figure whose layout was kept is laid out again too
    assert np.abs(_pixels(fig) - fixed).max() <= 2


def test_arm_panel_keeps_its_scale_whatever_the_pose():
    """Issue: fixed axis limits, so a change of angle moves the arm, not the axes (±reach, m)."""
    panel = kinematics_panels.joint_angles_panel()
    fig = panel.figures[0]
    limits = [(ax.get_xlim(), ax.get_ylim()) for ax in fig.axes]
    reach = kinematics_panels.reach_m(paper_arm())
    assert all(np.isclose(x[1], 1.05 * reach) and np.isclose(y[1], 1.05 * reach) for x, y in limits)
    before = fig.axes[0].lines[0].get_xydata().copy()
    panel.controls["q2"].value = -80.0
    assert panel.figures[0] is fig and [(ax.get_xlim(), ax.get_ylim()) for ax in fig.axes] == limits
    assert not np.allclose(fig.axes[0].lines[0].get_xydata(), before)  # the arm moved in the fixed axes


def test_coefficient_panel_keeps_the_defaults_as_reference():
    """Issue: a payload change must be visible: D's colour scale stays, h and C keep the default bars as outlines."""
    panel = coefficient_panels.coefficients_panel(np.radians([30.0, 40.0, -70.0, 20.0]), np.ones(4))
    fig = panel.figures[0]
    ax_d, _, ax_c = fig.axes[:3]
    clim = ax_d.images[0].get_clim()
    default_c = np.array([patch.get_height() for patch in ax_c.patches[4:]])   # the dashed outlines
    panel.controls["payload"].value = 3.0
    assert ax_d.images[0].get_clim() == clim
    np.testing.assert_allclose([patch.get_height() for patch in ax_c.patches[4:]], default_c)
    grown = np.array([patch.get_height() for patch in ax_c.patches[:4]])
    np.testing.assert_allclose(grown, panel.result["C"])
    assert grown[1] > default_c[1] + 10   # joint 2 carries 3 kg at 0.9 m: about 26 N·m more than its outline
