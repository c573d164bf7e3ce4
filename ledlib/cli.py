"""The command line, ``python -m ledlib {bench,case} ...``: options, checks and exit statuses.

Each sub-command's ``--help`` is plain text. A bad argument or file ends with one line
``error: ...`` on standard error and exit status 2; Ctrl-C with one line and status 130.
"""

import argparse
import sys

from .errors import LedlibError

CASE_HELP = """\
Build one of the paper's section-5 cases on the workcell's route and print its summary:
duration, peak |T| of every joint, peak tool speed and acceleration against the workcell's
limits, and the minimum clearance to the obstacle (time, link, segment).

  1       case I: all joints, round the obstacle 7 -> P -> 9
  2       case II: joint 2 locked at point 7, straight 7 -> 9, released at 9
  direct  all joints straight 7 -> 9: link 2 strikes the obstacle

--csv writes one row per sample; the columns and their units are listed in the README
(section "Command line"): t_s, q1.., qd1.., qdd1.., T1.., D11.. (row-major), h1.., C1..,
clearance_m, joint2_locked.
"""

BENCH_HELP = """\
Time inverse dynamics of the paper's arm: microseconds per sample for ledlib's batched
Newton-Euler and Lagrange-Euler and its compiled closed form, beside pinocchio's rnea called
sample by sample in the same process, with every figure also given as a ratio to the first
row (compare ratios between machines, not seconds).
"""


def add_case_arguments(parser):
    """Options of ``python -m ledlib case``.

    >>> parser = argparse.ArgumentParser()
    >>> add_case_arguments(parser)
    >>> args = parser.parse_args(["2", "--csv", "out.csv"])
    >>> args.case, args.robot, args.workcell, args.csv
    ('2', 'data/robots/paper_arm.toml', 'data/workcell.toml', 'out.csv')
    """
    from .cases import DEFAULT_ROBOT, DEFAULT_WORKCELL
    from .workcell import CASES

    parser.add_argument("case", choices=CASES, help="1: 7-P-9 all joints; 2: joint 2 locked 7->9; "
                        "direct: all joints 7->9 (collides)")
    parser.add_argument("--robot", default=DEFAULT_ROBOT, metavar="FILE", help=f"robot TOML (default {DEFAULT_ROBOT})")
    parser.add_argument("--workcell", default=DEFAULT_WORKCELL, metavar="FILE",
                        help=f"workcell TOML (default {DEFAULT_WORKCELL})")
    parser.add_argument("--move-time", type=float, default=None, metavar="S",
                        help="duration of the case-specific part 7..9, s (default: from the time law); "
                        "a what-if: the summary flags any tool limit it breaks")
    parser.add_argument("--csv", default=None, metavar="PATH",
                        help="write one row per sample to this CSV file ('-' for standard output)")


def run_case(args):
    """Build the case, print its summary, write the CSV if asked; returns the exit status 0.

    Raises :class:`LedlibError` (or ``OSError``) for a bad file or argument; :func:`main`
    turns it into a one-line ``error: ...`` and exit status 2.

    >>> parser = argparse.ArgumentParser()
    >>> add_case_arguments(parser)
    >>> run_case(parser.parse_args(["direct"]))  # doctest: +ELLIPSIS
    direct 7->9 with all joints (collides): ...
    minimum clearance -37.2 mm (COLLISION) at t = 5.42 s, link 2, segment 7->9 (tool over point 8)
    0
    """
    from pathlib import Path

    from .cases import CSV_COLUMNS, build_case, summary, write_csv
    from .model.robot_file import load_robot
    from .workcell import load_workcell

    robot = load_robot(args.robot)
    workcell = load_workcell(args.workcell)
    if args.csv:
        target = Path(args.csv)
        if target.is_dir():
            raise LedlibError(f"--csv {args.csv}: is a directory, not a file path")
        if not target.parent.is_dir():
            raise LedlibError(f"--csv {args.csv}: folder {target.parent} does not exist")
    table = build_case(args.case, robot, workcell, move_time_s=args.move_time)
    print(summary(table))
    if args.csv:
        out = write_csv(table, args.csv)
        print(f"wrote {len(table.t)} rows x {len(CSV_COLUMNS)} columns to {out}")
    return 0


def add_bench_arguments(parser):
    """Options of ``python -m ledlib bench``."""
    parser.add_argument("--samples", type=int, default=100_000, help="samples per timed call (default 100000)")
    parser.add_argument("--repeat", type=int, default=3, help="best of this many calls (default 3)")


def run_bench(args):
    """Print the benchmark table; returns the exit status."""
    from .bench import benchmark

    if args.samples < 1 or args.repeat < 1:
        raise LedlibError(f"bench: --samples and --repeat must be >= 1, got {args.samples} and {args.repeat}")
    table = benchmark(args.samples, args.repeat)
    print(f"inverse dynamics of the paper arm, {args.samples} samples, best of {args.repeat}; "
          f"ratios to the first row")
    print(table.to_string(index=False, formatters={
        "us_per_sample": "{:.3f}".format, "ratio_to_reference": "{:.3f}".format, "max_rel_diff": "{:.1e}".format}))
    return 0


COMMANDS = {
    "bench": ("time inverse dynamics beside pinocchio", BENCH_HELP, add_bench_arguments, run_bench),
    "case": ("the paper's obstacle cases: summary and CSV", CASE_HELP, add_case_arguments, run_case),
}


def build_parser():
    """The argument parser of ``python -m ledlib``, plain-text help on every sub-command.

    >>> build_parser().parse_args(["bench", "--samples", "10"]).samples
    10
    """
    parser = argparse.ArgumentParser(
        prog="python -m ledlib", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="ledlib, the workbook's library, from the command line. "
                    "Run 'python -m ledlib COMMAND --help' for a command's options.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (summary, description, add_arguments, run) in COMMANDS.items():
        sub = commands.add_parser(name, help=summary, description=description,
                                  formatter_class=argparse.RawDescriptionHelpFormatter)
        add_arguments(sub)
        sub.set_defaults(run=run)
    return parser


def main(argv=None):
    """Parse the command line and run one sub-command; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        return args.run(args) or 0
    except (LedlibError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
