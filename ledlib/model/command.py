"""``python -m ledlib robot FILE``: a robot's chain, DH table and link bodies; ``--toml`` writes it as a robot TOML."""

from ..errors import LedlibError
from ..streams import is_standard_output

HELP = """\
Print a robot's chain, its standard DH table (a, alpha, d, theta offset and joint type per row,
with the base and tool transforms) and each link's mass, centre of mass and inertia in its DH
frame. FILE is a robot TOML or a URDF (.urdf): a URDF's chain runs from --base (default: its
root link) to --tip (default: its only leaf); fixed joints, side branches (their joints held at
0) and bodies past the tip are lumped rigidly into the link they hang from, as the summary says.
--toml writes the model as a robot TOML that load_robot reads back to the same dynamics
(replaced atomically; '-' writes it to standard output, the table then goes to standard error).
"""


def add_arguments(parser):
    """Options of ``python -m ledlib robot``.

    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> args = parser.parse_args(["arm.urdf", "--tip", "tool0"])
    >>> args.file, args.base, args.tip, args.toml
    ('arm.urdf', None, 'tool0', None)
    """
    parser.add_argument("file", metavar="FILE", help="a robot TOML or a URDF (.urdf)")
    parser.add_argument("--base", metavar="LINK", help="a URDF's link the chain starts at (default: the root)")
    parser.add_argument("--tip", metavar="LINK", help="a URDF's link the chain ends at (default: the only leaf)")
    parser.add_argument("--toml", metavar="OUT", help="write the model as a robot TOML ('-': standard output)")


def run(args):
    """Print the table of ``args.file`` and write ``--toml``; every input is checked first."""
    import sys
    from pathlib import Path

    from ..files import check_input_file
    from ..outputs import check_output_targets, write_outputs
    from .robot_file import load_robot
    from .robot_toml import robot_table, robot_toml
    from .urdf import import_urdf

    urdf = Path(args.file).suffix.lower() == ".urdf"
    check_input_file("FILE", args.file, "URDF" if urdf else "TOML")
    if args.toml is not None:
        check_output_targets([("--toml", args.toml)], [("FILE", args.file)])
    if urdf:
        imported = import_urdf(args.file, base=args.base, tip=args.tip)
        robot, summary = imported.robot, imported.summary()
    elif args.base is not None or args.tip is not None:
        raise LedlibError(f"--base and --tip are for a URDF file, and {args.file} is not one (.urdf)")
    else:
        robot = load_robot(args.file)
        summary = f"{args.file}: {robot!r}"
    if robot.is_symbolic:
        raise LedlibError(f"{args.file}: has symbolic parameters: the table needs numbers")
    table_out = sys.stderr if is_standard_output(args.toml) else sys.stdout
    print(robot_table(robot, summary), file=table_out)
    if args.toml is not None:
        text = robot_toml(robot, name=Path(args.file).stem, description=f"written by python -m ledlib robot from "
                          f"{args.file}")
        (out,) = write_outputs([("--toml", args.toml, text)])
        print(f"wrote {out}", file=table_out)
    return 0
