"""Importing a URDF into the one model: a serial chain becomes a standard DH :class:`Manipulator`.

:func:`import_urdf` reads the file (``defusedxml``: no entities, no external references; meshes,
visuals and collisions are never opened), takes the chain from ``base`` (default: the root
link) to ``tip`` (default: the only leaf) and gives each moving joint (revolute, continuous,
prismatic) a DH row (:func:`~ledlib.model.dh_from_axes.dh_from_axes`) with the URDF's zero and
sign, so ``q`` passes 1:1 between a URDF joint state and ledlib. What is not a moving joint of
the chain is **lumped rigidly, at zero joint positions**: bodies behind fixed joints, on side
branches (their joints, of any type, held at 0) and past the tip join the DH link they hang
from; bodies before the first moving joint sit on the base and move nothing, and links above
``base`` (when it is not the root) are not part of the arm. Each
``<inertial>`` is checked (the model's physical consistency check; ``physical_check=False`` is
the opt-out) and transformed into its DH frame. The base (DH frame 0 in the base link) and the
tool (the tip link in the last DH frame) are kept, and so are the joints' names and limits
(an ``effort`` or ``velocity`` of 0, which CAD exporters write for "not given", is unknown: inf).
Refused, in one line naming the joint or link: floating and planar joints and mimic joints on
the chain (or mimicking one), a chain that does not exist, malformed XML.
"""

import warnings
from dataclasses import dataclass

import defusedxml
import numpy as np
from defusedxml.ElementTree import ParseError, fromstring

from ..errors import LedlibError
from ..files import check_input_file, read_text
from . import inertia as _inertia
from .dh_from_axes import dh_from_axes
from .link import MAX_LENGTH_M, Link
from .manipulator import Manipulator

MOVING = ("revolute", "continuous", "prismatic")
KINDS = (*MOVING, "fixed", "floating", "planar")


@dataclass(frozen=True)
class UrdfImport:
    """A URDF chain imported into a :class:`Manipulator`, and what the import did with the rest.

    Attributes
    ----------
    robot : Manipulator
    chain : tuple of str
        The links from base to tip.
    lumped : tuple of tuple of str
        For each DH link 1..n, the URDF links whose bodies it carries.
    on_base : tuple of str
        Links before the first moving joint (they move nothing).
    held : tuple of str
        Moving joints off the chain, held at 0.
    """

    robot: Manipulator
    source: str
    chain: tuple
    lumped: tuple
    on_base: tuple
    held: tuple

    def summary(self):
        """What was imported, in a few lines of text (the ``robot`` command prints them)."""
        robot = self.robot
        def names(values):
            return ", ".join(map(printable, values))

        lines = [f"{printable(self.source)}: chain {' -> '.join(map(printable, self.chain))}: {robot.n} moving "
                 f"joints ({names(robot.joint_names)})"]
        lines += [f"  link {i} carries {names(bodies)}" for i, bodies in enumerate(self.lumped, 1) if bodies]
        if self.on_base:
            lines.append(f"  on the base (moves nothing): {names(self.on_base)}")
        if self.held:
            lines.append(f"  held at 0 (off the chain, lumped rigidly): {names(self.held)}")
        return "\n".join(lines)


def example_robot_data(path):
    """The file ``path`` under ``robots/`` of the installed ``example-robot-data`` (its URDFs, no download).

    Parameters
    ----------
    path : str
        E.g. ``"ur_description/urdf/ur5_robot.urdf"``.

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> example_robot_data("so_arm_description/urdf/so101.urdf").name
    'so101.urdf'
    """
    import importlib.metadata

    try:
        folder = importlib.metadata.distribution("example-robot-data").locate_file(
            "cmeel.prefix/share/example-robot-data/robots")
    except importlib.metadata.PackageNotFoundError:
        raise LedlibError("example-robot-data is not installed: pip install -r environment.txt") from None
    if not (folder / path).is_file():
        raise LedlibError(f"example-robot-data has no file robots/{printable(path)}")
    return folder / path


def printable(text):
    r"""A name from a file as one printable line: control characters shown as escapes.

    >>> print(printable("wrist\nlink"))
    wrist\nlink
    """
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))


def _numbers(element, attribute, count, where, default, largest_m=None):
    text = element.get(attribute) if element is not None else None
    if text is None:
        return np.array(default, dtype=float)
    try:
        values = np.array([float(x) for x in text.split()])
    except ValueError:
        values = np.array([])
    if values.shape != (count,) or not np.isfinite(values).all():
        raise LedlibError(f"{where}: {attribute}={text[:60]!r} is not {count} finite number{'s' * (count > 1)}")
    if largest_m is not None and np.abs(values).max() > largest_m:
        raise LedlibError(f"{where}: {attribute}={text[:60]!r} is beyond the {largest_m:g} m a robot file may give")
    return values


def _origin(element, where):
    """The 4 x 4 transform of an ``<origin xyz rpy>`` child (rpy: fixed-axis roll, pitch, yaw)."""
    origin = element.find("origin")
    xyz = _numbers(origin, "xyz", 3, f"{where} <origin>", (0, 0, 0), largest_m=MAX_LENGTH_M)
    T = np.eye(4)
    T[:3, :3] = rpy_rotation(*_numbers(origin, "rpy", 3, f"{where} <origin>", (0, 0, 0)))
    T[:3, 3] = xyz
    return T


def rpy_rotation(roll, pitch, yaw):
    """The rotation of fixed-axis roll, pitch, yaw (rad; URDF's ``rpy``): ``Rz(yaw) Ry(pitch) Rx(roll)``, (3, 3).

    >>> rpy_rotation(0.0, 0.0, np.pi / 2).round(12).tolist()
    [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    """
    cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]]) + 0.0


def _parse(text, source):
    """Links ({name: element}) and joints ({child link: (name, element)}) of a URDF text."""
    try:
        root = fromstring(text)
    except defusedxml.DefusedXmlException as err:
        raise LedlibError(f"{source}: refused: {err} (entities and external references are not read)") from None
    except ParseError as err:
        raise LedlibError(f"{source}: not well-formed XML: {err}") from None
    if root.tag != "robot":
        raise LedlibError(f"{source}: not a URDF: the root element is <{root.tag[:40]}>, not <robot>")
    links = {}
    for element in root.findall("link"):
        name = element.get("name")
        if not name or name in links:
            raise LedlibError(f"{source}: a <link> has {'the same name as another' if name else 'no name'}: {name!r}")
        links[name] = element
    joints, names = {}, set()
    for element in root.findall("joint"):
        name, kind = element.get("name"), element.get("type")
        where = f"{source}: joint {name!r}"
        if not name or name in names:      # q passes by joint name: each names one joint
            raise LedlibError(f"{where}: a <joint> has {'the same name as another' if name else 'no name'}")
        names.add(name)
        parent, child = (element.find(tag).get("link") if element.find(tag) is not None else None
                         for tag in ("parent", "child"))
        if kind not in KINDS:
            raise LedlibError(f"{where}: type {kind!r} is not one of {', '.join(KINDS)}")
        for role, link in (("parent", parent), ("child", child)):
            if link not in links:
                raise LedlibError(f"{where}: its {role} link {link!r} is not a <link> of the file")
        if child in joints:
            raise LedlibError(f"{where}: link {child!r} is already the child of joint {joints[child][0]!r}: "
                              f"a URDF is a tree")
        joints[child] = (name, element)
    return links, joints


def _listed(names, most=12):
    """Names for a message: the first ``most``, then ``...`` (a file may have thousands)."""
    return ", ".join(map(printable, names[:most])) + (", ..." if len(names) > most else "")


def _chain(links, joints, base, tip, source):
    """The link names from base to tip, and the children of every link."""
    children = {name: [] for name in links}
    for child, (_, element) in joints.items():
        children[element.find("parent").get("link")].append(child)
    if not links:
        raise LedlibError(f"{source}: no <link> in the file")
    roots = [name for name in links if name not in joints]
    if len(roots) != 1:
        raise LedlibError(f"{source}: expected one root link (a tree), found {len(roots)}: "
                          f"{', '.join(roots[:10]) or 'none (the joints form a loop)'}")
    base = roots[0] if base is None else base
    for role, name in (("base", base), ("tip", tip)):
        if name is not None and name not in links:
            raise LedlibError(f"{source}: {role} link {name!r} is not in the file (links: {_listed(list(links))})")
    if tip is None:
        below, leaves = [base], []
        while below:
            name = below.pop()
            below += children[name]
            leaves += [] if children[name] else [name]
        if len(leaves) != 1:
            raise LedlibError(f"{source}: {len(leaves)} leaf links below {base!r}: {_listed(leaves)}; "
                              f"say which is the tip (tip=..., --tip)")
        tip = leaves[0]
    chain = [tip]
    while chain[-1] != base:
        if chain[-1] not in joints:
            raise LedlibError(f"{source}: no chain from {base!r} down to {tip!r}: {tip!r} is not below {base!r}")
        chain.append(joints[chain[-1]][1].find("parent").get("link"))
    return chain[::-1], children


def _inertial(element, where, physical_check):
    """The pseudo-inertia J (4, 4) of a link's ``<inertial>`` in the link frame (zeros if none)."""
    inertial = element.find("inertial")
    if inertial is None:
        return np.zeros((4, 4))
    mass = _numbers(inertial.find("mass"), "value", 1, f"{where} <mass>", (np.nan,))[0]
    if not np.isfinite(mass):
        raise LedlibError(f"{where}: <inertial> has no <mass value=...>")
    tensor = inertial.find("inertia")
    if tensor is None:
        raise LedlibError(f"{where}: <inertial> has no <inertia>")
    xx, xy, xz, yy, yz, zz = (_numbers(tensor, key, 1, f"{where} <inertia>", (0.0,))[0]
                              for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
    inertia = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    for field, message in _inertia.consistency_problems(mass, inertia):
        text = f"{where}: <inertial> {field}: {message}"
        if physical_check:
            raise LedlibError(text + " (physical_check=False to import it anyway)")
        warnings.warn(text + " (physical_check=False)", UserWarning, stacklevel=4)
    return _placed(_origin(inertial, f"{where} <inertial>"), _inertia.pseudo_inertia(mass, [0.0, 0.0, 0.0], inertia))


def _placed(T, J):
    """A pseudo-inertia given in a frame F, expressed in the frame where F is at ``T``."""
    return T @ np.asarray(J, dtype=float) @ T.T


def _limits(element, kind, where):
    limit = element.find("limit")
    position = (-np.inf, np.inf)
    if limit is not None and kind != "continuous":
        position = tuple(_numbers(limit, key, 1, f"{where} <limit>", (0.0,))[0] for key in ("lower", "upper"))
    rates = [_numbers(limit, key, 1, f"{where} <limit>", (0.0,))[0] for key in ("velocity", "effort")]
    for key, value in zip(("velocity", "effort"), rates, strict=True):
        if value < 0:
            raise LedlibError(f"{where} <limit>: {key}={value:g} is negative")
    velocity, effort = (x if x > 0 else np.inf for x in rates)    # 0: not given (CAD exporters write it)
    return dict(position_limits=position, velocity_limit=velocity, effort_limit=effort)


def import_urdf(path, *, base=None, tip=None, gravity=(0.0, 0.0, -9.81), physical_check=True):
    """Import the serial chain ``base`` → ``tip`` of a URDF file (module docstring).

    Parameters
    ----------
    path : str or pathlib.Path
        A ``.urdf`` file (a regular file, at most ``ledlib.files.MAX_INPUT_BYTES["URDF"]``).
    base, tip : str, optional
        Link names; default the root link and the only leaf below it.
    gravity : sequence of 3
        m/s² in the base link's frame.
    physical_check : bool
        Refuse a link whose ``<inertial>`` is not a physical body (True), or warn (False).

    Returns
    -------
    UrdfImport
        ``.robot`` the Manipulator, ``.summary()`` what was lumped where.

    Examples
    --------
    A pendulum hanging from a bracket: a 2 kg bob 0.5 m down a rod that swings about y.

    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "pendulum.urdf"
    >>> _ = path.write_text('''<robot name="pendulum"><link name="bracket"/>
    ...   <link name="rod"><inertial><origin xyz="0 0 -0.5"/><mass value="2"/>
    ...     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
    ...   <joint name="swing" type="revolute"><parent link="bracket"/><child link="rod"/>
    ...     <origin xyz="0 0 1"/><axis xyz="0 1 0"/><limit effort="30" velocity="2" lower="-1" upper="1"/>
    ...   </joint></robot>''')
    >>> pendulum = import_urdf(path).robot
    >>> pendulum.joint_names, pendulum.effort_limits.tolist(), pendulum.position_limits.tolist()
    (('swing',), [30.0], [[-1.0, 1.0]])
    >>> pendulum.tool_pose([0.0])[:3, 3].round(12).tolist()   # the rod's frame, where the joint is
    [0.0, 0.0, 1.0]
    >>> round(float(pendulum.gravity_terms([np.pi / 2])[0]), 6)   # held level: m g l, N·m
    9.81
    """
    check_input_file("URDF file", str(path), "URDF")
    text, path = read_text(path, "URDF")
    source = str(path)
    links, joints = _parse(text, source)
    chain, children = _chain(links, joints, base, tip, source)
    moving = [joints[name][1] for name in chain[1:] if joints[name][1].get("type") in MOVING]
    for name in chain[1:]:
        joint_name, element = joints[name]
        kind, where = element.get("type"), f"{source}: joint {joint_name!r}"
        if kind in ("floating", "planar"):
            raise LedlibError(f"{where}: a {kind} joint on the chain cannot be imported (only revolute, "
                              f"continuous, prismatic and fixed joints)")
        if element.find("mimic") is not None:
            raise LedlibError(f"{where}: mimics joint {element.find('mimic').get('joint')!r}: mimic joints on the "
                              f"chain cannot be imported")
    if not moving:
        raise LedlibError(f"{source}: no moving joint between {chain[0]!r} and {chain[-1]!r}")
    # every link below the base at zero joint values, and the DH link (0: the base) it moves with
    pose, owner, order = {chain[0]: np.eye(4)}, {chain[0]: 0}, [chain[0]]
    on_chain, held = set(chain), []
    for name in order:
        for child in children[name]:
            joint_name, element = joints[child]
            kind, where = element.get("type"), f"{source}: joint {joint_name!r}"
            pose[child] = pose[name] @ _origin(element, where)
            owner[child] = owner[name] + (child in on_chain and kind in MOVING)
            if child not in on_chain and kind != "fixed":
                held.append(joint_name)
                mimic = element.find("mimic")
                if mimic is not None and mimic.get("joint") in {e.get("name") for e in moving}:
                    raise LedlibError(f"{where}: mimics joint {mimic.get('joint')!r} of the chain: it cannot be "
                                      f"held at 0")
            order.append(child)
    points, directions = [], []
    for element in moving:
        where = f"{source}: joint {element.get('name')!r}"
        axis = _numbers(element.find("axis"), "xyz", 3, f"{where} <axis>", (1, 0, 0))
        if not np.abs(axis).max() > 0:
            raise LedlibError(f"{where} <axis>: xyz is the zero vector")
        axis = axis / np.abs(axis).max()          # 1e-300 or 1e300 components normalise too
        T = pose[element.find("child").get("link")]
        points.append(T[:3, 3])
        directions.append(T[:3, :3] @ axis)
    rows, base_T, frames, tool = dh_from_axes(points, directions, pose[chain[-1]])
    J = np.zeros((len(moving) + 1, 4, 4))
    for name in order:
        J[owner[name]] += _placed(pose[name], _inertial(links[name], f"{source}: link {name!r}", physical_check))
    lumped = [[] for _ in moving]
    for name in order:
        if owner[name] and links[name].find("inertial") is not None:
            lumped[owner[name] - 1].append(name)
    dh_links = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)     # said once per URDF link above
        for k, (element, (a, alpha, d, theta)) in enumerate(zip(moving, rows, strict=True)):
            body = _placed(np.linalg.inv(frames[k]), J[k + 1])
            if body[3, 3] > 0:
                mass, com, inertia = _inertia.mass_properties(body)
            else:                                 # no mass (physical_check=False data): no COM to shift to
                mass, com, inertia = 0.0, np.zeros(3), np.trace(body[:3, :3]) * np.eye(3) - body[:3, :3]
            kind = element.get("type")
            dh_links.append(Link(a=a, alpha=alpha, d=d, theta=theta, joint="prismatic" if kind == "prismatic" else
                                 "revolute", mass=mass, com=com, inertia=(inertia + inertia.T) / 2,
                                 name=f"{source}: link {k + 1}", physical_check=physical_check,
                                 joint_name=element.get("name"),
                                 **_limits(element, kind, f"{source}: joint {element.get('name')!r}")))
    robot = Manipulator(dh_links, gravity=gravity, base=base_T, tool=tool)
    return UrdfImport(robot, source, tuple(chain), tuple(map(tuple, lumped)),
                      tuple(n for n in order if owner[n] == 0 and links[n].find("inertial") is not None), tuple(held))
