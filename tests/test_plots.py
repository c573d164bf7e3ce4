"""ledlib.viz: each function draws the given arrays, and says clearly what it cannot draw."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from ledlib import LedlibError, paper_arm
from ledlib.viz import arm, matrices, series

Q = np.radians([30.0, 40.0, -70.0, 20.0])


@pytest.fixture
def frames():
    return paper_arm().fkine(Q)


def axes(projection=None):
    return Figure().add_subplot(projection=projection)


@pytest.mark.parametrize(("view", "dims"), [("side", (0, 2)), ("top", (0, 1))])
def test_draw_arm_2d_projects_the_frame_origins(frames, view, dims):
    ax = axes()
    line = arm.draw_arm(ax, frames, view=view)
    np.testing.assert_allclose(line.get_xydata(), frames[:, :3, 3][:, dims])
    assert ax.get_xlabel() == f"{'xyz'[dims[0]]}$_0$ (m)"
    assert [t.get_text() for t in ax.texts] == [f" {i}" for i in range(5)]


def test_draw_arm_3d(frames):
    ax = axes("3d")
    line = arm.draw_arm(ax, frames, view="3d")
    x, y, z = line.get_data_3d()
    np.testing.assert_allclose(np.stack([x, y, z], axis=1), frames[:, :3, 3])


def test_draw_arm_frame_axes_draw_three_segments_per_frame(frames):
    ax = axes()
    arm.draw_arm(ax, frames, view="side", annotate=False)
    plain = len(ax.lines)
    ax = axes()
    arm.draw_arm(ax, frames, view="side", frame_axes=0.05, annotate=False)
    assert len(ax.lines) == plain + 3 * len(frames)
    assert not ax.texts


def test_draw_arm_several_poses_on_one_axes(frames):
    ax = axes()
    arm.draw_arm(ax, frames, label="a", alpha=0.3)
    arm.draw_arm(ax, paper_arm().fkine(np.zeros(4)), color="C1", label="b")
    ax.legend()
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["a", "b"]


@pytest.mark.parametrize(("view", "projection", "message"), [
    ("front", None, "view 'front' is not one of"),
    ("3d", None, "needs a 3-D Axes"),
    ("side", "3d", "needs a 2-D Axes"),
])
def test_draw_arm_rejects_bad_views(frames, view, projection, message):
    with pytest.raises(LedlibError, match=message):
        arm.draw_arm(axes(projection), frames, view=view)


def test_draw_arm_rejects_bad_frames():
    with pytest.raises(LedlibError, match=r"frames has shape \(4, 4\)"):
        arm.draw_arm(axes(), np.eye(4))


def test_show_matrix_writes_every_value_without_negative_zero():
    ax = axes()
    M = np.array([[1.5, -0.0], [0.0, -2.25]])
    image = matrices.show_matrix(ax, M, labels=["q1", "q2"], fmt="{:.2f}", title="D", unit="kg·m²")
    assert [t.get_text() for t in ax.texts] == ["1.50", "0.00", "0.00", "-2.25"]
    assert image.get_clim() == (-2.25, 2.25)
    assert [t.get_text() for t in ax.get_yticklabels()] == ["q1", "q2"]
    assert ax.get_title() == "D [kg·m²]"


def test_rounding_residue_is_written_as_zero():
    ax = axes()
    matrices.show_matrix(ax, [[1.5, 5.2e-17], [-1.4e-17, 0.4]])
    assert [t.get_text() for t in ax.texts] == ["1.5", "0", "0", "0.4"]
    ax = axes()
    matrices.show_vector(ax, [-3e-17, 31.0])
    assert [t.get_text() for t in ax.texts] == ["0", "31"]


def test_show_matrix_rectangular_and_separate_labels():
    ax = axes()
    matrices.show_matrix(ax, np.ones((2, 3)), labels=(["a", "b"], ["x", "y", "z"]))
    assert [t.get_text() for t in ax.get_xticklabels()] == ["x", "y", "z"]
    assert [t.get_text() for t in ax.get_yticklabels()] == ["a", "b"]
    ax = axes()
    matrices.show_matrix(ax, np.zeros((2, 3)))  # all zero: still a valid colour scale
    assert [t.get_text() for t in ax.get_xticklabels()] == ["1", "2", "3"]


def test_show_matrix_rejects_bad_input():
    with pytest.raises(LedlibError, match="expected a 2-D matrix"):
        matrices.show_matrix(axes(), np.zeros(3))
    with pytest.raises(LedlibError, match="3 labels given for 2 entries"):
        matrices.show_matrix(axes(), np.eye(2), labels=["a", "b", "c"])


def test_show_vector():
    ax = axes()
    bars = matrices.show_vector(ax, [-1.0, 0.0, 2.5], labels=["1", "3", "4"], unit="N·m", title="C")
    assert [b.get_height() for b in bars] == [-1.0, 0.0, 2.5]
    assert [t.get_text() for t in ax.texts] == ["-1", "0", "2.5"]
    assert ax.get_ylabel() == "N·m"
    with pytest.raises(LedlibError, match="expected a 1-D array"):
        matrices.show_vector(axes(), np.eye(2))


def test_plot_cost_by_joints():
    ax = axes()
    joints = [1, 2, 4, 8]
    lines = series.plot_cost_by_joints(ax, joints, {"L-E": [1, 4, 16, 64], "N-E": [1, 2, 4, 8]},
                                      fits={"L-E": (2.0, 1.0)})
    assert len(lines) == 2
    assert (ax.get_xscale(), ax.get_yscale()) == ("log", "log")
    fit = [line for line in ax.lines if line.get_linestyle() == "--"]
    assert len(fit) == 1
    np.testing.assert_allclose(fit[0].get_ydata(), fit[0].get_xdata() ** 2)
    with pytest.raises(LedlibError, match="series 'x' has shape"):
        series.plot_cost_by_joints(axes(), joints, {"x": [1, 2]})


def test_draw_box_section():
    ax = axes()
    patch = arm.draw_box_section(ax, 0.10, 0.08, 0.006)
    vertices = patch.get_path().vertices
    assert vertices[:, 0].max() == pytest.approx(0.05)
    assert vertices[:, 1].max() == pytest.approx(0.04)
    assert "100 × 80 mm, wall 6 mm" in ax.get_title()
    with pytest.raises(LedlibError, match="wall"):
        arm.draw_box_section(axes(), 0.1, 0.1, 0.06)


def test_pair_panels_are_titled_in_mathtext_and_a_constant_one_has_no_offset_clutter():
    from matplotlib.figure import Figure

    fig = Figure()
    axes = fig.subplots(1, 2)
    values = np.zeros((3, 4, 4))
    values[:, 3, 3] = 0.01125 + np.array([0.0, 1e-17, -1e-17])  # D44: constant up to rounding
    values[:, 1, 2] = [0.0, 1.0, 2.0]
    series.plot_pairs(axes, [0.0, 1.0, 2.0], values, [(4, 4), (2, 3)], "kg·m²")
    assert [ax.get_title() for ax in axes] == ["$D_{44}$", "$D_{23}$"]
    fig.canvas.draw()
    assert axes[0].yaxis.get_offset_text().get_text() == ""
    low, high = axes[0].get_ylim()
    assert low < 0.01125 < high and np.isclose(high - low, 0.1 * 0.01125)
    series.plot_pairs(axes[1:], [0.0, 1.0, 2.0], values, [(2, 3)], "N·m", symbol=r"$D_{{{i}{j}}}\,\ddot q_{{{j}}}$")
    assert axes[1].get_title() == r"$D_{23}\,\ddot q_{3}$"
