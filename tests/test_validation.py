"""Bad models, inputs and files: each raises LedlibError whose message names what and where.

Every test checks both the exception type and that the message names the field (and the link
or the file where there is one), as DESIGN.md's "Data" section and STYLE.md rule 10 require.
"""

import math
import warnings
from contextlib import contextmanager

import numpy as np
import pytest

from ledlib import LedlibError, Link, Manipulator, load_robot, paper_arm

NAN, INF = math.nan, math.inf


@contextmanager
def raises_naming(*parts):
    """Expect a LedlibError whose message contains every one of ``parts``."""
    with pytest.raises(LedlibError) as info:
        yield info
    message = str(info.value)
    for part in parts:
        assert str(part) in message, f"{part!r} not in the message {message!r}"


def test_ledlib_error_is_a_value_error():
    assert issubclass(LedlibError, ValueError)


# -- Link: physical consistency -------------------------------------------------------------
def test_negative_mass():
    with raises_naming("link 3", "field 'mass'", "-1.0 kg", "negative"):
        Link(mass=-1.0, name="link 3")


def test_non_symmetric_inertia():
    inertia = np.diag([0.1, 0.2, 0.3])
    inertia[0, 2] = 0.05
    with raises_naming("wrist", "field 'inertia'", "not symmetric"):
        Link(mass=1.0, inertia=inertia, name="wrist")


def test_triangle_inequality():
    with raises_naming("link 2", "field 'inertia'", "triangle inequality", "0.1 + 0.1 < 0.3"):
        Link(mass=1.0, inertia=np.diag([0.1, 0.1, 0.3]), name="link 2")


def test_negative_principal_moment():
    with raises_naming("field 'inertia'", "negative"):
        Link(mass=1.0, inertia=np.diag([-0.01, 0.2, 0.2]))


def test_inertia_without_mass():
    with raises_naming("link 4", "field 'inertia'", "zero mass"):
        Link(mass=0.0, inertia=np.diag([0.1, 0.1, 0.1]), name="link 4")


def test_physical_check_false_warns_instead():
    with pytest.warns(UserWarning, match=r"link 9: field 'mass': -2.0 kg is negative \(physical_check=False\)"):
        link = Link(mass=-2.0, name="link 9", physical_check=False)
    assert link.mass == -2.0
    with pytest.warns(UserWarning, match="triangle inequality"):
        Link(mass=1.0, inertia=np.diag([0.1, 0.1, 0.3]), physical_check=False)


def test_physical_check_false_is_silent_for_a_good_link():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Link(mass=1.0, physical_check=False)


# -- Link: NaN, inf, wrong types and shapes -------------------------------------------------
@pytest.mark.parametrize("bad", [NAN, INF, -INF])
@pytest.mark.parametrize("field", ["a", "alpha", "d", "theta", "mass"])
def test_non_finite_scalar_parameter(field, bad):
    with raises_naming("elbow", f"field '{field}'", "not finite"):
        Link(**{field: bad}, name="elbow")


@pytest.mark.parametrize("bad", [NAN, INF])
def test_non_finite_com(bad):
    with raises_naming("elbow", "field 'com'", "not finite"):
        Link(mass=1.0, com=(0.0, bad, 0.0), name="elbow")


@pytest.mark.parametrize("bad", [NAN, -INF])
def test_non_finite_inertia(bad):
    inertia = np.diag([0.1, 0.1, 0.1])
    inertia[1, 1] = bad
    with raises_naming("elbow", "field 'inertia'", "not finite"):
        Link(mass=1.0, inertia=inertia, name="elbow")


def test_non_numeric_parameter():
    with raises_naming("field 'a'", "'long'", "not a number"):
        Link(a="long")
    with raises_naming("field 'mass'", "not a number"):
        Link(mass=None)


def test_wrong_shapes():
    with raises_naming("field 'com'", "shape (3,)"):
        Link(com=(0.0, 0.0))
    with raises_naming("field 'inertia'", "shape (3, 3)"):
        Link(inertia=np.eye(2))


@pytest.mark.parametrize("joint", ["spherical", "Revolute", "", None, 1])
def test_unknown_joint_kind(joint):
    with raises_naming("link 1", "field 'joint'", repr(joint), "revolute, prismatic, fixed"):
        Link(joint=joint, name="link 1")


# -- Manipulator ------------------------------------------------------------------------------
def test_manipulator_needs_links():
    with raises_naming("at least one link"):
        Manipulator([])
    with raises_naming("link 2", "ledlib.Link", "dict"):
        Manipulator([Link(), {"a": 1.0}])


@pytest.mark.parametrize("gravity", [(0, 0, NAN), (INF, 0, 0), (0, 0), (0, 0, -9.81, 0)])
def test_bad_gravity(gravity):
    with raises_naming("field 'gravity'"):
        Manipulator([Link()], gravity=gravity)


@pytest.mark.parametrize("numbers", [(1, 2, 3), (2, 2), (0, 1), (1.0, 2), (True, 2)])
def test_joint_numbers_must_be_distinct_whole_numbers_one_per_joint(numbers):
    with raises_naming("joint_numbers", str(numbers), "expected 2 distinct whole numbers >= 1"):
        Manipulator([Link(), Link()], joint_numbers=numbers)


# -- joint-space inputs -----------------------------------------------------------------------
@pytest.fixture
def arm():
    return paper_arm()


ALL_Q_METHODS = ["fkine", "inertia_matrix", "gravity_terms", "u_matrices", "u2_matrices", "christoffel"]


@pytest.mark.parametrize("method", ALL_Q_METHODS)
@pytest.mark.parametrize("q", [np.zeros(3), np.zeros(5), np.zeros((2, 3)), np.zeros((1, 2, 4)), 0.0])
def test_q_of_wrong_length_or_ndim(arm, method, q):
    with raises_naming("q has shape", str(np.shape(q)), "(4,) or (N, 4)"):
        getattr(arm, method)(q)


@pytest.mark.parametrize("method", ALL_Q_METHODS)
@pytest.mark.parametrize("bad", [NAN, INF, -INF])
def test_non_finite_q(arm, method, bad):
    with raises_naming("q contains NaN or infinite values"):
        getattr(arm, method)([0.0, bad, 0.0, 0.0])
    with raises_naming("q contains NaN or infinite values"):
        getattr(arm, method)(np.array([[0.0] * 4, [0.0, 0.0, 0.0, bad]]))


def test_non_numeric_q(arm):
    with raises_naming("q is not an array of real numbers"):
        arm.inertia_matrix(["a", "b", "c", "d"])


@pytest.mark.parametrize("name, position", [("qd", 1), ("qdd", 2)])
@pytest.mark.parametrize("bad", [NAN, INF])
def test_non_finite_qd_qdd(arm, name, position, bad):
    args = [np.zeros(4), np.zeros(4), np.zeros(4)]
    args[position] = np.array([0.0, 0.0, bad, 0.0])
    with raises_naming(f"{name} contains NaN or infinite values"):
        arm.inverse_dynamics(*args)
    with raises_naming(f"{name} contains NaN or infinite values"):
        arm.inverse_dynamics(*args, method="newton-euler")
    if name == "qd":
        with raises_naming("qd contains NaN"):
            arm.velocity_terms(args[0], args[1])


@pytest.mark.parametrize("bad", [NAN, INF])
def test_non_finite_tau(arm, bad):
    with raises_naming("tau contains NaN or infinite values"):
        arm.forward_dynamics(np.zeros(4), np.zeros(4), [bad, 0, 0, 0])


def test_qd_of_wrong_length(arm):
    with raises_naming("qd has shape (3,)"):
        arm.velocity_terms(np.zeros(4), np.zeros(3))
    with raises_naming("qdd has shape (5,)"):
        arm.inverse_dynamics(np.zeros(4), np.zeros(4), np.zeros(5))
    with raises_naming("tau has shape (2, 3)"):
        arm.forward_dynamics(np.zeros((2, 4)), np.zeros((2, 4)), np.zeros((2, 3)))


@pytest.mark.parametrize("qd_shape", [(2, 4), (1, 4)])
def test_qd_shape_mismatched_with_q(arm, qd_shape):
    # (1, 4) is a batch of one: not the same shape as q (4,), as the docstrings require
    q = np.zeros((3, 4)) if qd_shape == (2, 4) else np.zeros(4)
    with raises_naming("mismatched shapes", f"q {q.shape}", f"qd {qd_shape}"):
        arm.velocity_terms(q, np.zeros(qd_shape))
    with raises_naming("mismatched shapes", f"q {q.shape}", f"qd {qd_shape}"):
        arm.inverse_dynamics(q, np.zeros(qd_shape), np.zeros(q.shape))
    with raises_naming("mismatched shapes", f"tau {qd_shape}"):
        arm.forward_dynamics(q, np.zeros(q.shape), np.zeros(qd_shape))


def test_unknown_dynamics_method(arm):
    with raises_naming("method", "'recursive'"):
        arm.inverse_dynamics(np.zeros(4), np.zeros(4), np.zeros(4), method="recursive")


# -- lock, pseudo_inertia, with_payload, paper_arm ------------------------------------------
@pytest.mark.parametrize("joint", [0, 5, -1, 1.0, 2.5, "1", True, None])
def test_lock_joint_out_of_range_or_not_an_int(arm, joint):
    with raises_naming("lock", f"joint {joint!r}", "joints are 1, 2, 3, 4"):
        arm.lock(joint, at=0.0)


@pytest.mark.parametrize("at", [NAN, INF, "up"])
def test_lock_at_must_be_a_finite_number(arm, at):
    with raises_naming("lock", "field 'at'"):
        arm.lock(2, at=at)


@pytest.mark.parametrize("i", [0, 5, 1.0, True])
def test_pseudo_inertia_link_out_of_range(arm, i):
    with raises_naming("pseudo_inertia", f"link {i!r}", "links 1..4"):
        arm.pseudo_inertia(i)


def test_negative_payload(arm):
    with raises_naming("with_payload", "field 'mass'", "-0.5 kg", "negative"):
        arm.with_payload(-0.5)
    with raises_naming("with_payload", "field 'mass'", "negative"):
        paper_arm(payload=-1.0)


@pytest.mark.parametrize("mass, com", [(NAN, (0, 0, 0)), (INF, (0, 0, 0)), (1.0, (0, NAN, 0)), (1.0, (0, 0))])
def test_non_finite_or_misshapen_payload(arm, mass, com):
    field = "mass" if not math.isfinite(mass) else "com"
    with raises_naming("with_payload", f"field '{field}'"):
        arm.with_payload(mass, com=com)


def test_paper_arm_needs_four_of_each():
    with raises_naming("paper_arm", "4 masses", "got 3 and 4"):
        paper_arm(masses=(1, 2, 3), lengths=(1, 1, 1, 1))


# -- robot TOML files -----------------------------------------------------------------------
def toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return repr(float(value)) if isinstance(value, float) else str(value)


ROD = dict(joint="revolute", a_m=0.4, alpha_deg=0.0, d_m=0.0, theta_deg=0.0, shape="rod", mass_kg=4.0,
           length_m=0.4, axis="-x")


def robot_toml(*links, header=""):
    """TOML text of a robot; each link a dict of fields (``None`` values are left out)."""
    parts = [header]
    for link in links:
        parts.append("[[links]]\n" + "".join(f"{k} = {toml_value(v)}\n" for k, v in link.items() if v is not None))
    return "\n".join(parts)


@pytest.fixture
def write(tmp_path):
    def write(text, name="robot.toml"):
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        return path
    return write


def test_toml_file_not_found(tmp_path):
    path = tmp_path / "nowhere.toml"
    with raises_naming(str(path), "file not found"):
        load_robot(path)


def test_toml_malformed_syntax(write):
    path = write(robot_toml(ROD) + "\n[[links]\njoint = \n")
    with raises_naming(str(path), "not valid TOML", "line"):
        load_robot(path)


@pytest.mark.parametrize("text", ["", "# only a comment\n", 'name = "arm"\n', "links = []\n"])
def test_toml_without_links(write, text):
    path = write(text)
    with raises_naming(str(path), "no [[links]]"):
        load_robot(path)


def test_toml_links_not_tables(write):
    path = write('links = "rod"\n')
    with raises_naming(str(path), "'links'", "array of tables"):
        load_robot(path)
    path = write("links = [1, 2]\n")
    with raises_naming(str(path), "link 1", "table of link fields"):
        load_robot(path)


@pytest.mark.parametrize("field", ["joint", "a_m", "alpha_deg", "d_m", "theta_deg", "shape", "mass_kg",
                                   "length_m", "axis"])
def test_toml_missing_field(write, field):
    path = write(robot_toml(ROD, {**ROD, field: None}))
    with raises_naming(str(path), "link 2", "missing field", f"'{field}'"):
        load_robot(path)


def test_toml_missing_fields_of_other_shapes(write):
    path = write(robot_toml({**ROD, "shape": "explicit", "length_m": None, "axis": None, "com_m": [0, 0, 0]}))
    with raises_naming(str(path), "link 1", "missing field", "'inertia_kg_m2'"):
        load_robot(path)
    box = {**ROD, "shape": "box_section", "mass_kg": None, "width_m": 0.1, "height_m": 0.1, "wall_m": 0.01}
    path = write(robot_toml(box))
    with raises_naming(str(path), "link 1", "missing field", "'density_kg_m3'"):
        load_robot(path)


def test_toml_unknown_field(write):
    path = write(robot_toml(ROD, {**ROD, "colour": "red"}))
    with raises_naming(str(path), "link 2", "unknown field", "'colour'", "shape 'rod'"):
        load_robot(path)
    # a field of another shape is unknown for this one
    path = write(robot_toml({**ROD, "density_kg_m3": 2700.0}))
    with raises_naming(str(path), "link 1", "unknown field", "'density_kg_m3'"):
        load_robot(path)


def test_toml_unknown_top_level_field(write):
    path = write(robot_toml(ROD, header="gravity = [0.0, 0.0, -9.81]\n"))
    with raises_naming(str(path), "unknown top-level field", "'gravity'"):
        load_robot(path)


@pytest.mark.parametrize("field, value", [("a_m", "0.4"), ("alpha_deg", True), ("d_m", [0.0]),
                                          ("theta_deg", "zero"), ("mass_kg", "heavy"), ("length_m", False)])
def test_toml_wrong_type(write, field, value):
    path = write(robot_toml(ROD, {**ROD, field: value}))
    with raises_naming(str(path), "link 2", f"field '{field}'", "not a number"):
        load_robot(path)


@pytest.mark.parametrize("value", ["inf", "-inf", "nan"])
def test_toml_non_finite_number(write, value):
    path = write(robot_toml(ROD).replace("a_m = 0.4", f"a_m = {value}"))
    with raises_naming(str(path), "link 1", "field 'a_m'", "not finite"):
        load_robot(path)


@pytest.mark.parametrize("shape", ["sphere", "Rod", "", 3, ["rod"]])
def test_toml_bad_shape_name(write, shape):
    path = write(robot_toml(ROD, {**ROD, "shape": shape}))
    with raises_naming(str(path), "link 2", "field 'shape'", "rod, box_section, explicit"):
        load_robot(path)


@pytest.mark.parametrize("axis", ["w", "-", "x+", 1])
@pytest.mark.parametrize("shape", ["rod", "box_section"])
def test_toml_bad_axis(write, shape, axis):
    link = {**ROD, "axis": axis}
    if shape == "box_section":
        link = {**link, "shape": shape, "mass_kg": None, "width_m": 0.1, "height_m": 0.1, "wall_m": 0.01,
                "density_kg_m3": 2700.0}
    path = write(robot_toml(link))
    with raises_naming(str(path), "link 1", "axis", repr(axis)):
        load_robot(path)


def test_toml_unknown_joint(write):
    path = write(robot_toml(ROD, {**ROD, "joint": "ball"}))
    with raises_naming(str(path), "link 2", "field 'joint'", "'ball'"):
        load_robot(path)


def test_toml_impossible_box_section(write):
    box = {**ROD, "shape": "box_section", "mass_kg": None, "width_m": 0.1, "height_m": 0.1, "wall_m": 0.06,
           "density_kg_m3": 2700.0}
    path = write(robot_toml(box))
    with raises_naming(str(path), "link 1", "wall"):
        load_robot(path)


@pytest.mark.parametrize("length", [0.0, -0.4])
def test_toml_rod_needs_positive_length(write, length):
    path = write(robot_toml({**ROD, "length_m": length}))
    with raises_naming(str(path), "link 1", "field 'length_m'"):
        load_robot(path)


def explicit(**changes):
    link = {**ROD, "shape": "explicit", "length_m": None, "axis": None, "com_m": [-0.2, 0.0, 0.0],
            "inertia_kg_m2": [[0.0, 0.0, 0.0], [0.0, 0.05, 0.0], [0.0, 0.0, 0.05]]}
    link.update(changes)
    return link


@pytest.mark.parametrize("name", [None, "upper arm"])
def test_toml_physical_errors_name_file_and_link(write, name):
    # the link's own ``name`` must not hide which file and which [[links]] entry is wrong
    path = write(robot_toml(ROD, explicit(name=name, mass_kg=-1.0)))
    with raises_naming(str(path), "link 2", "field 'mass_kg'", "negative"):
        load_robot(path)
    path = write(robot_toml(ROD, explicit(name=name, inertia_kg_m2=[[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.3]])))
    with raises_naming(str(path), "link 2", "field 'inertia_kg_m2'", "triangle inequality"):
        load_robot(path)


@pytest.mark.parametrize("field, value", [("com_m", [0.0, 0.0]), ("com_m", "origin"), ("com_m", [0, "x", 0]),
                                          ("inertia_kg_m2", [[0.1, 0.0, 0.0]]), ("inertia_kg_m2", 0.1)])
@pytest.mark.parametrize("name", [None, "upper arm"])
def test_toml_explicit_wrong_shape_or_type(write, field, value, name):
    path = write(robot_toml(explicit(name=name, **{field: value})))
    with raises_naming(str(path), "link 1", f"field '{field}'"):
        load_robot(path)


@pytest.mark.parametrize("gravity", ["[0.0, -9.81]", '"down"', '[0.0, 0.0, "g"]', "[0.0, 0.0, nan]"])
def test_toml_bad_gravity(write, gravity):
    path = write(robot_toml(ROD, header=f"gravity_m_s2 = {gravity}\n"))
    with raises_naming(str(path), "field 'gravity_m_s2'"):
        load_robot(path)


def test_toml_messages_name_the_file_once(write):
    path = write(robot_toml({**ROD, "mass_kg": "heavy"}))
    with pytest.raises(LedlibError) as info:
        load_robot(path)
    assert str(info.value).count(str(path)) == 1


def test_toml_name_must_be_a_string(write):
    path = write(robot_toml({**ROD, "name": 3}))
    with raises_naming(str(path), "link 1", "field 'name'"):
        load_robot(path)


def test_toml_physical_check_must_be_a_bool(write):
    path = write(robot_toml({**ROD, "physical_check": "no"}))
    with raises_naming(str(path), "link 1", "field 'physical_check'"):
        load_robot(path)


@pytest.mark.parametrize("name", [None, "published link"])
def test_toml_physical_check_false_warns_naming_file_and_link(write, name):
    path = write(robot_toml(ROD, explicit(name=name, mass_kg=-1.0, physical_check=False)))
    with pytest.warns(UserWarning) as record:
        robot = load_robot(path)
    messages = [str(w.message) for w in record if issubclass(w.category, UserWarning)]
    assert len(messages) == 1
    for part in (str(path), "link 2", "field 'mass_kg'", "negative", "physical_check"):
        assert part in messages[0], f"{part!r} not in {messages[0]!r}"
    assert robot.links[1].mass == -1.0


def test_dynamics_of_a_robot_without_moving_joints():
    rigid = Manipulator([Link(joint="fixed", a=1.0, mass=1.0)])
    assert rigid.n == 0 and rigid.fkine([]).shape == (2, 4, 4)  # kinematics still works
    with raises_naming("no moving joints"):
        rigid.inertia_matrix([])
    with raises_naming("no moving joints"):
        paper_arm().lock(1, 0.0).lock(2, 0.0).lock(3, 0.0).lock(4, 0.0).inverse_dynamics([], [], [])


@pytest.mark.parametrize("q", [np.ones(4, dtype=complex), np.ones(4, dtype=bool), ["0.1", "0.2", "0.3", "0.4"],
                               [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0]]])
def test_q_must_be_real_numbers(arm, q):
    with raises_naming("q is not an array of real numbers"):
        arm.inverse_dynamics(q, np.zeros(4), np.zeros(4))


def test_lock_says_when_the_joint_is_not_a_whole_number(arm):
    with raises_naming("lock: joint 2.0 is not a whole number", "joints are 1, 2, 3, 4"):
        arm.lock(2.0, at=0.0)


@pytest.mark.parametrize("lengths", [(0.4, 0.4, 0.35, 0.0), (0.4, -0.4, 0.35, 0.15)])
def test_paper_arm_lengths_must_be_positive(lengths):
    bad = next(i for i, value in enumerate(lengths, start=1) if value <= 0)
    with raises_naming(f"paper_arm: link {bad}", "field 'length'", "not positive"):
        paper_arm(lengths=lengths)


def test_paper_arm_gravity_must_point_down():
    with raises_naming("paper_arm: gravity g = -9.81", "g >= 0"):
        paper_arm(gravity=-9.81)
    assert np.allclose(paper_arm(gravity=0.0).gravity_terms(np.zeros(4)), 0.0)  # weightless is allowed


def test_shape_errors_print_the_shape(arm):
    with raises_naming("field 'gravity'", "expected shape (3,), got shape (2,)"):
        Manipulator(arm.links, gravity=(0.0, -9.81))


@pytest.mark.parametrize("method", ["lagrange-euler", "newton-euler"])
def test_a_result_that_overflows_is_an_error_not_nan(method):
    """Finite but absurd rates (1e300 rad/s) overflow float64: one line naming the sample, never nan."""
    robot = paper_arm()
    qd = np.zeros((3, 4))
    qd[2, 0] = 1e300
    with pytest.raises(LedlibError, match="inverse_dynamics: the result overflows float64 at sample 2"):
        robot.inverse_dynamics(np.zeros((3, 4)), qd, np.zeros((3, 4)), method=method)
    with pytest.raises(LedlibError, match="the result overflows float64 at sample 0"):
        robot.held_torques(np.zeros(4), qd[2], np.zeros(4))
    assert np.isfinite(robot.inverse_dynamics(np.zeros(4), [1e100, 0, 0, 0], np.zeros(4), method=method)).all()
