"""The command line, ``python -m ledlib {bench,case} ...``: options, checks and exit statuses.

Each sub-command's ``--help`` is plain text. Every argument and file is checked before the slow
work. A bad one ends with one line ``error: ...`` on standard error and exit status 2; Ctrl-C
with one line and status 130; SIGTERM or SIGHUP with one line and status 128 + the signal number,
after the cleanup ran (no temp file is left and an old output stays as it was).
"""

import argparse
import contextlib
import io
import os
import signal
import sys
import threading

from .control.command import HELP as CONTROL_HELP
from .course.command import HELP as COURSE_HELP
from .design import command as design_command
from .errors import LedlibError
from .model.command import HELP as ROBOT_HELP
from .sizing.command import HELP as SIZE_HELP
from .streams import is_standard_output
from .ui.design_figures import run_command as run_design

#: The exit statuses, as every ``--help`` lists them.
EXIT_HELP = """\
exit status:
  0        done
  2        a bad argument or file (one line "error: ..." on standard error)
  3        size: some joint has no feasible pair (the outputs are written; the CSV's
           infeasible_reason says why); design: no design of the space is feasible
  130      interrupted by Ctrl-C
  128+N    stopped by signal N: 143 SIGTERM, 129 SIGHUP, 141 SIGPIPE (standard output closed)
"""

CASE_HELP = """\
Build one of the paper's section-5 cases on the workcell's route and print its summary:
duration, peak |T| of every joint, peak tool speed and acceleration against the workcell's
limits, and the minimum clearance to the obstacle (time, link, segment).

  1       case I: all joints, round the obstacle 7 -> P -> 9
  2       case II: joint 2 locked at point 7, straight 7 -> 9, released at 9
  direct  all joints straight 7 -> 9: link 2 strikes the obstacle

--csv writes one row per sample; the columns and their units are listed in the README
(section "Command line"): t_s, q1.., qd1.., qdd1.., T1.., D11.. (row-major), h1.., C1..,
clearance_m, joint2_locked. A file is replaced atomically (an error or an interrupt leaves an
old file as it was), a symbolic link is followed, a device or FIFO is written straight
through, and '-' writes the CSV to standard output (the summary then goes to standard error).
"""

BENCH_HELP = """\
Time inverse dynamics of the paper's arm: microseconds per sample for ledlib's batched
Newton-Euler and Lagrange-Euler and its compiled closed form, beside pinocchio's rnea called
sample by sample in the same process, with every figure also given as a ratio to the first
row (compare ratios between machines, not seconds). A --samples count whose arrays would not
fit in the available memory is refused before anything runs. For the paper's arm the other
layers follow: an imported URDF beside pinocchio, the sizing, the lightest-arm search beside
NSGA-II at as many evaluations, and the closed-loop simulation.
"""

def _load(option, loader, value):
    """``loader(value)`` with an unreadable file turned into a one-line error naming ``option``."""
    from .files import check_input_file

    check_input_file(option, value)
    try:
        return loader(value)
    except OSError as err:
        raise LedlibError(f"{option} {value}: {err.strerror or err}") from None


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
                        help="duration of the case-specific part 7..9, s (default: from the time law); a "
                        "what-if: the summary flags any tool limit it breaks, and a move too fast to sample at "
                        "the workcell's rate is refused, naming the shortest one that can be")
    parser.add_argument("--csv", default=None, metavar="PATH",
                        help="write one row per sample to this CSV file ('-' for standard output)")


def run_case(args):
    """Build the case, print its summary, write the CSV if asked; returns the exit status 0.

    Every argument and file is checked first (:func:`ledlib.outputs.check_output_targets`), then the case is
    built. With ``--csv -`` the CSV goes to standard output and the summary to standard error.

    Raises :class:`LedlibError` for a bad file or argument; :func:`main` turns it into a
    one-line ``error: ...`` and exit status 2.

    >>> parser = argparse.ArgumentParser()
    >>> add_case_arguments(parser)
    >>> run_case(parser.parse_args(["direct"]))  # doctest: +ELLIPSIS
    direct 7->9 with all joints (collides): ...
    minimum clearance -37.2 mm (COLLISION) at t = 5.42 s, link 2, segment 7->9 (tool over point 8)
    0
    """
    from .cases import build_case, csv_columns, summary, write_csv
    from .model.robot_file import load_robot
    from .outputs import check_output_targets, write_outputs
    from .workcell import load_workcell

    check_output_targets([("--csv", args.csv)], [("--robot", args.robot), ("--workcell", args.workcell)])
    robot = _load("--robot", load_robot, args.robot)
    workcell = _load("--workcell", load_workcell, args.workcell)
    table = build_case(args.case, robot, workcell, move_time_s=args.move_time)
    notes = sys.stderr if is_standard_output(args.csv) else sys.stdout  # with --csv -: the CSV alone
    print(summary(table), file=notes)
    if args.csv is not None:
        (out,) = write_outputs([("--csv", args.csv, write_csv(table, io.StringIO()).getvalue())])
        columns = csv_columns(table.n, table.held_joints)
        print(f"wrote {len(table.t)} rows x {len(columns)} columns to {out}", file=notes)
    return 0


def add_bench_arguments(parser):
    """Options of ``python -m ledlib bench``.

    >>> parser = argparse.ArgumentParser()
    >>> add_bench_arguments(parser)
    >>> parser.parse_args(["--samples", "500"]).samples, parser.parse_args([]).repeat
    (500, 3)
    """
    parser.add_argument("--samples", type=int, default=100_000, metavar="N",
                        help="samples per timed call, a positive whole number (default 100000); refused "
                        "if its arrays would not fit in the available memory")
    parser.add_argument("--repeat", type=int, default=3, metavar="N",
                        help="best of this many calls, a positive whole number (default 3)")
    parser.add_argument("--robot", metavar="FILE", help="time this robot TOML or URDF instead of the paper's arm "
                        "(the URDF, sizing, design and control rows are the paper's and are left out)")
    parser.add_argument("--base", metavar="LINK", help="a URDF's link the chain starts at (default: the root)")
    parser.add_argument("--tip", metavar="LINK", help="a URDF's link the chain ends at (default: the only leaf)")


def run_bench(args):
    """Print the benchmark table; returns the exit status 0.

    The counts and the memory they need are checked before anything is timed
    (:func:`ledlib.bench.check_benchmark_size`).

    >>> parser = argparse.ArgumentParser()
    >>> add_bench_arguments(parser)
    >>> run_bench(parser.parse_args(["--samples", "0"]))
    Traceback (most recent call last):
    ledlib.errors.LedlibError: bench: --samples must be a positive whole number, got 0
    """
    from .bench import benchmark, check_benchmark_size
    from .files import check_input_file

    for option, value in (("--samples", args.samples), ("--repeat", args.repeat)):
        if value < 1:
            raise LedlibError(f"bench: {option} must be a positive whole number, got {value}")
    robot = None
    if args.robot is not None:
        from .model.robot_file import load_robot

        kind = "URDF" if args.robot.lower().endswith(".urdf") else "TOML"
        check_input_file("--robot", args.robot, kind)
        robot = load_robot(args.robot, **{key: getattr(args, key) for key in ("base", "tip")
                                          if getattr(args, key) is not None})
    elif args.base is not None or args.tip is not None:
        raise LedlibError("bench: --base and --tip are for a --robot URDF file")
    check_benchmark_size(args.samples, args.repeat, 4 if robot is None else robot.n)
    table = benchmark(args.samples, args.repeat, robot=robot)
    print(f"inverse dynamics of {'the paper arm' if robot is None else args.robot}, {args.samples} samples, "
          f"best of {args.repeat}; ratios to the first row")
    print(table.to_string(index=False, formatters={
        "us_per_sample": "{:.3f}".format, "ratio_to_reference": "{:.3f}".format, "max_rel_diff": "{:.1e}".format}))
    if robot is not None:
        return 0
    from .bench import print_workbook_benchmarks

    print_workbook_benchmarks(args.samples, args.repeat)
    return 0


def add_control_arguments(parser):
    """Options of ``python -m ledlib control`` (:func:`ledlib.control.command.add_arguments`)."""
    from .control.command import add_arguments

    add_arguments(parser)


def run_control(args):
    """``python -m ledlib control`` (:func:`ledlib.control.command.run`)."""
    from .control.command import run

    return run(args)


def add_robot_arguments(parser):
    """Options of ``python -m ledlib robot`` (:func:`ledlib.model.command.add_arguments`)."""
    from .model.command import add_arguments

    add_arguments(parser)


def run_robot(args):
    """``python -m ledlib robot`` (:func:`ledlib.model.command.run`)."""
    from .model.command import run

    return run(args)


def add_size_arguments(parser):
    """Options of ``python -m ledlib size`` (:func:`ledlib.sizing.command.add_arguments`)."""
    from .sizing.command import add_arguments

    add_arguments(parser)


def run_size(args):
    """``python -m ledlib size``; the report's figures come from :mod:`ledlib.ui` (drawing sits above sizing)."""
    from .sizing.command import run

    def figures(result):  # only drawn for --report
        from .ui.sizing_figures import report_figures
        return report_figures(result)

    return run(args, figures=figures)


def add_course_arguments(parser):
    """Options of ``python -m ledlib course`` (:func:`ledlib.course.command.add_arguments`)."""
    from .course.command import add_arguments

    add_arguments(parser)


def run_course(args):
    """``python -m ledlib course`` (:func:`ledlib.course.command.run`)."""
    from .course.command import run

    return run(args)


COMMANDS = {
    "bench": ("time inverse dynamics beside pinocchio", BENCH_HELP, add_bench_arguments, run_bench),
    "case": ("the paper's obstacle cases: summary and CSV", CASE_HELP, add_case_arguments, run_case),
    "control": ("the arm under control: one case, one strategy; tracking error and torques", CONTROL_HELP,
                add_control_arguments, run_control),
    "course": ("exercises: student copies of the notebooks, and grading them", COURSE_HELP, add_course_arguments,
               run_course),
    "design": ("the proven lightest arm of a design space, its drives sized", design_command.HELP,
               design_command.add_arguments, run_design),
    "robot": ("a robot TOML or URDF: its chain, DH table and link bodies; --toml writes it", ROBOT_HELP,
              add_robot_arguments, run_robot),
    "size": ("actuator sizing: requirements, motor + gear per joint, margins, report", SIZE_HELP,
             add_size_arguments, run_size),
}


def build_parser():
    """The argument parser of ``python -m ledlib``, plain-text help on every sub-command.

    >>> build_parser().parse_args(["bench", "--samples", "10"]).samples
    10
    """
    parser = argparse.ArgumentParser(
        prog="python -m ledlib", formatter_class=argparse.RawDescriptionHelpFormatter, epilog=EXIT_HELP,
        description="ledlib, the workbook's library, from the command line. "
                    "Run 'python -m ledlib COMMAND --help' for a command's options.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (summary, description, add_arguments, run) in COMMANDS.items():
        sub = commands.add_parser(name, help=summary, description=description, epilog=EXIT_HELP,
                                  formatter_class=argparse.RawDescriptionHelpFormatter)
        add_arguments(sub)
        sub.set_defaults(run=run)
    return parser


class Interrupted(BaseException):
    """A SIGTERM or SIGHUP arrived: raised by the handler :func:`signals_raise` installs.

    A ``BaseException`` like ``KeyboardInterrupt``, so ``except Exception`` does not catch it
    and every cleanup on the way (a temp file's removal) runs.

    >>> Interrupted(signal.SIGTERM).name
    'SIGTERM'
    """

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = int(signum)
        self.name = signal.Signals(signum).name


#: The signals :func:`main` turns into :class:`Interrupted` (where the platform has them).
CAUGHT_SIGNALS = tuple(getattr(signal, name) for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name))


def _raise_interrupted(signum, frame):
    for number in CAUGHT_SIGNALS:  # a second signal must not cut the cleanup short
        signal.signal(number, signal.SIG_IGN)
    raise Interrupted(signum)


@contextlib.contextmanager
def signals_raise():
    """Within the block, SIGTERM and SIGHUP raise :class:`Interrupted`; the old handlers return after.

    Outside the main thread (where Python cannot set handlers) it does nothing. Once one such
    signal arrived, further ones are ignored until the block ends, so the cleanup finishes.

    >>> with signals_raise():
    ...     signal.getsignal(signal.SIGTERM) is _raise_interrupted
    True
    >>> signal.getsignal(signal.SIGTERM) is _raise_interrupted
    False
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {number: signal.signal(number, _raise_interrupted) for number in CAUGHT_SIGNALS}
    try:
        yield
    finally:
        for number, handler in old.items():
            signal.signal(number, signal.SIG_DFL if handler is None else handler)


def _one_line(err):
    """The message of ``err`` on one line; an ``OSError`` as ``file: reason``."""
    if isinstance(err, OSError) and err.strerror:
        text = f"{err.filename}: {err.strerror}" if err.filename else err.strerror
    else:
        text = str(err) or type(err).__name__
    return " ".join(text.split())


def _quiet_stdout():
    """After a broken pipe: point standard output at /dev/null so the exit flush cannot fail again."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)


def main(argv=None):
    """Parse the command line and run one sub-command; returns the exit status.

    0 done; 2 a bad argument or file, with one line ``error: ...`` on standard error (argparse
    exits with 2 itself for an unknown option or a malformed number); 3 a ``size`` in which some
    joint has no feasible pair (its outputs written all the same); 130 Ctrl-C; 128 + N for
    signal N (SIGTERM, SIGHUP, and SIGPIPE when standard output is closed early), each with one
    line and never a traceback. SIGTERM and SIGHUP handlers are installed only while it runs.

    >>> main(["case", "1", "--move-time", "nan"])
    2
    """
    with signals_raise():
        try:
            args = build_parser().parse_args(argv)
            return args.run(args) or 0
        except BrokenPipeError:  # e.g. `... --csv - | head`: the reader is gone, nothing to say
            _quiet_stdout()
            return 128 + signal.SIGPIPE if hasattr(signal, "SIGPIPE") else 2
        except (LedlibError, OSError) as err:
            print(f"error: {_one_line(err)}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print("error: interrupted", file=sys.stderr)
            return 130
        except Interrupted as stop:
            print(f"error: interrupted by {stop.name}", file=sys.stderr)
            return 128 + stop.signum
