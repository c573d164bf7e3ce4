"""Workcell file validation, capsule geometry and the segment–segment distance."""

import re

import numpy as np
import pytest

from ledlib import LedlibError, paper_arm
from ledlib.files import resolve
from ledlib.workcell import Obstacle, clearance, link_segments, load_workcell, segment_distance

WORKCELL = resolve("data/workcell.toml")


@pytest.mark.parametrize("p0, p1, q0, q1, expected", [
    ([0, 0, 0], [1, 0, 0], [0.5, -1, 1], [0.5, 1, 1], 1.0),          # skew, perpendicular, interior points
    ([0, 0, 0], [1, 0, 0], [0.5, -1, 0], [0.5, 1, 0], 0.0),          # crossing
    ([0, 0, 0], [1, 0, 0], [0.2, 0.3, 0], [0.8, 0.3, 0], 0.3),       # parallel, overlapping
    ([0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0], 1.0),               # collinear, apart
    ([0, 0, 0], [1, 0, 0], [1.3, 0.4, 0], [2, 0.4, 0], 0.5),         # parallel, offset past the end: 3-4-5
    ([0, 0, 0], [1, 0, 0], [2, 1, 0], [3, 5, 0], np.sqrt(2)),        # end point to end point
    ([0, 0, 0], [1, 0, 0], [0.5, 0, 2], [0.5, 0, 2], 2.0),           # point above the interior
    ([0, 0, 0], [0, 0, 0], [3, 4, 0], [3, 4, 0], 5.0),               # two points
    ([1, 1, 1], [1, 1, 1], [0, 0, 0], [2, 0, 0], np.sqrt(2)),        # point to segment
    ([0, 0, 0], [1, 0, 0], [-1, 0, 1], [-1, 0, 1], np.sqrt(2)),      # point beyond the start
])
def test_segment_distance_hand_cases(p0, p1, q0, q1, expected):
    distance, s, t = segment_distance(p0, p1, q0, q1)
    assert float(distance) == pytest.approx(expected, abs=1e-12)
    # the parameters really give points at that distance
    a = np.add(p0, s * np.subtract(p1, p0))
    b = np.add(q0, t * np.subtract(q1, q0))
    assert np.linalg.norm(a - b) == pytest.approx(expected, abs=1e-12)
    # symmetric in the two segments
    assert float(segment_distance(q0, q1, p0, p1)[0]) == pytest.approx(expected, abs=1e-12)


def _point_to_segment(x, q0, q1):
    """Exact distance from points x (..., 3) to segments q0-q1 (..., 3), by projection."""
    d = q1 - q0
    e = np.einsum("...i,...i", d, d)
    t = np.clip(np.einsum("...i,...i", x - q0, d) / np.where(e > 0, e, 1.0), 0.0, 1.0)
    return np.linalg.norm(x - (q0 + t[..., None] * d), axis=-1)


def _reference_distance(p0, p1, q0, q1, iterations=100):
    """Minimise f(s) = distance(p0 + s (p1 - p0), segment q0-q1) over s in [0, 1] by ternary search.

    f is convex (the distance to a convex set along a line), so ternary search converges to the
    minimum; after 100 steps the bracket is (2/3)^100 ~ 2e-18 wide, and f is |p1 - p0|-Lipschitz,
    so the result is exact to rounding (~1e-15 m for unit-sized segments).
    """
    lo, hi = np.zeros(p0.shape[:-1]), np.ones(p0.shape[:-1])
    f = lambda s: _point_to_segment(p0 + s[..., None] * (p1 - p0), q0, q1)  # noqa: E731
    for _ in range(iterations):
        m1, m2 = lo + (hi - lo) / 3, hi - (hi - lo) / 3
        right = f(m1) <= f(m2)  # the minimum is not beyond m2
        hi, lo = np.where(right, m2, hi), np.where(right, lo, m1)
    return f(0.5 * (lo + hi))


def test_segment_distance_batched_against_a_reference_minimisation():
    rng = np.random.default_rng(7)
    n = 400
    P0, P1, Q0 = (rng.normal(size=(n, 3)) for _ in range(3))
    Q1 = rng.normal(size=(n, 3))
    # degenerate kinds too: exactly and nearly parallel, collinear, a near-point, a point
    Q1[:50] = Q0[:50] + (P1 - P0)[:50] * rng.uniform(-2, 2, (50, 1))
    Q1[50:100] = Q0[50:100] + (P1 - P0)[50:100] * rng.uniform(-2, 2, (50, 1)) + rng.normal(size=(50, 3)) * 1e-7
    Q0[100:150] = P0[100:150] + (P1 - P0)[100:150] * 1.5
    Q1[100:150] = P0[100:150] + (P1 - P0)[100:150] * 2.5
    Q1[150:200] = Q0[150:200] + rng.normal(size=(50, 3)) * 1e-9
    P1[200:250] = P0[200:250]
    distance, s, t = segment_distance(P0, P1, Q0, Q1)
    error = np.abs(distance - _reference_distance(P0, P1, Q0, Q1))
    exact = np.r_[0:50, 100:150, 200:n]  # generic, exactly parallel, collinear, point: exact to rounding
    assert error[exact].max() < 1e-12
    # nearly parallel (angle ~1e-7 rad): segment_distance takes sin² of the angle below 1e-12 as
    # parallel, which moves the closest points by at most sin(angle) ~ 1e-6 times the length
    length = np.maximum(np.linalg.norm(P1 - P0, axis=1), np.linalg.norm(Q1 - Q0, axis=1))
    assert np.all(error[50:100] <= 1e-6 * length[50:100])
    # a near-point segment (length ~1e-9 m): off by at most its length
    assert np.all(error[150:200] <= np.linalg.norm(Q1 - Q0, axis=1)[150:200] + 1e-12)
    # and s, t name points at that distance
    gap = P0 + s[:, None] * (P1 - P0) - (Q0 + t[:, None] * (Q1 - Q0))
    assert np.allclose(np.linalg.norm(gap, axis=1), distance, atol=1e-12)


def test_link_segments_and_clearance_shapes():
    robot = paper_arm()
    q = np.zeros((5, 4))
    starts, ends = link_segments(robot.fkine(q))
    assert starts.shape == ends.shape == (5, 4, 3)
    assert np.allclose(starts[:, 1], [0, 0, 0.4]) and np.allclose(ends[:, 3], [0.9, 0, 0.4])
    ball = Obstacle("ball", (0.6, 0.0, 0.6), (0.6, 0.0, 0.6), 0.1)  # 0.2 m above link 3
    c = clearance(robot.fkine(q), [0.05, 0.05, 0.04, 0.03], ball)
    assert c.shape == (5, 4) and np.allclose(c[:, 2], 0.2 - 0.04 - 0.1)
    with pytest.raises(LedlibError, match="3 link radii given for 4 links"):
        clearance(robot.fkine(q), [0.05, 0.05, 0.04], ball)


def test_default_workcell_loads():
    cell = load_workcell()
    assert set(cell.points) == {*map(str, range(1, 10)), "P"}
    assert all(p[2] == cell.working_height_m for p in cell.points.values())
    assert cell.tool_pitch_rad == pytest.approx(-np.pi / 2)
    assert cell.route_points("1") == ["1", "2", "3", "4", "5", "6", "7", "P", "9"]
    assert cell.route_points("2") == cell.route_points("direct") == ["1", "2", "3", "4", "5", "6", "7", "9"]
    # 7 and 9 lie at the same distance from the joint-1 axis (case II releases in the tool-down posture)
    assert np.hypot(*cell.points["7"][:2]) == pytest.approx(np.hypot(*cell.points["9"][:2]), abs=1e-12)
    # point 8 is on the direct line 7-9
    p7, p8, p9 = (cell.points[n] for n in "789")
    assert np.linalg.norm(np.cross(p8 - p7, p9 - p7)) < 1e-12


def edited(tmp_path, old, new, count=1):
    text = WORKCELL.read_text()
    assert old in text, old
    path = tmp_path / "cell.toml"
    path.write_text(text.replace(old, new, count))
    return path


@pytest.mark.parametrize("old, new, message", [
    ('"P" = { xy_m = [0.710, 0.000]', '"Q" = { xy_m = [0.710, 0.000]', r"\[points\]: missing points 'P'"),
    ('"3" = { xy_m = [0.420, -0.550] }', '"3" = { xy_m = [0.420] }', r"\[points\] entry '3': field 'xy_m'"),
    ('"4" = { xy_m = [0.420, -0.420] }', '"4" = { xy_m = [0.420, -0.420], z_m = 1 }',
     r"\[points\] entry '4': unknown field 'z_m'"),
    ("radius_m = 0.04", "radius_m = -0.04", r"\[obstacle\]: field 'radius_m': -0.04 must be > 0"),
    ('shape = "capsule"', 'shape = "box"', r"\[obstacle\]: field 'shape': 'box' is not 'capsule'"),
    ("start_m = [0.26, -0.05, 0.58]", "start_m = [0.26, -0.05]", r"\[obstacle\]: field 'start_m'"),
    ("radius_m = [0.060, 0.050, 0.040, 0.030]", "radius_m = [0.06, 0.05]", r"\[link_radii\]: field 'radius_m'"),
    ("max_speed_m_s = 0.5", 'max_speed_m_s = "fast"', r"\[time_law\]: field 'max_speed_m_s'"),
    ("rate_hz = 100.0", "", r"\[time_law\]: missing field 'rate_hz'"),
    ('case_1 = ["7", "P", "9"]', 'case_1 = ["7", "X", "9"]', r"\[route\]: field 'case_1': unknown point 'X'"),
    ('case_2 = ["7", "9"]', 'case_2 = ["6", "9"]', r"\[route\]: field 'case_2': must start at the last point"),
    ('case_2 = ["7", "9"]', 'case_2 = ["7", "8", "9"]', r"\[route\]: field 'case_2': the locked move is one"),
    ("working_height_m = 0.10", "working_height_m = true", r"field 'working_height_m'"),
    ('name = "paper_section_5"', 'nmae = "paper_section_5"', r"unknown field 'nmae'"),
    ("[time_law]", "[time_laws]", r"unknown field 'time_laws'"),
    ("start_m = [0.26, -0.05, 0.58]", "", r"\[obstacle\]: missing field 'start_m'"),
    ("end_m = [0.26, 0.05, 0.58]", "", r"\[obstacle\]: missing field 'end_m'"),
    ('shape = "capsule"', "", r"\[obstacle\]: missing field 'shape'"),
    ('kind = "quintic"', "", r"\[time_law\]: missing field 'kind'"),
    ("radius_m = [0.060, 0.050, 0.040, 0.030]", "", r"\[link_radii\]: missing field 'radius_m'"),
    ('before = ["1", "2", "3", "4", "5", "6", "7"]', "", r"\[route\]: missing field 'before'"),
    ("after = []", "", r"\[route\]: missing field 'after'"),
    ('direct = ["7", "9"]', "", r"\[route\]: missing field 'direct'"),
    ('"2" = { xy_m = [0.300, -0.620] }', '"2" = { note = "no coordinates" }',
     r"\[points\] entry '2': missing field 'xy_m'"),
])
def test_bad_files_name_file_entry_field(tmp_path, old, new, message):
    path = edited(tmp_path, old, new)
    with pytest.raises(LedlibError, match=re.escape(str(path)) + ".*" + message):
        load_workcell(path)


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(LedlibError, match="file not found"):
        load_workcell(tmp_path / "nothing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("points = [")
    with pytest.raises(LedlibError, match="not valid TOML"):
        load_workcell(bad)


def test_zero_length_segment_is_a_one_line_error(tmp_path):
    path = edited(tmp_path, '"7" = { xy_m = [0.505, -0.455]', '"7" = { xy_m = [0.600, -0.350]')  # = point 6
    with pytest.raises(LedlibError) as err:
        load_workcell(path)
    message = str(err.value)
    assert "\n" not in message
    assert re.search(re.escape(str(path)) + r": \[route\]: field 'before': points '6' and '7' have the same "
                     r"coordinates \[0\.6, -0\.35\] m, a zero-length segment", message)
