"""``python -m ledlib course {student,grade}``: student copies of the notebooks, and grading them.

:func:`add_arguments` adds the options and :func:`run` does the work; :mod:`ledlib.cli`
registers both. Arguments and files are checked before the slow work; a bad one is a one-line
:class:`~ledlib.errors.LedlibError`. Nothing heavy is imported until :func:`run`.
"""

import io
import math
import sys

from ..errors import LedlibError
from ..streams import is_standard_output

DEFAULT_OUT = "student-notebooks"

HELP = """\
The course's exercises (answer cells checked against ledlib's own results).

  student [--out DIR]    write a student copy of every notebook into DIR (default
                         student-notebooks; never notebooks/ or data/): answer cells blank,
                         solution cells removed; each file replaced atomically
  grade NOTEBOOK...      run each filled-in copy in a fresh Jupyter kernel (time limit
                         --timeout per notebook), check every answer cell, print one line per
                         exercise and, with --csv PATH, write the columns notebook, exercise,
                         passed, message ('-' for standard output)
"""


def add_arguments(parser):
    """The options of ``python -m ledlib course``.

    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> args = parser.parse_args(["grade", "a.ipynb", "b.ipynb", "--csv", "g.csv"])
    >>> args.action, args.notebooks, args.csv, args.timeout
    ('grade', ['a.ipynb', 'b.ipynb'], 'g.csv', 300.0)
    >>> parser.parse_args(["student"]).out
    'student-notebooks'
    """
    actions = parser.add_subparsers(dest="action", required=True, metavar="ACTION", help="student or grade")
    student = actions.add_parser("student", help="write student copies of the notebooks")
    student.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help=f"folder to write (default {DEFAULT_OUT})")
    grade = actions.add_parser("grade", help="grade filled-in student copies")
    grade.add_argument("notebooks", nargs="+", metavar="NOTEBOOK", help="filled-in student copies (.ipynb)")
    grade.add_argument("--csv", default=None, metavar="PATH",
                       help="write the grades to this CSV ('-': standard output)")
    grade.add_argument("--timeout", type=float, default=300.0, metavar="S",
                       help="time limit per notebook, s (default 300)")


def run(args):
    """Write the student copies or grade notebooks; returns the exit status 0."""
    from ..files import check_input_file
    from ..outputs import check_output_targets, write_outputs

    if args.action == "student":
        from .notebooks import write_student_copies

        written = write_student_copies(args.out)
        print(f"wrote {len(written)} student notebooks to {args.out} (answer cells blank, solution cells removed)")
        return 0
    from .grade import grade_notebook, write_grades

    if not (math.isfinite(args.timeout) and args.timeout > 0):
        raise LedlibError(f"course grade: --timeout must be a positive number of seconds, got {args.timeout}")
    for path in args.notebooks:
        check_input_file("NOTEBOOK", path, kind="notebook")
    if args.csv is not None:
        check_output_targets([("--csv", args.csv)], [("NOTEBOOK", path) for path in args.notebooks])
    rows = [row for path in args.notebooks for row in grade_notebook(path, args.timeout)]
    notes = sys.stderr if is_standard_output(args.csv) else sys.stdout
    for notebook, key, passed, message in rows:
        print(f"{notebook}  {key:<13} {'pass' if passed else 'FAIL'}  {message}", file=notes)
    print(f"{sum(r[2] for r in rows)} of {len(rows)} exercises passed", file=notes)
    if args.csv is not None:
        write_outputs([("--csv", args.csv, write_grades(rows, io.StringIO()).getvalue())])
    return 0
