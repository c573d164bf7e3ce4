"""The paper's six-joint arm and its frozen joints 5 and 6.

- ``paper_arm()`` (four joints, link 4 the lump of links 4–6) has the dynamics of
  ``paper_arm(frozen=False)`` (six joints) locked at the frozen angles, and ``load_robot`` of the
  file gives the same; the six-joint wrist reaches the same tool point.
- The torques the frozen joints hold (``held_torques``) agree with pinocchio's RNEA on the
  six-joint arm, an independent implementation, with payloads too; they have the physics the
  structure implies (T6 = 0 for rods on the roll axis, no gravity torque at the yaw joint).
- A locked model from ``lock`` holds what the free model's inverse dynamics says.
- A ``[frozen]`` table that does not lump to its ``[[links]]`` entry is a one-line error.
- The case CSV carries q5, q6, T5, T6.
"""

import numpy as np
import pytest
from strategies import assert_close_rel, relative_error

from ledlib import LedlibError, load_robot, paper_arm
from ledlib.cases import build_case, csv_rows
from ledlib.cases.table import CSV_COLUMNS
from ledlib.dynamics.pinocchio_bridge import pinocchio_inverse_dynamics, to_pinocchio
from ledlib.files import resolve

PAPER_FILE = "data/robots/paper_arm.toml"


def states(n, count=50, seed=5):
    rng = np.random.default_rng(seed)
    return rng.uniform(-np.pi, np.pi, (count, n)), rng.uniform(-2, 2, (count, n)), rng.uniform(-5, 5, (count, n))


def with_frozen(q, qd, qdd, values=(0.0, 0.0)):
    """Six-joint states: the four moving joints, joints 5 and 6 at ``values`` and at rest."""
    n = len(q)
    return (np.column_stack([q, np.tile(values, (n, 1))]), np.column_stack([qd, np.zeros((n, 2))]),
            np.column_stack([qdd, np.zeros((n, 2))]))


def test_paper_arm_is_the_six_joint_arm_frozen():
    lumped, six = paper_arm(), paper_arm(frozen=False)
    frozen = six.lock(5, 0.0).lock(6, 0.0)
    assert (lumped.n, six.n, frozen.n) == (4, 6, 4) and lumped.locked_joints == frozen.locked_joints == (5, 6)
    q, qd, qdd = states(4)
    assert relative_error(lumped.inertia_matrix(q), frozen.inertia_matrix(q)) < 1e-13
    assert relative_error(lumped.velocity_terms(q, qd), frozen.velocity_terms(q, qd)) < 1e-13
    assert relative_error(lumped.gravity_terms(q), frozen.gravity_terms(q)) < 1e-13
    np.testing.assert_allclose(lumped.fkine(q)[:, -1, :3, 3], six.fkine(with_frozen(q, qd, qdd)[0])[:, -1, :3, 3],
                               atol=1e-14)
    assert sum(link.mass for link in six.links[3:]) == pytest.approx(lumped.links[3].mass, abs=1e-15)


def test_the_file_loads_as_paper_arm():
    loaded, whole = load_robot(PAPER_FILE), load_robot(PAPER_FILE, frozen=False)
    q, qd, qdd = states(4, 10)
    np.testing.assert_allclose(loaded.inverse_dynamics(q, qd, qdd), paper_arm().inverse_dynamics(q, qd, qdd),
                               rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(loaded.held_torques(q, qd, qdd), paper_arm().held_torques(q, qd, qdd), atol=1e-13)
    six = with_frozen(q, qd, qdd)
    np.testing.assert_allclose(whole.inverse_dynamics(*six), paper_arm(frozen=False).inverse_dynamics(*six),
                               rtol=1e-13, atol=1e-13)
    with pytest.raises(LedlibError, match="frozen 'yes' is not True or False"):
        load_robot(PAPER_FILE, frozen="yes")
    with pytest.raises(LedlibError, match="paper_arm: frozen 1 is not True or False"):
        paper_arm(frozen=1)


@pytest.mark.parametrize("payload", [0.0, 2.0])
def test_held_torques_agree_with_pinocchio(payload):
    q, qd, qdd = states(4)
    held = paper_arm(payload=payload).held_torques(q, qd, qdd)
    reference = pinocchio_inverse_dynamics(to_pinocchio(paper_arm(payload=payload, frozen=False)),
                                           *with_frozen(q, qd, qdd))
    assert_close_rel(held, reference[:, 4:], 1e-12)
    assert np.abs(held[:, 0]).max() > 0.05  # joint 5 holds something: the test can see it


def test_held_torques_have_the_structures_physics():
    robot = paper_arm(payload=1.0)
    q, qd, qdd = states(4)
    held = robot.held_torques(q, qd, qdd)
    # joint 6 rolls about the wrist line, on which every rod and the payload lie: nothing to hold
    assert np.abs(held[:, 1]).max() < 1e-12
    # at rest, gravity (in the arm's vertical plane, like the yaw axis) gives joint 5 no torque
    assert np.abs(robot.held_torques(q, 0 * qd, 0 * qdd)).max() < 1e-12
    # heavier payload, more torque held (linear in the payload's mass for a point at the tool)
    heavier = paper_arm(payload=3.0).held_torques(q, qd, qdd)[:, 0]
    lighter = paper_arm(payload=0.0).held_torques(q, qd, qdd)[:, 0]
    np.testing.assert_allclose(heavier - held[:, 0], 2 * (held[:, 0] - lighter), rtol=1e-9, atol=1e-12)


def test_a_lock_holds_what_the_free_model_says():
    free = paper_arm()
    locked = free.lock(2, 0.3)
    q, qd, qdd = states(3)
    q4 = np.column_stack([q[:, 0], np.full(len(q), 0.3), q[:, 1:]])
    zeros = np.zeros((len(q), 1))
    qd4, qdd4 = (np.column_stack([x[:, :1], zeros, x[:, 1:]]) for x in (qd, qdd))
    held = locked.held_torques(q, qd, qdd)
    assert locked.locked_joints == (2, 5, 6)
    np.testing.assert_allclose(held[:, 0], free.inverse_dynamics(q4, qd4, qdd4)[:, 1], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(held[:, 1:], free.held_torques(q4, qd4, qdd4), rtol=1e-12, atol=1e-12)


def test_changes_keep_or_drop_the_record():
    locked = paper_arm(frozen=False).lock(2, 0.3)
    heavier = locked.replace_link(3, mass=6.0)  # same links as the free model: kept, changed in both
    assert heavier.locked_from.free.links[2].mass == 6.0
    lumped = paper_arm().replace_link(4, mass=3.0)  # a lump: the six-joint wrist cannot follow
    assert lumped.locked_joints == ()
    with pytest.raises(LedlibError, match="has no record of locked joints"):
        lumped.held_torques(np.zeros(4), np.zeros(4), np.zeros(4))


def frozen_file(tmp_path, old, new):
    text = resolve(PAPER_FILE).read_text()
    assert old in text
    path = tmp_path / "arm.toml"
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize(("old", "new", "message"), [
    ("mass_kg = 0.5\nlength_m = 0.05\naxis = \"+z\"", "mass_kg = 0.9\nlength_m = 0.05\naxis = \"+z\"",
     "the last \\[\\[links\\]\\] entry is not the lump of \\[\\[frozen.links\\]\\] at their frozen angles: D\\(q\\)"),
    ("d_m = 0.10", "d_m = 0.20", "the tool point differs"),
    ("lumped_into_link = 4", "lumped_into_link = 3", "'lumped_into_link': 3 is not the last \\[\\[links\\]\\] entry"),
    ("axis = \"-z\"\nfrozen_deg = 0.0", "axis = \"-z\"\nfrozen_deg = \"zero\"", "link 6: field 'frozen_deg'"),
    ("axis = \"-z\"\nfrozen_deg = 0.0", "axis = \"-z\"\nfrozen_deg = 0.0\nstiffness = 3",
     "link 6: unknown field 'stiffness'"),
])
def test_a_bad_frozen_table_is_a_one_line_error(tmp_path, old, new, message):
    path = frozen_file(tmp_path, old, new)
    with pytest.raises(LedlibError, match=message) as caught:
        load_robot(path)
    assert "\n" not in str(caught.value) and str(path) in str(caught.value)


def test_no_frozen_joint_is_an_error(tmp_path):
    path = frozen_file(tmp_path, "frozen_deg = 0.0\n", "")
    with pytest.raises(LedlibError, match="no link has frozen_deg"):
        load_robot(path)


def test_a_frozen_angle_moves_the_lump_out_of_line(tmp_path):
    """Freezing joint 5 at 30° turns the wrist off link 4's line: the file's lump no longer holds."""
    path = frozen_file(tmp_path, "axis = \"+z\"\nfrozen_deg = 0.0", "axis = \"+z\"\nfrozen_deg = 30.0")
    with pytest.raises(LedlibError, match="the tool point differs"):
        load_robot(path)
    whole = load_robot(path, frozen=False)  # the whole arm stays loadable: nothing is lumped
    tool = whole.fkine(np.radians([0, 0, 0, 0, 30, 0]))[-1][:3, 3]
    assert np.allclose(tool, [0.8 + 0.1 * np.cos(np.radians(30)), 0.1 * np.sin(np.radians(30)), 0.4], atol=1e-12) \
        or np.allclose(tool, [0.8 + 0.1 * np.cos(np.radians(30)), -0.1 * np.sin(np.radians(30)), 0.4], atol=1e-12)


def test_case_csv_carries_the_frozen_joints():
    table = build_case("1")
    rows = csv_rows(table)
    column = {name: rows[:, i] for i, name in enumerate(CSV_COLUMNS)}
    assert np.all(column["q5"] == 0) and np.all(column["q6"] == 0)
    held = paper_arm().held_torques(table.q, table.qd, table.qdd)
    np.testing.assert_allclose(column["T5"], held[:, 0], rtol=0, atol=1e-14)
    assert 0.05 < np.abs(column["T5"]).max() < 1.0  # a wrist yaw's torque: small, not zero


def test_the_six_joint_arm_moving_agrees_with_pinocchio():
    """All six joints moving (wrist yaw and roll too): L-E against pinocchio's RNEA."""
    six = paper_arm(payload=1.0, frozen=False)
    q, qd, qdd = states(6, seed=11)
    assert_close_rel(six.inverse_dynamics(q, qd, qdd), pinocchio_inverse_dynamics(to_pinocchio(six), q, qd, qdd),
                     1e-12)
