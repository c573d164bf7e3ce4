"""Workcell file validation, capsule geometry and the segment–segment distance."""

import re

import numpy as np
import pytest

from ledlib import LedlibError, paper_arm
from ledlib.data import resolve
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


def test_segment_distance_batched_against_dense_sampling():
    rng = np.random.default_rng(7)
    P0, P1, Q0, Q1 = (rng.normal(size=(100, 3)) for _ in range(4))
    distance, _, _ = segment_distance(P0, P1, Q0, Q1)
    u = np.linspace(0, 1, 151)
    A = P0[:, None, :] + u[None, :, None] * (P1 - P0)[:, None, :]
    B = Q0[:, None, :] + u[None, :, None] * (Q1 - Q0)[:, None, :]
    brute = np.linalg.norm(A[:, :, None, :] - B[:, None, :, :], axis=-1).min(axis=(1, 2))
    assert np.all(distance <= brute + 1e-12)
    assert np.all(brute - distance < 0.02)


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
