"""``python -m ledlib design``: the proven lightest arm of a design space, from the command line.

:func:`add_arguments` adds the options, :func:`run` does the work (:mod:`ledlib.cli` registers
both). Every argument and file is checked before the slow work; a bad one is a one-line
:class:`~ledlib.errors.LedlibError` (exit status 2); a space without a feasible design prints why
in one line and exits with status 3, as ``size`` does for a joint without a pair.
"""

import io
import math
import sys

from ..errors import LedlibError
from ..sizing.command import DEFAULT_CATALOG, DEFAULT_ROBOT, DEFAULT_WORKCELL, EXIT_INFEASIBLE, catalog_folders

DEFAULT_SPACE = "data/design/paper_arm_space.toml"

HELP = """\
Find the lightest arm of a design space and prove it: per link its material, section and
length, per joint its drive placement (at the joint, or on the base through a belt), the
drives chosen by the sizing (python -m ledlib size: every check, the mass loop) for the
paper's two cases, and the structural checks (stress, wall buckling, the tool's static
deflection against --max-deflection-mm, the lowest natural frequency against 3 x the control
bandwidth, reach). A branch and bound over the space with a rigorous lower bound proves the
optimum: it prints the design, every check's margin, the designs in the space, evaluated and
pruned, and the gap (0: proven).

The space is the robot file's [design] table, or --space FILE (default, when the robot file
has none: data/design/paper_arm_space.toml). --objective energy minimises the positive work
the drives deliver per cycle instead of the moving mass (links, carried drives, belts, frozen
bodies). --toml writes the design as a robot file that python -m ledlib size --robot reads back
to the same drives and margins; --csv one row per link and joint with moving_mass_kg; --front
the exact Pareto front of moving mass against the tool's deflection (within the limit), one row
per front point: each link's and joint's choices, moving_mass_kg, tool_deflection_m.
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
    parser.add_argument("--toml", default=None, metavar="PATH", help="write the design as a robot TOML file")
    parser.add_argument("--csv", default=None, metavar="PATH", help="write one row per link and joint ('-': stdout)")
    parser.add_argument("--front", default=None, metavar="PATH",
                        help="write the exact Pareto front of moving mass against the tool's deflection as CSV")


def _number(option, value, low, high):
    if value is None:
        return None
    if not (isinstance(value, float | int) and math.isfinite(value) and low < value <= high):
        raise LedlibError(f"{option} {value}: must be a number above {low:g} and at most {high:g}")
    return float(value)


def run(args):
    """Search, print the optimum with every margin, write the outputs; returns the exit status (0, or 3).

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

    deflection = _number("--max-deflection-mm", args.max_deflection_mm, 0.0, 1000.0)
    bandwidth = _number("--bandwidth-rad-s", args.bandwidth_rad_s, 0.0, 1e5)
    check_input_file("--robot", args.robot, "TOML")
    check_input_file("--workcell", args.workcell, "TOML")
    folders = catalog_folders(args)
    for folder in folders:
        _check_folder("--catalog", folder)
    doc, robot_path = read_toml(args.robot)
    space_file = args.space or (None if "design" in doc else DEFAULT_SPACE)
    if space_file is not None:
        check_input_file("--space", space_file, "TOML")
    read = [f for folder in folders for f in (folder, *_subfolders(folder))]
    inputs = [("--robot", args.robot), ("--workcell", args.workcell), ("--space", space_file or args.robot)] + [
        ("--catalog", f, "*.csv") for f in read]
    check_output_targets([("--toml", args.toml), ("--csv", args.csv), ("--front", args.front)], inputs)
    from ..sizing.catalogs import load_catalogs
    from ..sizing.checks import Rules, pair_table
    from ..sizing.drive_limits import DriveRules
    from ..sizing.structure_file import structure_from_dict
    from ..workcell import load_workcell
    from .problem import MAX_DEFLECTION_M, design_problem
    from .solve import describe, solve
    from .space import load_space, space_from_dict

    structure = structure_from_dict(doc, str(robot_path))
    if structure is None:
        raise LedlibError(f"--robot {args.robot}: no [sizing] table (link sections and drive seats) to design from")
    space = load_space(space_file, structure) if space_file else space_from_dict(doc["design"], structure,
                                                                                 str(robot_path))
    rules = Rules(drive=DriveRules(**({} if bandwidth is None else {"bandwidth_rad_s": bandwidth})))
    catalog = load_catalogs(folders)
    problem = design_problem(structure, space, pair_table(catalog, rules), rules, load_workcell(args.workcell),
                             objective=args.objective,
                             max_deflection_m=MAX_DEFLECTION_M if deflection is None else deflection / 1000)
    notes = sys.stderr if "-" in (args.csv, args.front) else sys.stdout
    found = solve(problem)
    if found.design is None:
        print(f"no feasible design in {space.source}: every one of its {space.count():,} designs fails a check "
              f"(searched {found.boxes:,} boxes)", file=notes)
        return EXIT_INFEASIBLE
    text, toml, rows = describe(problem, found, catalog, robot_path)
    print(text, file=notes)
    outputs = [(o, p, v) for o, p, v in (("--toml", args.toml, toml), ("--csv", args.csv, rows)) if p is not None]
    outputs += front_output(problem, args.front, notes)
    for (option, _, _), where in zip(outputs, write_outputs(outputs), strict=True):
        what = {"--toml": "the design", "--csv": "its rows", "--front": "the mass-deflection front"}[option]
        print(f"wrote {what} to {where}", file=notes)
    return 0


def front_output(problem, path, notes):
    """``[("--front", path, csv)]``: the exact mass-deflection front of ``problem`` (:mod:`.fronts`), its size
    printed to ``notes``; ``[]`` without a path."""
    if path is None:
        return []
    from .fronts import deflection_front, front_csv, front_rows

    front = deflection_front(problem)
    print(f"mass-deflection front: {len(front.designs)} designs, {'proven' if front.proven else 'not proven'} "
          f"({front.evaluated:,} evaluated, {front.boxes:,} boxes)", file=notes)
    return [("--front", path, front_csv(front_rows(problem, front)))]


def csv_text(rows):
    """CSV text of the rows (dicts with :data:`ledlib.design.result.CSV_COLUMNS`), formula-like cells quoted.

    >>> csv_text([{"row": "link", "gear": "=1"}]).splitlines()[1]
    "link,,,,,,,'=1,,,,,"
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
