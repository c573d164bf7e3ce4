"""The sizing web app (``notebooks/09-sizing-app.ipynb`` served by voila) in headless Chromium.

Reading the rendered page only, ``test_sizing_app_in_voila`` checks the app's contract:

* the page shows no code, and no error or traceback;
* it has the Dropdowns "robot file" and "catalog" and the FloatSliders "payload …" and
  "move time …";
* the selection is a ``<table class="ledlib-selection">`` with one row per joint and the
  columns joint, gear and motor; the torque–speed figure is an ``<img>`` in ``.ledlib-figure``;
* raising the payload with the keyboard changes the table (the peak joint-2 torque grows) and
  the figure;
* the links "Download selection (CSV)" and "Download report (HTML)" download a CSV whose header
  holds joint, gear and motor, with one row per joint and the gears and motors of the table,
  and an HTML report that names every selected gear and motor.

The redraw time (payload key press to the new figure) is recorded with the notebooks' in
``artifacts/redraw-times.json``; the app is screenshotted at 1280×800 and 1920×1080 into
``artifacts/layout/``.
"""

import csv
import io
import re
import time

from lab_ui import RedrawTimer, image_signatures, press, readout

from ledlib.ui.sizing_app import REPORT_QUIET_S

APP = "09-sizing-app.ipynb"
LOAD_TIMEOUT_S = 180  # voila runs the notebook (a sizing) before it sends the page
LAYOUTS = [(1280, 800), (1920, 1080)]


def _control(page, kind, label):
    """The widget of class ``widget-<kind>`` whose description starts with ``label``."""
    return page.locator(f".widget-{kind}").filter(
        has=page.locator(".widget-label", has_text=re.compile("^" + re.escape(label))))


def _table(page):
    """The selection table as (headings, rows of cell texts)."""
    table = page.locator("table.ledlib-selection")
    headings = [text.strip() for text in table.locator("thead th").all_inner_texts()]
    rows = [[text.strip() for text in row.locator("td").all_inner_texts()] for row in table.locator("tbody tr").all()]
    return headings, rows


def _column(headings, name):
    """Index of the heading that is ``name`` or starts with ``name (`` (a unit)."""
    matches = [k for k, heading in enumerate(headings) if heading == name or heading.startswith(name + " (")]
    assert matches, f"no column {name!r} in {headings}"
    return matches[0]


def _figure_src(page):
    return page.locator(".ledlib-figure img").first.get_attribute("src")


def _figure(page):
    """The figure's signature (lab_ui's ``image_signatures``): what polling compares, a few bytes."""
    return image_signatures(page.locator(".ledlib-figure img").first)[0]


def _ready(page):
    """True when the app shows a table, a figure and both download links."""
    return (page.locator("table.ledlib-selection tbody tr").count() > 0 and page.locator(".ledlib-figure img").count()
            and page.locator("a[download]", has_text="Download report (HTML)").count() > 0)


def _wait_settled(page, before, timeout_s=120, settle_s=2.0):
    """Wait until the table and the figure differ from ``before`` and the page stays put for ``settle_s``."""
    deadline, seen, since = time.monotonic() + timeout_s, None, None
    while time.monotonic() < deadline:
        now = (_table(page), _figure(page)) if _ready(page) else None
        if now is not None and now[0] != before[0] and now[1] != before[1]:
            if now != seen:
                seen, since = now, time.monotonic()
            elif time.monotonic() - since >= settle_s:
                return now
        time.sleep(0.2)
    text = page.inner_text('body')[:2000]
    raise AssertionError(f"the app did not show a new selection within {timeout_s} s:\n{text}")


def _download(page, text, folder):
    """Click the link ``text``; the downloaded file's name and its text."""
    link = page.locator("a[download]", has_text=text)
    assert link.count() == 1, f"{link.count()} links {text!r}"
    with page.expect_download(timeout=30_000) as info:
        link.click()
    download = info.value
    path = folder / download.suggested_filename
    download.save_as(path)
    return download.suggested_filename, path.read_text(encoding="utf-8")


def test_sizing_app_in_voila(voila_server, new_page, shots, redraw_samples, layout_log, artifacts, tmp_path):
    page = new_page(1280, 800)
    page.goto(voila_server.url, timeout=LOAD_TIMEOUT_S * 1000)
    page.locator("table.ledlib-selection").wait_for(timeout=LOAD_TIMEOUT_S * 1000)
    page.wait_for_function("() => document.querySelectorAll('a[download]').length >= 2", timeout=60_000)
    shots(page, "loaded")

    body = page.inner_text("body")
    code = page.locator(".jp-CodeCell .jp-InputArea, .jp-CodeCell .jp-Cell-inputWrapper, .cm-editor, .CodeMirror")
    assert not code.locator("visible=true").count(), "a code cell's input is shown"
    assert "sizing_app()" not in body and "from ledlib" not in body, "the page shows code"
    assert "Traceback" not in body and "There was an error" not in body, body[:2000]
    assert not page.locator("[data-mime-type='application/vnd.jupyter.stderr']").count(), "an error or stderr output"
    for kind, label in (("dropdown", "robot file"), ("dropdown", "catalog"), ("slider", "payload"),
                        ("slider", "move time")):
        assert _control(page, kind, label).count() == 1, f"no single {kind} {label!r}"
    assert _control(page, "slider", "payload").locator(".noUi-handle").count() == 1  # a FloatSlider's handle

    headings, rows = _table(page)
    joint, gear, motor = (_column(headings, name) for name in ("joint", "gear", "motor"))
    assert [row[joint] for row in rows] == [str(j) for j in range(1, len(rows) + 1)] and len(rows) >= 2, rows
    assert all(row[gear] and row[motor] for row in rows), rows
    src = _figure_src(page)
    assert src.startswith("data:image/png;base64,") and len(src) > 1000
    size = page.locator(".ledlib-figure img").first.evaluate("img => [img.naturalWidth, img.naturalHeight]")
    assert min(size) > 100, f"the torque-speed figure is {size} px"

    payload = _control(page, "slider", "payload")
    timer = RedrawTimer(page, APP + " (voila)")
    timer.start(page.locator("body"), ".ledlib-figure img")
    peak = _column(headings, "peak torque")
    before = (_table(page), _figure(page))
    payload0 = readout(payload)
    press(payload, "ArrowRight")  # one step: timed alone
    first = _wait_settled(page, before)
    timer.measure("keyboard", [before[1]])
    shown, signature = _figure_src(page), first[1]
    for pause_s in (None, 0.0, REPORT_QUIET_S + 0.4):   # a press, one as soon as its figure shows, and one while
        if pause_s is not None:                         # the last one's report is being written (past the quiet)
            time.sleep(pause_s)
        press(payload, "ArrowRight")
        page.wait_for_function("src => document.querySelector('.ledlib-figure img').src !== src", arg=shown,
                               timeout=60_000)
        if pause_s is not None:
            assert timer.measure("keyboard", [signature]) is not None, f"no new figure timed after a {pause_s} s pause"
        shown, signature = _figure_src(page), _figure(page)
    first = _wait_settled(page, first)   # the last one's table, figure and downloads
    press(payload, "ArrowRight", 4)
    after = _wait_settled(page, first)
    shots(page, "payload-raised")
    assert readout(payload) > payload0
    new_headings, new_rows = after[0]
    assert new_headings == headings and len(new_rows) == len(rows)
    assert new_rows != rows, "the selection table did not change as the payload rose"
    assert float(new_rows[1][peak]) > float(rows[1][peak]), f"peak torque of joint 2: {rows[1]} -> {new_rows[1]}"

    name, text = _download(page, "Download selection (CSV)", tmp_path)
    assert name.endswith(".csv")
    table = list(csv.DictReader(io.StringIO(text)))
    header = next(csv.reader(io.StringIO(text)))
    assert {"joint", "gear", "motor"} <= set(header), header
    assert [int(row["joint"]) for row in table] == list(range(1, len(new_rows) + 1))
    assert [(row["gear"], row["motor"]) for row in table] == [(row[gear], row[motor]) for row in new_rows]
    name, report = _download(page, "Download report (HTML)", tmp_path)
    assert name.endswith(".html") and re.match(r"\s*(<!DOCTYPE html>|<html)", report, re.I), report[:200]
    for row in new_rows:
        assert row[gear] in report and row[motor] in report, f"the report does not name joint {row[joint]}'s drive"
    redraw_samples.extend(timer.samples)

    folder = artifacts / "layout"
    folder.mkdir(exist_ok=True)
    for width, height in LAYOUTS:
        page.set_viewport_size({"width": width, "height": height})
        page.wait_for_timeout(500)
        page.screenshot(path=folder / f"09-sizing-app-voila-{width}x{height}.png", full_page=True)
        layout_log.setdefault(APP + " (voila)", {})[f"{width}x{height}"] = page.evaluate("""() => ({
          overflow_x: document.documentElement.scrollWidth - document.documentElement.clientWidth,
          table_width: document.querySelector('table.ledlib-selection').getBoundingClientRect().width,
          figure: (i => ({shown: [i.width, i.height], natural: [i.naturalWidth, i.naturalHeight]}))(
            document.querySelector('.ledlib-figure img'))})""")

