"""Reading the project's data files and writing outputs without damaging what is there.

``data/`` sits at the repository root (the design fixes it); :func:`resolve` finds it from any
working directory. Every reader and writer here names the file in its errors.
"""

import os
import tomllib
from pathlib import Path

from .errors import LedlibError

#: The project's ``data/`` folder (ledlib is installed in place with ``pip install -e .``).
DATA_DIR = Path(__file__).resolve().parent.parent / "data"


def resolve(path):
    """A data path as given, or, if relative and absent, relative to the project root.

    So ``"data/robots/paper_arm.toml"`` works from the repository root and from
    ``notebooks/`` alike.

    >>> resolve("data/robots/paper_arm.toml").is_file()
    True
    """
    path = Path(path)
    if not path.is_absolute() and not path.exists() and (DATA_DIR.parent / path).exists():
        return DATA_DIR.parent / path
    return path


def read_toml(path):
    """Parse a TOML file; a missing or malformed file is a :class:`LedlibError` naming it."""
    path = resolve(path)
    try:
        with open(path, "rb") as handle:
            return tomllib.load(handle), path
    except FileNotFoundError:
        raise LedlibError(f"{path}: file not found") from None
    except tomllib.TOMLDecodeError as err:
        raise LedlibError(f"{path}: not valid TOML: {err}") from None


def _umask():
    """The process umask, read without changing it where Linux allows (``/proc/self/status``).

    Elsewhere it is set and restored at once (``os.umask`` can only be read by setting it).

    >>> 0 <= _umask() <= 0o777
    True
    """
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
