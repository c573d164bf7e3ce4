"""``python -m ledlib design``: the proven lightest arm of a design space, from the command line.

:func:`add_arguments` adds the options, :func:`run` does the work (:mod:`ledlib.cli` registers
both). Every argument and file is checked before the slow work; a bad one is a one-line
:class:`~ledlib.errors.LedlibError` (exit status 2); a space without a feasible design prints why
in one line and exits with status 3, as ``size`` does for a joint without a pair.
"""

import argparse
import io
import sys

from ..errors import LedlibError
from ..sizing.command import (
    DEFAULT_CATALOG,
    DEFAULT_ROBOT,
    DEFAULT_WORKCELL,
    EXIT_INFEASIBLE,
    catalog_folders,
    option_number,
)
from ..streams import is_standard_output
from ..validate import whole_number

DEFAULT_SPACE = "data/design/paper_arm_space.toml"
#: Boxes a search bounds at most by default (``--max-boxes``): a search that has not proven its result by
#: then stops and says its gap.
MAX_BOXES = 20_000

HELP = """\
Find the lightest arm of a design space and prove it: per link its material, section and
length, per joint its drive placement (at the joint, or on the base through a belt) and its
drive, for the paper's two cases: the catalog pairs that make the design lightest, each the
sizing's choice (python -m ledlib size: every check, the mass loop) among the gears at least
as stiff as its joint's level (a stiffer gear can keep a lighter arm within the deflection or
frequency limit; for --objective energy, any drive set of the catalog), and the structural checks
(stress, wall buckling, the tool's static deflection against --max-deflection-mm, the lowest
natural frequency against 3 x the control bandwidth, reach). A branch and bound over the
space with a rigorous lower bound proves the optimum: it prints the design, every check's
margin, the designs in the space, evaluated and pruned, and the gap (proven: at most 1e-9 of
the objective, the ties of a flat objective).

The space is the robot file's [design] table, or --space FILE (default, when the robot file has
none: data/design/paper_arm_space.toml). --objective energy minimises the positive work the
drives deliver per cycle instead of the moving mass (links, carried drives, belts, frozen
bodies): proven over every drive set where no heavier carried drive lowers the work (convexity;
else the gap says by how much the design found may miss). --toml writes the design as a robot
file that python -m ledlib size --robot reads back to the same drives and margins; --csv one row
per link and joint with moving_mass_kg; --front the exact Pareto front of moving mass against
the tool's deflection (within the limit) over every drive set (a stiffer, heavier gear is a
point of its own), one row per front point: each link's and joint's choices, moving_mass_kg,
tool_deflection_m, each joint's gear stiffness; --report one self-contained HTML file (with the
front when --front is given): every check and margin of the optimum, the search's counts, the
sizing's tables of the re-sized design and the design drawn to scale.

--trajectory CSV (repeatable; columns as python -m ledlib size takes them) designs against
your own joint-space cycles instead of the paper's cases: they hold for every length. --task
FILE.toml does too: a joint-space task as it is, a Cartesian one solved by the IK on every
length combination of the space (one the IK cannot reach is infeasible). With either, the
reach check is the cycles' own (the workcell's points are the paper's cases').

--workers N bounds the search's batches on a local Dask cluster of N worker processes,
--scheduler ADDRESS (tcp://host:port) on a running one; the dashboard's link is printed.
The design, its objective and the counts are those of the run in this process. A progress
bar shows on a terminal.
"""


def add_arguments(parser):
    """The options of ``python -m ledlib design``.

    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> args = parser.parse_args(["--objective", "energy", "--max-deflection-mm", "2"])
    >>> args.objective, args.max_deflection_mm, args.space, args.bandwidth_rad_s
    ('energy', 2.0, None, None)
    """
    parser.add_argument("--robot", default=DEFAULT_ROBOT, metavar="FILE", help=f"robot TOML (default {DEFAULT_ROBOT})")
    parser.add_argument("--space", default=None, metavar="FILE",
                        help=f"design space TOML with a [design] table (default: the robot file's, else "
                        f"{DEFAULT_SPACE})")
    parser.add_argument("--workcell", default=DEFAULT_WORKCELL, metavar="FILE",
                        help=f"workcell TOML for the paper's cases (default {DEFAULT_WORKCELL})")
    parser.add_argument("--catalog", action="append", default=None, metavar="DIR",
                        help=f"folder of catalog CSV files (repeat for several; default {DEFAULT_CATALOG})")
    parser.add_argument("--objective", choices=("mass", "energy"), default="mass",
                        help="minimise the moving mass (default) or the drives' energy per cycle")
    parser.add_argument("--max-deflection-mm", type=float, default=None, metavar="X",
                        help="the tool's static deflection allowed, mm (default 3)")
    parser.add_argument("--bandwidth-rad-s", type=float, default=None, metavar="W",
                        help="the control bandwidth, rad/s: joints and arm must ring above 3 W (default 20)")
    parser.add_argument("--task", default=None, metavar="FILE.toml",
                        help="a task file (data/tasks/*.toml) as the duty cycle, instead of the paper's cases")
    parser.add_argument("--trajectory", action="append", default=None, metavar="CSV",
                        help="a joint-space duty cycle t_s, q1..qn (repeat for several), instead of the paper's cases")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="bound the search on a local Dask cluster of N worker processes")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="bound the search on the running Dask cluster at ADDRESS (tcp://host:port)")
    parser.add_argument("--max-boxes", type=float, default=MAX_BOXES, metavar="N",
                        help=f"stop a search after bounding N boxes and say its gap (default {MAX_BOXES:,}: the paper "
                        f"arm's mass optimum needs about 2,100, a few seconds; one box takes about 7 ms)")
    parser.add_argument("--toml", default=None, metavar="PATH", help="write the design as a robot TOML file")
    parser.add_argument("--csv", default=None, metavar="PATH", help="write one row per link and joint ('-': stdout)")
    parser.add_argument("--report", default=None, metavar="PATH.html", help="write a self-contained HTML report")
    parser.add_argument("--front", default=None, metavar="PATH",
                        help="write the exact Pareto front of moving mass against the tool's deflection as CSV")


def _duty_cycles(args, structure):
    """``duty_cycles(robot)`` of ``--task`` / ``--trajectory`` for :func:`~ledlib.design.problem.design_problem`,
    or None (the paper's cases): the files read here, once; joint-space cycles built once (their errors
    raised here), a Cartesian task solved by the IK on each geometry's arm."""
    if args.task is not None:
        from ..sizing.task_sizing import task_trajectory
        from ..workcell.task import load_task, task_motion

        task = load_task(args.task)
        if task.space == "cartesian":
            return lambda robot: [task_trajectory(task_motion(task, robot), task.name)]
        cycles = [task_trajectory(task_motion(task, structure.robot), task.name)]
    elif args.trajectory:
        from ..sizing.trajectory import read_trajectory_csv

        cycles = [read_trajectory_csv(path, structure.n) for path in args.trajectory]
    else:
        return None
    return lambda robot: cycles


def run(args, figures=None):
    """Search, print the optimum with every margin, write the outputs; returns the exit status (0, or 3).

    ``figures(drawing, front) -> [(caption, Figure)]`` draws the report's figures
    (:func:`ledlib.ui.design_figures.design_figures`; ``python -m ledlib design`` passes it).

    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> run(parser.parse_args(["--max-deflection-mm", "nan"]))
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --max-deflection-mm nan: must be a number above 0 and at most 1000
    """
    from ..files import check_input_file, read_toml
    from ..outputs import check_output_targets, write_outputs
    from ..sizing.command import _check_folder, _subfolders
    from ..sizing.task_sizing import check_task_options

    deflection = option_number("--max-deflection-mm", args.max_deflection_mm, 0.0, 1000.0, above=True)
    bandwidth = option_number("--bandwidth-rad-s", args.bandwidth_rad_s, 0.0, 1e5, above=True)
    max_boxes = whole_number(args.max_boxes, "--max-boxes", 1, 10**9)
    check_task_options(argparse.Namespace(**vars(args), move_time=None, material=None), False)
    check_input_file("--robot", args.robot, "TOML")
    check_input_file("--workcell", args.workcell, "TOML")
    for path in args.trajectory or []:
        check_input_file("--trajectory", path, "CSV")
    if args.task is not None:
        check_input_file("--task", args.task, "TOML")
    folders = catalog_folders(args)
    for folder in folders:
        _check_folder("--catalog", folder)
    doc, robot_path = read_toml(args.robot)
    space_file = args.space or (None if "design" in doc else DEFAULT_SPACE)
    if space_file is not None:
        check_input_file("--space", space_file, "TOML")
    read = [f for folder in folders for f in (folder, *_subfolders(folder))]
    cycle_files = [("--trajectory", t) for t in args.trajectory or []] + [("--task", t) for t in [args.task] if t]
    inputs = [("--robot", args.robot), ("--workcell", args.workcell), ("--space", space_file or args.robot)] + [
        ("--catalog", f, "*.csv") for f in read] + cycle_files
    check_output_targets([("--toml", args.toml), ("--csv", args.csv), ("--report", args.report),
                          ("--front", args.front)], inputs)
    from ..sizing.catalogs import load_catalogs
    from ..sizing.checks import Rules, pair_table
    from ..sizing.drive_limits import DriveRules
    from ..sizing.structure_file import structure_from_dict
    from ..workcell import load_workcell
    from .cluster import design_executor, search_progress
    from .problem import MAX_DEFLECTION_M, design_problem
    from .solve import describe, resize, solve
    from .space import load_space, space_from_dict

    structure = structure_from_dict(doc, str(robot_path))
    if structure is None:
        raise LedlibError(f"--robot {args.robot}: no [sizing] table (link sections and drive seats) to design from")
    space = load_space(space_file, structure) if space_file else space_from_dict(doc["design"], structure,
                                                                                 str(robot_path))
    rules = Rules(drive=DriveRules(**({} if bandwidth is None else {"bandwidth_rad_s": bandwidth})))
    to_stdout = any(map(is_standard_output, (args.csv, args.toml, args.report, args.front)))
    notes = sys.stderr if to_stdout else sys.stdout  # standard output: the output alone
    duty_cycles = _duty_cycles(args, structure)   # the files read (and refused) before the cluster and catalog
    with design_executor(args.workers, args.scheduler) as (executor, dashboard):  # bad values refused before the work
        if dashboard:
            print(f"Dask dashboard: {dashboard}", file=notes)
        catalog = load_catalogs(folders)
        problem = design_problem(structure, space, pair_table(catalog, rules), rules, load_workcell(args.workcell),
                                 objective=args.objective, duty_cycles=duty_cycles,
                                 max_deflection_m=MAX_DEFLECTION_M if deflection is None else deflection / 1000)
        if duty_cycles is not None and all(g.why for g in problem.geometry.values()):
            raise LedlibError(f"--{'task' if args.task else 'trajectory'}: on no length of the space: "
                              f"{next(iter(problem.geometry.values())).why}")
        with search_progress(space.count()) as progress:
            found = solve(problem, executor, max_boxes=max_boxes, progress=progress)
    if found.design is None:
        print(f"no feasible design in {space.source}: every one of its {space.count():,} designs fails a check "
              f"(searched {found.boxes:,} boxes)" if found.proven else f"no feasible design found in {space.source} "
              f"within --max-boxes {max_boxes:,} (not proven infeasible: a larger --max-boxes searches on)", file=notes)
        return EXIT_INFEASIBLE
    resized = resize(problem, found, catalog)
    text, toml, rows = describe(problem, found, catalog, robot_path, resized)
    print(text, file=notes)
    outputs = [(o, p, v) for o, p, v in (("--toml", args.toml, toml), ("--csv", args.csv, rows)) if p is not None]
    front = front_points(problem, args.front, notes, max_boxes)
    outputs += [] if front is None else [("--front", args.front, front[1])]
    if args.report is not None:
        from .report import design_report

        shown = _report_inputs(args, problem, robot_path, catalog, space_file)
        outputs.append(("--report", args.report, design_report(problem, found, catalog, shown, figures,
                                                                     front=None if front is None else front[0],
                                                                     resized=resized)))
    done = {"--toml": "the design", "--csv": "its rows", "--report": "the report",
            "--front": "the mass-deflection front"}
    for (option, _, _), where in zip(outputs, write_outputs(outputs), strict=True):
        print(f"wrote {done[option]} to {where}", file=notes)
    return 0


def _report_inputs(args, problem, robot_path, catalog, space_file):
    """The report's "Inputs": the space, objective, and :func:`ledlib.sizing.command.report_inputs`' list."""
    from ..sizing.command import report_inputs

    names = dict.fromkeys(c.name for g in problem.geometry.values() for c in g.trajectories)
    files = [*(args.trajectory or []), *([args.task] if args.task else [])]
    return {"design space": str(problem.space.source), "objective": args.objective} | report_inputs(
        robot_path, list(names), None if files else args.workcell, catalog_folders(args), catalog,
        "per link (the design's)", problem.structure.payload_kg, problem.rules.torque_safety,
        [*files, *([space_file] if space_file else [])])


def front_points(problem, path, notes, max_boxes=MAX_BOXES):
    """``(rows, csv)``: the exact mass-deflection front of ``problem`` (:mod:`.fronts`), one dict per point and
    as CSV, its size printed to ``notes``; None without a path."""
    if path is None:
        return None
    from .fronts import deflection_front, front_csv, front_rows

    front = deflection_front(problem, max_boxes=max_boxes)
    print(f"mass-deflection front: {len(front.designs)} points, " + ("proven" if front.proven else
          f"NOT proven: stopped at --max-boxes {max_boxes:,}, points may be missing or dominated") +
          f" ({front.evaluated:,} evaluated, {front.boxes:,} boxes)", file=notes)
    rows = front_rows(problem, front)
    return rows, front_csv(rows)


def csv_text(rows):
    """CSV text of the rows (dicts with :data:`ledlib.design.result.CSV_COLUMNS`), formula-like cells quoted.

    >>> csv_text([{"row": "link", "gear": "=1"}]).splitlines()[1]
    "link,,,,,,,'=1,,,,,,"
    """
    import csv

    from .result import CSV_COLUMNS

    out = io.StringIO()
    writer = csv.DictWriter(out, CSV_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: ("'" + v if isinstance(v, str) and v[:1] in ("=", "+", "-", "@", "\t", "\r") else v)
                         for k, v in row.items()})
    return out.getvalue()
