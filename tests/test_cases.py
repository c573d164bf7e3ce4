"""The section-5 cases end to end: CLI, CSV, dynamics identity, locking, clearance claims."""

import dataclasses
import os
import stat
import tomllib

import numpy as np
import pytest

from ledlib import LedlibError, paper_arm
from ledlib.__main__ import main
from ledlib.cases import CSV_COLUMNS, build_case, min_clearance, nearest_point, summary, torque_stats, write_csv
from ledlib.files import resolve

CASE_IDS = ("1", "2", "direct")


@pytest.fixture(scope="module")
def csvs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cases")
    tables = {}
    for case in CASE_IDS:
        path = folder / f"case_{case}.csv"
        assert main(["case", case, "--csv", str(path)]) == 0
        header = path.read_text().splitlines()[0].split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1)
        tables[case] = (header, {name: data[:, i] for i, name in enumerate(header)})
    return tables


@pytest.fixture(scope="module")
def tables():
    return {case: build_case(case) for case in CASE_IDS}


def test_csv_columns_exactly(csvs):
    expected = (["t_s", "q1", "q2", "q3", "q4", "qd1", "qd2", "qd3", "qd4", "qdd1", "qdd2", "qdd3", "qdd4",
                 "T1", "T2", "T3", "T4"] + [f"D{i}{j}" for i in range(1, 5) for j in range(1, 5)]
                + ["h1", "h2", "h3", "h4", "C1", "C2", "C3", "C4", "clearance_m", "joint2_locked"]
                + ["q5", "q6", "T5", "T6"])  # the frozen joints: their angles and the torques they hold
    for header, _ in csvs.values():
        assert header == expected == CSV_COLUMNS


@pytest.mark.parametrize("case", CASE_IDS)
def test_csv_satisfies_lagrange_euler(csvs, case):
    """T = D q̈ + h + C, recomputed from the CSV columns alone."""
    _, col = csvs[case]
    D = np.stack([[col[f"D{i}{j}"] for j in range(1, 5)] for i in range(1, 5)]).transpose(2, 0, 1)
    qdd = np.column_stack([col[f"qdd{j}"] for j in range(1, 5)])
    h = np.column_stack([col[f"h{j}"] for j in range(1, 5)])
    C = np.column_stack([col[f"C{j}"] for j in range(1, 5)])
    T = np.column_stack([col[f"T{j}"] for j in range(1, 5)])
    assert np.allclose(np.einsum("nij,nj->ni", D, qdd) + h + C, T, rtol=1e-9, atol=1e-9)
    assert np.allclose(D, D.transpose(0, 2, 1), atol=1e-10)
    # and the paper's remark: joint 1's axis is parallel to gravity, so C1 = 0
    assert np.abs(col["C1"]).max() <= 1e-12


def test_csv_agrees_with_newton_euler(csvs):
    _, col = csvs["2"]
    q, qd, qdd, T = (np.column_stack([col[f"{k}{j}"] for j in range(1, 5)]) for k in ("q", "qd", "qdd", "T"))
    assert np.allclose(paper_arm().inverse_dynamics(q, qd, qdd, method="newton-euler"), T, atol=1e-8)


def test_joint2_locked_exactly_in_case_2(csvs, tables):
    _, col = csvs["2"]
    locked = col["joint2_locked"] == 1
    assert set(np.unique(col["joint2_locked"])) == {0.0, 1.0}
    table = tables["2"]
    t7, t9 = table.starts[table.route.index("7")], table.starts[table.route.index("9")]
    assert np.allclose(col["t_s"][locked][[0, -1]], [t7, t9])  # locked on arrival at 7, released at 9
    assert np.all(col["qd2"][locked] == 0.0) and np.all(col["qdd2"][locked] == 0.0)
    assert np.all(col["q2"][locked] == col["q2"][locked][0])
    assert np.any(col["qd2"][~locked] != 0)  # joint 2 moves before the lock
    assert np.abs(col["T2"][locked]).min() > 1.0  # the lock holds a real torque
    for case in ("1", "direct"):
        assert not np.any(csvs[case][1]["joint2_locked"])


def test_locked_model_gives_the_same_torques(tables):
    """While locked, the 3-joint model robot.lock(2) predicts T1, T3, T4 of the full model."""
    table = tables["2"]
    q2 = table.q[table.locked, 1][0]
    small = paper_arm().lock(2, at=q2)
    idx = [0, 2, 3]
    T = small.inverse_dynamics(table.q[table.locked][:, idx], table.qd[table.locked][:, idx],
                               table.qdd[table.locked][:, idx])
    assert np.allclose(T, table.T[table.locked][:, idx], atol=1e-10)


def test_clearance_claims(tables, csvs):
    direct = min_clearance(tables["direct"])
    one, two = min_clearance(tables["1"]), min_clearance(tables["2"])
    assert direct["clearance_m"] < -0.02 and direct["link"] == 2 and direct["segment"] == "7->9"
    assert direct["nearest_point"] == "8" and direct["nearest_point_m"] < 1e-3
    direct_links = tables["direct"].link_clearance.min(axis=0)
    assert np.all(np.delete(direct_links, 1) > 0)  # only link 2 strikes
    assert one["clearance_m"] > 0.02 and two["clearance_m"] > 0.02
    for case in CASE_IDS:
        assert np.allclose(csvs[case][1]["clearance_m"], tables[case].clearance, atol=1e-11)


def test_same_initial_configuration_and_common_prefix(tables):
    one, two, direct = tables["1"], tables["2"], tables["direct"]
    assert np.array_equal(one.q[0], two.q[0]) and np.array_equal(one.q[0], direct.q[0])
    k7 = int(np.rint(one.starts[one.route.index("7")] * 100))
    assert np.array_equal(one.q[:k7], two.q[:k7])
    # case II ends at 9 in the same posture as case I
    assert np.allclose(one.q[-1], two.q[-1], atol=1e-9)
    assert np.allclose(one.p[-1], two.p[-1]) and np.all(one.qd[-1] == 0) and np.all(two.qd[-1] == 0)


def test_move_time_and_stats(tables):
    slow = build_case("1", move_time_s=8.0)
    assert slow.case_span[1] - slow.case_span[0] == pytest.approx(8.0)
    fast, slow_stats = torque_stats(tables["1"], "case"), torque_stats(slow, "case")
    assert np.all(slow_stats["rms_Nm"][[0]] < fast["rms_Nm"][[0]])  # slower: less inertial torque at joint 1
    with pytest.raises(LedlibError, match="move time"):
        build_case("1", move_time_s=-1)


def test_atomic_csv_write_leaves_nothing_on_error(tables, tmp_path, monkeypatch):
    import ledlib.cases.report

    def broken_savetxt(handle, rows, **kwargs):
        handle.write("t_s,q1\n0,")
        raise OSError("disk full (simulated)")

    monkeypatch.setattr(ledlib.cases.report.np, "savetxt", broken_savetxt)
    target = tmp_path / "out.csv"
    with pytest.raises(OSError, match="disk full"):
        write_csv(tables["1"], target)
    assert list(tmp_path.iterdir()) == []


def test_atomic_csv_write_keeps_an_old_file_on_a_write_error(tables, tmp_path, monkeypatch):
    """The write itself fails after some rows: the old file is intact and no temp file is left."""
    import ledlib.cases.report

    real_savetxt = np.savetxt
    written = {}

    def savetxt_then_fail(handle, rows, **kwargs):
        real_savetxt(handle, rows[:10], **kwargs)  # header and ten rows reach the temp file
        handle.flush()
        written["bytes"] = handle.tell()
        raise OSError("disk full (simulated)")

    monkeypatch.setattr(ledlib.cases.report.np, "savetxt", savetxt_then_fail)
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    with pytest.raises(OSError, match="disk full"):
        write_csv(tables["1"], target)
    assert written["bytes"] > 1000  # the failure really came in the middle of writing
    assert target.read_text() == "old\n" and [p.name for p in tmp_path.iterdir()] == ["out.csv"]


def test_build_error_keeps_an_old_csv(tmp_path, capsys):
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    bad = tmp_path / "cell.toml"
    bad.write_text(resolve("data/workcell.toml").read_text().replace("[0.710, 0.000]", "[0.950, 0.000]"))
    assert main(["case", "1", "--workcell", str(bad), "--csv", str(target)]) == 2
    assert target.read_text() == "old\n" and sorted(p.name for p in tmp_path.iterdir()) == ["cell.toml", "out.csv"]
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "point 'P'" in err and "too far" in err


@pytest.mark.parametrize("umask", [0o022, 0o027, 0o002], ids=oct)
def test_csv_gets_the_mode_of_a_plain_new_file(tables, tmp_path, umask):
    old = os.umask(umask)
    try:
        out = write_csv(tables["1"], tmp_path / "case1.csv")
        plain = tmp_path / "plain.txt"
        plain.write_text("x")  # what open() gives under this umask
    finally:
        os.umask(old)
    assert stat.S_IMODE(out.stat().st_mode) == 0o666 & ~umask == stat.S_IMODE(plain.stat().st_mode)


@pytest.mark.parametrize("argv, needle", [
    (["case", "1", "--workcell", "no/such.toml"], "file not found"),
    (["case", "1", "--robot", "no/such_robot.toml"], "file not found"),
    (["case", "2", "--csv", "/no/such/folder/x.csv"], "does not exist"),
    (["case", "1", "--move-time", "0"], "move time"),
])
def test_bad_arguments_give_one_line_errors(argv, needle, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and needle in err


def test_csv_path_is_a_directory(tmp_path, capsys):
    assert main(["case", "1", "--csv", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_robot_of_another_structure_is_a_one_line_error(tmp_path, capsys):
    text = resolve("data/robots/paper_arm.toml").read_text().replace("alpha_deg = 90.0", "alpha_deg = 0.0", 1)
    robot = tmp_path / "flat.toml"
    robot.write_text(text)
    assert main(["case", "1", "--robot", str(robot)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "link 1: field 'alpha'" in err


def test_argparse_rejects_unknown_case(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["case", "3"])
    assert stop.value.code == 2 and "invalid choice" in capsys.readouterr().err


def test_summary_is_printed(capsys):
    assert main(["case", "direct"]) == 0
    out = capsys.readouterr().out
    assert "COLLISION" in out and "link 2" in out and "peak |T|" in out


def test_widget_compute_render_and_panel():
    from ledlib.ui.case_panels import case_response, case_torque_panel, render_response

    base = case_response("1", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15)
    heavy = case_response("1", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15, payload_kg=2.0)
    assert base["error"] is None and base["T"].shape == (len(base["t"]), 4)
    assert np.allclose(base["T"], base["inertial"] + base["h"] + base["C"])
    assert heavy["stats"]["peak_Nm"][1] > base["stats"]["peak_Nm"][1]
    slow = case_response("2", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15, move_time_s=6.0)
    assert slow["spans"][0][1] - slow["spans"][0][0] == pytest.approx(6.0)
    short = case_response("1", 8, 5, 3, 1.5, 0.4, 0.2, 0.2, 0.15)
    assert "out of reach" in short["error"]
    text, figures = render_response(base)
    assert "peak |T|" in text and len(figures) == 1 and len(figures[0].axes) == 4
    assert render_response(short)[1] == []
    panel = case_torque_panel("2")  # runs its callback once with the defaults
    assert panel.result["error"] is None and len(panel.result["spans"]) == 1
    assert all(not getattr(c, "continuous_update", False) for c in panel.controls.values())
    panel.controls["l2"].value = 0.2  # unreachable: the panel reports it instead of raising
    assert "cannot build the route" in panel.text


def test_unreachable_sample_mid_segment_is_named(tmp_path):
    from ledlib.workcell import load_workcell

    text = resolve("data/workcell.toml").read_text()
    text = text.replace('"7" = { xy_m = [0.505, -0.455]', '"7" = { xy_m = [0.300, 0.000]')
    text = text.replace('"9" = { xy_m = [0.505, 0.455]', '"9" = { xy_m = [-0.300, 0.000]')
    path = tmp_path / "through_the_column.toml"
    path.write_text(text)
    with pytest.raises(LedlibError, match=r"route of case direct, t = .* s \(segment 7->9\) .* joint-1 axis"):
        build_case("direct", workcell=load_workcell(path), move_time_s=2.0)  # a sample at the midpoint


def test_release_posture_mismatch_is_an_error(tmp_path):
    from ledlib.workcell import load_workcell

    text = resolve("data/workcell.toml").read_text().replace('"9" = { xy_m = [0.505, 0.455]',
                                                             '"9" = { xy_m = [0.450, 0.455]')
    path = tmp_path / "cell.toml"
    path.write_text(text)
    with pytest.raises(LedlibError, match=r"releases joint 2 at point '9'.*same distance"):
        build_case("2", workcell=load_workcell(path))


def case2_only_cell(tmp_path):
    """Like the reviewer's wc_case2_only.toml: tool level (pitch 0) at the shoulder height, 7 and 9
    close to the base, so that on the line 7-9 (0.15 m from the axis) the wrist would come within
    |a2 - a3| of joint 2: the tool-held arm cannot follow it, the locked arm can."""
    text = resolve("data/workcell.toml").read_text()
    for old, new in (("working_height_m = 0.10", "working_height_m = 0.40"),
                     ("tool_pitch_deg = -90.0", "tool_pitch_deg = 0.0"),
                     ('"7" = { xy_m = [0.505, -0.455]', '"7" = { xy_m = [0.150, -0.476]'),
                     ('"9" = { xy_m = [0.505, 0.455]', '"9" = { xy_m = [0.150, 0.476]')):
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "case2_only.toml"
    path.write_text(text)
    return path


def test_route_only_the_locked_arm_can_follow(tmp_path, capsys):
    from ledlib.workcell import load_workcell

    path = case2_only_cell(tmp_path)
    cell = load_workcell(path)
    # independently: at the middle of 7-9 the wrist (tool less a4 along the level tool) is
    # 0.15 - 0.15 = 0 m from joint 2 in the arm's plane, nearer than |a2 - a3| = 0.05 m
    robot = paper_arm()
    a2, a3, a4 = (link.a for link in robot.links[1:])
    assert abs(0.150 - a4) < abs(a2 - a3)
    table = build_case("2", robot, cell)
    assert table.locked.any()
    assert np.allclose(robot.fkine(table.q)[:, -1, :3, 3], table.p, atol=1e-12)  # the locked arm reaches all 7-9
    assert np.all(table.q[table.locked, 1] == table.q[table.locked, 1][0])
    assert np.isfinite(table.T).all()
    with pytest.raises(LedlibError, match=r"route of case direct, t = .* \(segment 7->9\) .* out of reach"):
        build_case("direct", robot, cell)
    assert main(["case", "direct", "--workcell", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "segment 7->9" in err and "too near" in err
    assert main(["case", "2", "--workcell", str(path)]) == 0


def test_default_cases_respect_the_tool_limits(tables):
    """From finite differences of the tool point of fkine(q): peak speed and acceleration within
    the limits of the TOML (read here directly) and every segment at least min_segment_s."""
    doc = tomllib.loads(resolve("data/workcell.toml").read_text())
    law = doc["time_law"]
    dt = 1.0 / law["rate_hz"]
    robot = paper_arm()
    for case, table in tables.items():
        x = robot.fkine(table.q)[:, -1, :3, 3]
        speed = np.linalg.norm(x[2:] - x[:-2], axis=1) / (2 * dt)
        acceleration = np.linalg.norm(x[2:] - 2 * x[1:-1] + x[:-2], axis=1) / dt**2
        assert speed.max() <= law["max_speed_m_s"] and acceleration.max() <= law["max_acceleration_m_s2"]
        assert speed.max() > 0.99 * law["max_speed_m_s"]  # the limits bind: the route is as quick as allowed
        assert acceleration.max() > 0.99 * law["max_acceleration_m_s2"]
        # arrival times at each route point, found from the tool position
        arrivals, k = [], 0
        for name in table.route:
            xy = doc["points"][name]["xy_m"]
            target = np.array([xy[0], xy[1], doc["working_height_m"]])
            k += int(np.flatnonzero(np.linalg.norm(x[k:] - target, axis=1) < 1e-12)[0])
            arrivals.append(k * dt)
        assert np.diff(arrivals).min() >= law["min_segment_s"] - 1e-9, case


def test_short_move_time_is_flagged(capsys):
    doc = tomllib.loads(resolve("data/workcell.toml").read_text())
    assert main(["case", "1"]) == 0
    assert "WARNING" not in capsys.readouterr().out
    assert main(["case", "1", "--move-time", "1.0"]) == 0
    out = capsys.readouterr().out
    # 7-P and P-9 get 0.5 s each; peak of the quintic 15/8 L/T at mid-segment (a sample)
    p7, pp = (np.array(doc["points"][n]["xy_m"]) for n in ("7", "P"))
    peak = 15 / 8 * np.linalg.norm(pp - p7) / 0.5
    assert f"WARNING: peak tool speed {peak:.3f} m/s" in out and "exceeds the workcell limit of 0.5 m/s" in out
    assert "exceeds the workcell limit of 2 m/s²" in out
    assert main(["case", "1", "--move-time", "0.6"]) == 0  # 0.3 s per leg, below min_segment_s = 0.5 s
    assert "segment 7->P lasts 0.30 s" in capsys.readouterr().out
    from ledlib.ui.case_panels import case_response, render_response

    text = render_response(case_response("1", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15, move_time_s=1.0))[0]
    assert "WARNING: peak tool speed" in text and "exceeds the workcell limit of 0.5 m/s" in text


def test_singular_point_is_named(tmp_path):
    from ledlib.workcell import load_workcell

    # P at the full stretch: wrist sqrt(r^2 + (z - d1 + a4)^2) = a2 + a3 with z = 0.1, d1 = 0.4, a4 = 0.15
    r = np.sqrt((0.4 + 0.35) ** 2 - (0.1 - 0.4 + 0.15) ** 2)
    path = tmp_path / "cell.toml"
    path.write_text(resolve("data/workcell.toml").read_text().replace("[0.710, 0.000]", f"[{float(r)!r}, 0.000]"))
    with pytest.raises(LedlibError, match=r"point 'P' at .* is singular: the arm is fully stretched"):
        build_case("1", workcell=load_workcell(path))


def test_minimum_clearance_tie_goes_to_the_first_sample(tables):
    one = tables["1"]
    where = min_clearance(one)
    # case I is mirror-symmetric about y = 0: the minimum on 7->P has a twin on P->9
    k = where["index"]
    twin = int(np.argmin(np.linalg.norm(one.p - one.p[k] * [1, -1, 1], axis=1)))
    assert twin > k and abs(one.clearance[twin] - one.clearance[k]) < 1e-12
    # the refined minimum lies between samples: within half a period of the sampled one at 4.74 s
    assert where["segment"] == "7->P" and one.t[k] == pytest.approx(4.74) and abs(where["t_s"] - 4.74) < 0.005
    # a later sample smaller by noise (1e-15 m) does not win; one smaller by 1e-9 m does
    for delta, expected in ((1e-15, 100), (1e-9, 200)):
        lc = one.link_clearance.copy()
        lc[100, 1], lc[200, 1] = -1.0, -1.0 - delta
        assert min_clearance(dataclasses.replace(one, link_clearance=lc))["index"] == expected


def test_nearest_point_is_on_the_current_segment(tables):
    one = tables["1"]
    where = min_clearance(one)
    k = where["index"]
    xy = {n: one.points[n][:2] for n in one.points}
    distances = {n: np.linalg.norm(one.p[k, :2] - p) for n, p in xy.items()}
    assert min(distances, key=distances.get) == "5"  # point 5 is nearer in XY, but on another segment
    assert nearest_point(one, k) == ("P", round(float(distances["P"]), 6))
    assert "segment 7->P (tool 203 mm from point P)" in summary(one)  # at the refined minimum, 3 ms after k


def test_unknown_case_in_the_widget_is_a_ledlib_error():
    from ledlib.ui.case_panels import case_response, case_torque_panel

    with pytest.raises(LedlibError, match="unknown case '3'"):
        case_response("3", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15)
    with pytest.raises(LedlibError, match="unknown case '3'"):
        case_torque_panel("3")


@pytest.mark.filterwarnings("error")   # no overflow on the way: T² of a 1e300 N·m torque is not finite
def test_an_absurd_payload_gives_torques_linear_in_it_printed_short():
    """A 1e300 kg payload is valid: every torque is linear in it, the peaks and RMS are its multiples, and the
    summary, the panel's text and the held torques print three significant digits, not 300."""
    from ledlib.cases import paper_case
    from ledlib.ui.case_panels import case_response, response_text

    huge, unit, none = (paper_case("2", payload=p) for p in (1e300, 1.0, 0.0))
    per_kg = unit.T - none.T   # the torque of 1 kg at the tool point, N·m/kg
    stats, expected = torque_stats(huge), torque_stats(dataclasses.replace(none, T=per_kg))
    assert np.allclose(stats.peak_Nm / 1e300, expected.peak_Nm, rtol=1e-9)
    assert np.allclose(stats.rms_Nm / 1e300, expected.rms_Nm, rtol=1e-9)
    holding = 1e300 * np.abs(per_kg[none.locked, 1]).max()
    text = summary(huge)
    assert f"T2 {1e300 * expected.peak_Nm[1]:.3g} at" in text, text
    assert f"peak holding torque {holding:.3g} N·m" in text and max(map(len, text.splitlines())) < 200, text
    case_1 = [paper_case("1", payload=p) for p in (1.0, 0.0)]
    peak_per_kg = torque_stats(dataclasses.replace(case_1[1], T=case_1[0].T - case_1[1].T)).peak_Nm
    panel_text = response_text(case_response("1", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15, payload_kg=1e300))
    assert f"T2 {1e300 * peak_per_kg[1]:.3g}" in panel_text, panel_text
    assert max(map(len, panel_text.splitlines())) < 120, panel_text
