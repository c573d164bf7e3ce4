"""Loading and validating the files under ``data/`` (robots as TOML).

A robot file holds a list of ``[[links]]``, each with its DH row and its mass model::

    gravity_m_s2 = [0.0, 0.0, -9.81]      # optional, base frame

    [[links]]
    joint = "revolute"                    # revolute | prismatic | fixed
    a_m = 0.4
    alpha_deg = 0.0
    d_m = 0.0
    theta_deg = 0.0                       # joint offset for a revolute joint
    shape = "rod"                         # rod | box_section | explicit
    mass_kg = 4.0                         # rod: mass_kg, length_m, axis
    length_m = 0.4
    axis = "-x"

``box_section`` takes ``length_m, width_m, height_m, wall_m, density_kg_m3, axis``;
``explicit`` takes ``mass_kg, com_m`` (3) and ``inertia_kg_m2`` (3x3, about the centre of mass).
An optional ``[sizing]`` table (sections, material, drives as bodies of their own) is read by
:mod:`ledlib.sizing.structure`, not here: it does not change the model this module loads.
``physical_check = false`` in a link is the explicit opt-out for published data that breaks
physical consistency. Every error names the file, the link and the field.
"""

import math
import warnings

from ..errors import LedlibError
from ..files import read_toml
from ..validate import file_number, file_numbers
from .inertia import box_section, rod
from .link import Link
from .manipulator import Manipulator

_DH = ("joint", "a_m", "alpha_deg", "d_m", "theta_deg", "shape")
_SHAPES = {
    "rod": ("mass_kg", "length_m", "axis"),
    "box_section": ("length_m", "width_m", "height_m", "wall_m", "density_kg_m3", "axis"),
    "explicit": ("mass_kg", "com_m", "inertia_kg_m2"),
}
_OPTIONAL = ("name", "physical_check", "note")
#: Link's field names in its messages -> the file's keys.
_FILE_KEYS = {"mass": "mass_kg", "com": "com_m", "inertia": "inertia_kg_m2"}


def _located(where, message):
    """``message`` prefixed by ``where`` (file and link) unless it already starts with it."""
    text = str(message)
    for field, key in _FILE_KEYS.items():
        text = text.replace(f"field '{field}'", f"field '{key}'")
    return text if text.startswith(where) else f"{where}: {text}"


def _link(entry, where):
    if not isinstance(entry, dict):
        raise LedlibError(f"{where}: expected a table of link fields, got {entry!r}")
    shape = entry.get("shape")
    if shape is not None and (not isinstance(shape, str) or shape not in _SHAPES):
        raise LedlibError(f"{where}: field 'shape': {shape!r} is not one of {', '.join(_SHAPES)}")
    required = _DH + _SHAPES.get(shape, ())
    missing = [key for key in required if key not in entry]
    if missing:
        raise LedlibError(f"{where}: missing field{'s' if len(missing) > 1 else ''} {', '.join(map(repr, missing))}")
    unknown = sorted(set(entry) - set(required) - set(_OPTIONAL))
    if unknown:
        raise LedlibError(f"{where}: unknown field{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))}"
                          f" for shape {shape!r} (allowed: {', '.join(required + _OPTIONAL)})")
    dh = dict(a=file_number(entry, "a_m", where), alpha=math.radians(file_number(entry, "alpha_deg", where)),
              d=file_number(entry, "d_m", where), theta=math.radians(file_number(entry, "theta_deg", where)))
    try:
        if shape == "rod":
            mass, length = file_number(entry, "mass_kg", where), file_number(entry, "length_m", where)
            if length <= 0:
                raise LedlibError(f"{where}: field 'length_m': {length} m is not positive")
            com, inertia = rod(mass, length, entry["axis"])
        elif shape == "box_section":
            mass, com, inertia = box_section(*(file_number(entry, k, where) for k in _SHAPES[shape][:-1]),
                                             axis=entry["axis"])
        else:
            mass = file_number(entry, "mass_kg", where)
            com = file_numbers(entry["com_m"], (3,), "com_m", where)
            inertia = file_numbers(entry["inertia_kg_m2"], (3, 3), "inertia_kg_m2", where)
    except ValueError as err:  # LedlibError included: one "file: link i" prefix, not two
        raise LedlibError(_located(where, err)) from None
    check = entry.get("physical_check", True)
    if not isinstance(check, bool):
        raise LedlibError(f"{where}: field 'physical_check': {check!r} is not true or false")
    name = entry.get("name", where)
    if not isinstance(name, str):
        raise LedlibError(f"{where}: field 'name': {name!r} is not a string")
    # the link's own name must not hide the file and the entry: Link's errors and warnings
    # are re-raised naming both, with the file's keys
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            link = Link(**dh, joint=entry["joint"], mass=mass, com=com, inertia=inertia, name=name,
                        physical_check=check)
    except LedlibError as err:
        raise LedlibError(_located(where, err)) from None
    for warning in caught:
        if warning.category is UserWarning:
            warnings.warn(_located(where, warning.message), UserWarning, stacklevel=5)  # load_robot's caller
        else:
            warnings.warn_explicit(warning.message, warning.category, warning.filename, warning.lineno)
    return link


def robot_from_dict(doc, source="robot"):
    """Build a :class:`Manipulator` from a parsed robot document (see the module docstring).

    >>> robot_from_dict({"links": []}, source="empty.toml")
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: empty.toml: no [[links]] given
    """
    # [sizing] describes structure and drives apart (ledlib.sizing.structure reads and checks it);
    # the dynamics model here is the [[links]] alone
    unknown = sorted(set(doc) - {"name", "description", "gravity_m_s2", "links", "notes", "sizing"})
    if unknown:
        raise LedlibError(f"{source}: unknown top-level field{'s' if len(unknown) > 1 else ''} "
                          f"{', '.join(map(repr, unknown))}")
    entries = doc.get("links")
    if not entries:
        raise LedlibError(f"{source}: no [[links]] given")
    if not isinstance(entries, list):
        raise LedlibError(f"{source}: 'links' must be an array of tables ([[links]])")
    links = [_link(entry, f"{source}: link {i}") for i, entry in enumerate(entries, start=1)]
    gravity = doc.get("gravity_m_s2", [0.0, 0.0, -9.81])
    if not isinstance(gravity, list) or len(gravity) != 3:
        raise LedlibError(f"{source}: field 'gravity_m_s2': expected 3 numbers, got {gravity!r}")
    gravity = [file_number({"gravity_m_s2": g}, "gravity_m_s2", source) for g in gravity]
    return Manipulator(links, gravity=gravity)


def load_robot(path):
    """Load a robot TOML file into a :class:`Manipulator`.

    Parameters
    ----------
    path : str or pathlib.Path
        The file; a relative path that does not exist from the working directory is looked
        up from the project root (so notebooks can use ``"data/robots/..."``).

    Returns
    -------
    Manipulator

    Examples
    --------
    >>> robot = load_robot("data/robots/paper_arm.toml")
    >>> robot.n, [round(link.mass, 2) for link in robot.links]
    (4, [8.0, 5.0, 3.0, 1.5])
    """
    doc, path = read_toml(path)
    return robot_from_dict(doc, source=str(path))
