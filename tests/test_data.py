"""ledlib.model.robot_file and ledlib.files: robot TOML files that load, and what they load into.

(Files that must not load are in ``test_validation.py``.)
"""

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ledlib import load_robot, paper_arm
from ledlib.files import DATA_DIR, read_toml, resolve
from ledlib.model.robot_file import robot_from_dict

PAPER_FILE = "data/robots/paper_arm.toml"


def write(tmp_path, text, name="robot.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


LINK = """
[[links]]
joint = "{joint}"
a_m = {a}
alpha_deg = {alpha}
d_m = {d}
theta_deg = {theta}
"""


def test_data_dir_is_the_projects():
    assert DATA_DIR == Path(__file__).resolve().parent.parent / "data"
    assert (DATA_DIR / "robots" / "paper_arm.toml").is_file()


def test_resolve_from_any_working_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert resolve(PAPER_FILE) == DATA_DIR / "robots" / "paper_arm.toml"
    assert resolve(PAPER_FILE).is_file()
    mine = write(tmp_path, "", name="local.toml")
    assert resolve("local.toml") == Path("local.toml")  # an existing relative path is kept
    assert resolve(mine) == mine


def test_read_toml(tmp_path):
    doc, path = read_toml(write(tmp_path, 'name = "x"\n# comment\nvalue = 1.5\n'))
    assert doc == {"name": "x", "value": 1.5} and path == tmp_path / "robot.toml"


def test_read_toml_gives_each_caller_its_own_document_and_follows_an_edited_file(tmp_path):
    """Reads of the same text are parsed once: each still gets a document of its own, and a new text is read anew."""
    file = write(tmp_path, 'name = "x"\n[link]\nmass = [1.0, 2.0]\n')
    first, _ = read_toml(file)
    first["link"]["mass"].append(3.0)
    assert read_toml(file)[0] == {"name": "x", "link": {"mass": [1.0, 2.0]}}
    file.write_text('name = "y"\n', encoding="utf-8")
    assert read_toml(file)[0] == {"name": "y"}


def test_load_the_paper_arm(paper):
    robot = load_robot(PAPER_FILE)
    assert robot.n == 4 and [link.joint for link in robot.links] == ["revolute"] * 4
    assert [link.mass for link in robot.links] == [8.0, 5.0, 3.0, 1.5]
    assert robot.links[0].alpha == pytest.approx(math.pi / 2, rel=1e-15) and robot.links[0].d == 0.4
    assert [link.a for link in robot.links] == [0.0, 0.4, 0.35, 0.15]
    assert robot.gravity.tolist() == [0.0, 0.0, -9.81]
    assert robot.links[1].name == "link 2 (upper arm)"
    # link 1 is a rod down its own -y axis: centre of mass 0.2 m below frame 1
    np.testing.assert_allclose(robot.links[0].com, [0, -0.2, 0])
    q = np.array([[0.1, 0.2, -0.3, 0.4], [1.0, -0.5, 0.2, 2.0]])
    np.testing.assert_allclose(robot.inertia_matrix(q), paper.inertia_matrix(q), rtol=1e-14)
    np.testing.assert_allclose(robot.gravity_terms(q), paper.gravity_terms(q), rtol=1e-14, atol=1e-14)


def test_load_by_absolute_path_and_path_object():
    a = load_robot(DATA_DIR / "robots" / "paper_arm.toml")
    b = load_robot(str(DATA_DIR / "robots" / "paper_arm.toml"))
    assert [link.mass for link in a.links] == [link.mass for link in b.links]


def test_each_shape_builds_its_mass_model(tmp_path):
    text = (
        'name = "three shapes"\ngravity_m_s2 = [0.0, -9.81, 0.0]\n'
        + LINK.format(joint="revolute", a=0.5, alpha=0.0, d=0.0, theta=0.0)
        + 'shape = "rod"\nmass_kg = 2.0\nlength_m = 0.5\naxis = "-x"\n'
        + LINK.format(joint="prismatic", a=0.0, alpha=-90.0, d=0.1, theta=30.0)
        + 'shape = "box_section"\nlength_m = 0.3\nwidth_m = 0.04\nheight_m = 0.04\nwall_m = 0.02\n'
          'density_kg_m3 = 1000.0\naxis = "+z"\n'
        + LINK.format(joint="fixed", a=0.1, alpha=0.0, d=0.0, theta=0.0)
        + 'shape = "explicit"\nmass_kg = 0.5\ncom_m = [0.01, 0.02, 0.03]\n'
          'inertia_kg_m2 = [[0.002, 0.0, 0.0], [0.0, 0.002, 0.0], [0.0, 0.0, 0.003]]\n'
          'name = "gripper"\nnote = "catalogue value"\nphysical_check = true\n'
    )
    robot = load_robot(write(tmp_path, text))
    rod, box, gripper = robot.links
    assert robot.n == 2 and robot.gravity.tolist() == [0.0, -9.81, 0.0]
    # rod: paper eq 33
    assert rod.mass == 2.0 and rod.com.tolist() == [-0.25, 0.0, 0.0]
    np.testing.assert_allclose(np.diag(rod.inertia), [0, 2.0 * 0.25 / 12, 2.0 * 0.25 / 12])
    # solid 40 x 40 mm bar, 0.3 m along +z: m = 1000 · 0.3 · 0.04²
    m = 1000.0 * 0.3 * 0.04**2
    assert box.joint == "prismatic" and box.mass == pytest.approx(m)
    assert box.alpha == pytest.approx(-math.pi / 2) and box.theta == pytest.approx(math.pi / 6) and box.d == 0.1
    np.testing.assert_allclose(box.com, [0, 0, 0.15])
    np.testing.assert_allclose(np.diag(box.inertia), m / 12 * np.array([0.09 + 0.0016, 0.09 + 0.0016, 0.0032]))
    assert gripper.joint == "fixed" and gripper.name == "gripper" and gripper.mass == 0.5
    np.testing.assert_allclose(gripper.com, [0.01, 0.02, 0.03])
    np.testing.assert_allclose(gripper.inertia, np.diag([0.002, 0.002, 0.003]))


def test_default_gravity_and_integer_values(tmp_path):
    text = LINK.format(joint="revolute", a=1, alpha=0, d=0, theta=0) + (
        'shape = "explicit"\nmass_kg = 1\ncom_m = [0, 0, 0]\ninertia_kg_m2 = [[0, 0, 0], [0, 0, 0], [0, 0, 0]]\n')
    robot = load_robot(write(tmp_path, text))
    assert robot.gravity.tolist() == [0.0, 0.0, -9.81]
    assert robot.links[0].a == 1.0 and robot.links[0].mass == 1.0
    # a point mass 1 m out on a horizontal arm turning about the vertical: D = m r²
    assert robot.inertia_matrix([0.3])[0, 0] == pytest.approx(1.0)


def test_robot_from_dict_matches_the_file():
    doc = tomllib.loads((DATA_DIR / "robots" / "paper_arm.toml").read_text(encoding="utf-8"))
    robot = robot_from_dict(doc, source="paper")
    assert robot.n == 4 and robot.links[0].name == "link 1 (column)"
    q = [0.3, 0.2, 0.1, 0.0]
    np.testing.assert_allclose(robot.inertia_matrix(q), paper_arm().inertia_matrix(q), rtol=1e-14)


def test_physical_check_false_loads_the_published_numbers(tmp_path):
    text = LINK.format(joint="revolute", a=0.3, alpha=0, d=0, theta=0) + (
        'shape = "explicit"\nmass_kg = 1.0\ncom_m = [0.0, 0.0, 0.0]\n'
        'inertia_kg_m2 = [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.3]]\nphysical_check = false\n')
    with pytest.warns(UserWarning, match="triangle inequality"):
        robot = load_robot(write(tmp_path, text))
    assert robot.links[0].inertia[2, 2] == 0.3 and not robot.links[0].physical_check
