"""The sizing app's downloads: a sizing's CSV and HTML report, written off the page's critical path.

:func:`write_downloads` writes what ``python -m ledlib size --csv ... --report ...`` writes for
the app's values (the same writers, :mod:`ledlib.sizing.report`), and the command line that
does; the report's four figures take a second or two. :class:`DownloadWriter` runs it for the
app: at once outside a kernel, and in a kernel in a process of its own (:func:`report_process`),
so the app's next change is sized and drawn while the report of the last one is being written.
Only the newest sizing's downloads reach the page: one that waits is replaced by a newer one,
and one written when a newer one came is dropped.
"""

import base64
import concurrent.futures
import concurrent.futures.process
import functools
import html
import io
import math
import multiprocessing
import shlex
import threading
import time
from dataclasses import dataclass

from ..errors import LedlibError
from ..sizing.command import DEFAULT_WORKCELL, report_inputs, size_command
from ..sizing.report import png_text, report_html, write_csv
from .sizing_figures import report_figures
from .sizing_panels import sizing_inputs


@dataclass(frozen=True)
class Downloads:
    """What the app's download links and command line hold for one sizing.

    Attributes
    ----------
    csv_text : str
        The selection, as ``--csv`` writes it.
    report_page : str
        The report, as ``--report`` writes it.
    command_html : str
        The paragraph naming the command line that writes both (or saying why none can).
    """

    csv_text: str
    report_page: str
    command_html: str


def downloads_html(csv_text, report_page):
    """The two download links: the selection (CSV) and the report (HTML), as base64 ``data:`` URIs.

    Examples
    --------
    >>> downloads_html("joint\\n1\\n", "<!DOCTYPE html>")  # doctest: +ELLIPSIS
    '<div class="ledlib-downloads"><a download="selection.csv" href="data:text/csv;base64,am9pbnQKMQo=">...'
    """
    def uri(kind, text):
        return f"data:{kind};base64,{base64.b64encode(text.encode('utf-8')).decode('ascii')}"

    return (f'<div class="ledlib-downloads"><a download="selection.csv" href="{uri("text/csv", csv_text)}">'
            f'Download selection (CSV)</a><a download="sizing-report.html" href="{uri("text/html", report_page)}">'
            f'Download report (HTML)</a></div>')


def write_downloads(values, result):
    """The CSV, the report and the command line of a sizing, as ``python -m ledlib size`` writes them.

    Parameters
    ----------
    values : dict
        The app's values: :func:`ledlib.ui.sizing_panels.sizing_response`'s arguments.
    result : ledlib.sizing.arm.SizingResult
        Their sizing.

    Returns
    -------
    Downloads

    Examples
    --------
    >>> from ledlib.ui.sizing_panels import sizing_response
    >>> values = dict(robot_file="data/robots/paper_arm.toml", catalog="data/actuators", material="steel",
    ...               l2=0.40, l3=0.35, payload_kg=2.0, move_time_factor=1.0, safety=1.5)
    >>> written = write_downloads(values, sizing_response(**values).result)
    >>> written.csv_text.splitlines()[0][:22], "<code>" in written.command_html  # the command writes these
    ('joint,peak_torque_Nm,r', True)
    """
    structure, catalog, _ = sizing_inputs(values["robot_file"], values["catalog"])
    inputs = report_inputs(values["robot_file"], [c.cycle for c in result.cycle_requirements], DEFAULT_WORKCELL,
                           values["catalog"], catalog, values["material"], values["payload_kg"], values["safety"])
    line = size_command(values, structure.lengths_m)
    if line is None:  # what the command line cannot set, stated in the report
        inputs |= {"link lengths": f"l2 {values['l2']:g} m, l3 {values['l3']:g} m",
                   "move time 7..9": f"{values['move_time_factor']:g} x the workcell's time law"}
    figures = [(caption, png_text(figure)) for caption, figure in report_figures(result)]  # as report_html draws
    words = " ".join(f'<span style="white-space:nowrap">{html.escape(shlex.quote(word))}</span>'
                     for word in shlex.split(line or ""))  # wrapped between words only
    command = (f'<p class="ledlib-help">The same CSV and report from the command line: <code>{words}</code></p>'
               if line else
               '<p class="ledlib-help">No command line writes these: <code>python -m ledlib size</code> has no '
               "option for link lengths or a move-time factor (the report lists them).</p>")
    return Downloads(write_csv(result, io.StringIO()).getvalue(), report_html(result, figures, inputs), command)


@functools.cache
def report_process():
    """The process that writes the app's downloads in the background: one per kernel, started when first asked.

    A process of its own (spawned: a kernel's threads must not be forked) has an interpreter of
    its own, so the report's drawing does not slow the app's next change; a thread would share
    the interpreter's lock with it, and that change would take about twice as long.

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
        With one worker.
    """
    return concurrent.futures.ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"))


class DownloadWriter:
    """Writes the downloads of the newest sizing, in the background when ``background()`` is true.

    :meth:`submit` hands over a sizing; ``deliver(downloads)`` gets its :class:`Downloads`, or
    ``deliver(message)`` (a str) when they cannot be written, unless a newer sizing was submitted
    or :meth:`cancel` called meanwhile. With ``background()`` false (outside a kernel) the
    writing is done at once, in :meth:`submit`. In the background a worker thread hands one
    sizing at a time to ``executor()`` (:func:`report_process`), once ``quiet_s`` have passed
    without a newer one: a sizing submitted meanwhile replaces it, and one written when a newer
    one came is dropped.

    Parameters
    ----------
    deliver : callable
        Called with a :class:`Downloads` or a one-line str, on the worker thread in the background.
    background : callable
        No arguments; True to write in the background.
    quiet_s : float
        In the background, the time without a newer sizing before one is written, s.
    executor : callable, optional
        No arguments; the :class:`concurrent.futures.Executor` that runs :func:`write_downloads`
        in the background. :func:`report_process` (looked up when it is needed) by default.

    Examples
    --------
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> from ledlib.ui.sizing_panels import sizing_response
    >>> values = dict(robot_file="data/robots/paper_arm.toml", catalog="data/actuators", material="steel",
    ...               l2=0.40, l3=0.35, payload_kg=2.0, move_time_factor=1.0, safety=1.5)
    >>> delivered, pool = [], ThreadPoolExecutor(1)
    >>> writer = DownloadWriter(delivered.append, background=lambda: True, executor=lambda: pool)
    >>> writer.submit(values, sizing_response(**values).result)
    >>> writer.wait(60), type(delivered[0]).__name__
    (True, 'Downloads')
    """

    def __init__(self, deliver, background, quiet_s=0.0, executor=None):
        self.deliver, self.background, self.quiet_s, self.executor = deliver, background, quiet_s, executor
        self._state = threading.Condition()   # guards what follows; notified when it changes
        self._newest, self._waiting, self._worker, self._submitted_at = 0, None, None, -math.inf

    def cancel(self):
        """Nothing submitted so far reaches ``deliver`` (a sizing that is not the newest is dropped)."""
        with self._state:
            self._newest += 1
            self._waiting = None
            self._state.notify_all()

    def submit(self, values, result):
        """Write the downloads of this sizing (values: the app's; result: their sizing) and deliver them."""
        with self._state:
            self._newest += 1
            job = (self._newest, dict(values), result)
            if self.background():
                self._waiting, self._submitted_at = job, time.monotonic()
                if self._worker is None:
                    self._worker = threading.Thread(target=self._work, name="ledlib-downloads")
                    self._worker.start()
                self._state.notify_all()
                return
        self._write(job, write_downloads)

    def wait(self, timeout_s=None):
        """Block until no sizing is being written or waits; False if ``timeout_s`` (s) passed first."""
        with self._state:
            return self._state.wait_for(lambda: self._worker is None, timeout_s)

    def _work(self):
        me = threading.current_thread()
        try:
            while True:
                with self._state:   # the decision to stop and the worker's leaving, at once: no job is left behind
                    while self._waiting is not None and time.monotonic() < self._submitted_at + self.quiet_s:
                        self._state.wait(self._submitted_at + self.quiet_s - time.monotonic())
                    job, self._waiting = self._waiting, None
                    if job is None:
                        self._worker = None
                        self._state.notify_all()
                        return
                self._write(job, self._in_the_background)
        finally:
            with self._state:
                if self._worker is me:   # left by an error: the next submit starts a worker
                    self._worker = None
                self._state.notify_all()

    def _in_the_background(self, values, result):
        executor = (self.executor or report_process)()
        return executor.submit(write_downloads, values, result).result()   # this thread waits, unlocked

    def _write(self, job, write):
        number, values, result = job
        try:
            written = write(values, result)
        except LedlibError as err:
            written = f"the downloads could not be written: {err}"
        except concurrent.futures.process.BrokenProcessPool:
            report_process.cache_clear()   # the next sizing starts a new one
            written = "the downloads could not be written: their process stopped (change a value to try again)"
        with self._state:   # delivered while held: a newer submit or a cancel cannot slip in between
            if number == self._newest:
                self.deliver(written)
