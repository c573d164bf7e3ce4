"""Any file content gives a one-line LedlibError naming the file, through the API and the CLI."""

import pytest

from ledlib import LedlibError, load_robot
from ledlib.__main__ import main
from ledlib.files import resolve
from ledlib.workcell import load_workcell

ROBOT = resolve("data/robots/paper_arm.toml").read_text(encoding="utf-8")
CELL = resolve("data/workcell.toml").read_text(encoding="utf-8")

CONTENTS = {
    "latin-1 bytes": (b'name = "Gr\xfcn"\n', "not UTF-8 text (byte 0xfc at position 10)"),
    "a NUL and binary junk": (b"\x00\x01\x02\xff\xfe", "not UTF-8 text"),
    "deep arrays": (("a = " + "[" * 5000 + "]" * 5000 + "\n").encode(), "nested too deeply to read"),
    "deep tables": (("a = " + "{ b = " * 3000 + "1" + " }" * 3000 + "\n").encode(), "nested too deeply to read"),
    "not TOML": (b"this is [not toml\n", "not valid TOML"),
}


@pytest.mark.parametrize("case", sorted(CONTENTS))
@pytest.mark.parametrize("load", [load_robot, load_workcell], ids=["robot", "workcell"])
def test_bad_bytes_name_the_file(tmp_path, load, case):
    content, message = CONTENTS[case]
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    with pytest.raises(LedlibError) as info:
        load(path)
    text = str(info.value)
    assert text.startswith(str(path)) and message in text and "\n" not in text


@pytest.mark.parametrize("load", [load_robot, load_workcell], ids=["robot", "workcell"])
def test_a_directory_is_not_a_file(tmp_path, load):
    with pytest.raises(LedlibError, match="is a directory, not a TOML file"):
        load(tmp_path)


def test_an_integer_too_large_for_a_float_is_named(tmp_path):
    path = tmp_path / "big.toml"
    path.write_text(ROBOT.replace("mass_kg = 5.0", "mass_kg = 1" + "0" * 400, 1), encoding="utf-8")
    with pytest.raises(LedlibError, match=r"link 2: field 'mass_kg': 1000.*\(401 digits\) is too large for a float"):
        load_robot(path)


def test_an_integer_too_large_in_the_workcell_is_named(tmp_path):
    path = tmp_path / "cell.toml"
    assert "rate_hz = 100.0" in CELL
    path.write_text(CELL.replace("rate_hz = 100.0", "rate_hz = " + "9" * 400, 1), encoding="utf-8")
    with pytest.raises(LedlibError, match=r"\[time_law\]: field 'rate_hz': 9999.* is too large for a float"):
        load_workcell(path)


@pytest.mark.parametrize("option", ["--robot", "--workcell"])
@pytest.mark.parametrize("case", sorted(CONTENTS))
def test_the_command_line_says_one_line(tmp_path, capsys, option, case):
    path = tmp_path / "bad.toml"
    path.write_bytes(CONTENTS[case][0])
    assert main(["case", "1", option, str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and str(path) in err
