"""Notebook 08's panel (material, link lengths, payload, move time, safety factor → the drives
selected, their operating points and gear loads).

Three parts (STYLE.md point 7): **compute** :func:`sizing_response` (pure: sizes the paper arm,
or another robot file with a ``[sizing]`` table, with the given values, or returns the error text
when the arm cannot reach the route), **plot** :func:`render_sizing` (text and figures through
:mod:`ledlib.ui.sizing_figures`), **panel** :func:`sizing_panel` (explicit controls,
:func:`sizing_controls`, ``continuous_update=False``, through :class:`ledlib.ui.panel.Panel`,
which runs the callback once with the defaults). The sizing app (:mod:`ledlib.ui.sizing_app`)
reuses the compute and the controls.
"""

import functools
from dataclasses import dataclass

import ipywidgets

from ..cases import build_case
from ..cases.metrics import FieldsByKey
from ..cases.table import DEFAULT_WORKCELL
from ..errors import LedlibError
from ..files import file_stamp, resolve
from ..sizing.arm import selectable_pairs, size_arm
from ..sizing.catalog import DEFAULT_MATERIALS, load_materials
from ..sizing.catalogs import load_catalogs
from ..sizing.checks import Rules
from ..sizing.command import DEFAULT_CATALOG, DEFAULT_ROBOT
from ..sizing.model import load_columns
from ..sizing.report import selection_table, shown_path
from ..sizing.structure_file import load_structure
from ..sizing.trajectory import trajectory_from_case
from .panel import Panel, slider
from .sizing_figures import LiveSizingFigures, _joint_figures


def _stamps(robot_file, catalog):
    """The cache key of everything :func:`sizing_inputs` reads: an edit of any of these files is a new key."""
    return tuple(file_stamp(path) for path in (robot_file, catalog, DEFAULT_WORKCELL, DEFAULT_MATERIALS))


def sizing_inputs(robot_file=DEFAULT_ROBOT, catalog=DEFAULT_CATALOG):
    """A robot file's sizing structure, a catalog and each case's own 7..9 time, read once per version of the files.

    Kept by the files' stamps (:func:`ledlib.files.file_stamp`), not their names: after an edit
    of the robot file, the catalog, the workcell or the materials the next call reads them again.

    Parameters
    ----------
    robot_file : str
        A robot TOML with a ``[sizing]`` table (``python -m ledlib size --robot``).
    catalog : str
        A catalog folder (``--catalog``).

    Returns
    -------
    structure : ledlib.sizing.structure.Structure
    catalog : ledlib.sizing.records.CatalogRecords
        As ``size --catalog`` reads it (today's tables and MGDB's subfolders).
    spans : dict of str to float
        Case ``"1"``, ``"2"`` → the duration of its part 7..9 by the workcell's time law, s.

    Raises
    ------
    LedlibError
        A file cannot be read, or the robot file has no ``[sizing]`` table (one line, naming it).

    Examples
    --------
    >>> structure, catalog, spans = sizing_inputs()
    >>> structure.lengths_m[1:3], len(catalog.motors), {case: round(s, 2) for case, s in spans.items()}
    ((0.4, 0.35), 1038, {'1': 3.76, '2': 3.42})
    """
    return _sizing_inputs(robot_file, catalog, _stamps(robot_file, catalog))


@functools.lru_cache(maxsize=8)
def _sizing_inputs(robot_file, catalog, stamps):
    structure = load_structure(robot_file)
    if structure is None:
        shown = shown_path(resolve(robot_file))
        raise LedlibError(f"{shown} has no [sizing] table (link sections, material and drive seats), which these "
                          f"controls need; python -m ledlib size --robot {shown} sizes its masses as they are")
    tables = {case: build_case(case, structure.robot) for case in ("1", "2")}
    return structure, load_catalogs([catalog]), {case: t.case_span[1] - t.case_span[0] for case, t in tables.items()}


@dataclass(frozen=True, eq=False)
class SizingResponse(FieldsByKey):
    """What :func:`sizing_response` computes for the panel: a selection, or why not.

    ``response.table`` reads ``response.table`` (for code written against the dict results).

    Attributes
    ----------
    error : str or None
        None, or the message when the route cannot be built; then the others are None.
    result : ledlib.sizing.arm.SizingResult
    table : pandas.DataFrame
        The selection table, one row per joint (units in the column names).
    """

    error: str | None
    result: object = None
    table: object = None


def sizing_response(material, l2, l3, payload_kg=0.0, move_time_factor=1.0, safety=1.5, robot_file=DEFAULT_ROBOT,
                    catalog=DEFAULT_CATALOG):
    """Size an arm's drives (the paper arm's by default) with the given material, lengths, payload, move time, safety.

    Parameters
    ----------
    material : str
        A name of ``data/materials.csv``.
    l2, l3 : float
        Upper-arm and forearm lengths, m (the sections stay; the cases are rebuilt).
    payload_kg : float
        At the tool point, kg.
    move_time_factor : float
        Each case's part 7..9 lasts this times its duration by the workcell's time law (1: as the
        time law says; below 1 the tool is faster than the workcell allows — a what-if).
    safety : float
        Torque safety factor, >= 1.
    robot_file : str
        A robot TOML with a ``[sizing]`` table, as ``python -m ledlib size --robot`` takes it.
    catalog : str
        A catalog folder, as ``--catalog`` takes it.

    Returns
    -------
    SizingResponse
        With ``error`` set (and nothing else) when the files cannot be read or the arm sized.

    Examples
    --------
    >>> r = sizing_response("aluminium_6061", 0.40, 0.35)
    >>> r.error is None, r.table["gear"].tolist()[1]
    (True, 'CSG-20-160-2UH')
    >>> "too far" in sizing_response("steel", 0.20, 0.20).error
    True
    >>> sizing_response("steel", 0.40, 0.35, robot_file="data/robots/puma560.toml").error  # doctest: +ELLIPSIS
    'data/robots/puma560.toml has no [sizing] table (link sections, material and drive seats), which ...'
    """
    try:
        structure, loaded_catalog, _ = sizing_inputs(robot_file, catalog)
        lengths = list(structure.lengths_m)
        lengths[1:3] = [l2, l3]
        known = _materials(file_stamp(DEFAULT_MATERIALS)).get(material) if isinstance(material, str) else None
        arm = structure.with_material(known or material).with_payload(payload_kg).with_lengths(lengths)
        cycles, columns = _cycles(robot_file, catalog, tuple(lengths), move_time_factor, _stamps(robot_file, catalog))
        result = size_arm(arm, cycles, loaded_catalog, Rules(torque_safety=safety), columns=columns,
                          pairs=_pairs(robot_file, catalog, _stamps(robot_file, catalog)))
    except LedlibError as err:
        return SizingResponse(error=str(err))
    return SizingResponse(error=None, result=result, table=selection_table(result))


@functools.lru_cache(maxsize=4)
def _pairs(robot_file, catalog, stamps):
    """The catalog's selectable pairs under the panel's rules, once per version of the files (``stamps``).

    The panel varies only the torque safety factor, which the pair table does not read (see
    :func:`~ledlib.sizing.arm.selectable_pairs`), so ``Rules()``'s pairs serve every safety: the
    whole default catalog's pair table was two thirds of a change's time.
    """
    return selectable_pairs(_sizing_inputs(robot_file, catalog, stamps)[1], Rules())


@functools.lru_cache(maxsize=4)
def _materials(stamp):
    """``data/materials.csv``, read once per version (``stamp``, as :func:`sizing_inputs` keeps its files)."""
    return load_materials()


@functools.lru_cache(maxsize=16)
def _cycles(robot_file, catalog, lengths_m, move_time_factor, stamps):
    """The two cases' duty cycles and their load columns for one set of link lengths (m) and move time.

    Both follow from the geometry and the time law alone (the route's IK and timing do not read
    a mass; the columns are per unit mass, :mod:`ledlib.sizing.model`), so a change of material,
    payload or safety factor reuses them: of a sizing they were three quarters of the time.
    ``stamps`` (:func:`_stamps`) keys them on the files' versions too.
    """
    structure, _, spans = _sizing_inputs(robot_file, catalog, stamps)
    geometry = structure.with_lengths(list(lengths_m))
    cycles = [trajectory_from_case(build_case(case, geometry.robot, move_time_s=None if move_time_factor == 1 else
                                              move_time_factor * span)) for case, span in spans.items()]
    columns = [load_columns(geometry, cycle) for cycle in cycles]
    for array in [*(getattr(c, key) for c in cycles for key in ("t_s", "q", "qd", "qdd", "holding")),
                  *(getattr(c, key) for c in columns for key in ("torque_Nm", "inertia_kgm2"))]:
        array.flags.writeable = False   # shared by every response of this geometry: kept as computed
    return cycles, columns


#: The selection table's columns in the panel's text, and their short headings there (the text
#: stays under 100 characters a line: a notebook's output area breaks longer lines anywhere).
_TEXT_COLUMNS = {"joint": "joint", "peak_torque_Nm": "peak_Nm", "rms_torque_Nm": "rms_Nm", "gear": "gear",
                 "motor": "motor", "drive_mass_kg": "mass_kg", "tightest_margin": "margin",
                 "tightest_check": "tightest_check"}


def sizing_text(response):
    """The panel's text of a :func:`sizing_response`: the loop's status and the selection table.

    >>> sizing_text(SizingResponse(error="point 7 is out of reach"))
    'cannot size: point 7 is out of reach'
    """
    if response.error:
        return f"cannot size: {response.error}"
    result = response.result
    table = response.table[list(_TEXT_COLUMNS)].rename(columns=_TEXT_COLUMNS)
    text = result.status + "\n" + table.to_string(index=False, float_format=lambda x: f"{x:.3g}")
    return text + "".join(f"\njoint {s.joint}: {s.reason}" for s in result.selections if not s.feasible)


def render_sizing(response):
    """Text (selection table and the loop's status) and two figures of a :func:`sizing_response`.

    Examples
    --------
    >>> render_sizing(SizingResponse(error="point 7 is out of reach"))
    ('cannot size: point 7 is out of reach', [])
    """
    if response.error:
        return sizing_text(response), []
    return sizing_text(response), [fig for fig, _ in _joint_figures(response.result)]


def sizing_panel(material="aluminium_6061", safety=1.5):
    """Controls for material, l2, l3, payload, move time and safety factor; the sizing follows.

    Returns
    -------
    ledlib.ui.panel.Panel
        ``.result`` is the last :func:`sizing_response`.

    Examples
    --------
    >>> panel = sizing_panel()
    >>> panel.result.error is None, sorted(panel.controls)
    (True, ['l2', 'l3', 'material', 'move_time_factor', 'payload_kg', 'safety'])
    >>> panel.controls["material"].value = "steel"
    >>> panel.result.table["gear"].tolist()[1]
    'CSG-25-160-2UH'
    """
    live = LiveSizingFigures()

    def render(response):
        """The figures moved in place (their curves, labels and titles over the defaults' axes) or drawn anew."""
        if response.error:
            live.forget()
            return render_sizing(response)
        return sizing_text(response), live.figures(response.result)

    return Panel(sizing_controls(sizing_inputs()[0], material, safety), compute=sizing_response, render=render,
                 columns=3, title="size the paper arm's drives: change the design and watch the selection")


def sizing_controls(structure, material="aluminium_6061", safety=1.5):
    """The controls of :func:`sizing_panel`, keyed by :func:`sizing_response`'s arguments.

    Parameters
    ----------
    structure : ledlib.sizing.structure.Structure
        Its lengths of links 2 and 3 are the sliders' start, m.
    material : str
        A name of ``data/materials.csv``.
    safety : float
        The torque safety factor's start, >= 1.

    Returns
    -------
    dict of str to ipywidgets.ValueWidget

    Examples
    --------
    >>> controls = sizing_controls(sizing_inputs()[0])
    >>> [c.description for c in controls.values()]  # doctest: +NORMALIZE_WHITESPACE
    ['link material', 'l2 (m)', 'l3 (m)', 'payload (kg)', 'move time 7..9 (x time law)', 'torque safety factor']
    """
    names = sorted(load_materials())
    if material not in names:
        raise LedlibError(f"sizing_panel: material {material!r} is not one of {', '.join(names)}")
    return {"material": ipywidgets.Dropdown(options=names, value=material, description="link material",
                                            style={"description_width": "initial"}),
            "l2": slider("l2", structure.lengths_m[1], 0.30, 0.60, 0.01, "m"),
            "l3": slider("l3", structure.lengths_m[2], 0.25, 0.55, 0.01, "m"),
            "payload_kg": slider("payload", 0.0, 0.0, 5.0, 0.1, "kg"),
            "move_time_factor": slider("move time 7..9 (x time law)", 1.0, 0.5, 3.0, 0.05),
            "safety": slider("torque safety factor", safety, 1.0, 3.0, 0.05)}
