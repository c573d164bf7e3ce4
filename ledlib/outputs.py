"""Writing outputs without damaging what is there: checked before the slow work, then written
atomically for a file, straight through for a device or FIFO, or to standard output.

:func:`check_output_target` refuses a bad output option (a directory, a missing or unwritable
folder, an input file, a file of ``data/``) before any slow work; :func:`write_text_safely`
writes a path safely. A command with several outputs checks them all before its slow work
(:func:`check_output_targets`: no two to one file, standard output for one at most) and
delivers them together (:func:`write_outputs`: if one fails, no file is changed).
"""

import contextlib
import errno
import fnmatch
import os
import stat
import tempfile
from pathlib import Path

from .errors import LedlibError
from .files import DATA_DIR, resolve
from .streams import is_standard_output, open_stream, same_stream, write_stream


def _umask():
    """The process umask, read without changing it where Linux allows (``/proc/self/status``); elsewhere
    set and restored at once (``os.umask`` can only be read by setting it).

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


#: Prefix and suffix of the temp file beside an output: short, so any name the folder accepts works.
TEMP_PREFIX, TEMP_SUFFIX = ".ledlib-", ".tmp"


def _name_max(folder):
    """The longest file name, bytes, that ``folder`` accepts (255 where the OS does not say)."""
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (AttributeError, OSError, ValueError):
        return 255


def _output_target(path):
    """``(target, info)``: the file writing ``path`` really writes (links followed) and its
    ``os.stat`` result, or None when it does not exist yet. Raises :class:`LedlibError`."""
    text = os.fspath(path)
    if not text:
        raise LedlibError("output path is empty: give a file name")
    target = Path(os.path.realpath(text))
    with contextlib.suppress(OSError):  # /dev/stdout onto a pipe: its link's target (pipe:[…]) is no path
        if stat.S_ISCHR(os.stat(text).st_mode) or stat.S_ISFIFO(os.stat(text).st_mode):
            target = Path(os.path.abspath(text))
    where = text if str(target) == os.path.abspath(text) else f"{text} (via links: {target})"
    try:
        info = os.stat(target)
    except OSError as err:
        if err.errno not in (errno.ENOENT, errno.ENAMETOOLONG):  # those two: the checks below say more
            reasons = {errno.ELOOP: "a loop of symbolic links", errno.ENOTDIR: "a part of it is not a folder"}
            raise LedlibError(f"{where}: {reasons.get(err.errno, err.strerror)}") from None
        info = None
    if info is not None and stat.S_ISDIR(info.st_mode):
        raise LedlibError(f"{where}: is a directory, not a file path")
    if text.endswith(("/", os.sep)):
        raise LedlibError(f"{where}: ends with '/', so it names a folder, not a file")
    if info is not None and not stat.S_ISREG(info.st_mode):
        if stat.S_ISBLK(info.st_mode) or stat.S_ISSOCK(info.st_mode):
            kind = "block device" if stat.S_ISBLK(info.st_mode) else "socket"
            raise LedlibError(f"{where}: is a {kind}; only a file, a character device or a FIFO is written")
        if not os.access(target, os.W_OK):
            raise LedlibError(f"{where}: no permission to write to it")
        return target, info
    folder = target.parent
    if not folder.exists():
        raise LedlibError(f"{where}: folder {folder} does not exist")
    if not folder.is_dir():
        raise LedlibError(f"{where}: {folder} is not a folder")
    size, limit = len(os.fsencode(target.name)), _name_max(folder)
    if size > limit:
        raise LedlibError(f"{where}: the file name is {size} bytes, longer than the {limit} folder {folder} allows")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise LedlibError(f"{where}: cannot write to folder {folder} (no permission or a read-only file system)")
    try:  # the real test (root passes os.access, yet /proc takes no new file): make the temp file once
        descriptor, probe = tempfile.mkstemp(dir=folder, prefix=TEMP_PREFIX, suffix=TEMP_SUFFIX)
    except OSError as err:
        raise LedlibError(f"{where}: cannot create a file in folder {folder}: {err.strerror}") from None
    try:
        os.close(descriptor)
    finally:
        os.unlink(probe)
    return target, info


def check_output_path(path):
    """Check that ``path`` can be written, before any slow work; returns the file really written.

    Accepted: a new file in an existing folder one can write to, an existing regular file (its
    folder must be writable too: the new content is written beside it and renamed over it), a
    character device or FIFO one may write to (``/dev/null``, ``/dev/stdout``), and a symbolic
    link to any of these (followed). Refused, each with a one-line :class:`LedlibError` naming
    the path: an empty path, a directory, a missing folder, a folder one cannot write to, a
    name longer than the folder allows, a loop of links, a block device and a socket. To be
    sure the folder takes a new file, it makes and removes one empty temp file there.

    Parameters
    ----------
    path : str or pathlib.Path
        The output path as the user gave it.

    Returns
    -------
    pathlib.Path
        The absolute path that :func:`write_text_safely` writes (symbolic links resolved). A path that
        cannot be written raises :class:`LedlibError` saying why.

    Examples
    --------
    >>> check_output_path("/dev/null")
    PosixPath('/dev/null')
    >>> folder = Path(tempfile.mkdtemp())
    >>> check_output_path(folder / "out.csv") == folder.resolve() / "out.csv"
    True
    >>> check_output_path(folder / "no" / "out.csv")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ledlib.errors.LedlibError: .../no/out.csv: folder .../no does not exist
    """
    return _output_target(path)[0]


def write_text_safely(path, write, *, encoding="utf-8"):
    """Write a text output through ``write(handle)`` without damaging what is at ``path``.

    * A new or existing regular file is written atomically: ``write`` fills a temp file
      ``.ledlib-XXXXXXXX.tmp`` in the same folder, which is flushed to disk and then renamed
      over ``path`` (``os.replace``). An error or an interrupt (an exception of any kind, Ctrl-C
      included) on the way removes the temp file and leaves an old file as it was. A new file
      gets the mode a plain ``open()`` gives it (``0o666`` less the umask), an existing file
      keeps its mode (and, where allowed, its owner). Other hard links to an old file keep
      the old content.
    * A symbolic link is followed: its target is written as above and the link stays a link.
    * A character device or FIFO (``/dev/null``, a named pipe) is written straight through:
      no temp file, no rename; an error on the way leaves what was already written. A FIFO that
      no process reads is refused at once (it would block).

    Parameters
    ----------
    path : str or pathlib.Path
        The output; checked first by :func:`check_output_path` (same errors).
    write : callable
        ``write(handle)`` writes the whole text to the open text handle (newlines untranslated).
    encoding : str
        Text encoding of the handle (default UTF-8).

    Returns
    -------
    pathlib.Path
        ``path`` as given.

    Raises
    ------
    LedlibError
        ``path`` cannot be written (see :func:`check_output_path`).
    OSError
        The write itself failed (disk full, ...); nothing is left behind.

    Examples
    --------
    >>> folder = Path(tempfile.mkdtemp())
    >>> out = write_text_safely(folder / "hello.txt", lambda handle: handle.write("hello\\n"))
    >>> out.read_text(), [p.name for p in folder.iterdir()]
    ('hello\\n', ['hello.txt'])
    >>> def fail(handle):
    ...     handle.write("half")
    ...     raise OSError("disk full (simulated)")
    >>> write_text_safely(out, fail)
    Traceback (most recent call last):
    OSError: disk full (simulated)
    >>> out.read_text(), [p.name for p in folder.iterdir()]
    ('hello\\n', ['hello.txt'])
    >>> write_text_safely("/dev/null", lambda handle: handle.write("gone"))
    PosixPath('/dev/null')
    """
    target, info = _output_target(path)
    if info is not None and not stat.S_ISREG(info.st_mode):  # device or FIFO: no temp file, no rename
        with open_stream(target, path, encoding) as handle:
            write(handle)
        return Path(path)
    temp = _staged(target, info, write, encoding)
    try:
        os.replace(temp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise
    return Path(path)


def _staged(target, info, write, encoding="utf-8"):
    """A temp file beside ``target`` holding what ``write(handle)`` wrote, on disk, with the mode (and owner)
    the output will have; removed again if anything fails on the way."""
    mode = stat.S_IMODE(info.st_mode) & 0o777 if info is not None else 0o666 & ~_umask()
    descriptor, temp = tempfile.mkstemp(dir=target.parent, prefix=TEMP_PREFIX, suffix=TEMP_SUFFIX)
    try:
        with open(descriptor, "w", encoding=encoding, newline="") as handle:
            write(handle)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(temp, mode)  # mkstemp makes it 0600
        if info is not None and hasattr(os, "chown"):
            with contextlib.suppress(OSError):  # only root may give a file away: then keep the old owner
                os.chown(temp, info.st_uid, info.st_gid)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise
    return temp


def check_output_target(value, option="--csv", inputs=(), stdout=True):
    """Every check of an output option, made before the slow work; returns the file to write.

    Parameters
    ----------
    value : str
        The option's path; ``"-"`` is standard output where ``stdout`` allows it.
    option : str
        The option, for the messages.
    inputs : sequence of (str, str) or (str, str, str)
        ``(option, path)`` of the input files, which the output may not overwrite, and input
        folders; ``(option, folder, pattern)`` for a folder whose files of that pattern are read
        (a catalog's ``*.csv``): no output may be such a file (without a pattern: none at all).
    stdout : bool
        Whether ``"-"`` (standard output) is allowed.

    Returns
    -------
    pathlib.Path or None
        The file that will be written (symbolic links followed), None for standard output.

    Raises
    ------
    LedlibError
        One line naming the option and the path: empty, a directory, a missing folder, a
        folder one cannot write to, a name too long, a block device (:func:`check_output_path`),
        an input file, a path inside an input folder, or any path inside the project's
        ``data/`` folder (new files too: the next run would read them).

    Examples
    --------
    >>> check_output_target("-") is None
    True
    >>> check_output_target("/no/such/folder/x.csv")
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --csv /no/such/folder/x.csv: folder /no/such/folder does not exist
    >>> check_output_target("data/workcell.toml", inputs=[("--workcell", "data/workcell.toml")])
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --csv data/workcell.toml: is the --workcell file; refusing to overwrite an input
    """
    if stdout and is_standard_output(value):  # "-", or /dev/stdout: one stream, said once
        return None
    if not value:
        hint = ", or '-' for standard output" if stdout else ""
        raise LedlibError(f"{option}: the path is empty; give a file name{hint}")
    try:
        target = check_output_path(value)
    except LedlibError as err:
        raise LedlibError(f"{option} {err}") from None
    for other, path, *listed in inputs:
        source = Path(os.path.realpath(resolve(path)))
        if source.is_dir() and target.parent == source and fnmatch.fnmatchcase(target.name, (*listed, "*")[0]):
            raise LedlibError(f"{option} {value}: is inside the {other} folder {path}; refusing to write a file "
                              f"the next run would read as an input")
        with contextlib.suppress(OSError):
            if target.exists() and os.path.samefile(target, source):
                raise LedlibError(f"{option} {value}: is the {other} file; refusing to overwrite an input")
    if DATA_DIR.resolve() in target.parents:
        raise LedlibError(f"{option} {value}: is inside the project's data folder (as "
                          f"data/{target.relative_to(DATA_DIR.resolve())}); refusing to write there: every later "
                          f"run would read it")
    return target


def check_output_targets(outputs, inputs=()):
    """Check every output option of one run before the slow work: each as :func:`check_output_target`
    says, no two to one file (links followed) and standard output (``"-"``) for one at most.

    Parameters
    ----------
    outputs : sequence of (str, str or None)
        ``(option, value)``; a None value (option not given) is skipped.
    inputs : sequence of tuple
        As :func:`check_output_target` takes them: the input files and folders no output may replace.

    Returns
    -------
    dict of str to pathlib.Path or None
        The file each given option writes, None for standard output.

    Examples
    --------
    >>> folder = Path(tempfile.mkdtemp())
    >>> check_output_targets([("--csv", "-"), ("--report", "-")])
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --report -: standard output is already the --csv output; give one of them a file
    >>> check_output_targets([("--csv", str(folder / "x")), ("--report", str(folder / "x"))])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --report .../x: is also the --csv output; give each output its own file
    """
    targets = {}
    for option, value in outputs:
        if value is None:
            continue
        target = check_output_target(value, option, inputs)
        for other, seen in targets.items():
            if same_stream(target, seen):
                raise LedlibError(f"{option} {value}: " + (f"standard output is already the {other} output; give "
                                  f"one of them a file" if target is None else f"is also the {other} output; give "
                                  f"each output its own file"))
        targets[option] = target
    return targets


def write_outputs(outputs):
    """Write several outputs of one run so that a failure of any leaves every file as it was.

    Every file is first written to a temp file beside it (:func:`write_text_safely`'s way);
    then standard output and any device or FIFO get their text; only then are the temp files
    renamed over their files. An error on the way removes every temp file and is a one-line
    :class:`LedlibError` naming the option. Check the targets first with
    :func:`check_output_targets`.

    Parameters
    ----------
    outputs : sequence of (str, str, str)
        ``(option, value, text)``: the option, its path or ``"-"``, the whole text to write.

    Returns
    -------
    list of str
        Where each went: the path as given, or ``"standard output"``.

    Examples
    --------
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = (folder / "a.csv").write_text("old\\n")
    >>> write_outputs([("--csv", str(folder / "a.csv"), "new\\n"), ("--report", "/dev/full", "<html>")])
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --report /dev/full: could not write it: No space left on device
    >>> (folder / "a.csv").read_text(), sorted(p.name for p in folder.iterdir())
    ('old\\n', ['a.csv'])
    """
    staged, streams, where = [], [], []
    try:
        for option, value, text in outputs:
            where.append("standard output" if is_standard_output(value) else value)
            if is_standard_output(value):
                streams.append((option, value, None, text))
                continue
            target, info = _output_target(value)
            if info is not None and not stat.S_ISREG(info.st_mode):
                streams.append((option, value, target, text))
                continue
            try:
                staged.append((_staged(target, info, lambda handle, text=text: handle.write(text)), target))
            except OSError as err:
                raise LedlibError(f"{option} {value}: could not write it: {err.strerror or err}") from None
        for option, value, target, text in streams:
            write_stream(target, text, f"{option} {value}")
        while staged:
            os.replace(*staged[0])
            staged.pop(0)
    finally:
        for temp, _ in staged:
            with contextlib.suppress(OSError):
                os.unlink(temp)
    return where
