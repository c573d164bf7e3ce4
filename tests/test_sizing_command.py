"""python -m ledlib size (through ledlib.sizing.command), the report, the panel, the figures, the bench."""

import argparse
import re

import numpy as np
import pytest
from matplotlib.figure import Figure

from ledlib import LedlibError
from ledlib.cases import build_case, write_csv
from ledlib.files import DATA_DIR
from ledlib.sizing import command
from ledlib.sizing.bench import sizing_benchmark
from ledlib.sizing.report import CSV_COLUMNS
from ledlib.ui.sizing_figures import report_figures
from ledlib.ui.sizing_panels import sizing_panel, sizing_response
from ledlib.viz import sizing as viz

REQUIRED_COLUMNS = ("joint", "peak_torque_Nm", "rms_torque_Nm", "peak_speed_rad_s", "peak_power_W", "gear",
                    "gear_ratio", "motor", "motor_peak_torque_Nm", "motor_rms_torque_Nm", "motor_peak_speed_rpm",
                    "drive_mass_kg", "tightest_margin", "tightest_check")


def parse(*argv):
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    return parser.parse_args(list(argv))


def read_csv(path):
    import pandas as pd
    return pd.read_csv(path)


def test_defaults_print_requirements_and_selection_and_write_csv_and_report(tmp_path, capsys):
    csv, html = tmp_path / "size.csv", tmp_path / "size.html"
    assert command.run(parse("--csv", str(csv), "--report", str(html)), figures=report_figures) == 0
    out = capsys.readouterr().out
    assert "converged in 3 rounds" in out and "CSG-20-160-2UH" in out and "tightest_check" in out
    table = read_csv(csv)
    assert tuple(table.columns) == CSV_COLUMNS and set(REQUIRED_COLUMNS) <= set(table.columns)
    assert table["joint"].tolist() == [1, 2, 3, 4] and (table["tightest_margin"] >= 0).all()
    assert table.loc[1, "gear"] == "CSG-20-160-2UH" and table.loc[1, "gear_ratio"] == 160
    page = html.read_text(encoding="utf-8")
    assert page.count("data:image/png;base64,") == 6  # envelopes, gear loads, current, winding, margins, loop
    assert not re.search(r"(src|href)=\"(?!data:)", page)  # nothing outside the file
    assert "Every check" in page and "emergency-stop torque" in page


def test_own_trajectories_from_case_csvs_give_the_default_selection(tmp_path, capsys):
    paths = [write_csv(build_case(c), tmp_path / f"case{c}.csv") for c in ("1", "2")]
    out = tmp_path / "mine.csv"
    command.run(parse("--trajectory", str(paths[0]), "--trajectory", str(paths[1]), "--csv", str(out)))
    reference = tmp_path / "default.csv"
    command.run(parse("--csv", str(reference)))
    mine, default = read_csv(out), read_csv(reference)
    assert mine[["gear", "motor"]].equals(default[["gear", "motor"]])
    np.testing.assert_allclose(mine["peak_torque_Nm"], default["peak_torque_Nm"], rtol=1e-5)
    assert "case1.csv + case2.csv" in capsys.readouterr().out


def test_csv_to_standard_output(capsys):
    command.run(parse("--csv", "-", "--payload", "1.0", "--material", "cfrp_quasi_isotropic"))
    captured = capsys.readouterr()
    assert captured.out.splitlines()[0] == ",".join(CSV_COLUMNS) and len(captured.out.splitlines()) == 5
    assert "converged" in captured.err


def test_a_robot_file_without_a_sizing_table_is_sized_as_it_is(tmp_path, capsys):
    text = (DATA_DIR / "robots" / "paper_arm.toml").read_text(encoding="utf-8").split("\n[sizing]")[0]
    robot = tmp_path / "lumped.toml"
    robot.write_text(text, encoding="utf-8")
    command.run(parse("--robot", str(robot)))
    assert "one round: the robot file has no [sizing] table" in capsys.readouterr().out
    with pytest.raises(LedlibError, match=r"--material steel: .* has no \[sizing\] table"):
        command.run(parse("--robot", str(robot), "--material", "steel"))


@pytest.mark.parametrize(("argv", "message"), [
    (["--payload", "-1"], r"--payload -1.0: must be a number from 0 to 1000"),
    (["--safety", "0.5"], r"--safety 0.5: must be a number from 1 to 100"),
    (["--move-time", "nan"], r"move_time_s = nan is not a positive finite number"),
    (["--move-time", "0.0001"], r"the shortest move time this rate can sample is 0.2 s"),
    (["--material", "wood"], r"material 'wood' is not in .*materials.csv"),
    (["--catalog", "/no/such/folder"], r"--catalog /no/such/folder: file not found"),
    (["--catalog", "data/workcell.toml"], r"--catalog data/workcell.toml: is not a folder"),
    (["--robot", "/dev/zero"], r"--robot /dev/zero: is not a regular file"),
    (["--trajectory", "/no/such.csv"], r"--trajectory /no/such.csv: file not found"),
    (["--csv", "/no/such/folder/x.csv"], r"--csv /no/such/folder/x.csv: folder /no/such/folder does not exist"),
    (["--report", "data/robots/paper_arm.toml"], r"--report data/robots/paper_arm.toml: is the --robot file"),
    (["--csv", "data/materials.csv"], r"is inside the project's data folder \(as data/materials.csv\)"),
])
def test_bad_input_is_one_line_naming_it(argv, message):
    with pytest.raises(LedlibError, match=message) as info:
        command.run(parse(*argv))
    assert "\n" not in str(info.value)


def test_a_trajectory_for_another_arm_is_refused(tmp_path):
    path = tmp_path / "two.csv"
    path.write_text("t_s,q1,q2\n0,0,0\n0.1,0,0\n0.2,0,0\n")
    with pytest.raises(LedlibError, match=r"two.csv: missing columns q3, q4"):
        command.run(parse("--trajectory", str(path)))


def test_help_is_plain_text():
    assert "``" not in command.HELP and ":func:" not in command.HELP and ":mod:" not in command.HELP
    parser = argparse.ArgumentParser(description=command.HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    command.add_arguments(parser)
    text = parser.format_help()
    for option in ("--robot", "--workcell", "--trajectory", "--catalog", "--material", "--payload", "--safety",
                   "--csv", "--report"):
        assert option in text


# -- the panel and the figures ------------------------------------------------------------------

def test_the_panel_runs_with_its_defaults_and_follows_its_controls():
    panel = sizing_panel()
    assert panel.result["error"] is None and "converged" in panel.text and len(panel.figures) == 2
    before = panel.result["table"]["drive_mass_kg"].sum()
    panel.controls["payload_kg"].value = 3.0
    assert panel.result["table"]["peak_torque_Nm"][1] > 45 and panel.result["table"]["drive_mass_kg"].sum() > before
    panel.controls["l2"].value = 0.30
    assert panel.result["error"] is not None and panel.text.startswith("cannot size:") and panel.figures == []


def test_sizing_response_is_the_command_lines_answer():
    response = sizing_response("aluminium_6061", 0.40, 0.35)
    assert response["table"]["gear"].tolist() == ["CSG-17-120-2UH", "CSG-20-160-2UH", "CSG-14-80-2UH",
                                                  "CSG-14-50-2UH"]


def test_figures_draw_and_return_their_artists():
    result = sizing_response("aluminium_6061", 0.40, 0.35)["result"]
    ax = Figure().subplots()
    assert len(viz.plot_operating_points(ax, result.series[1], result.selections[1])) == 5
    assert ax.get_xlabel() == "motor speed |n_m| (rpm)"
    assert len(viz.plot_gear_load(Figure().subplots(), result.series[1], result.selections[1])) == 8
    assert viz.plot_margins(Figure().subplots(), result.selections).get_array().shape == (4, 15)
    assert len(viz.plot_mass_history(Figure().subplots(), result.history)) == 4
    with pytest.raises(LedlibError, match="for 2 points"):
        viz.plot_sweep_lines(Figure().subplots(), [0, 1], [[1.0]], "x")


def test_the_bench_rows():
    table = sizing_benchmark(variants=6)
    assert table["variants"].tolist() == [1, 1, 6] and (table["seconds"] > 0).all()
    assert table["note"].tolist()[:2] == ["2655 gears, 1038 motors", "converged in 3 rounds"]


def test_sizing_responses_reusing_cycles_are_what_a_fresh_sizing_gives():
    from ledlib.sizing.arm import size_arm
    from ledlib.sizing.checks import Rules
    from ledlib.sizing.report import selection_table
    from ledlib.sizing.trajectory import trajectory_from_case
    from ledlib.ui.sizing_panels import sizing_inputs

    structure, catalog, spans = sizing_inputs()
    # geometry first, then material, payload and safety on the same geometry (the kept cycles), then back
    for material, l2, l3, payload, factor, safety in [("aluminium_6061", 0.42, 0.33, 0.0, 0.9, 1.5),
                                                      ("steel", 0.42, 0.33, 2.5, 0.9, 1.5),
                                                      ("aluminium_6061", 0.42, 0.33, 1.0, 0.9, 2.0),
                                                      ("aluminium_6061", 0.40, 0.35, 1.0, 1.0, 2.0)]:
        lengths = list(structure.lengths_m)
        lengths[1:3] = [l2, l3]
        arm = structure.with_material(material).with_payload(payload).with_lengths(lengths)
        cycles = [trajectory_from_case(build_case(case, arm.robot, move_time_s=None if factor == 1 else factor * span))
                  for case, span in spans.items()]
        fresh = size_arm(arm, cycles, catalog, Rules(torque_safety=safety))   # every column from this arm
        response = sizing_response(material, l2, l3, payload, factor, safety)
        assert response.error is None
        assert [(s.gear, s.motor) for s in response.result.selections] == [(s.gear, s.motor) for s in fresh.selections]
        assert response.result.status == fresh.status
        expected = selection_table(fresh)
        for column in ("peak_torque_Nm", "rms_torque_Nm", "drive_mass_kg", "tightest_margin"):
            np.testing.assert_allclose(response.table[column], expected[column], rtol=1e-12, err_msg=column)
