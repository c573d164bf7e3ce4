"""Outputs that are streams, not files: standard output, a character device, a FIFO.

A file output is written beside itself and renamed over (:mod:`ledlib.outputs`); a stream
cannot be, so it is written straight through, in chunks, and two things are checked that a
file does not need: that a FIFO has a reader (an open for writing would wait for one for
ever), and that two options do not name one stream (``-`` and ``/dev/stdout``).
"""

import contextlib
import errno
import os
import sys
import time

from .errors import LedlibError

#: Seconds a FIFO may take to find its reader (one being started beside the command) before it is an error.
READER_WAIT_S = 1.0
#: Characters written to a stream at a time (standard output, a FIFO): a closed pipe stops the write soon.
STREAM_CHUNK = 8192


def open_stream(target, where, encoding="utf-8"):
    """``target``, a character device or FIFO, open for writing text.

    Parameters
    ----------
    target : str or pathlib.Path
        The device or FIFO (links followed).
    where : str
        How the messages name it (the option and the path).
    encoding : str

    Returns
    -------
    io.TextIOWrapper
        Blocking, untranslated newlines. A FIFO that no process reads within :data:`READER_WAIT_S`
        is a one-line :class:`LedlibError`, not a wait for ever.

    Examples
    --------
    >>> import tempfile
    >>> fifo = os.path.join(tempfile.mkdtemp(), "pipe")
    >>> os.mkfifo(fifo)
    >>> open_stream(fifo, "--csv pipe")
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --csv pipe: cannot write to it: no process is reading this FIFO
    """
    deadline = time.monotonic() + READER_WAIT_S
    while True:
        try:
            descriptor = os.open(target, os.O_WRONLY | os.O_NONBLOCK)  # a FIFO without a reader: ENXIO at once
            break
        except OSError as err:
            if err.errno == errno.ENXIO and time.monotonic() < deadline:  # a reader may be starting
                time.sleep(0.05)
                continue
            reason = "no process is reading this FIFO" if err.errno == errno.ENXIO else err.strerror
            raise LedlibError(f"{where}: cannot write to it: {reason}") from None
    os.set_blocking(descriptor, True)
    return open(descriptor, "w", encoding=encoding, newline="")


def write_stream(target, text, where):
    """Write ``text`` to ``target`` (None: standard output) in chunks of :data:`STREAM_CHUNK`.

    A reader that stops is seen at once: :class:`BrokenPipeError` passes (the command line
    ends quietly on it); any other write error is a one-line :class:`LedlibError` naming ``where``.

    >>> write_stream("/dev/null", "gone", "--csv /dev/null")
    >>> write_stream("/dev/full", "x", "--report /dev/full")
    Traceback (most recent call last):
    ledlib.errors.LedlibError: --report /dev/full: could not write it: No space left on device
    """
    try:
        with contextlib.nullcontext(sys.stdout) if target is None else open_stream(target, where) as handle:
            for start in range(0, len(text), STREAM_CHUNK):
                handle.write(text[start:start + STREAM_CHUNK])
                handle.flush()
    except BrokenPipeError:
        raise
    except OSError as err:
        raise LedlibError(f"{where}: could not write it: {err.strerror or err}") from None


def same_stream(first, second):
    """Whether two output targets (None: standard output) are one file or stream.

    ``-`` and ``/dev/stdout`` are (and any two names of one device or file); two paths that do
    not exist yet are one only when equal.

    >>> same_stream("/dev/null", "/dev/../dev/null"), same_stream("/no/a", "/no/a"), same_stream("/no/a", "/no/b")
    (True, True, False)
    """
    def identity(target):
        with contextlib.suppress(OSError, ValueError):
            info = os.fstat(sys.stdout.fileno()) if target is None else os.stat(target)
            return info.st_dev, info.st_ino
        return target
    return first == second or identity(first) == identity(second)


def is_standard_output(value):
    """Whether an output option's ``value`` is standard output: ``-``, or a path to the same stream
    (``/dev/stdout``, ``/dev/fd/1``, the file standard output is redirected to).

    >>> is_standard_output("-"), is_standard_output("/no/such/file.csv")
    (True, False)
    """
    if value == "-":
        return True
    with contextlib.suppress(OSError, ValueError, TypeError):
        return bool(value) and same_stream(None, value)
    return False
