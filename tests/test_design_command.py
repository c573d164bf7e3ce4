"""``python -m ledlib design``: the optimum's robot TOML sized again by ``size``, its CSV, bad input in one line."""

import csv
import io
import re
import warnings

import pytest

from ledlib import LedlibError
from ledlib.cli import main

SPACE = """[design]
[[design.links]]
sections = ["SHS 40x40x2 EN 10219"]
[[design.links]]
sections = ["SHS 40x40x2 EN 10219", "SHS 60x60x3 EN 10219"]
[[design.links]]
sections = ["SHS 40x40x2 EN 10219"]
[[design.links]]
sections = ["SHS 40x40x2 EN 10219", "SHS 50x50x2 EN 10219"]
[[design.joints]]
joint = 4
placements = ["joint", "base"]
belt_efficiency = 0.95
belt_mass_kg = 0.3
belt_inertia_kgm2 = 1e-4
belt_stiffness_Nm_per_rad = 2.0e4
"""


@pytest.fixture(scope="module")
def designed(tmp_path_factory):
    folder = tmp_path_factory.mktemp("design")
    (folder / "space.toml").write_text(SPACE)
    paths = {k: folder / f"design.{k}" for k in ("toml", "csv")}
    status = main(["design", "--space", str(folder / "space.toml"), "--max-deflection-mm", "4",
                   "--toml", str(paths["toml"]), "--csv", str(paths["csv"])])
    return status, paths


def test_the_written_toml_is_sized_by_size_to_the_same_drives_and_margins(designed, tmp_path, capsys):
    status, paths = designed
    assert status == 0
    rows = list(csv.DictReader(io.StringIO(paths["csv"].read_text())))
    assert [r["row"] for r in rows] == ["link"] * 4 + ["joint"] * 4
    assert len({r["moving_mass_kg"] for r in rows}) == 1
    assert main(["size", "--robot", str(paths["toml"]), "--csv", str(tmp_path / "size.csv")]) == 0
    sized = list(csv.DictReader(io.StringIO((tmp_path / "size.csv").read_text())))
    joints = [r for r in rows if r["row"] == "joint"]
    assert [r["gear"] for r in sized] == [r["gear"] for r in joints]
    assert [r["motor"] for r in sized] == [r["motor"] for r in joints]
    for again, first in zip(sized, joints, strict=True):  # size's CSV has 6 significant digits
        assert again["tightest_check"] == first["tightest_check"]
        assert float(again["tightest_margin"]) == pytest.approx(float(first["tightest_margin"]), rel=1e-5)
        assert float(again["drive_mass_kg"]) == pytest.approx(float(first["drive_mass_kg"]), rel=1e-5)
    # the moving mass by hand: tubes + the drives of joints 2..4 on the arm (or joint 4's belt) + frozen bodies
    links = sum(float(r["tube_mass_kg"]) for r in rows if r["row"] == "link")
    carried = sum(float(r["drive_mass_kg"]) if r["placement"] == "joint" else 0.3 for r in joints[1:])
    assert float(rows[0]["moving_mass_kg"]) == pytest.approx(links + carried + 1.1, rel=1e-12)


@pytest.mark.parametrize("limit", [["--max-deflection-mm", "0.01"], ["--bandwidth-rad-s", "200"]])
def test_a_space_with_no_feasible_design_is_one_line_and_status_3(tmp_path, capsys, limit):
    # 200 rad/s: no pair is stiff enough for a joint, which made the bound's masses infinite (NaN, an error)
    (tmp_path / "space.toml").write_text(SPACE)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        assert main(["design", "--space", str(tmp_path / "space.toml"), *limit]) == 3
    out = capsys.readouterr().out.strip()
    assert out.startswith("no feasible design in") and "\n" not in out


@pytest.mark.parametrize("argv, message", [
    (["--max-deflection-mm", "nan"], "--max-deflection-mm nan: must be a number above 0"),
    (["--bandwidth-rad-s", "-3"], "--bandwidth-rad-s -3.0: must be a number above 0"),
    (["--space", "/no/such/space.toml"], "--space /no/such/space.toml: file not found"),
    (["--csv", "data/materials.csv"], r"is inside the project's data folder"),
    (["--max-boxes", "0"], "--max-boxes: 0.0 must be a whole number from 1 to 1000000000"),
    (["--max-boxes", "nan"], "--max-boxes: nan"),
])
def test_bad_input_is_one_line_naming_it(argv, message, capsys):
    assert main(["design", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


def test_a_robot_without_a_sizing_table_is_refused(tmp_path):
    import argparse

    from ledlib.design.command import add_arguments, run

    (tmp_path / "arm.toml").write_text('name = "x"\n')
    parser = argparse.ArgumentParser()
    add_arguments(parser)
    with pytest.raises(LedlibError):
        run(parser.parse_args(["--robot", str(tmp_path / "arm.toml")]))


def test_a_search_stopped_by_max_boxes_ends_and_claims_nothing(capsys):
    # the energy objective on the paper arm's full space needs about 2,000 boxes to prove its optimum:
    # stopped at the root box it has no design, stopped at 40 its dive's design and the gap left
    assert main(["design", "--objective", "energy", "--max-boxes", "1"]) == 3
    out = capsys.readouterr().out.strip()
    assert out.endswith("within --max-boxes 1 (not proven infeasible: a larger --max-boxes searches on)"), out
    assert main(["design", "--objective", "energy", "--max-boxes", "40"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    gap = float(re.search(r"not proven \(gap ([0-9.e+-]+)\)", first).group(1))
    assert gap > 1e-9 * 15, first  # J: more than the tolerance of a proof
    assert first.startswith("the least-energy design of "), first  # over every drive set, not the lightest alone


def test_a_space_proven_infeasible_within_the_cap_is_still_called_so(tmp_path, capsys):
    (tmp_path / "space.toml").write_text(SPACE)   # 0.01 mm: the root box alone is infeasible for sure
    assert main(["design", "--space", str(tmp_path / "space.toml"), "--max-deflection-mm", "0.01",
                 "--max-boxes", "1"]) == 3
    out = capsys.readouterr().out.strip()
    assert "every one of its 8 designs fails a check (searched 1 boxes)" in out and "\n" not in out, out
