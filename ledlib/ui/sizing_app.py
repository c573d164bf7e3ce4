"""The sizing web app of notebook 09, for ``voila``: an engineer sizes an arm's drives without code.

A robot file and a catalog chosen from ``data/``, the design controls of notebook 08's panel
(material, link lengths, payload, move time, safety factor), then the selection table, the
torque–speed figure and two downloads: the selection as the CSV and the report as the HTML that
``python -m ledlib size --csv ... --report ...`` writes (the same writers, :mod:`ledlib.sizing.report`).

Three parts (STYLE.md point 7): **compute** :func:`ledlib.ui.sizing_panels.sizing_response` (the
panel's, given the chosen files); **render** :func:`selection_html`, :func:`figure_html` and the
downloads (:mod:`ledlib.ui.sizing_downloads`, written off the critical path); **app**
:class:`SizingApp` (explicit controls wired to both, run once with the defaults). Its HTML keeps
fixed hooks for a browser test: ``table.ledlib-selection``, ``div.ledlib-figure img``,
``a[download="selection.csv"]``, ``a[download="sizing-report.html"]`` and ``div.ledlib-status``
(one line: the mass loop's state, or why nothing could be sized).
"""

import asyncio
import base64
import html
import math
import time

import ipywidgets
import numpy as np

from ..errors import LedlibError
from ..files import DATA_DIR, read_toml
from ..sizing.checks import CHECKS
from ..sizing.command import DEFAULT_CATALOG, DEFAULT_ROBOT
from ..sizing.report import png_text, shown_path
from . import canvas
from .panel import in_kernel
from .sizing_downloads import DownloadWriter, downloads_html
from .sizing_figures import OPERATING_POINTS_CAPTION, LiveSizingFigures
from .sizing_panels import sizing_controls, sizing_inputs, sizing_response

_CHECK_NAMES = {key: what for key, what, _ in CHECKS}
#: The selection table's columns: heading (with its unit), the CSV column, how a value is shown.
SELECTION_COLUMNS = (
    ("joint", "joint", "{:d}".format),
    ("peak torque (N·m)", "peak_torque_Nm", "{:.3g}".format),
    ("RMS torque (N·m)", "rms_torque_Nm", "{:.3g}".format),
    ("peak speed (rad/s)", "peak_speed_rad_s", "{:.3g}".format),
    ("gear", "gear", str),
    ("gear ratio (–)", "gear_ratio", "{:g}".format),
    ("motor", "motor", str),
    ("drive mass (kg)", "drive_mass_kg", "{:.3g}".format),
    ("tightest margin (%)", "tightest_margin", lambda margin: f"{100 * margin:.0f}"),
    ("tightest check", "tightest_check", lambda key: _CHECK_NAMES.get(key, key)),
)
_STYLE = ("<style>.ledlib-scroll{overflow-x:auto}.ledlib-selection{border-collapse:collapse;margin:0.4em 0;"
          "line-height:1.4}.ledlib-selection th,.ledlib-selection td{border:1px solid #bbb;padding:2px 8px;"
          "text-align:right}.ledlib-selection td{white-space:nowrap}.ledlib-selection th{background:#eee}"
          ".ledlib-selection td.name{text-align:left}.ledlib-selection td.check{white-space:normal;text-align:left}"
          ".ledlib-figure img{max-width:100%}.ledlib-figure div{font-size:0.9em;color:#555}"
          ".ledlib-downloads a{margin-right:2em;font-weight:bold}.ledlib-help,.ledlib-status{line-height:1.4}</style>")


def robot_file_choices(folder=DATA_DIR / "robots"):
    """The robot files of a folder as dropdown options: those without a ``[sizing]`` table say so.

    Parameters
    ----------
    folder : pathlib.Path
        Holds ``*.toml`` robot files.

    Returns
    -------
    list of (str, str)
        Label and path (``data/...`` for a file of the project, as ``--robot`` takes it).

    Examples
    --------
    >>> robot_file_choices()
    [('paper_arm.toml', 'data/robots/paper_arm.toml'), ('puma560.toml (no [sizing] table)', 'data/robots/puma560.toml')]
    """
    choices = []
    for path in sorted(folder.glob("*.toml")):
        try:
            doc, _ = read_toml(path)
            label = path.name if "sizing" in doc else f"{path.name} (no [sizing] table)"
        except LedlibError:
            label = f"{path.name} (unreadable)"
        choices.append((label, shown_path(path)))
    return choices


def catalog_choices(folder=DATA_DIR / "actuators"):
    """The catalog folders as dropdown options: the folder itself and each subfolder holding CSV files.

    ``python -m ledlib size --catalog`` loads every CSV of one folder (gear and motor tables).

    Examples
    --------
    >>> catalog_choices()
    [('data/actuators (3 CSV files)', 'data/actuators')]
    """
    folders = [path for path in (folder, *sorted(folder.iterdir())) if path.is_dir() and any(path.glob("*.csv"))]
    return [(f"{shown_path(path)} ({len(list(path.glob('*.csv')))} CSV files)", shown_path(path)) for path in folders]


def selection_html(table):
    """The selection as ``<table class="ledlib-selection">``, one row per joint, units in the headings.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`ledlib.sizing.report.selection_table` (a joint without a feasible pair has no gear).

    Examples
    --------
    >>> page = selection_html(sizing_response("aluminium_6061", 0.40, 0.35).table)
    >>> '<table class="ledlib-selection">' in page, page.count("<tr>"), "CSG-20-160-2UH" in page
    (True, 5, True)
    """
    def cell(value, show, heading):
        shown = "–" if isinstance(value, float) and np.isnan(value) else show(value)
        if heading == "gear" and not value:
            shown = "no feasible pair"
        kind = {"gear": ' class="name"', "motor": ' class="name"', "tightest check": ' class="check"'}.get(heading, "")
        return f"<td{kind}>{html.escape(shown)}</td>"

    head = "".join(f"<th>{html.escape(heading)}</th>" for heading, _, _ in SELECTION_COLUMNS)
    rows = "".join("<tr>" + "".join(cell(row[column], show, heading) for heading, column, show in SELECTION_COLUMNS)
                   + "</tr>" for _, row in table.iterrows())
    return (f'<div class="ledlib-scroll"><table class="ledlib-selection"><thead><tr>{head}</tr></thead>'
            f'<tbody>{rows}</tbody></table></div>')


def figure_html(figure, caption):
    """A matplotlib figure (or its PNG as base64 text) as ``<div class="ledlib-figure"><img src="data:...">``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> figure_html(Figure(figsize=(1, 1)), "empty")[:75]
    '<div class="ledlib-figure"><img alt="empty" src="data:image/png;base64,iVBO'
    """
    return (f'<div class="ledlib-figure"><img alt="{html.escape(caption)}" src="data:image/png;base64,'
            f'{png_text(figure)}"><div>{html.escape(caption)}</div></div>')


#: In a kernel, a change's downloads are written once the app has had no newer change for this long, s:
#: a run of changes is sized and drawn without a report being written for each.
REPORT_QUIET_S = 1.0


class SizingApp(ipywidgets.VBox):
    """The app: file choices and design controls above, the status line, selection, figure and downloads below.

    Every change re-sizes and replaces the table and the figure (a tenth of a second), then both
    downloads (the report's figures: a second or two; a progress bar shows the step). In a
    kernel a change's downloads are written in a process of their own once no newer change has
    come for :data:`REPORT_QUIET_S` (the first sizing's at once:
    :class:`ledlib.ui.sizing_downloads.DownloadWriter`), so the next change is sized and drawn
    without waiting for them, and only the newest sizing's downloads reach the page. A change of
    robot file first sets the lengths and the material to the file's. Use :func:`sizing_app` to
    build one.

    Parameters
    ----------
    controls : dict of str to ipywidgets.ValueWidget
        :func:`sizing_response`'s arguments → their controls (``robot_file`` and ``catalog`` first).
    settle_s : float
        In a kernel, a change less than this after the last sizing waits this long for the next
        before the sizing runs, s (a change after a quiet spell is sized at once).

    Attributes
    ----------
    controls : dict of str to ipywidgets.ValueWidget
        As given.
    status, selection, figure, downloads, command : ipywidgets.HTML
        The status line, ``table.ledlib-selection``, ``div.ledlib-figure``, the two links, the command line.
    progress : ipywidgets.IntProgress
        Steps done of the current update (hidden when idle).
    response : SizingResponse
        The last sizing.
    csv_text, report_page : str
        What the downloads hold ("" when nothing could be sized).
    """

    def __init__(self, controls, settle_s=0.05):
        self.controls = controls
        self.status, self.selection, self.figure, self.downloads, self.command = (ipywidgets.HTML() for _ in range(5))
        self.progress = ipywidgets.IntProgress(min=0, max=3, description="updating (step)",
                                               style={"description_width": "initial"})
        self.response, self.csv_text, self.report_page = None, "", ""
        self._live = {}   # (robot file, catalog) → its torque–speed figure, moved from one sizing to the next
        # the first sizing's downloads are written at once: a page (or a saved notebook) starts complete
        self._writer = DownloadWriter(self._deliver, background=lambda: self._shown and in_kernel(),
                                      quiet_s=REPORT_QUIET_S)
        self._shown = False
        self.settle_s, self._holding, self._pending, self._sized_at = settle_s, False, None, -math.inf
        files = ipywidgets.HBox([controls["robot_file"], controls["catalog"]])
        design = [controls[name] for name in controls if name not in ("robot_file", "catalog")]
        grid = ipywidgets.HBox([ipywidgets.VBox(design[k:k + 3]) for k in range(0, len(design), 3)])
        head = ipywidgets.HTML(_STYLE + '<p class="ledlib-help">Choose a robot file and a catalog, then the design '
                               "(l2, l3: upper-arm and forearm lengths; move time of the route's part 7 → 9 as a "
                               "multiple of the workcell's time law). Per joint the lightest motor + gear pair passing "
                               "every check follows; margin = limit / required − 1.</p>")
        for control in design:
            control.layout.width = "30em"
        super().__init__([head, files, grid, self.progress, self.status, self.selection, self.downloads, self.command,
                          self.figure])
        controls["robot_file"].observe(self._robot_chosen, names="value")
        for name, control in controls.items():
            if name != "robot_file":
                control.observe(self._changed, names="value")
        self.refresh()
        self._shown = True

    def values(self):
        """The controls' values, ``{name: value}``: :func:`sizing_response`'s arguments (units in the labels)."""
        return {name: control.value for name, control in self.controls.items()}

    def _robot_chosen(self, change):
        """Set the lengths and the material to the new robot file's, then size once."""
        try:
            structure = sizing_inputs(change["new"], self.controls["catalog"].value)[0]
        except LedlibError:
            structure = None  # refresh() shows why, in one line
        if structure is not None:
            self._holding = True
            try:
                for name, length in (("l2", structure.lengths_m[1]), ("l3", structure.lengths_m[2])):
                    control = self.controls[name]
                    control.max, control.min = max(control.max, length), min(control.min, length)
                    control.value = length
                if structure.material.name in self.controls["material"].options:
                    self.controls["material"].value = structure.material.name
            finally:
                self._holding = False
        self._changed()

    def _step(self, done, what):
        self.progress.value, self.progress.description = done, f"{what} (step {done + 1} of 3)"
        self.progress.layout.visibility = "visible"

    def _changed(self, change=None):
        """A value changed: size now, or once the changes settle (the rest of a burst of arrow keys, once).

        In a kernel a change after a quiet spell (:attr:`settle_s` since the last sizing ended) is
        sized at once; one that follows closer waits :attr:`settle_s` for the next on the kernel's
        event loop, so a burst is sized twice: its first change and its last values. Elsewhere
        (plain Python, pytest, an event loop that is not a kernel's, such as one Playwright runs)
        every change is sized at once.
        """
        if self._holding:
            return
        try:
            loop = asyncio.get_running_loop() if in_kernel() else None
        except RuntimeError:
            loop = None
        if loop is None or (self._pending is None and time.monotonic() - self._sized_at >= self.settle_s):
            self.refresh()
            return
        if self._pending is not None:
            self._pending.cancel()
        self._step(0, "sizing")
        self._pending = loop.call_later(self.settle_s, self.refresh)

    def refresh(self):
        """Size with the current values and replace the status, table, figure and downloads."""
        self._pending = None
        try:
            self._size()
        finally:
            self._sized_at = time.monotonic()  # a quiet spell is counted from here

    def _size(self):
        """:meth:`refresh`'s work: the table first, then the figure, then the downloads (the slowest)."""
        values = self.values()
        self._writer.cancel()   # the downloads on the page, or being written, are an older sizing's
        self.downloads.value, self.command.value = "<i>preparing the downloads…</i>", ""
        self._step(0, "sizing")
        self.response = sizing_response(**values)
        if self.response.error:
            self._show_message(f"cannot size: {self.response.error}")
            return
        result = self.response.result
        problems = [s.reason or f"joint {s.joint}: no feasible pair" for s in result.selections if not s.feasible]
        self._set_status("no feasible selection: " + "; ".join(problems) if problems else result.status,
                         warn=bool(problems))
        self.selection.value = selection_html(self.response.table)
        self._step(1, "drawing the figure")
        live = self._live.setdefault((values["robot_file"], values["catalog"]), LiveSizingFigures(kinds=(0,)))
        [torque_speed] = live.figures(result)
        shown = base64.b64encode(canvas.figure_png(torque_speed)).decode("ascii")
        self.figure.value = figure_html(shown, OPERATING_POINTS_CAPTION)
        self._step(2, "writing the report")
        self._writer.submit(values, result)   # in a kernel, in a process of its own: the next change need not wait

    def _deliver(self, downloads):
        """The downloads of the newest sizing (:class:`ledlib.ui.sizing_downloads.Downloads`), or why there are none."""
        if isinstance(downloads, str):
            self.csv_text = self.report_page = self.command.value = ""
            self.downloads.value = f'<div class="ledlib-status" style="color:#b00">{html.escape(downloads)}</div>'
        else:
            self.csv_text, self.report_page = downloads.csv_text, downloads.report_page
            self.downloads.value = downloads_html(self.csv_text, self.report_page)
            self.command.value = downloads.command_html
        self.progress.layout.visibility = "hidden"

    def wait_for_downloads(self, timeout_s=None):
        """Block until the newest sizing's downloads are on the page; False if ``timeout_s`` (s) passed first."""
        return self._writer.wait(timeout_s)

    def _set_status(self, line, warn):
        color = "#b00" if warn else "#060"
        self.status.value = f'<div class="ledlib-status" style="color:{color}">{html.escape(line)}</div>'

    def _show_message(self, line):
        """A state with nothing to show: one line, and no table, figure or downloads."""
        self._set_status(line.replace("\n", " "), warn=True)
        self.selection.value = self.figure.value = self.downloads.value = self.command.value = ""
        self.csv_text = self.report_page = ""
        self.progress.layout.visibility = "hidden"

    def _repr_mimebundle_(self, **kwargs):
        """The widget view, and for a reader without the widget (GitHub) a line saying how to serve it."""
        data = super()._repr_mimebundle_(**kwargs) or {}
        data["text/plain"] = "sizing app (serve it: voila notebooks/09-sizing-app.ipynb)"
        return data


def sizing_app(robot_file=DEFAULT_ROBOT, catalog=DEFAULT_CATALOG, robots_folder=DATA_DIR / "robots",
               catalogs_folder=DATA_DIR / "actuators"):
    """The sizing app: end a notebook cell with it (voila serves the notebook as a page without code).

    Parameters
    ----------
    robot_file : str
        The robot file chosen at the start, one of :func:`robot_file_choices` (``data/robots/...``).
    catalog : str
        The catalog folder chosen at the start, one of :func:`catalog_choices`.
    robots_folder, catalogs_folder : pathlib.Path
        Where the choices come from.

    Returns
    -------
    SizingApp

    Examples
    --------
    >>> app = sizing_app()
    >>> app.controls["robot_file"].description, app.controls["catalog"].description
    ('robot file', 'catalog')
    >>> app.response.table["gear"].tolist()[1], app.csv_text.splitlines()[0][:22]
    ('CSG-20-160-2UH', 'joint,peak_torque_Nm,r')
    """
    files = {"robot_file": ("robot file", robot_file_choices(robots_folder), robot_file),
             "catalog": ("catalog", catalog_choices(catalogs_folder), catalog)}
    choosers = {}
    for name, (description, options, value) in files.items():
        if value not in [path for _, path in options]:
            raise LedlibError(f"sizing_app: {name} {value!r} is not one of {', '.join(p for _, p in options)}")
        choosers[name] = ipywidgets.Dropdown(options=options, value=value, description=description,
                                             style={"description_width": "initial"},
                                             layout=ipywidgets.Layout(width="24em"))
    try:
        structure = sizing_inputs(robot_file, catalog)[0]
    except LedlibError as err:
        raise LedlibError(f"sizing_app: {err}") from None
    return SizingApp(choosers | sizing_controls(structure, structure.material.name))
