"""Driving JupyterLab and ipywidgets panels in the browser (Playwright), for the e2e tests.

Everything here reads the rendered page: cell prompts and outputs, a slider's readout, a panel's
printed text and its figures' ``<img>`` sources. Nothing asks the kernel.
"""

import re
import statistics
import time

WIDGET_AS_TEXT = re.compile(r"(VBox|HBox|Panel|FloatSlider|Dropdown|Output|ToggleButtons)\(children=|"
                            r"FloatSlider\(value=|Error displaying widget|Loading widget\.\.\.|"
                            r"<ledlib\.ui\.panel\.Panel")
ERROR_TEXT = re.compile(r"Traceback \(most recent call last\)")
NUMBER = r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?"

#: In the page: a figure's identity, its ``src``'s length and 32-bit FNV-1a hash. Polls and the observer below
#: move these few bytes, not every figure's ~150 kB of base64 (polled every 0.1 s, that copying competed with the
#: kernel for the machine's two cores while it drew the very redraw being timed).
_SIGNATURE = ("s => { let h = 0x811c9dc5; for (let i = 0; i < s.length; i++) { h ^= s.charCodeAt(i);"
              " h = Math.imul(h, 0x01000193); } return s.length + ':' + (h >>> 0).toString(16); }")

# In the page: record input events and every change of the figures (their signatures) under an element.
_WATCH = """(out, selector) => {
  const hash = __SIGNATURE__;
  const signature = () => Array.from(out.querySelectorAll(selector)).map(i => hash(i.getAttribute('src') || ''));
  const log = {events: [], changes: []};
  let last = signature().join('|');
  new MutationObserver(() => {
    const now = performance.now(), srcs = signature(), joined = srcs.join('|');
    if (joined !== last) {
      last = joined;
      log.changes.push({t: now, srcs});
    }
  }).observe(out, {subtree: true, childList: true, attributes: true, attributeFilter: ['src']});
  for (const type of ['keydown', 'pointerup']) {
    document.addEventListener(type, e => log.events.push({t: e.timeStamp, type}), true);
  }
  window.__ledlibRedraw = log;
}""".replace("__SIGNATURE__", _SIGNATURE)


def lab_url(server, path, workspace):
    """The URL of ``path`` (under the server's root) in a fresh JupyterLab workspace."""
    return f"{server.url}lab/workspaces/{workspace}/tree/{path}?reset&token={server.token}"


def open_notebook(page, server, name, workspace, timeout_s=90, kernel=True):
    """Open ``notebooks/<name>`` in a fresh workspace; wait for its cells and, if ``kernel``, an idle kernel."""
    page.goto(lab_url(server, f"notebooks/{name}", workspace), timeout=timeout_s * 1000)
    page.locator(".jp-NotebookPanel .jp-Cell").first.wait_for(timeout=timeout_s * 1000)
    if kernel:
        wait_kernel_idle(page, timeout_s)


def kernel_status(page):
    """The kernel status the notebook's toolbar and status bar show, e.g. ``"Python 3 (ipykernel) | Idle"``."""
    return page.locator("#jp-main-statusbar").inner_text()


def wait_kernel_idle(page, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if "| Idle" in kernel_status(page):
            return
        time.sleep(0.25)
    raise AssertionError(f"the kernel is not idle after {timeout_s} s: {kernel_status(page)!r}")


def menu(page, menu_name, command):
    """Click a main-menu entry: open ``menu_name`` (e.g. "Run"), then the item of ``command`` (its data-command)."""
    page.locator(".lm-MenuBar-itemLabel", has_text=re.compile(f"^{menu_name}$")).click()
    page.locator(f"li.lm-Menu-item[data-command='{command}']").click()


def code_prompts(page):
    """The input prompt of every code cell, e.g. ``["[1]:", "[2]:", "[*]:", "[ ]:"]``."""
    return [text.strip() for text in page.locator(".jp-CodeCell .jp-InputArea-prompt").all_inner_texts()]


def run_all_cells(page, timeout_s):
    """Clear every output, then Run ▸ Run All Cells (the menus), and wait until each code cell has run.

    A fresh kernel numbers the cells 1, 2, ... in order; the run is over when every code cell
    shows its number and the kernel idles. Returns the wall time, s.
    """
    menu(page, "Edit", "editmenu:clear-all")
    page.wait_for_function("() => document.querySelectorAll('.jp-NotebookPanel .jp-OutputArea-output').length === 0")
    start = time.monotonic()
    menu(page, "Run", "runmenu:run-all")
    deadline = start + timeout_s
    while time.monotonic() < deadline:
        prompts = code_prompts(page)
        if prompts and all(re.fullmatch(r"\[\d+\]:", p) for p in prompts) and "| Idle" in kernel_status(page):
            return time.monotonic() - start
        time.sleep(0.5)
    raise AssertionError(f"not every cell ran within {timeout_s} s: prompts {code_prompts(page)}")


def output_problems(page):
    """Every output that shows an error, a traceback, stderr or a widget as text: ``[(cell, text)]``."""
    problems = []
    cells = page.locator(".jp-NotebookPanel .jp-CodeCell")
    for k in range(cells.count()):
        for output in cells.nth(k).locator(".jp-OutputArea-output").all():
            mime = output.get_attribute("data-mime-type") or ""
            text = output.inner_text()
            if "stderr" in mime or ERROR_TEXT.search(text) or WIDGET_AS_TEXT.search(text):
                problems.append((k + 1, f"[{mime}] {text[:300]}"))
    return problems


def panels(page):
    """The rendered widget panels: the ipywidgets VBoxes that hold a slider, in page order."""
    return page.locator(".jp-OutputArea-output > .widget-vbox:has(.widget-slider)")


def panel_text(panel):
    """What the panel printed: the stdout text inside its Output widget."""
    return "\n".join(panel.locator(".widget-output [data-mime-type='application/vnd.jupyter.stdout']")
                     .all_inner_texts())


def panel_images(panel):
    """The signature (:data:`_SIGNATURE`) of every figure ``<img>``'s ``src`` in the panel's Output widget."""
    return image_signatures(panel.locator(".widget-output img"))


def image_signatures(images):
    """The signatures (:data:`_SIGNATURE`) of the ``src`` of the ``<img>`` elements a locator finds."""
    return images.evaluate_all(f"imgs => imgs.map(i => ({_SIGNATURE})(i.getAttribute('src') || ''))")


def slider(panel, label):
    """The panel's slider whose label starts with ``label``."""
    return panel.locator(".widget-slider").filter(
        has=panel.page.locator(".widget-label", has_text=re.compile("^" + re.escape(label))))


def readout(control):
    """A slider's value as its readout shows it (a minus sign may be U+2212)."""
    return float(control.locator(".widget-readout").inner_text().replace("\u2212", "-"))


def press(control, key, times=1):
    """Focus the slider's handle and press ``key`` (e.g. ``"ArrowRight"``) ``times`` times."""
    handle = control.locator(".noUi-handle")
    handle.focus()
    for _ in range(times):
        handle.press(key)


def drag(page, control, fraction):
    """Drag the slider's handle by ``fraction`` of the track's width with the mouse (press, move, release)."""
    handle = control.locator(".noUi-handle").bounding_box()
    track = control.locator(".noUi-base").bounding_box()
    x, y = handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + fraction * track["width"], y, steps=8)
    page.mouse.up()


def wait_for_new_result(panel, before, timeout_s=60, settle_s=0.6):
    """Wait until the panel's text and figures differ from ``before`` and stay put for ``settle_s``.

    Parameters
    ----------
    panel : playwright Locator
    before : tuple of (str, list of str)
        ``(panel_text(panel), panel_images(panel))`` before the change.

    Returns
    -------
    tuple of (str, list of str)
        The new text and image sources.
    """
    deadline = time.monotonic() + timeout_s
    seen, since = None, None
    while time.monotonic() < deadline:
        now = (panel_text(panel), panel_images(panel))
        complete = now[0] and len(now[1]) == len(before[1])
        if complete and now[0] != before[0] and now[1] != before[1]:
            if now != seen:
                seen, since = now, time.monotonic()
            elif time.monotonic() - since >= settle_s:
                return now
        time.sleep(0.1)
    raise AssertionError(f"the panel did not show a new text and figure within {timeout_s} s; it shows:\n"
                         f"{panel_text(panel)}")


class RedrawTimer:
    """Time, in the page's own clock, from a slider input (key press, mouse release) to the new figures.

    ``start(element, selector)`` installs the observer on the figures ``selector`` finds under
    ``element`` (a panel's Output by default); after an action and the wait for its result,
    ``measure(kind, images_before)`` (their signatures, :func:`panel_images`) takes the last input
    event and the first moment the page again shows as many figures as before, all new, and records
    the seconds between.
    """

    def __init__(self, page, notebook):
        self.page, self.notebook = page, notebook
        self.samples = []

    def start(self, element, selector=".widget-output img"):
        element.evaluate(_WATCH, selector)

    def measure(self, kind, images_before):
        log = self.page.evaluate("() => { const l = window.__ledlibRedraw; const c = JSON.parse(JSON.stringify(l));"
                                 " l.events.length = 0; l.changes.length = 0; return c; }")
        inputs = [e["t"] for e in log["events"] if e["type"] == ("pointerup" if kind == "drag" else "keydown")]
        old = set(images_before)
        done = [c["t"] for c in log["changes"]
                if inputs and c["t"] > inputs[-1] and len(c["srcs"]) == len(images_before)
                and not old & set(c["srcs"])]
        if not inputs or not done:
            return None
        seconds = (done[0] - inputs[-1]) / 1000
        self.samples.append({"notebook": self.notebook, "input": kind, "seconds": round(seconds, 4)})
        return seconds


def summarize(samples):
    """Per notebook: count, min, median and max of the redraw times, s."""
    by_notebook = {}
    for sample in samples:
        by_notebook.setdefault(sample["notebook"], []).append(sample["seconds"])
    return {name: {"n": len(times), "min_s": min(times), "median_s": round(statistics.median(times), 4),
                   "max_s": max(times)} for name, times in sorted(by_notebook.items())}


def numbers(text):
    """Every number in a text, as floats.

    >>> numbers("tool at x = 0.900 m, y = -0.000 m, z = 1e-3 m")
    [0.9, -0.0, 0.001]
    """
    return [float(v) for v in re.findall(NUMBER, text)]
