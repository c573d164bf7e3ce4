"""The quintic time law and sampled paths: boundary values and C² continuity at via points."""

import numpy as np
import pytest

from ledlib import LedlibError
from ledlib.workcell.trajectory import (
    QUINTIC_PEAK_ACCELERATION,
    QUINTIC_PEAK_SPEED,
    cartesian_path,
    joint_path,
    limited_durations,
    quintic,
    snap_durations,
    time_grid,
)


def test_quintic_boundary_values_and_peaks():
    s, ds, dds = quintic([0.0, 1.0])
    assert s.tolist() == [0.0, 1.0] and ds.tolist() == [0.0, 0.0] and dds.tolist() == [0.0, 0.0]
    tau = np.linspace(0, 1, 100001)
    s, ds, dds = quintic(tau)
    assert np.isclose(ds.max(), QUINTIC_PEAK_SPEED) and np.isclose(np.abs(dds).max(), QUINTIC_PEAK_ACCELERATION)
    assert np.all(np.diff(s) >= 0)
    # the derivatives are those of s
    assert np.allclose(np.gradient(s, tau), ds, atol=1e-4) and np.allclose(np.gradient(ds, tau), dds, atol=1e-3)


def test_path_is_c2_across_via_points():
    points = [[0.5, -0.3, 0.1], [0.6, 0.0, 0.1], [0.5, 0.3, 0.1], [0.4, 0.3, 0.1]]
    rate = 1000.0
    path = cartesian_path(points, [0.8, 1.0, 0.5], rate)
    dt = 1 / rate
    assert np.allclose(path.x[0], points[0]) and np.allclose(path.x[-1], points[-1])
    for k, t_via in enumerate(path.starts):
        i = round(t_via * rate)
        assert np.allclose(path.x[i], points[k], atol=1e-15)  # every via point is a sample
        assert np.all(path.xd[i] == 0) and np.all(path.xdd[i] == 0)  # at rest, zero acceleration
    # no jumps anywhere, via points included: each sample-to-sample change is bounded by the
    # peak of the next derivative times the step (peak jerk of a quintic: 60 L / T³)
    lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
    jerk = (60 * lengths / np.array([0.8, 1.0, 0.5]) ** 3).max()
    for series, rate_of_change in ((path.x, np.abs(path.xd).max()), (path.xd, np.abs(path.xdd).max()),
                                   (path.xdd, jerk)):
        assert np.abs(np.diff(series, axis=0)).max() <= rate_of_change * dt * (1 + 1e-9)
    # velocity and acceleration are the derivatives of the samples
    assert np.allclose(np.gradient(path.x, dt, axis=0)[2:-2], path.xd[2:-2], atol=1e-5)
    inside = np.ones(len(path.t), dtype=bool)  # the jerk jumps at via points: skip them for d/dt of xd
    inside[np.rint(path.starts * rate).astype(int)] = False
    inside[[0, -1]] = False
    assert np.allclose(np.gradient(path.xd, dt, axis=0)[inside], path.xdd[inside], atol=1e-3)
    # straight lines: between via points the path stays on the chord
    seg = path.segment == 1
    chord = np.subtract(points[2], points[1])
    offsets = path.x[seg] - points[1]
    assert np.allclose(np.cross(offsets, chord), 0, atol=1e-15)


def test_joint_path_and_grid():
    path = joint_path([[0, 0], [1, 2], [0, 0]], [1.0, 1.0], 50)
    assert path.x.shape == (101, 2) and path.t[-1] == pytest.approx(2.0)
    assert np.allclose(path.x[50], [1, 2]) and np.all(path.xd[50] == 0)
    grid = time_grid([0.333], 10)
    assert grid.t[-1] == pytest.approx(0.4) and grid.s[-1] == 1.0


def test_durations_respect_limits():
    lengths = np.array([0.1, 0.874])
    T = limited_durations(lengths, 0.5, 2.0, 0.0)
    assert np.all(QUINTIC_PEAK_SPEED * lengths / T <= 0.5 + 1e-12)
    assert np.all(QUINTIC_PEAK_ACCELERATION * lengths / T**2 <= 2.0 + 1e-12)
    assert snap_durations([0.101], 100).tolist() == [0.11]


@pytest.mark.parametrize("bad", [[0.0], [-1.0], [np.nan]])
def test_bad_durations_are_errors(bad):
    with pytest.raises(LedlibError, match="durations"):
        snap_durations(bad, 100)


def test_mismatched_points_and_durations():
    with pytest.raises(LedlibError, match="3 via points, so 2 durations, got 1"):
        cartesian_path(np.zeros((3, 3)), [1.0], 100)
    with pytest.raises(LedlibError, match="rate_hz"):
        cartesian_path(np.zeros((2, 3)), [1.0], 0)


def test_zero_duration_error_is_one_line():
    points = np.array([[0.3, -0.5, 0.1], [0.3, -0.6, 0.1], [0.4, -0.5, 0.1], [0.4, -0.4, 0.1], [0.5, -0.3, 0.1],
                       [0.6, -0.3, 0.1], [0.6, -0.3, 0.1], [0.5, 0.4, 0.1], [0.5, 0.5, 0.1]])  # 6 == 5: zero length
    durations = limited_durations(np.linalg.norm(np.diff(points, axis=0), axis=1), 0.5, 2.0, 0.0)
    with pytest.raises(LedlibError, match=r"segment 5 \(0-based\) has 0 s") as err:
        cartesian_path(points, durations, 100)
    assert "\n" not in str(err.value)
