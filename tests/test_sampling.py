"""Verdicts that must not depend on sampling: typed results, exact tool peaks, the clearance
refined between samples, time laws too fast (or too long) to sample, and joint-count generic tables.

Every test here runs with RuntimeWarnings turned into errors: an absurd number must end in a
one-line LedlibError, never in an overflow warning and a wrong answer.
"""

import copy
import dataclasses
import tomllib

import numpy as np
import pytest

from ledlib import LedlibError, paper_arm
from ledlib.__main__ import main
from ledlib.cases import CSV_COLUMNS, build_case, csv_rows, min_clearance, summary, tool_peaks, torque_stats
from ledlib.files import resolve
from ledlib.paper.ik import solve_oriented
from ledlib.workcell import clearance, load_workcell, workcell_from_dict
from ledlib.workcell.trajectory import limited_durations, quintic, snap_durations, time_grid

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

CASE_IDS = ("1", "2", "direct")
RATE_HZ = 100.0
#: The known minima (mm, s, link, segment) of the paper's workcell, from the default time law.
KNOWN = {"direct": (-37.2, 5.42, 2, "7->9"), "1": (34.7, 4.74, 2, "7->P"), "2": (44.7, 2.57, 2, "5->6")}


@pytest.fixture(scope="module")
def tables():
    return {case: build_case(case) for case in CASE_IDS}


def workcell_doc():
    return tomllib.loads(resolve("data/workcell.toml").read_text())


def cell_with(**time_law):
    doc = copy.deepcopy(workcell_doc())
    doc["time_law"].update(time_law)
    return workcell_from_dict(doc, source="cell.toml")


def one_line_error(call, *needles):
    with pytest.raises(LedlibError) as err:
        call()
    text = str(err.value)
    assert "\n" not in text
    for needle in needles:
        assert needle in text, text
    return text


# A. typed results ------------------------------------------------------------------------------


def test_results_are_frozen_dataclasses_whose_fields_are_the_old_keys(tables):
    from ledlib.ui.case_panels import case_response

    table = tables["1"]
    response = case_response("1", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15)
    old_keys = {
        "torque_stats": (torque_stats(table), {"duration_s", "peak_Nm", "peak_t_s", "rms_Nm", "energy_J"}),
        "min_clearance": (min_clearance(table), {"clearance_m", "t_s", "link", "segment", "nearest_point",
                                                 "nearest_point_m", "index"}),
        "tool_peaks": (tool_peaks(table), {"speed_m_s", "speed_t_s", "acceleration_m_s2", "acceleration_t_s",
                                           "shortest_segment", "shortest_segment_s", "warnings"}),
        "case_response": (response, {"error", "title", "t", "T", "inertial", "h", "C", "spans", "via", "stats",
                                     "clearance", "tool"}),
    }
    getters = set()
    for name, (result, keys) in old_keys.items():
        assert dataclasses.is_dataclass(result) and not isinstance(result, dict), name
        fields = {field.name for field in dataclasses.fields(result)}
        assert keys <= fields, (name, keys - fields)
        for key in keys:  # the dict spelling still reads every field
            assert result[key] is getattr(result, key)
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(result, sorted(keys)[0], None)
        with pytest.raises(TypeError):
            result["index"] = 0  # read-only
        with pytest.raises(KeyError, match="no field 'nonsense'"):
            result["nonsense"]
        getters.add(type(result).__getitem__)
    assert len(getters) == 1  # one shared mixin, not four copies
    assert response.stats.peak_Nm.shape == (4,) and response.clearance.link == 2


def test_render_response_reads_the_typed_response():
    from ledlib.ui.case_panels import CaseResponse, case_response, render_response

    response = case_response("2", 8, 5, 3, 1.5, 0.4, 0.4, 0.35, 0.15, move_time_s=1.0)
    assert isinstance(response, CaseResponse)
    text, figures = render_response(response)
    assert f"minimum clearance {response.clearance.clearance_m * 1000:.0f} mm" in text
    assert text.count("WARNING:") == len(response.tool.warnings) > 0 and len(figures) == 1
    error = CaseResponse(error="too far", title="case I")
    assert render_response(error) == ("case I: cannot build the route: too far", [])


# B1. tool peaks hold between samples -----------------------------------------------------------


def test_tool_peaks_are_the_exact_quintic_peaks_not_the_sampled_ones():
    """7->9 in 0.11 s: 11 sample periods, so no sample at mid-segment or at the acceleration peak."""
    table = build_case("direct", move_time_s=0.11)
    doc = workcell_doc()
    a, b = (np.array(doc["points"][n]["xy_m"]) for n in ("7", "9"))
    length, start = np.linalg.norm(b - a), table.starts[table.route.index("7")]
    speed, acceleration = 15 / 8 * length / 0.11, 10 / np.sqrt(3) * length / 0.11**2
    # the samples miss both peaks by more than a percent
    assert np.linalg.norm(table.pd, axis=1).max() < 0.99 * speed
    assert np.linalg.norm(table.pdd, axis=1).max() < 0.99 * acceleration
    peaks = tool_peaks(table)
    assert peaks["speed_m_s"] == pytest.approx(speed, rel=1e-12)
    assert peaks["acceleration_m_s2"] == pytest.approx(acceleration, rel=1e-12)
    assert peaks["speed_t_s"] == pytest.approx(start + 0.055, abs=1e-12)
    assert peaks["acceleration_t_s"] == pytest.approx(start + (0.5 - np.sqrt(3) / 6) * 0.11, abs=1e-12)
    assert peaks.speed_segment == peaks.acceleration_segment == "7->9"


def test_a_limit_broken_only_between_samples_is_flagged():
    base = build_case("direct", move_time_s=0.11)
    sampled_speed, sampled_acc = np.linalg.norm(base.pd, axis=1).max(), np.linalg.norm(base.pdd, axis=1).max()
    length = np.linalg.norm(base.points["9"] - base.points["7"])
    speed, acceleration = 15 / 8 * length / 0.11, 10 / np.sqrt(3) * length / 0.11**2
    cell = cell_with(max_speed_m_s=float(0.5 * (sampled_speed + speed)),
                     max_acceleration_m_s2=float(0.5 * (sampled_acc + acceleration)))
    table = build_case("direct", workcell=cell, move_time_s=0.11)
    assert np.linalg.norm(table.pd, axis=1).max() < cell.time_law.max_speed_m_s  # every sample is within
    assert np.linalg.norm(table.pdd, axis=1).max() < cell.time_law.max_acceleration_m_s2
    warnings = tool_peaks(table)["warnings"]
    assert any(w.startswith(f"peak tool speed {speed:.3f} m/s") for w in warnings), warnings
    assert any(w.startswith(f"peak tool acceleration {acceleration:.3f} m/s²") for w in warnings), warnings
    assert "WARNING: peak tool speed" in summary(table)


def test_default_routes_respect_the_limits_exactly(tables):
    law = load_workcell().time_law
    for table in tables.values():
        peaks = tool_peaks(table)
        assert peaks["warnings"] == []
        assert 0.99 * law.max_speed_m_s < peaks["speed_m_s"] <= law.max_speed_m_s
        assert 0.99 * law.max_acceleration_m_s2 < peaks["acceleration_m_s2"] <= law.max_acceleration_m_s2


# B2. the minimum clearance holds between samples -----------------------------------------------


@pytest.mark.parametrize("case", CASE_IDS)
def test_known_minima(tables, case):
    """A guard: the brief's values, which refinement keeps to the last digit."""
    mm, t_s, link, segment = KNOWN[case]
    where = min_clearance(tables[case])
    assert round(where["clearance_m"] * 1000, 1) == mm and round(where["t_s"], 2) == t_s
    assert where["link"] == link and where["segment"] == segment


@pytest.mark.parametrize("case", CASE_IDS)
def test_refined_minimum_states_its_bound(tables, case):
    where = min_clearance(tables[case])
    assert where.clearance_m <= where.sampled_clearance_m == tables[case].clearance.min()
    assert 0 <= where.bound_m <= where.tolerance_m / 2 and where.tolerance_m == 0.5e-3


@pytest.mark.parametrize("case, move_time_s", [
    (case, move_time_s) for case in CASE_IDS for move_time_s in (0.1, 0.11, 0.13, 0.17, 0.23, 1.0, 10.0)
    if not (case == "1" and move_time_s < 0.2)])  # case I's two legs need 0.2 s at 100 Hz
def test_clearance_does_not_depend_on_the_move_time(tables, case, move_time_s):
    """The arm's pose depends on the path fraction only: so must the minimum clearance."""
    reference, where = min_clearance(tables[case]), min_clearance(build_case(case, move_time_s=move_time_s))
    assert (where["clearance_m"] < 0) == (case == "direct")
    assert abs(where["clearance_m"] - reference["clearance_m"]) <= 0.25e-3  # half the 0.5 mm tolerance
    assert where["link"] == reference["link"] and where["segment"] == reference["segment"]
    assert abs(where.clearance_m - reference.clearance_m) <= max(where.bound_m, reference.bound_m) + 1e-9


def test_the_direct_move_is_a_collision_at_its_fastest_move_time(capsys):
    assert main(["case", "direct", "--move-time", "0.11"]) == 0
    assert "minimum clearance -37.2 mm (COLLISION)" in capsys.readouterr().out


def test_refined_minimum_against_a_dense_independent_evaluation():
    """On the segment of the minimum, the IK and the clearance at 20001 path fractions (not the
    refinement's own code): nothing lies more than bound_m below the reported minimum."""
    robot, cell = paper_arm(), load_workcell()
    for case, move_time_s in (("direct", 0.11), ("1", 0.23), ("direct", None), ("1", None)):
        table = build_case(case, move_time_s=move_time_s)
        where = min_clearance(table)
        a, b = (cell.points[n] for n in where["segment"].split("->"))
        s = np.linspace(0.0, 1.0, 20001)
        q = solve_oriented(robot, a + s[:, None] * (b - a), cell.tool_pitch_rad)[0]
        dense = clearance(robot.fkine(q), cell.link_radii_m, cell.obstacle).min()
        assert dense <= where["clearance_m"] + 1e-6, case  # no point is missed by more than 1 µm
        assert where.clearance_m - where.bound_m - 1e-12 <= dense, case  # and the stated bound holds
        # and the time is where the quintic puts that path fraction
        k = table.route.index(where.segment.split("->")[0])
        tau = (where.t_s - table.starts[k]) / (table.starts[k + 1] - table.starts[k])
        assert quintic(tau)[0] == pytest.approx(where.s, abs=1e-12)


def test_the_samples_are_the_route_geometry_at_their_path_fraction(tables):
    for table in tables.values():
        q = table.geometry.solve(table.segment, table.s, table.locked)[0]
        np.testing.assert_allclose(q, table.q, rtol=0, atol=1e-12)
        c, _ = table.geometry.link_clearance(table.segment, table.s)
        np.testing.assert_allclose(c, table.link_clearance, rtol=0, atol=1e-12)


def test_quintic_inverse():
    from ledlib.workcell.trajectory import quintic_inverse

    tau = np.linspace(0.0, 1.0, 1001)
    np.testing.assert_allclose(quintic_inverse(quintic(tau)[0]), tau, rtol=0, atol=1e-7)  # flat ends: √ε
    s = np.linspace(0.0, 1.0, 1001)
    np.testing.assert_allclose(quintic(quintic_inverse(s))[0], s, rtol=0, atol=4e-15)  # s(τ)'s own rounding


# B3. a time law too fast to sample is refused ---------------------------------------------------


@pytest.mark.parametrize("case, move_time_s, shortest", [
    ("direct", 1e-6, "0.1"), ("direct", 1e-3, "0.1"), ("direct", 0.05, "0.1"), ("direct", 0.0999, "0.1"),
    ("1", 0.05, "0.2"), ("1", 0.19, "0.2"), ("2", 1e-6, "0.1"),
])
def test_too_fast_a_move_time_is_refused_with_the_shortest_that_samples(case, move_time_s, shortest):
    one_line_error(lambda: build_case(case, move_time_s=move_time_s), "move_time_s",
                   f"the shortest move time this rate can sample is {shortest} s")
    table = build_case(case, move_time_s=float(shortest))  # and the shortest one is accepted
    assert np.rint(table.segment_durations * RATE_HZ).min() >= 10


def test_every_accepted_segment_has_ten_sample_periods():
    for case, move_time_s in (("direct", 0.1), ("direct", 0.1000001), ("1", 0.2), ("2", 0.37), ("1", None)):
        periods = np.rint(build_case(case, move_time_s=move_time_s).segment_durations * RATE_HZ)
        assert periods.min() >= 10, (case, move_time_s)


def test_min_samples_per_segment_keeps_the_stated_accuracy():
    """The sampled peaks of the quintic and the trapezoid RMS of s'' are as accurate as the
    constant's comment says from 10 periods on, and not at 7."""
    from ledlib.workcell.trajectory import MIN_SAMPLES_PER_SEGMENT, QUINTIC_PEAK_ACCELERATION, QUINTIC_PEAK_SPEED

    fine = np.linspace(0.0, 1.0, 200001)
    exact_ms = np.trapezoid(quintic(fine)[2] ** 2, fine)

    def errors(periods):
        tau = np.arange(periods + 1) / periods
        _, ds, dds = quintic(tau)
        return (1 - ds.max() / QUINTIC_PEAK_SPEED, 1 - np.abs(dds).max() / QUINTIC_PEAK_ACCELERATION,
                abs(np.trapezoid(dds**2, tau) / exact_ms - 1))

    assert MIN_SAMPLES_PER_SEGMENT == 10
    worst = np.max([errors(n) for n in range(10, 401)], axis=0)
    assert worst[0] <= 0.017 and worst[1] <= 0.026 and worst[2] <= 0.0021
    assert errors(7)[1] > 0.09


@pytest.mark.parametrize("move_time_s", [np.nan, np.inf, -np.inf, -1.0, 0.0, -0.0, True, "3"])
def test_a_move_time_that_is_not_a_duration_names_the_argument(move_time_s):
    one_line_error(lambda: build_case("direct", move_time_s=move_time_s), "move time", "move_time_s")


@pytest.mark.parametrize("move_time_s", [1e20, 1e300, np.finfo(float).max])
def test_an_absurdly_long_move_time_is_refused_not_overflowed(move_time_s):
    one_line_error(lambda: build_case("1", move_time_s=move_time_s), "move_time_s", "sample count")


def test_a_long_move_time_that_fits_is_built_and_judged_the_same(tables):
    table = build_case("direct", move_time_s=1000.0)
    assert len(table.t) == 371 + 100_000 + 1 and np.isfinite(table.T).all()  # 1..7 in 3.71 s, then 7->9
    reference = min_clearance(tables["direct"])["clearance_m"]
    assert min_clearance(table)["clearance_m"] == pytest.approx(reference, abs=1e-9)


def test_a_route_that_would_not_fit_in_memory_is_refused_up_front(monkeypatch):
    import ledlib.workcell.sampling

    monkeypatch.setattr(ledlib.workcell.sampling, "available_memory_bytes", lambda: 1_000_000)
    text = one_line_error(lambda: build_case("1"), "748 samples of about 2.24 kB each", "1.68 MB in all",
                          "more than the 1 MB of memory available", "route 1-2-3-4-5-6-7-P-9")
    assert "set by [time_law] max_speed_m_s" in text  # the longest segment, 7->P, and what sized it


# B4. counts that do not fit, and absurd workcell timings ----------------------------------------


def test_time_grid_refuses_a_count_that_does_not_fit():
    one_line_error(lambda: time_grid([1e20], 100), "1e+22", "sample count")
    one_line_error(lambda: time_grid([1.0, 1e300], 100), "segment 1 (0-based)", "sample count")
    one_line_error(lambda: snap_durations([1e10], 1e300), "rate_hz = 1e+300 Hz", "sample count")


def test_time_grid_refuses_what_would_not_fit_in_memory(monkeypatch):
    import ledlib.workcell.sampling

    monkeypatch.setattr(ledlib.workcell.sampling, "available_memory_bytes", lambda: 10_000)
    one_line_error(lambda: time_grid([1.0], 1000), "1e+03 samples of about 96 B each", "memory available")
    assert len(time_grid([1.0], 100).t) == 101  # 9.7 kB: fits


def test_a_positive_duration_never_snaps_to_zero():
    assert snap_durations([1e-12, 0.5], 100).tolist() == [0.01, 0.5]
    assert snap_durations([0.5], 1e-9)[0] == pytest.approx(1e9, rel=1e-15)  # one period of 1e9 s
    grid = time_grid([1e-12], 100)
    assert grid.t.tolist() == [0.0, 0.01] and grid.s.tolist() == [0.0, 1.0]


def test_limited_durations_names_a_limit_that_overflows():
    one_line_error(lambda: limited_durations([0.1], 1e-320, 2.0), "max_speed")
    one_line_error(lambda: limited_durations([0.1], 0.5, 1e-320), "max_acceleration")
    one_line_error(lambda: limited_durations([0.1], np.inf, 2.0), "finite")


@pytest.mark.parametrize("time_law, needles", [
    ({"rate_hz": 1e-9}, ("rate_hz = 1e-09 Hz is too low", "the route needs rate_hz >= 20 Hz")),
    ({"rate_hz": 5.0}, ("rate_hz = 5 Hz is too low", "segment 1->2", "the route needs rate_hz >= 20 Hz")),
    ({"rate_hz": 1e12}, ("at rate_hz = 1e+12 Hz", "memory available")),
    ({"rate_hz": 1e300}, ("at rate_hz = 1e+300 Hz", "sample count")),
    ({"max_speed_m_s": 1e-300}, ("set by [time_law] max_speed_m_s = 1e-300 m/s", "sample count")),
    ({"max_speed_m_s": 1e-320}, ("[time_law]", "max_speed")),
    ({"max_acceleration_m_s2": 1e-300}, ("set by [time_law] max_acceleration_m_s2 = 1e-300 m/s²", "sample count")),
    ({"min_segment_s": 1e300}, ("set by [time_law] min_segment_s = 1e+300 s", "sample count")),
    ({"max_speed_m_s": 1e300, "max_acceleration_m_s2": 1e300, "min_segment_s": 0.0},
     ("too low to sample", "max_acceleration_m_s2 = 1e+300")),
])
def test_absurd_workcell_timings_name_their_cause(time_law, needles):
    cell = cell_with(**time_law)
    text = one_line_error(lambda: build_case("1", workcell=cell), "cell.toml", *needles)
    assert "fewer than two samples" not in text


def test_absurd_workcell_timing_on_the_command_line(tmp_path, capsys):
    path = tmp_path / "cell.toml"
    path.write_text(resolve("data/workcell.toml").read_text().replace("rate_hz = 100.0", "rate_hz = 1e-9"))
    assert main(["case", "1", "--workcell", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and "rate_hz = 1e-09 Hz is too low" in err


# C. generic in the number of joints -----------------------------------------------------------


def test_csv_columns_follow_the_number_of_joints():
    from ledlib.cases.table import csv_columns

    assert csv_columns(4, (5, 6)) == CSV_COLUMNS and len(CSV_COLUMNS) == 43 + 4
    assert csv_columns(4) == CSV_COLUMNS[:43]
    assert csv_columns(3) == (["t_s", "q1", "q2", "q3", "qd1", "qd2", "qd3", "qdd1", "qdd2", "qdd3", "T1", "T2", "T3"]
                              + [f"D{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
                              + ["h1", "h2", "h3", "C1", "C2", "C3", "clearance_m", "joint2_locked"])


def test_rows_stats_and_summary_of_a_three_joint_table(tables, monkeypatch):
    """A table with three joints (the paper arm's first three columns): no literal 4 is left."""
    import ledlib.cases.report

    four = tables["1"]
    three = dataclasses.replace(four, q=four.q[:, :3], qd=four.qd[:, :3], qdd=four.qdd[:, :3], T=four.T[:, :3],
                                D=four.D[:, :3, :3], h=four.h[:, :3], C=four.C[:, :3],
                                link_clearance=four.link_clearance[:, :3])
    rows = csv_rows(three)
    from ledlib.cases.table import csv_columns

    assert rows.shape == (len(four.t), len(csv_columns(3, (5, 6))))
    np.testing.assert_array_equal(rows[:, csv_columns(3).index("D33")], four.D[:, 2, 2])
    assert torque_stats(three).peak_Nm.shape == (3,)
    where = min_clearance(four)  # the clearance needs the whole arm's geometry
    monkeypatch.setattr(ledlib.cases.report, "min_clearance", lambda table: where)
    line = summary(three).splitlines()[1]
    assert line.startswith("peak |T| (N·m): T1 ") and "T3 " in line and "T4" not in line
