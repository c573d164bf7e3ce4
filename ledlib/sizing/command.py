"""``python -m ledlib size``: size the drives of an arm from the command line.

:func:`add_arguments` adds the options to an argparse parser and :func:`run` does the work;
:mod:`ledlib.cli` registers both. Every argument and file is checked before the slow work; a
bad one is a :class:`~ledlib.errors.LedlibError` (one line; the command line's exit status 2).
This module imports nothing heavy until :func:`run`, so building the parser stays quick.
"""

import io
import math
import shlex
import sys
from pathlib import Path

from ..errors import LedlibError
from ..streams import is_standard_output

DEFAULT_ROBOT = "data/robots/paper_arm.toml"
DEFAULT_WORKCELL = "data/workcell.toml"
DEFAULT_CATALOG = "data/actuators"
#: The exit status of a sizing in which some joint has no feasible pair (the outputs are still written).
EXIT_INFEASIBLE = 3

HELP = """\
Size the drives of an arm: per joint, the duty-cycle requirements (peak, RMS and cube-mean
torque, peak and average speed, peak power, regenerated energy), then the lightest motor +
gear pair of the catalog that passes every check (gear repeated and momentary peak torque,
average torque, input speeds and L10 life; motor RMS and peak torque and speed; inertia
ratio; then the drive checks: the current limit that protects the gear, winding
temperature, voltage against the supply (--supply-voltage), continuous torque derated as
the catalog defines it, natural frequency >= 3 omega/2pi of the control loop), with the
margin of every check (0.2 = 20 % spare). The selected drives' masses replace the assumed
ones and the arm is sized again until the choice repeats.

--catalog (repeatable) takes folders of today's tables or of MGDB's (told apart by their
columns); the default, data/actuators, is both. A gearbox with a compatibility list pairs
only with the motors it lists.

By default both of the paper's cases (1: 7-P-9, 2: joint 2 locked 7->9) on the robot file's
arm are the duty cycles; --trajectory CSV (repeatable) sizes against your own cycles instead:
columns t_s, q1..qn (rad), optionally qd1..qn and qdd1..qn (else q is differentiated by
central differences) and jointK_locked (0/1, where a brake holds joint K); or --task FILE.toml
(data/tasks/*.toml: joint or Cartesian waypoints, the latter solved by a numerical IK) is the
duty cycle, and the arm's joint torques and speeds along it are checked against its own effort
and velocity limits, joint by joint.

--robot ARM.urdf (with --base/--tip LINK) imports a URDF; it needs --task or --trajectory. A
URDF has no [sizing] table and its link masses already hold its stock drives: the drives are
selected for the arm as given, and their own masses are not added on top (the output says so).

The robot file's [sizing] table gives the link sections, material and where each drive sits;
without it the file's masses are sized as they are (no mass feedback). A catalog figure left
empty makes its check unknown, and such a pair is not selected unless --accept-unknown.

--csv writes one row per joint: joint, peak_torque_Nm, rms_torque_Nm, average_torque_Nm,
peak_speed_rad_s, average_speed_rad_s, peak_power_W, regenerated_energy_J, gear, gear_ratio,
motor, motor_peak_torque_Nm, motor_rms_torque_Nm, motor_peak_speed_rpm, drive_mass_kg,
reflected_inertia_kgm2, tightest_margin, tightest_check, feasible, margin_<check> for every
check and infeasible_reason (why a joint has no feasible pair, else empty), then
current_limit_A, peak_current_A, rms_current_A, peak_voltage_V, winding_temperature_C,
natural_frequency_Hz, source (empty where the catalog lacks the figures) and the drive
checks' margin_<check>. --alternatives writes the next three lightest feasible pairs per
joint; --write-drives a data/drives file for python -m ledlib control --drives. A text cell that
a spreadsheet would run as a formula (starting with = + - @, a tab or CR) gets a leading '.
--report writes one self-contained HTML file (tables and figures embedded) for a design
review. '-' sends one of them to standard output (the tables then go to standard error).
Every output is checked before the work (no two to one file, none into data/, the catalog
folder or over an input) and all are replaced together: if one cannot be written, none is.
"""


def add_arguments(parser):
    """The options of ``python -m ledlib size``.

    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> args = parser.parse_args(["--payload", "1.5", "--trajectory", "a.csv", "--trajectory", "b.csv"])
    >>> args.payload, args.trajectory, args.safety, catalog_folders(args)
    (1.5, ['a.csv', 'b.csv'], 1.5, ['data/actuators'])
    """
    parser.add_argument("--robot", default=DEFAULT_ROBOT, metavar="FILE",
                        help=f"robot TOML or URDF (.urdf) (default {DEFAULT_ROBOT})")
    parser.add_argument("--base", metavar="LINK", help="a URDF's link the chain starts at (default: the root)")
    parser.add_argument("--tip", metavar="LINK", help="a URDF's link the chain ends at (default: the only leaf)")
    parser.add_argument("--task", default=None, metavar="FILE.toml",
                        help="a task file (data/tasks/*.toml) as the duty cycle, instead of the cases or --trajectory")
    parser.add_argument("--workcell", default=DEFAULT_WORKCELL, metavar="FILE",
                        help=f"workcell TOML for the paper's cases (default {DEFAULT_WORKCELL})")
    parser.add_argument("--trajectory", action="append", default=None, metavar="CSV",
                        help="a duty cycle t_s, q1..qn (repeat for several); default: the paper's cases 1 and 2")
    parser.add_argument("--move-time", type=float, default=None, metavar="S",
                        help="duration of the cases' part 7..9, s (default: the workcell's time law); a move too "
                        "fast to sample at the workcell's rate is refused, naming the shortest one that can be")
    parser.add_argument("--catalog", action="append", default=None, metavar="DIR",
                        help=f"folder of catalog CSV files, today's tables or MGDB's, told apart by their columns "
                        f"(repeat for several; default {DEFAULT_CATALOG}: today's tables and mgdb/)")
    parser.add_argument("--material", default=None, metavar="NAME",
                        help="link material, a name in data/materials.csv (default: the robot file's)")
    parser.add_argument("--payload", type=float, default=0.0, metavar="KG", help="payload at the tool point, kg")
    parser.add_argument("--safety", type=float, default=1.5, metavar="F",
                        help="torque safety factor on every torque requirement, >= 1 (default 1.5)")
    parser.add_argument("--supply-voltage", type=float, default=None, metavar="V",
                        help="the drives' supply (DC bus) voltage for the voltage check (default: each motor's "
                        "nominal voltage)")
    parser.add_argument("--accept-unknown", action="store_true",
                        help="also select pairs whose checks need a figure the catalog leaves empty (flagged)")
    parser.add_argument("--csv", default=None, metavar="PATH", help="write one row per joint ('-': standard output)")
    parser.add_argument("--report", default=None, metavar="PATH.html", help="write a self-contained HTML report")
    parser.add_argument("--alternatives", default=None, metavar="PATH",
                        help="write the next three lightest feasible pairs per joint with their tightest margin and "
                        "check (CSV; '-': standard output)")
    parser.add_argument("--write-drives", default=None, metavar="FILE.toml",
                        help="write the selection as a drive file (data/drives format, with the current limit) "
                        "for python -m ledlib control --drives")


def catalog_folders(args):
    """The ``--catalog`` folders given (a list; one string from older callers), else the default."""
    folders = args.catalog or [DEFAULT_CATALOG]
    return [folders] if isinstance(folders, str) else list(folders)


def _subfolders(folder):
    from ..files import resolve

    return [str(sub) for sub in sorted(resolve(folder).iterdir()) if sub.is_dir()]


def _check_folder(option, value):
    """The catalog option must name an existing folder."""
    from ..files import resolve

    folder = resolve(value)
    if not folder.exists():
        raise LedlibError(f"{option} {value}: file not found")
    if not folder.is_dir():
        raise LedlibError(f"{option} {value}: is not a folder of catalog CSV files")


def option_number(option, value, low, high=math.inf, above=False):
    """A numeric option's value as a float (None stays None): finite, in ``[low, high]`` (``(low, high]``
    with ``above``), else a one-line :class:`LedlibError` naming the option.

    >>> option_number("--payload", 2, 0.0, 50.0), option_number("--x", None, 0.0)
    (2.0, None)
    >>> option_number("--max-deflection-mm", 0.0, 0.0, 1000.0, above=True)
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --max-deflection-mm 0.0: must be a number above 0 and at most 1000
    """
    if value is None:
        return None
    inside = (low < value if above else low <= value) if isinstance(value, float | int) else False
    if not (inside and math.isfinite(value) and value <= high):
        raise LedlibError(f"{option} {value}: must be a number " + (f"above {low:g} and at most {high:g}" if above
                                                                     else f"from {low:g} to {high:g}"))
    return float(value)


def run(args, figures=None):
    """Size the drives, print the tables, write the CSV and the report if asked; returns the exit status.

    0 when every joint has a feasible pair, :data:`EXIT_INFEASIBLE` (3) when some joint has
    none (the CSV's ``infeasible_reason`` says why, and the outputs are written all the same).
    Every output is checked before the work and all are written together
    (:func:`ledlib.outputs.write_outputs`): if one cannot be written, no file is changed.

    Parameters
    ----------
    args : argparse.Namespace
        From a parser :func:`add_arguments` filled.
    figures : callable, optional
        ``figures(result) -> [(caption, Figure)]`` for the HTML report
        (:func:`ledlib.ui.sizing_figures.report_figures`; ``python -m ledlib size`` passes it). Without
        it the report has the tables only.

    Raises
    ------
    LedlibError
        A bad argument or file, named; nothing is written.

    Examples
    --------
    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> run(parser.parse_args(["--payload", "-1"]))
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --payload -1.0: must be a number from 0 to 1000
    """
    from ..files import check_input_file
    from ..outputs import check_output_targets, write_outputs
    from .structure import MAX_PAYLOAD_KG

    payload = option_number("--payload", args.payload, 0.0, MAX_PAYLOAD_KG)
    safety = option_number("--safety", args.safety, 1.0, 100.0)
    supply = option_number("--supply-voltage", getattr(args, "supply_voltage", None), 1e-3, 1e5)
    move_time = args.move_time  # the cases check it and name the real limit (too fast to sample, memory)
    from .task_sizing import check_task_options

    urdf = str(args.robot).lower().endswith(".urdf")
    task_file = getattr(args, "task", None)
    check_task_options(args, urdf)
    check_input_file("--robot", args.robot, "URDF" if urdf else "TOML")
    folders = catalog_folders(args)
    for folder in folders:
        _check_folder("--catalog", folder)
    trajectories = args.trajectory or []
    for path in trajectories:
        check_input_file("--trajectory", path, "CSV")
    if task_file is not None:
        check_input_file("--task", task_file, "TOML")
    elif not trajectories:
        check_input_file("--workcell", args.workcell, "TOML")
    read = [f for folder in folders for f in (folder, *_subfolders(folder))]  # MGDB reads its subfolders' CSVs
    inputs = [("--robot", args.robot), ("--workcell", args.workcell)] + [("--catalog", f, "*.csv") for f in read] + [
        ("--trajectory", t) for t in trajectories] + ([("--task", task_file)] if task_file else [])
    write_drives = getattr(args, "write_drives", None)
    alternatives = getattr(args, "alternatives", None)
    check_output_targets([("--csv", args.csv), ("--report", args.report), ("--alternatives", alternatives),
                          ("--write-drives", write_drives)], inputs)
    from ..files import read_toml, resolve
    from ..model.robot_file import robot_from_dict
    from ..model.urdf import import_urdf, printable
    from ..workcell import load_workcell
    from . import report
    from .alternatives import alternatives_table
    from .arm import case_trajectories, size_arm
    from .catalogs import load_catalogs
    from .checks import Rules
    from .drive_limits import DriveRules
    from .structure_file import structure_from_dict
    from .task_sizing import as_imported, task_limit_check, task_trajectory, with_tool_payload
    from .trajectory import read_trajectory_csv

    to_stdout = any(map(is_standard_output, (args.csv, args.report, alternatives)))
    notes = sys.stderr if to_stdout else sys.stdout  # standard output: the output alone
    if urdf:
        imported = import_urdf(args.robot, base=args.base, tip=args.tip)
        robot, structure, robot_path = imported.robot, None, resolve(args.robot)
        print(imported.summary(), file=notes)
    else:
        doc, robot_path = read_toml(args.robot)
        robot = robot_from_dict(doc, str(robot_path))
        structure = structure_from_dict(doc, str(robot_path))
    if structure is None and args.material:
        raise LedlibError(f"--material {args.material}: {robot_path} has no [sizing] table (link sections) to "
                          f"make of another material")
    if structure is not None:
        structure = structure.with_payload(payload)
        if args.material:
            structure = structure.with_material(args.material)
    elif payload:
        robot = with_tool_payload(robot, payload)
    if task_file is not None:   # before the catalog: a task refused (unreachable, wrong size) costs no reading
        from ..workcell.task import load_task, task_motion

        task = load_task(task_file)
        cycles = [task_trajectory(task_motion(task, robot), task.name)]
    elif trajectories:
        cycles = [read_trajectory_csv(path, robot.n) for path in trajectories]
    else:
        cycles = case_trajectories(robot, load_workcell(args.workcell), move_time)
    catalog = load_catalogs(folders)
    rules = Rules(torque_safety=safety, accept_unknown=args.accept_unknown, drive=DriveRules(supply_voltage_V=supply))
    result = size_arm(structure, cycles, catalog, rules, robot=robot)
    if urdf:   # its masses as given: said among the assumptions
        result = as_imported(result, robot_path)
    print(report.summary(result), file=notes)
    if urdf or task_file is not None:  # the arm's own limits against what was sized
        model = robot if structure is None else structure.model(result.history[-1]["drive_kg"])
        arm = printable(f"the stock {Path(args.robot).stem}" if urdf else Path(args.robot).stem)
        check = task_limit_check(model, cycles).lines(arm + (f" carrying {payload:g} kg" if payload else ""), 7,
                                                      "task" if task_file else "duty cycle")
        print("\n".join(["", *check]), file=notes)
    outputs = [] if args.csv is None else [("--csv", args.csv, report.write_csv(result, io.StringIO()).getvalue())]
    if args.report is not None:  # drawn and rendered before anything is written
        shown = report_inputs(robot_path, [c.name for c in cycles], None if trajectories or task_file else
                              args.workcell, folders, catalog, structure.material.name if structure is not None
                              else None, payload, safety, [*trajectories, *([task_file] if task_file else [])])
        outputs.append(("--report", args.report,
                        report.report_html(result, figures(result) if figures is not None else [], shown)))
    if alternatives is not None:
        outputs.append(("--alternatives", alternatives, report.write_table_csv(
            alternatives_table(result), ("gear", "motor", "tightest_check"))))
    if write_drives is not None:
        from .drive_file import drive_file_text

        if result.feasible:
            outputs.append(("--write-drives", write_drives, drive_file_text(result, catalog)))
        else:
            print("--write-drives: not written: a joint has no feasible pair", file=notes)
    done = {"--csv": f"{len(result.selections)} rows", "--report": "the report", "--write-drives": "the drive file",
            "--alternatives": "the runner-ups"}
    for (option, _, _), where in zip(outputs, write_outputs(outputs), strict=True):
        print(f"wrote {done[option]} to {where}", file=notes)
    return 0 if result.feasible else EXIT_INFEASIBLE


def report_inputs(robot_path, cycle_names, workcell, catalog_path, catalog, material, payload_kg, safety,
                  trajectory_files=()):
    """What the report lists under "Inputs": the files, duty cycles, material, payload and safety factor,
    and the provenance (:func:`ledlib.sizing.provenance.provenance`: version, commit, a SHA-256 of every file read).

    Parameters
    ----------
    robot_path : str or pathlib.Path
        As given to ``--robot``.
    catalog_path : str, pathlib.Path or sequence of them
        As given to ``--catalog`` (each folder).
    cycle_names : sequence of str
        The duty cycles' names.
    workcell : str or None
        As given to ``--workcell``; None when the cycles come from ``--trajectory`` files.
    catalog : ledlib.sizing.catalog.Catalog or ledlib.sizing.records.CatalogRecords
    material : str or None
        The links' material; None when the robot file has no ``[sizing]`` table.
    payload_kg : float
        kg.
    safety : float
        The torque safety factor.
    trajectory_files : sequence of str
        The ``--trajectory`` files read.

    Returns
    -------
    dict of str to str

    Examples
    --------
    >>> from ledlib.sizing.catalog import load_catalog
    >>> report_inputs(DEFAULT_ROBOT, ["case 1", "case 2"], DEFAULT_WORKCELL, DEFAULT_CATALOG, load_catalog(),
    ...               "steel", 2.0, 1.5)["catalog"]
    'data/actuators (114 gears, 13 motors)'
    """
    from ..files import resolve
    from .provenance import provenance
    from .report import shown_path

    def shown(path):  # data/... from any working directory, as the files are found
        return shown_path(resolve(path))

    paths = [catalog_path] if isinstance(catalog_path, str | Path) else catalog_path
    return {"robot": shown(robot_path), "duty cycles": ", ".join(cycle_names),
            "workcell": shown(workcell) if workcell is not None else "-",
            "catalog": f"{', '.join(map(shown, paths))} ({len(catalog.gears)} gears, {len(catalog.motors)} motors)",
            "material": material if material is not None else "as in the robot file",
            "payload": f"{payload_kg:g} kg", "torque safety factor": f"{safety:g}"} | provenance(
        [robot_path, *trajectory_files, *([workcell] if workcell is not None else []), *catalog.files])


def size_command(values, file_lengths_m):
    """The ``python -m ledlib size`` line that writes the same CSV and report, or None if it has no options for them.

    Parameters
    ----------
    values : dict
        The sizing app's values: :func:`ledlib.ui.sizing_panels.sizing_response`'s arguments.
    file_lengths_m : sequence of float
        The robot file's link lengths, m: the command cannot change them.

    Returns
    -------
    str or None
        None when l2, l3 differ from the file's or the move time is not the time law's (factor 1).

    Examples
    --------
    >>> values = dict(robot_file="data/robots/paper_arm.toml", catalog="data/actuators", material="steel",
    ...               l2=0.40, l3=0.35, payload_kg=2.0, move_time_factor=1.0, safety=1.5)
    >>> size_command(values, (0.2, 0.40, 0.35, 0.1))  # doctest: +NORMALIZE_WHITESPACE
    'python -m ledlib size --robot data/robots/paper_arm.toml --catalog data/actuators --material steel --payload 2
     --safety 1.5 --csv selection.csv --report sizing-report.html'
    >>> size_command(dict(values, move_time_factor=1.2), (0.2, 0.40, 0.35, 0.1)) is None
    True
    """
    lengths = zip((values["l2"], values["l3"]), file_lengths_m[1:3], strict=True)
    if values["move_time_factor"] != 1 or not all(math.isclose(a, b, rel_tol=1e-5, abs_tol=1e-8) for a, b in lengths):
        return None
    return shlex.join(["python", "-m", "ledlib", "size", "--robot", values["robot_file"], "--catalog",
                       values["catalog"], "--material", values["material"], "--payload", f"{values['payload_kg']:g}",
                       "--safety", f"{values['safety']:g}", "--csv", "selection.csv", "--report",
                       "sizing-report.html"])
