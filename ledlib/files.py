"""Reading the project's data files: where ``data/`` is, UTF-8 text, TOML, and the inputs a command accepts.

``data/`` sits at the repository root (the design fixes it); :func:`resolve` finds it from any
working directory. Every reader names the file in its errors. Writing outputs without damaging
what is there is :mod:`ledlib.outputs`.
"""

import copy
import functools
import os
import stat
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


#: The largest input file the commands read, bytes, by kind (the project's TOML files are a few kB).
MAX_INPUT_BYTES = {"TOML": 1_000_000, "CSV": 200_000_000, "notebook": 50_000_000, "URDF": 20_000_000}


def _refusal(info, kind, limit):
    """Why a file of ``os.stat`` result ``info`` is not read, or None: not a regular file, too large."""
    if stat.S_ISDIR(info.st_mode):
        return f"is a directory, not a {kind} file"
    if not stat.S_ISREG(info.st_mode):
        return "is not a regular file (a device, FIFO or socket)"
    if info.st_size > limit:
        return f"is {info.st_size} bytes, more than the {limit} a {kind} input may have"
    return None


def _read_bounded(path, kind, where):
    """The bytes of a regular file of at most ``MAX_INPUT_BYTES[kind]``; else a one-line error starting ``where``.

    Opened without blocking (a FIFO with no writer would wait for ever), the open descriptor
    checked (no race between a check and the open), and never more than the limit read.
    """
    limit = MAX_INPUT_BYTES[kind]
    try:
        descriptor = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise LedlibError(f"{where}: file not found") from None
    except OSError as err:
        raise LedlibError(f"{where}: cannot be read: {err.strerror or err}") from None
    if problem := _refusal(os.fstat(descriptor), kind, limit):
        os.close(descriptor)
        raise LedlibError(f"{where}: {problem}")
    with os.fdopen(descriptor, "rb") as handle:
        try:
            raw = handle.read(limit + 1)
        except OSError as err:
            raise LedlibError(f"{where}: cannot be read: {err.strerror or err}") from None
    if len(raw) > limit:
        raise LedlibError(f"{where}: grew beyond the {limit} bytes a {kind} input may have while it was read")
    return raw


def read_text(path, kind):
    """The UTF-8 text of a data file (without a leading byte order mark), and its path; a one-line error naming it.

    Parameters
    ----------
    path : str or pathlib.Path
        Looked up as :func:`resolve` says. Only a regular file of at most
        :data:`MAX_INPUT_BYTES` is read: the open descriptor is checked (a FIFO, a device,
        ``-> /dev/zero`` or a file that grows while read is refused), so no caller can skip it.
    kind : {"TOML", "CSV"}
        What the file should be, for the messages and the size limit.

    Returns
    -------
    text : str
    path : pathlib.Path

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> read_text(folder, "CSV")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: ...: is a directory, not a CSV file
    >>> read_text("/dev/zero", "CSV")
    Traceback (most recent call last):
    ledlib.errors.LedlibError: /dev/zero: is not a regular file (a device, FIFO or socket)
    """
    path = resolve(path)
    raw = _read_bounded(path, kind, str(path)).removeprefix(b"\xef\xbb\xbf")   # a byte order mark (Excel, Notepad)
    try:
        return raw.decode("utf-8"), path
    except UnicodeDecodeError as err:
        raise LedlibError(f"{path}: not UTF-8 text (byte 0x{raw[err.start]:02x} at position {err.start}): "
                          f"{kind} files are UTF-8") from None


def read_toml(path):
    """Parse a TOML file; whatever is wrong with it is a one-line :class:`LedlibError` naming it.

    Parameters
    ----------
    path : str or pathlib.Path
        Looked up as :func:`resolve` says.

    Returns
    -------
    doc : dict
    path : pathlib.Path
        The file that was read.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> bad = pathlib.Path(tempfile.mkdtemp()) / "latin1.toml"
    >>> _ = bad.write_bytes(b'name = "Gr' + bytes([0xFC]) + b'n"')  # Latin-1, not UTF-8
    >>> read_toml(bad)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: .../latin1.toml: not UTF-8 text (byte 0xfc at position 10): TOML files are UTF-8
    >>> read_toml("arm.urdf")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: arm.urdf: is a URDF, and a robot TOML is read here (load_robot and the robot and ...
    """
    if str(path).lower().endswith(".urdf"):   # e.g. size --robot arm.urdf, before sizing takes a URDF
        raise LedlibError(f"{path}: is a URDF, and a robot TOML is read here (load_robot and the robot and "
                          f"control commands take a URDF; `python -m ledlib robot FILE.urdf --toml OUT.toml` "
                          f"writes one from it)")
    text, path = read_text(path, "TOML")
    try:
        return copy.deepcopy(_parsed_toml(text)), path   # a copy: the caller may change it
    except tomllib.TOMLDecodeError as err:
        raise LedlibError(f"{path}: not valid TOML: {err}") from None
    except RecursionError:
        raise LedlibError(f"{path}: nested too deeply to read (arrays or tables inside each other "
                          f"hundreds of levels deep)") from None


@functools.lru_cache(maxsize=16)
def _parsed_toml(text):
    """A TOML text parsed, kept for the next read of the same text (a panel rereads its arm at every change)."""
    return tomllib.loads(text)


def file_stamp(path):
    """What a cache keys a file or folder on: (path, inode, size, mtime_ns) of it, or of every file in it.

    An edit, a replacement or a new file changes the stamp, so a cache keyed on it (a panel's
    inputs) sees the edit; None where the path cannot be read (the reader then says why).

    >>> file_stamp("data/robots/paper_arm.toml") == file_stamp("data/robots/paper_arm.toml")
    True
    >>> file_stamp("no/such/file.toml") is None
    True
    """
    path = resolve(path)
    try:
        if path.is_dir():
            return tuple(file_stamp(entry) for entry in sorted(path.iterdir()))
        info = os.stat(path)
    except OSError:
        return None
    return str(path), info.st_ino, info.st_size, info.st_mtime_ns


def check_input_file(option, value, kind="TOML"):
    """Refuse, naming the option, an input that is not a regular file of sane size.

    A device such as ``/dev/zero`` would be read without end, so only regular files pass.

    Parameters
    ----------
    option : str
        The command-line option (``"--robot"``).
    value : str
        Its path.
    kind : {"TOML", "CSV"}
        What the file should be; sets the size limit (:data:`MAX_INPUT_BYTES`).

    Examples
    --------
    >>> check_input_file("--robot", "/dev/zero")
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --robot /dev/zero: is not a regular file (a device, FIFO or socket)
    """
    try:
        info = os.stat(resolve(value))
    except FileNotFoundError:
        raise LedlibError(f"{option} {value}: file not found") from None
    except OSError as err:
        raise LedlibError(f"{option} {value}: {err.strerror}") from None
    if problem := _refusal(info, kind, MAX_INPUT_BYTES[kind]):
        raise LedlibError(f"{option} {value}: {problem}")
