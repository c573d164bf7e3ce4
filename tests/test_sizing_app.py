"""The sizing app of notebook 09, headless: the page's contract, its updates, its downloads against ``ledlib size``.

The widgets are found by walking the app's children, as a browser finds the page's elements, and the
HTML is read for the classes and links a browser test looks for.
"""

import argparse
import asyncio
import base64
import html
import io
import re
from html.parser import HTMLParser

import ipywidgets
import pandas as pd
import pytest

from ledlib import LedlibError
from ledlib.files import DATA_DIR
from ledlib.sizing import command
from ledlib.sizing.report import CSV_COLUMNS
from ledlib.ui.sizing_app import sizing_app
from ledlib.ui.sizing_figures import report_figures
from ledlib.ui.sizing_panels import sizing_response

LINK = re.compile(r'<a download="(?P<name>[^"]+)" href="data:(?P<kind>[^;"]+);base64,(?P<data>[^"]+)">'
                  r'(?P<text>[^<]+)</a>')
FIGURE = re.compile(r'<div class="ledlib-figure"><img [^>]*src="data:image/png;base64,(?P<png>[^"]+)"')
#: The app's values (sizing_response's arguments) for the download writer's tests.
APP_VALUES = dict(robot_file="data/robots/paper_arm.toml", catalog="data/actuators", material="steel", l2=0.40,
                  l3=0.35, payload_kg=1.0, move_time_factor=1.0, safety=1.5)


def widgets(root):
    """Every widget of the app, depth first."""
    yield root
    for child in getattr(root, "children", ()):
        yield from widgets(child)


def control(app, kind, starts_with):
    [found] = [w for w in widgets(app) if isinstance(w, kind) and w.description.startswith(starts_with)]
    return found


def page(app):
    """The HTML of every HTML widget, in order: what the browser shows."""
    return "".join(w.value for w in widgets(app) if isinstance(w, ipywidgets.HTML))


def downloads(app):
    """``{file name: (mime type, decoded text, link text)}`` of the page's download links."""
    return {m["name"]: (m["kind"], base64.b64decode(m["data"]).decode("utf-8"), m["text"])
            for m in LINK.finditer(page(app))}


def text_of(value):
    """An HTML widget's text, as the reader sees it (tags dropped, entities read)."""
    return html.unescape(re.sub("<[^>]+>", "", value))


def status_line(app):
    [status] = re.findall(r'<div class="ledlib-status"[^>]*>(.*?)</div>', page(app), flags=re.S)
    return html.unescape(status)


class _Tables(HTMLParser):
    """The cells of every ``<table class="ledlib-selection">``, row by row (no lxml needed)."""

    def __init__(self):
        super().__init__()
        self.tables, self.cell = [], None

    def handle_starttag(self, tag, attrs):
        if tag == "table" and ("class", "ledlib-selection") in attrs:
            self.tables.append([])
        elif tag == "tr" and self.tables:
            self.tables[-1].append([])
        elif tag in ("td", "th") and self.tables:
            self.cell = ""

    def handle_data(self, data):
        if self.cell is not None:
            self.cell += data

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self.cell is not None:
            self.tables[-1][-1].append(self.cell)
            self.cell = None
        elif tag == "table":
            self.cell = None


def selection(app):
    """The selection table as the page shows it (numbers where the cells are numbers)."""
    parser = _Tables()
    parser.feed(page(app))
    [(head, *rows)] = parser.tables
    table = pd.DataFrame(rows, columns=head)
    return table.apply(lambda column: pd.to_numeric(column, errors="coerce") if column.name not in
                       ("gear", "motor", "tightest check") else column)


def run_size_command(tmp_path, *argv):
    """``python -m ledlib size ... --csv --report`` through the command's own code; the CSV and the report's text."""
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    csv, report = tmp_path / "size.csv", tmp_path / "size.html"
    args = parser.parse_args([*argv, "--csv", str(csv), "--report", str(report)])
    assert command.run(args, figures=report_figures) == 0
    return csv.read_text(encoding="utf-8"), report.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def default_app():
    """The app as it opens (read, never changed, by the tests that use it)."""
    return sizing_app()


def test_the_page_has_the_file_choices_with_the_ones_it_cannot_size_labelled(default_app):
    robots = control(default_app, ipywidgets.Dropdown, "robot file")
    assert robots.description == "robot file" and robots.value == "data/robots/paper_arm.toml"
    assert dict(robots.options) == {"paper_arm.toml": "data/robots/paper_arm.toml",
                                    "puma560.toml (no [sizing] table)": "data/robots/puma560.toml"}
    catalogs = control(default_app, ipywidgets.Dropdown, "catalog")
    assert catalogs.description == "catalog" and [value for _, value in catalogs.options] == ["data/actuators"]


def test_the_page_has_sliders_with_units(default_app):
    sliders = {w.description: w for w in widgets(default_app) if isinstance(w, ipywidgets.FloatSlider)}
    assert set(sliders) == {"payload (kg)", "move time 7..9 (x time law)", "l2 (m)", "l3 (m)", "torque safety factor"}
    assert not any(s.continuous_update for s in sliders.values())
    assert control(default_app, ipywidgets.Dropdown, "link material").value == "aluminium_6061"


def test_the_page_shows_the_selection_table_the_figure_and_two_downloads(default_app):
    assert '<table class="ledlib-selection">' in page(default_app)
    table = selection(default_app)
    assert {"joint", "gear", "motor", "tightest margin (%)"} <= set(table.columns)
    assert table["joint"].tolist() == [1, 2, 3, 4] and table["gear"].tolist()[1] == "CSG-20-160-2UH"
    [png] = FIGURE.findall(page(default_app))
    assert base64.b64decode(png)[:8] == b"\x89PNG\r\n\x1a\n"
    links = downloads(default_app)
    assert {name: (kind, text) for name, (kind, _, text) in links.items()} == {
        "selection.csv": ("text/csv", "Download selection (CSV)"),
        "sizing-report.html": ("text/html", "Download report (HTML)")}
    assert status_line(default_app).startswith("converged in 3 rounds")


def test_the_csv_download_has_the_size_commands_columns_one_row_per_joint(default_app):
    _, text, _ = downloads(default_app)["selection.csv"]
    table = pd.read_csv(io.StringIO(text))
    assert tuple(table.columns) == CSV_COLUMNS
    assert table["joint"].tolist() == [1, 2, 3, 4] and table["feasible"].all()


def test_the_report_download_is_the_html_report(default_app):
    _, text, _ = downloads(default_app)["sizing-report.html"]
    assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")
    assert "<h2>Selected drives</h2>" in text and "CSG-20-160-2UH" in text
    assert text.count('<img alt="') == 6 and "<script" not in text  # the six figures of report_figures


def test_changing_the_payload_redraws_the_table_and_the_figure():
    app = sizing_app()
    before_table, [before_png] = selection(app), FIGURE.findall(page(app))
    before_csv = downloads(app)["selection.csv"][1]
    control(app, ipywidgets.FloatSlider, "payload").value = 5.0
    after_table, [after_png] = selection(app), FIGURE.findall(page(app))
    assert after_png != before_png
    assert after_table["peak torque (N·m)"].iloc[1] > before_table["peak torque (N·m)"].iloc[1] + 10  # 5 kg at 0.9 m
    assert pd.read_csv(io.StringIO(downloads(app)["selection.csv"][1]))["peak_torque_Nm"].iloc[1] > \
        pd.read_csv(io.StringIO(before_csv))["peak_torque_Nm"].iloc[1] + 10
    assert app.progress.layout.visibility == "hidden"  # the update finished


def test_the_figure_is_moved_in_place_and_shows_what_a_new_one_would(monkeypatch):
    """A payload change moves the page's torque–speed figure (no whole drawing, even where an axes widens) and the
    PNG shown is the one a new figure at the first sizing's limits gives."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from ledlib.ui import canvas
    from ledlib.ui.sizing_figures import LiveSizingFigures

    app = sizing_app()
    first, gears = app.response.result, app.response.table["gear"].tolist()
    whole = []
    draw = FigureCanvasAgg.draw
    monkeypatch.setattr(FigureCanvasAgg, "draw", lambda c: (whole.append(c.figure), draw(c))[1])
    control(app, ipywidgets.FloatSlider, "payload").value = 1.6
    monkeypatch.setattr(FigureCanvasAgg, "draw", draw)
    assert app.response.table["gear"].tolist() != gears  # other drives ...
    live = [fig for figures in app._live.values() for fig, _ in figures._drawn]  # the page's torque–speed figure
    assert whole and not any(fig is shown for fig in whole for shown in live)  # ... yet only the report's drawn whole
    fresh = LiveSizingFigures(kinds=(0,))
    fresh.figures(first)
    fresh.forget()
    [shown] = FIGURE.findall(page(app))
    assert base64.b64decode(shown) == canvas.figure_png(fresh.figures(app.response.result)[0])


def test_the_downloads_are_what_the_size_command_writes_for_the_same_inputs(tmp_path):
    app = sizing_app()
    control(app, ipywidgets.Dropdown, "link material").value = "steel"
    control(app, ipywidgets.FloatSlider, "payload").value = 2.0
    control(app, ipywidgets.FloatSlider, "torque safety factor").value = 2.0
    argv = ["--robot", "data/robots/paper_arm.toml", "--catalog", "data/actuators", "--material", "steel",
            "--payload", "2", "--safety", "2"]
    csv, report = run_size_command(tmp_path, *argv)
    links = downloads(app)
    assert links["selection.csv"][1] == csv
    assert links["sizing-report.html"][1] == report
    assert " ".join(argv) in text_of(app.command.value)  # the page names the command that writes them


def test_a_robot_file_without_sizing_table_gives_one_line_and_nothing_to_download():
    app = sizing_app()
    control(app, ipywidgets.Dropdown, "robot file").value = "data/robots/puma560.toml"
    line = status_line(app)
    assert line.startswith("cannot size: data/robots/puma560.toml has no [sizing] table") and "\n" not in line
    assert "Traceback" not in page(app)
    assert '<table class="ledlib-selection">' not in page(app) and '<div class="ledlib-figure">' not in page(app)
    assert downloads(app) == {} and app.csv_text == app.report_page == ""
    control(app, ipywidgets.Dropdown, "robot file").value = "data/robots/paper_arm.toml"
    assert selection(app)["gear"].tolist()[1] == "CSG-20-160-2UH" and set(downloads(app)) == {
        "selection.csv", "sizing-report.html"}


def test_no_feasible_selection_is_one_line_and_what_the_command_cannot_set_is_in_the_report():
    app = sizing_app()
    for name, value in (("payload", 5.0), ("torque safety factor", 3.0), ("move time", 0.5)):
        control(app, ipywidgets.FloatSlider, name).value = value
    line = status_line(app)
    assert line.startswith("no feasible selection: no catalog pair can do joint 2") and "\n" not in line
    assert selection(app)["gear"].tolist()[1] == "no feasible pair"
    csv = pd.read_csv(io.StringIO(downloads(app)["selection.csv"][1]))
    assert csv["feasible"].tolist() == [True, False, True, True]
    assert "<b>move time 7..9</b>: 0.5 x the workcell&#x27;s time law" in downloads(app)["sizing-report.html"][1]
    assert "No command line writes these" in text_of(app.command.value)


def test_choosing_another_robot_file_takes_its_lengths_and_an_unreadable_one_is_one_line(tmp_path):
    text = (DATA_DIR / "robots" / "paper_arm.toml").read_text(encoding="utf-8")
    assert text.count("length_m = 0.35\n") == 1
    (tmp_path / "a_paper_arm.toml").write_text(text, encoding="utf-8")
    (tmp_path / "b_longer_forearm.toml").write_text(text.replace("length_m = 0.35\n", "length_m = 0.38\n"),
                                                    encoding="utf-8")
    (tmp_path / "c_broken.toml").write_text("[links\n", encoding="utf-8")
    app = sizing_app(robot_file=str(tmp_path / "a_paper_arm.toml"), robots_folder=tmp_path)
    robots = control(app, ipywidgets.Dropdown, "robot file")
    assert [label for label, _ in robots.options] == ["a_paper_arm.toml", "b_longer_forearm.toml",
                                                      "c_broken.toml (unreadable)"]
    robots.value = str(tmp_path / "b_longer_forearm.toml")
    assert control(app, ipywidgets.FloatSlider, "l3").value == 0.38 and status_line(app).startswith("converged")
    assert "python -m ledlib size --robot" in text_of(app.command.value)  # the file's lengths: the command can
    robots.value = str(tmp_path / "c_broken.toml")
    line = status_line(app)
    assert line.startswith("cannot size: ") and "not valid TOML" in line and "\n" not in line


def test_a_start_file_that_is_not_among_the_choices_is_refused():
    with pytest.raises(LedlibError, match=r"robot_file 'robots/nope\.toml' is not one of data/robots/paper_arm"):
        sizing_app(robot_file="robots/nope.toml")


def test_in_a_kernel_a_burst_of_changes_is_sized_once_with_its_last_value(monkeypatch):
    import ledlib.ui.sizing_app

    monkeypatch.setattr(ledlib.ui.sizing_app, "in_kernel", lambda: True)  # the event loop below is a kernel's
    app = sizing_app()
    payload, sized = control(app, ipywidgets.FloatSlider, "payload"), []
    refresh = app.refresh
    app.refresh = lambda: (sized.append(payload.value), refresh())

    async def burst():  # a kernel's event loop: the changes arrive, then the sizing waits settle_s
        for value in (1.0, 2.0, 3.0):
            payload.value = value
        await asyncio.sleep(app.settle_s + 0.1)

    asyncio.run(burst())
    assert sized == [3.0]
    expected = sizing_response("aluminium_6061", 0.40, 0.35, payload_kg=3.0).table["peak_torque_Nm"]
    assert selection(app)["peak torque (N·m)"].tolist() == [float(f"{x:.3g}") for x in expected]
    assert app.wait_for_downloads(120)   # written on a worker thread in a kernel
    assert app.progress.layout.visibility == "hidden"
    written = pd.read_csv(io.StringIO(downloads(app)["selection.csv"][1]))
    assert written["peak_torque_Nm"].tolist() == pytest.approx(expected.tolist(), rel=1e-5)  # 6 digits; the last value


def test_in_a_kernel_a_change_after_a_quiet_spell_is_sized_at_once_and_the_rest_of_its_burst_once(monkeypatch):
    import ledlib.ui.sizing_app

    monkeypatch.setattr(ledlib.ui.sizing_app, "in_kernel", lambda: True)
    app = sizing_app()
    payload, sized = control(app, ipywidgets.FloatSlider, "payload"), []
    refresh = app.refresh
    app.refresh = lambda: (sized.append(payload.value), refresh())

    async def burst():
        await asyncio.sleep(app.settle_s + 0.05)  # quiet since the first sizing
        for value in (1.0, 2.0, 3.0):
            payload.value = value
            if value == 1.0:
                assert sized == [1.0]  # sized before the next change arrives
        await asyncio.sleep(app.settle_s + 0.1)

    asyncio.run(burst())
    assert sized == [1.0, 3.0]
    assert app.wait_for_downloads(120)
    assert app.response.result.selections[1].motor == sizing_response(
        "aluminium_6061", 0.40, 0.35, payload_kg=3.0).result.selections[1].motor


def test_an_event_loop_that_is_not_a_kernels_sizes_at_once():
    """Outside a kernel (here a plain asyncio loop, as Playwright's tests leave one running) nothing waits on it."""
    app = sizing_app()
    payload = control(app, ipywidgets.FloatSlider, "payload")
    before = selection(app)["peak torque (N·m)"].iloc[1]

    async def change():
        payload.value = 4.0
        return selection(app)["peak torque (N·m)"].iloc[1]

    assert asyncio.run(change()) > before + 10  # sized before the coroutine returned, not scheduled


@pytest.fixture
def reports_in_a_thread(monkeypatch):
    """The background downloads written by a thread of this process, where a test can hold or watch them."""
    from concurrent.futures import ThreadPoolExecutor

    import ledlib.ui.sizing_downloads

    pool = ThreadPoolExecutor(1)
    monkeypatch.setattr(ledlib.ui.sizing_downloads, "report_process", lambda: pool)
    yield
    pool.shutdown()


def test_in_a_kernel_the_next_change_is_drawn_while_the_last_ones_report_is_written(monkeypatch, reports_in_a_thread):
    """A change's report is written in the background (the first sizing's at once): a change meanwhile is sized
    and drawn at once, and only the newest sizing's downloads reach the page (the older report is dropped)."""
    import threading

    import ledlib.ui.sizing_app
    import ledlib.ui.sizing_downloads

    monkeypatch.setattr(ledlib.ui.sizing_app, "in_kernel", lambda: True)
    app = sizing_app()
    assert "Download report (HTML)" in app.downloads.value   # the page starts complete
    release, started, drawn_for = threading.Event(), threading.Event(), []

    def held_report_figures(result):   # a change's report waits until the test lets it go on
        drawn_for.append(result)
        started.set()
        assert release.wait(60)
        yield from report_figures(result)

    monkeypatch.setattr(ledlib.ui.sizing_downloads, "report_figures", held_report_figures)
    payload = control(app, ipywidgets.FloatSlider, "payload")
    payload.value = 2.0
    assert started.wait(60) and "preparing the downloads" in app.downloads.value
    payload.value = 3.0   # while the report of 2 kg is being written
    expected = sizing_response("aluminium_6061", 0.40, 0.35, payload_kg=3.0)
    assert selection(app)["gear"].tolist() == expected.table["gear"].tolist()  # sized and shown at once
    assert "preparing the downloads" in app.downloads.value
    release.set()
    assert app.wait_for_downloads(120)
    assert len(drawn_for) == 2 and drawn_for[1] is app.response.result   # 2 kg's report, dropped; then 3 kg's
    written = pd.read_csv(io.StringIO(downloads(app)["selection.csv"][1]))
    assert written["gear"].tolist() == expected.table["gear"].tolist()
    assert app.progress.layout.visibility == "hidden"


def test_the_download_writer_drops_what_is_not_the_newest_and_says_why_it_cannot_write(monkeypatch,
                                                                                      reports_in_a_thread):
    import threading

    import ledlib.ui.sizing_downloads
    from ledlib.ui.sizing_downloads import Downloads, DownloadWriter

    values = dict(APP_VALUES)
    result = sizing_response(**values).result
    release, started = threading.Event(), threading.Event()

    def held_report_figures(result):
        started.set()
        assert release.wait(60)
        yield from report_figures(result)

    monkeypatch.setattr(ledlib.ui.sizing_downloads, "report_figures", held_report_figures)
    delivered = []
    writer = DownloadWriter(delivered.append, background=lambda: True)
    writer.submit(values, result)
    assert started.wait(60)
    writer.cancel()   # while it is written (e.g. the next change could not be sized): it must not reach the page
    release.set()
    assert writer.wait(120) and delivered == []
    monkeypatch.setattr(ledlib.ui.sizing_downloads, "report_figures", report_figures)
    writer.submit(dict(values, robot_file="data/robots/nope.toml"), result)   # the worker starts again
    assert writer.wait(120) and len(delivered) == 1
    assert delivered[0].startswith("the downloads could not be written: ") and "nope.toml" in delivered[0]
    inline = DownloadWriter(delivered.append, background=lambda: False)
    inline.submit(values, result)   # outside a kernel: written before submit returns
    assert isinstance(delivered[-1], Downloads)


def test_the_download_writer_writes_a_run_of_sizings_once_it_is_quiet(monkeypatch, reports_in_a_thread):
    """Sizings submitted less than quiet_s apart: only the last is written, after quiet_s without a newer one."""
    import time

    import ledlib.ui.sizing_downloads
    from ledlib.ui.sizing_downloads import DownloadWriter

    values = dict(APP_VALUES)
    results = [sizing_response(**dict(values, payload_kg=p)).result for p in (1.0, 2.0, 3.0)]
    drawn = []

    def recorded_report_figures(result):
        drawn.append((result, time.monotonic()))
        yield from report_figures(result)

    monkeypatch.setattr(ledlib.ui.sizing_downloads, "report_figures", recorded_report_figures)
    delivered = []
    writer = DownloadWriter(delivered.append, background=lambda: True, quiet_s=0.4)
    for result in results:
        writer.submit(values, result)
        last = time.monotonic()
        time.sleep(0.1)
    assert writer.wait(120)
    assert [result for result, _ in drawn] == [results[-1]] and drawn[0][1] >= last + 0.4
    assert len(delivered) == 1


def test_the_background_downloads_are_written_in_a_process_of_their_own_as_they_are_at_once():
    """The default background: a spawned process (its own interpreter), whose downloads are the inline ones."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from ledlib.ui.sizing_downloads import DownloadWriter, report_process, write_downloads

    values = dict(APP_VALUES, payload_kg=2.0)
    result = sizing_response(**values).result
    delivered = []
    writer = DownloadWriter(delivered.append, background=lambda: True)
    writer.submit(values, result)
    assert writer.wait(180) and len(delivered) == 1
    assert delivered[0] == write_downloads(values, result)   # the same CSV, report and command line
    assert isinstance(report_process(), ProcessPoolExecutor) and multiprocessing.active_children()
