"""Importing URDFs: random trees against pinocchio's URDF loader, the DH geometry, and what is refused.

The random URDFs mix revolute, continuous, prismatic and fixed joints with arbitrary origins and
axes (parallel, intersecting and coincident neighbours among them), inertials with rotated
origins, and side branches (bodies behind moving joints that the import holds at 0), so every
case of the DH extraction and of the lumping is met.
"""

import numpy as np
import pytest
from strategies import assert_close_rel
from test_urdf_pinocchio import configuration, pinocchio_terms, reference

from ledlib import LedlibError, load_robot
from ledlib.dynamics.dh import dh_matrix
from ledlib.model.dh_from_axes import dh_from_axes
from ledlib.model.urdf import import_urdf

KINDS = ("revolute", "continuous", "prismatic", "fixed")


def _triple(values):
    return " ".join(f"{x:.17g}" for x in values)


def _inertial(rng):
    moments = rng.uniform(0.01, 0.1, 3)
    moments[2] = rng.uniform(abs(moments[0] - moments[1]), moments[0] + moments[1])   # a physical body
    R, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    I = R @ np.diag(moments) @ R.T
    return (f'<inertial><origin xyz="{_triple(rng.uniform(-0.3, 0.3, 3))}" rpy="{_triple(rng.uniform(-3, 3, 3))}"/>'
            f'<mass value="{rng.uniform(0.5, 3):.17g}"/><inertia ixx="{I[0, 0]:.17g}" ixy="{I[0, 1]:.17g}" '
            f'ixz="{I[0, 2]:.17g}" iyy="{I[1, 1]:.17g}" iyz="{I[1, 2]:.17g}" izz="{I[2, 2]:.17g}"/></inertial>')


def random_urdf(rng, n_chain):
    """A URDF text: a chain of ``n_chain`` joints from ``l0`` to the tip ``tip``, side branches off it."""
    links, joints = ['<link name="l0"/>'], []
    previous_axis = rng.normal(size=3)

    def joint(name, kind, parent, child, axis):
        limit = '<limit lower="-2" upper="2" effort="40" velocity="3"/>' if kind in ("revolute", "prismatic") else ""
        origin = rng.uniform(-0.5, 0.5, 3)
        rpy = rng.choice([rng.uniform(-3, 3, 3), np.zeros(3), np.array([0, np.pi / 2, 0])])
        if rng.uniform() < 0.3:
            origin[:] = 0.0                          # coincident or intersecting neighbours
        joints.append(f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                      f'<origin xyz="{_triple(origin)}" rpy="{_triple(rpy)}"/><axis xyz="{_triple(axis)}"/>{limit}'
                      f'</joint>')

    for k in range(1, n_chain + 1):
        kind = KINDS[int(rng.integers(0, 4))] if 1 < k < n_chain else "revolute"
        axis = previous_axis if rng.uniform() < 0.3 else rng.normal(size=3)   # parallel neighbours
        previous_axis = axis
        name = "tip" if k == n_chain else f"l{k}"
        links.append(f'<link name="{name}">{_inertial(rng) if rng.uniform() < 0.9 else ""}</link>')
        joint(f"j{k}", kind, "l0" if k == 1 else f"l{k - 1}", name, axis)
        if rng.uniform() < 0.4:                     # a side branch, held at 0
            links.append(f'<link name="side{k}">{_inertial(rng)}</link>')
            joint(f"side_joint{k}", KINDS[int(rng.integers(0, 4))], name if k < n_chain else f"l{k - 1}",
                  f"side{k}", rng.normal(size=3))
    return f'<?xml version="1.0"?><robot name="random">{"".join(links)}{"".join(joints)}</robot>'


@pytest.mark.parametrize("seed", range(12))
def test_a_random_urdf_has_pinocchios_dynamics(tmp_path, seed):
    rng = np.random.default_rng(seed)
    path = tmp_path / f"random{seed}.urdf"
    path.write_text(random_urdf(rng, 2 + seed % 6))
    imported = import_urdf(path, tip="tip")
    robot = imported.robot
    model, tip_frame = reference(path, robot, "tip")
    q = rng.uniform(-2, 2, (10, robot.n))
    qd, qdd = rng.uniform(-2, 2, (10, robot.n)), rng.uniform(-5, 5, (10, robot.n))
    theirs = pinocchio_terms(model, tip_frame, q, qd, qdd)
    D, h, C = robot.coefficients(q, qd)
    size = np.abs(theirs["T"]).max()    # N·m: h vanishes (to rounding) when all axes are parallel
    for key, value in {"D": D, "h": h, "C": C, "T": robot.inverse_dynamics(q, qd, qdd),
                       "tool": robot.tool_pose(q)}.items():
        assert_close_rel(value, theirs[key], 1e-9, floor=size if key in "hC" else 1e-12, what=f"seed {seed}: {key}")
    assert configuration(model, q[0]).shape == (model.nq,)


def test_the_dh_frames_sit_on_the_given_axes_and_rebuild_the_tool():
    rng = np.random.default_rng(3)
    for trial in range(100):
        n = int(rng.integers(1, 7))
        points, directions = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
        for i in range(1, n):
            case = trial % 4
            if case == 1:
                directions[i] = -directions[i - 1]                                 # parallel
            elif case == 2:
                points[i] = points[i - 1] + 0.7 * directions[i - 1]               # intersecting
            elif case == 3:
                directions[i], points[i] = directions[i - 1], points[i - 1] + directions[i - 1]  # coincident
        tool = np.eye(4)
        tool[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0] * [1, 1, -1 if trial % 2 else 1]
        tool[:3, :3] *= np.sign(np.linalg.det(tool[:3, :3]))
        tool[:3, 3] = points[-1] + 0.2 * directions[-1] if trial % 5 == 0 else rng.normal(size=3)
        rows, base, frames, tool_in_last = dh_from_axes(points, directions, tool)
        T = base
        for i, (a, alpha, d, theta) in enumerate(rows):
            axis = directions[i] / np.linalg.norm(directions[i])
            np.testing.assert_allclose(T[:3, 2], axis, atol=1e-12)                   # z_{i-1} on joint i, signed
            assert np.linalg.norm(np.cross(T[:3, 3] - points[i], axis)) < 1e-9 and a >= 0
            T = T @ dh_matrix(a, alpha, d, theta)
            np.testing.assert_allclose(T, frames[i], atol=1e-12)
        np.testing.assert_allclose(T @ tool_in_last, tool, atol=1e-12)


def write(tmp_path, body, name="arm.urdf"):
    path = tmp_path / name
    more = "".join(f'<link name="x{i}"/>' for i in range(30) if f'"x{i}"' in body)
    path.write_text(f'<robot name="arm"><link name="a"/><link name="b"/><link name="c"/>{more}{body}</robot>')
    return path


def joint(name, kind, parent, child, extra=""):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<axis xyz="0 0 1"/>{extra}</joint>')


@pytest.mark.parametrize("body, options, message", [
    (joint("float", "floating", "a", "b") + joint("j", "revolute", "b", "c"), {},
     "joint 'float': a floating joint on the chain cannot be imported"),
    (joint("flat", "planar", "a", "b") + joint("j", "revolute", "b", "c"), {}, "joint 'flat': a planar joint"),
    (joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "b", "c", '<mimic joint="j1"/>'), {},
     "joint 'j2': mimics joint 'j1': mimic joints on the chain cannot be imported"),
    (joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "a", "c", '<mimic joint="j1"/>'), {"tip": "b"},
     "joint 'j2': mimics joint 'j1' of the chain: it cannot be held at 0"),
    (joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "b", "c"), {"base": "c", "tip": "a"},
     "no chain from 'c' down to 'a'"),
    (joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "b", "c"), {"tip": "hand"},
     "tip link 'hand' is not in the file"),
    (joint("j1", "fixed", "a", "b") + joint("j2", "fixed", "b", "c"), {}, "no moving joint between 'a' and 'c'"),
    (joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "a", "b"), {}, "link 'b' is already the child"),
    (joint("j1", "revolute", "a", "b"), {}, "expected one root link .* found 2: a, c"),
    (joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "b", "c") + joint("j3", "revolute", "c", "a"), {},
     "found 0: none .the joints form a loop"),
    (joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "a", "c"), {}, "2 leaf links below 'a'"),
    (joint("j1", "ball", "a", "b"), {}, "joint 'j1': type 'ball' is not one of"),
    (joint("j1", "revolute", "a", "b") + joint("j1", "revolute", "b", "c"), {},
     r"joint 'j1': a <joint> has the same name as another$"),
    (joint("j1", "revolute", "a", "b").replace(' name="j1"', "") + joint("j2", "revolute", "b", "c"), {},
     r"joint None: a <joint> has no name$"),
    (joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "b", "c")
     + "".join(joint(f"f{i}", "fixed", "b", f"x{i}") for i in range(30)), {},
     r"31 leaf links below 'a': [^;]*, \.\.\.; say which is the tip"),
    (joint("j1", "revolute", "a", "x"), {}, "its child link 'x' is not a <link>"),
    (joint("j1", "revolute", "a", "b", '<origin xyz="0 nan 0"/>') + joint("j2", "revolute", "b", "c"), {},
     "joint 'j1' <origin>: xyz='0 nan 0' is not 3 finite numbers"),
    (joint("j1", "revolute", "a", "b", '<origin xyz="1e300 0 0"/>') + joint("j2", "revolute", "b", "c"), {},
     r"joint 'j1' <origin>: xyz='1e300 0 0' is beyond the 1000 m a robot file may give$"),
    (joint("j1", "revolute", "a", "b").replace('xyz="0 0 1"', 'xyz="0 0 0"') + joint("j2", "revolute", "b", "c"),
     {}, "joint 'j1' <axis>: xyz is the zero vector"),
    (joint("j1", "revolute", "a", "b", '<limit lower="1" upper="-1" effort="1" velocity="1"/>')
     + joint("j2", "revolute", "b", "c"), {}, "lower 1 is above upper -1"),
    (joint("j1", "revolute", "a", "b", '<limit effort="-3" velocity="1"/>') + joint("j2", "revolute", "b", "c"),
     {}, "joint 'j1' <limit>: effort=-3 is negative"),
    (joint("j1", "revolute", "a", "b", '<limit effort="x" velocity="1"/>') + joint("j2", "revolute", "b", "c"),
     {}, "joint 'j1' <limit>: effort='x' is not 1 finite number"),
])
def test_what_the_importer_refuses_is_one_line_naming_the_joint_or_link(tmp_path, body, options, message):
    with pytest.raises(LedlibError, match=message) as caught:
        import_urdf(write(tmp_path, body), **options)
    assert "\n" not in str(caught.value) and "arm.urdf" in str(caught.value)


BAD_BODY = '<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.3"/></inertial>'


def test_an_inconsistent_inertial_is_refused_naming_the_link_unless_opted_out(tmp_path):
    path = tmp_path / "bad.urdf"
    path.write_text(f'<robot name="r"><link name="a"/><link name="b">{BAD_BODY}</link>'
                    f'{joint("j1", "revolute", "a", "b")}</robot>')
    with pytest.raises(LedlibError, match=r"link 'b': <inertial> inertia: principal moments .* triangle inequality"):
        import_urdf(path)
    with pytest.warns(UserWarning, match="link 'b': <inertial> inertia") as caught:
        robot = import_urdf(path, physical_check=False).robot
    assert len(caught) == 1 and robot.links[0].mass == 1.0


@pytest.mark.parametrize("text, message", [
    ("<robot><link name='a'>", "not well-formed XML"),
    ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;&a;">]><robot name="&b;"/>',
     "refused: .*entit"),
    ("<sdf/>", "not a URDF: the root element is <sdf>"),
    ('<robot xmlns:xacro="http://wiki.ros.org/xacro"/>', r"x.urdf: no <link> in the file$"),   # ur3.urdf, as shipped
])
def test_malformed_files_are_refused_in_one_line(tmp_path, text, message):
    path = tmp_path / "x.urdf"
    path.write_text(text)
    with pytest.raises(LedlibError, match=message) as caught:
        load_robot(path)
    assert "\n" not in str(caught.value)


def test_unreadable_files_and_options_are_refused(tmp_path):
    with pytest.raises(LedlibError, match="is not a regular file"):
        import_urdf("/dev/zero")
    (tmp_path / "latin.urdf").write_bytes(b"<robot name='Gr\xfcn'/>")
    with pytest.raises(LedlibError, match="not UTF-8"):
        import_urdf(tmp_path / "latin.urdf")
    with pytest.raises(LedlibError, match="base and tip are for a URDF file"):
        load_robot("data/robots/paper_arm.toml", tip="hand")


def test_the_summary_says_what_was_lumped_and_held(tmp_path):
    body = BAD_BODY.replace("0.3", "0.1")
    path = tmp_path / "arm.urdf"
    path.write_text(f'<robot name="r"><link name="a">{body}</link><link name="b">{body}</link>'
                    f'<link name="c">{body}</link><link name="d">{body}</link>'
                    f'{joint("j1", "revolute", "a", "b")}{joint("grip", "prismatic", "b", "c")}'
                    f'{joint("tool", "fixed", "b", "d")}</robot>')
    summary = import_urdf(path, tip="d").summary()
    assert "chain a -> b -> d: 1 moving joints (j1)" in summary and "link 1 carries b, c, d" in summary
    assert "on the base (moves nothing): a" in summary and "held at 0 (off the chain, lumped rigidly): grip" in summary


def test_axes_of_any_length_and_names_with_control_characters_import(tmp_path):
    chain = (joint("j1", "revolute", "a", "b").replace('xyz="0 0 1"', 'xyz="0 1e-300 0"')
             + joint("j2", "revolute", "b", "c").replace('xyz="0 0 1"', 'xyz="1e300 0 0"'))
    tiny_and_huge = import_urdf(write(tmp_path, chain)).robot
    plain = import_urdf(write(tmp_path, chain.replace("1e-300", "1").replace("1e300", "1"), "plain.urdf")).robot
    q = np.array([[0.3, -0.7]])
    np.testing.assert_allclose(tiny_and_huge.tool_pose(q), plain.tool_pose(q), atol=1e-15)
    path = tmp_path / "named.urdf"
    named = joint("j&#10;1", "revolute", "a&#10;b", "c")          # XML's newline inside the names
    path.write_text(f'<robot name="r"><link name="a&#10;b"/><link name="c"/>{named}</robot>')
    imported = import_urdf(path)
    assert imported.robot.joint_names == ("j\n1",) and "\n" not in imported.summary()
    assert "a\\nb -> c" in imported.summary()
