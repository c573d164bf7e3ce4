"""Command line: ``python -m ledlib {bench,case} ...`` (``--help`` on each)."""

import argparse
import sys

from .errors import LedlibError


def main(argv=None):
    """Parse the command line and run one sub-command; returns the exit status."""
    from . import bench, cases

    parser = argparse.ArgumentParser(prog="python -m ledlib", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    for name, module in (("bench", bench), ("case", cases)):
        sub = commands.add_parser(name, help=module.__doc__.splitlines()[0], description=module.__doc__)
        module.add_arguments(sub)
        sub.set_defaults(run=module.run)
    args = parser.parse_args(argv)
    try:
        return args.run(args) or 0
    except (LedlibError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
