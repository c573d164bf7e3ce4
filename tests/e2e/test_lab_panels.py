"""The notebooks' panels in a real browser: JupyterLab in headless Chromium, driven by Playwright.

What each test checks, reading only the rendered page (cell prompts and outputs, slider
readouts, a panel's printed text and its figures' ``<img>`` sources), never the kernel:

* ``test_unrun_notebooks_show_each_panels_default_figure``: every notebook with a panel,
  opened without running it (untrusted, no widget model), shows in each panel cell the panel's
  still image (its default figure) and no widget written as text;
* ``test_*_panel`` (01, 02, 05, 07, 08; 06's panel is 05's for case II): Edit ▸ Clear Outputs of
  All Cells, then Run ▸ Run All Cells through the menus runs every cell with no error, no stderr
  and no widget shown as text; the panel's sliders moved by keyboard (arrow keys or PageUp on
  the focused handle) and by dragging the handle with the mouse change the printed result the
  way the physics says:

  - 01: a base rotation q1 keeps the tool's height and distance from the axis; every pose
    printed is the forward kinematics of the angles the sliders show;
  - 02: every entry of J_i scales with the mass; J_11 = m l²/3, J_14 = −m l/2, J_44 = m;
  - 05: the peak joint-2 torque grows with the payload and with the upper-arm length l2;
  - 07: a higher bandwidth ω tracks better, a wrong model mass tracks worse;
  - 08: the selection table changes as the payload rises, and no drive gets smaller.

  and, last, at 1280×800 and at 1920×1080 no two of the panel's controls overlap and none
  reaches past the output's right edge.

Along the way each slider change's redraw time (input event to the new figure ``<img>``, in
the page's clock) is recorded in ``artifacts/redraw-times.json`` (reported, never asserted),
Run All Cells' time in ``artifacts/run-all-times.json``, and each panel is screenshotted at
1280×800 and 1920×1080 into ``artifacts/layout/`` (its geometry in ``artifacts/layout.json``).
"""

import itertools
import re
from pathlib import Path

import nbformat
import numpy as np
import pytest
from lab_ui import (
    RedrawTimer,
    drag,
    numbers,
    open_notebook,
    output_problems,
    panel_images,
    panel_text,
    panels,
    press,
    readout,
    run_all_cells,
    slider,
    wait_for_new_result,
)
from playwright.sync_api import expect

from ledlib.ui.kinematics_panels import arm_pose

ROOT = Path(__file__).resolve().parent.parent.parent
NUMBER_RE = r"-?\d+(?:\.\d+)?"
RUN_TIMEOUT_S = {"07-control-strategies.ipynb": 300, "08-actuator-sizing.ipynb": 240}  # others: 150
PANEL_CELL = re.compile(r"^panel = \w+_panel\(.*\)\npanel$", re.S)
PANEL_NOTEBOOKS = [path.name for path in sorted((ROOT / "notebooks").glob("*.ipynb"))
                   if any(cell.cell_type == "code" and PANEL_CELL.match(cell.source.strip())
                          for cell in nbformat.read(path, as_version=4).cells)]
LAYOUTS = [(1280, 800), (1920, 1080)]


@pytest.fixture
def kernels_stopped(lab_server):
    """At the test's end (after its pages closed), every kernel the server runs is shut down."""
    yield
    lab_server.shutdown_kernels()


@pytest.fixture
def lab(kernels_stopped, new_page, run_times):
    """A 1280×800 page in a fresh browser context (``page.run_times``: where Run All Cells records its time)."""
    page = new_page(1280, 800)
    page.run_times = run_times
    return page


def _workspace(request):
    return "e2e-" + re.sub(r"[^a-z0-9]+", "-", request.node.name.lower()).strip("-")


def _run_notebook(page, server, name, request, shots):
    """Open a notebook, run all its cells through the menu, check the outputs; the (single) panel."""
    open_notebook(page, server, name, _workspace(request))
    shots(page, "opened")
    page.run_times[name] = round(run_all_cells(page, RUN_TIMEOUT_S.get(name, 150)), 1)
    shots(page, "ran-all")
    assert not output_problems(page), f"{name}: outputs with an error or a widget as text: {output_problems(page)}"
    found = panels(page)
    assert found.count() == 1, f"{name}: {found.count()} panels rendered as widgets, expected 1"
    panel = found.first
    panel.scroll_into_view_if_needed()
    assert panel_text(panel) and panel_images(panel), f"{name}: the panel shows no text or no figure"
    return panel


def _change(page, panel, timer, kind, action):
    """Do ``action`` (a key press or a drag), wait for the new text and figures, time the redraw."""
    before = (panel_text(panel), panel_images(panel))
    action()
    after = wait_for_new_result(panel, before)
    timer.measure(kind, before[1])
    return after[0]


_GEOMETRY = """el => {
  const out = el.closest('.jp-OutputArea-output').getBoundingClientRect();
  const controls = Array.from(el.querySelectorAll('.widget-slider, .widget-dropdown, .widget-toggle-buttons'))
    .map(c => c.getBoundingClientRect());
  let overlapping = 0;
  controls.forEach((a, i) => controls.slice(i + 1).forEach(b => {
    const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
    const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
    if (w > 1 && h > 1) overlapping += 1;
  }));
  const pre = el.querySelector('.widget-output pre');
  const lineHeight = pre ? parseFloat(getComputedStyle(pre).lineHeight) : 0;
  return {output_width: out.width, overflow_x: el.scrollWidth - el.clientWidth,
          controls_past_edge: controls.filter(c => c.right > out.right + 1).length, controls_overlapping: overlapping,
          text_lines: pre ? pre.textContent.replace(/\\n$/, '').split('\\n').length : 0,
          text_lines_shown: pre && lineHeight ? Math.round(pre.getBoundingClientRect().height / lineHeight) : 0,
          figures: Array.from(el.querySelectorAll('.widget-output img'))
            .map(i => ({shown: [i.width, i.height], natural: [i.naturalWidth, i.naturalHeight]}))};
}"""


def _screens(page, panel, name, artifacts, layout_log):
    """Screenshot the panel at each layout, record its geometry; return the layouts whose controls collide."""
    folder = artifacts / "layout"
    folder.mkdir(exist_ok=True)
    problems = []
    for width, height in LAYOUTS:
        page.set_viewport_size({"width": width, "height": height})
        page.wait_for_timeout(700)  # JupyterLab lays out again
        panel.evaluate("el => el.scrollIntoView({block: 'start'})")
        page.wait_for_timeout(300)
        page.screenshot(path=folder / f"{name.removesuffix('.ipynb')}-{width}x{height}.png")
        geometry = panel.evaluate(_GEOMETRY)
        layout_log.setdefault(name, {})[f"{width}x{height}"] = geometry
        if geometry["controls_past_edge"] or geometry["controls_overlapping"] or geometry["overflow_x"] > 0:
            problems.append(f"{width}x{height}: {geometry['controls_overlapping']} pairs of controls overlap, "
                            f"{geometry['controls_past_edge']} reach past the output's right edge")
    page.set_viewport_size({"width": 1280, "height": 800})
    return problems


def _peaks(text, line=0):
    """``{"T1": 5.4, ...}``: the peak torques printed on a line of a panel's text."""
    return {f"T{j}": float(v) for j, v in re.findall(rf"T(\d) ({NUMBER_RE})", text.splitlines()[line])}



# -- a notebook opened without running it ----------------------------------------------------------
def _unrun_panel_problems(page, server, name, workspace, shots):
    """Open a notebook as saved; what is wrong with each panel cell's output (a list of str)."""
    cells = nbformat.read(server.root / "notebooks" / name, as_version=4).cells
    panel_cells = [k for k, cell in enumerate(cells)
                   if cell.cell_type == "code" and PANEL_CELL.match(cell.source.strip())]
    open_notebook(page, server, name, workspace, kernel=False)  # the outputs as saved, untrusted
    rendered = page.locator(".jp-NotebookPanel .jp-Notebook .jp-Cell")
    expect(rendered).to_have_count(len(cells), timeout=60_000)
    problems = []
    for k in panel_cells:
        cell = rendered.nth(k)
        cell.scroll_into_view_if_needed()
        shots(page, f"{name.removesuffix('.ipynb')}-cell-{k}")
        text = "\n".join(cell.locator(".jp-OutputArea-output").all_inner_texts())
        images = cell.locator(".jp-OutputArea-output[data-mime-type='image/png'] img")
        if "children=" in text or "Error displaying widget" in text:
            problems.append(f"{name}, cell {k}: the panel is shown as text: {text[:120]!r}")
        if images.count() != 1:
            problems.append(f"{name}, cell {k}: {images.count()} still images of the panel's default figure")
        elif min(images.first.evaluate("img => img.complete ? [img.naturalWidth, img.naturalHeight] : [0, 0]")) < 100:
            problems.append(f"{name}, cell {k}: the panel's still image is empty or tiny")
    return problems


def test_unrun_notebooks_show_each_panels_default_figure(lab, lab_server, shots, request):
    problems = []
    for name in PANEL_NOTEBOOKS:
        problems += _unrun_panel_problems(lab, lab_server, name, _workspace(request), shots)
    assert PANEL_NOTEBOOKS and not problems, "without a kernel:\n" + "\n".join(problems)


# -- 01 ---------------------------------------------------------------------------------------------
def _tool(text):
    match = re.search(rf"x = ({NUMBER_RE}) m, y = ({NUMBER_RE}) m, z = ({NUMBER_RE}) m", text)
    assert match, f"no tool position in {text!r}"
    return np.array([float(v) for v in match.groups()])


def test_joint_angles_panel(lab, lab_server, shots, request, redraw_samples, artifacts, layout_log):
    name = "01-dh-kinematics.ipynb"
    panel = _run_notebook(lab, lab_server, name, request, shots)
    timer = RedrawTimer(lab, name)
    timer.start(panel)
    q = {j: slider(panel, f"q{j}") for j in (1, 2, 3, 4)}

    def angles():
        return [readout(q[j]) for j in (1, 2, 3, 4)]

    def expected(text):
        np.testing.assert_allclose(_tool(text), arm_pose(angles())[1], atol=1.5e-3,
                                   err_msg=f"the printed tool position is not fkine of the angles {angles()}")

    start_angles, start = angles(), _tool(panel_text(panel))
    for step in range(1, 4):  # q1 up one degree at a time: the arm turns about the base axis
        text = _change(lab, panel, timer, "keyboard", lambda: press(q[1], "ArrowRight"))
        assert readout(q[1]) == pytest.approx(start_angles[0] + step)
        expected(text)
        shots(lab, f"q1-plus-{step}")
    tool = _tool(text)
    assert not np.allclose(tool[:2], start[:2], atol=1e-3)  # x, y moved ...
    assert tool[2] == pytest.approx(start[2], abs=1.5e-3)  # ... at the same height ...
    assert np.hypot(*tool[:2]) == pytest.approx(np.hypot(*start[:2]), abs=2e-3)  # ... and distance from the axis
    text = _change(lab, panel, timer, "drag", lambda: drag(lab, q[2], 0.08))
    shots(lab, "q2-dragged")
    assert readout(q[2]) > start_angles[1]
    expected(text)
    redraw_samples.extend(timer.samples)
    layout = _screens(lab, panel, name, artifacts, layout_log)
    assert not layout, f"{name}: the panel's controls collide: {layout}"


# -- 02 ---------------------------------------------------------------------------------------------
def _matrix(text):
    rows = [numbers(line) for line in text.splitlines()[1:5]]
    assert [len(row) for row in rows] == [4] * 4, f"no 4×4 J_i in {text!r}"
    return np.array(rows)


def test_link_inertia_panel(lab, lab_server, shots, request, redraw_samples, artifacts, layout_log):
    name = "02-link-inertia.ipynb"
    panel = _run_notebook(lab, lab_server, name, request, shots)
    timer = RedrawTimer(lab, name)
    timer.start(panel)
    mass, length = slider(panel, "m_i"), slider(panel, "l_i")
    m0, J0 = readout(mass), _matrix(panel_text(panel))
    assert J0[3, 3] == pytest.approx(m0)
    for step in range(1, 4):
        text = _change(lab, panel, timer, "keyboard", lambda: press(mass, "ArrowRight"))
        m = readout(mass)
        assert m == pytest.approx(m0 + 0.1 * step)
        np.testing.assert_allclose(_matrix(text), J0 * m / m0, atol=2e-4,
                                   err_msg=f"J_i at m = {m} kg is not J_i at {m0} kg times {m / m0:.4f}")
        shots(lab, f"mass-plus-{step}")
    l0 = readout(length)
    text = _change(lab, panel, timer, "drag", lambda: drag(lab, length, 0.1))
    shots(lab, "length-dragged")
    m, l = readout(mass), readout(length)
    assert l > l0
    J = _matrix(text)
    assert J[0, 0] == pytest.approx(m * l**2 / 3, abs=1e-4) and J[3, 3] == pytest.approx(m)
    assert J[0, 3] == pytest.approx(-m * l / 2, abs=1e-4) and J[3, 0] == J[0, 3]
    redraw_samples.extend(timer.samples)
    layout = _screens(lab, panel, name, artifacts, layout_log)
    assert not layout, f"{name}: the panel's controls collide: {layout}"


# -- 05, 06 -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["05-case-1-non-redundant.ipynb"])  # 06's panel is the same, for case II
def test_case_panel(lab, lab_server, shots, request, redraw_samples, artifacts, layout_log, name):
    panel = _run_notebook(lab, lab_server, name, request, shots)
    timer = RedrawTimer(lab, name)
    timer.start(panel)
    payload, l2 = slider(panel, "payload"), slider(panel, "l2")
    peaks = [_peaks(panel_text(panel))]
    assert set(peaks[0]) == {"T1", "T2", "T3", "T4"}, panel_text(panel)
    for step in range(1, 3):
        text = _change(lab, panel, timer, "keyboard", lambda: press(payload, "ArrowRight"))
        assert readout(payload) == pytest.approx(0.1 * step)
        peaks.append(_peaks(text))
        shots(lab, f"payload-plus-{step}")
    joint2 = [p["T2"] for p in peaks]
    assert all(b > a for a, b in itertools.pairwise(joint2)), f"peak T2 against payload 0, 0.1, 0.2 kg: {joint2}"
    assert all(peaks[-1][j] >= peaks[0][j] for j in peaks[0]), f"a peak fell as the payload rose: {peaks}"
    l2_before, before = readout(l2), peaks[-1]
    text = _change(lab, panel, timer, "drag", lambda: drag(lab, l2, 0.1))
    shots(lab, "l2-dragged")
    assert readout(l2) > l2_before
    assert "cannot build the route" not in text, text
    after = _peaks(text)
    assert after["T2"] > before["T2"], f"peak T2 at l2 = {l2_before} m: {before['T2']}, at {readout(l2)} m: {after}"
    m4 = slider(panel, "m4")
    m4_before, before = readout(m4), after
    text = _change(lab, panel, timer, "drag", lambda: drag(lab, m4, 0.7))   # the hand ~2.8 kg heavier: joint 4's
    shots(lab, "m4-dragged")                                                # torque leaves its axis, which widens
    assert readout(m4) > m4_before + 2.0
    after = _peaks(text)
    assert after["T2"] > before["T2"] and after["T3"] > before["T3"], f"m4 {m4_before} -> {readout(m4)} kg: {after}"
    redraw_samples.extend(timer.samples)
    layout = _screens(lab, panel, name, artifacts, layout_log)
    assert not layout, f"{name}: the panel's controls collide: {layout}"


# -- 07 ---------------------------------------------------------------------------------------------
def _peak_errors(text):
    line = next(line for line in text.splitlines() if line.startswith("peak error (mrad)"))
    return {f"q{j}": float(v) for j, v in re.findall(rf"q(\d) ({NUMBER_RE})", line)}


def test_control_panel(lab, lab_server, shots, request, redraw_samples, artifacts, layout_log):
    name = "07-control-strategies.ipynb"
    panel = _run_notebook(lab, lab_server, name, request, shots)
    timer = RedrawTimer(lab, name)
    timer.start(panel)
    omega, masses = slider(panel, "ω"), slider(panel, "model masses")
    omega0, errors = readout(omega), [_peak_errors(panel_text(panel))]
    for key, expected in (("PageUp", omega0 + 5),):  # PageUp: five steps at once
        text = _change(lab, panel, timer, "keyboard", lambda key=key: press(omega, key))
        assert readout(omega) == pytest.approx(expected)
        errors.append(_peak_errors(text))
        shots(lab, f"omega-{expected:g}")
    for joint in ("q2", "q3"):  # the joints that move along 7..9
        series = [e[joint] for e in errors]
        assert all(b < a for a, b in itertools.pairwise(series)), f"peak error {joint} against ω: {series}"
    before = errors[-1]
    text = _change(lab, panel, timer, "drag", lambda: drag(lab, masses, 0.15))
    shots(lab, "mismatch-dragged")
    assert readout(masses) > 0
    after = _peak_errors(text)
    assert after["q2"] > before["q2"] and after["q3"] > before["q3"], f"a wrong model: {before} -> {after}"
    redraw_samples.extend(timer.samples)
    layout = _screens(lab, panel, name, artifacts, layout_log)
    assert not layout, f"{name}: the panel's controls collide: {layout}"


# -- 08 ---------------------------------------------------------------------------------------------
def _selection(text):
    """``{joint: (gear, motor)}`` from the selection table the panel prints."""
    lines = text.splitlines()
    header = next(k for k, line in enumerate(lines) if line.split()[:1] == ["joint"])
    columns = lines[header].split()
    rows = {}
    for line in lines[header + 1:]:
        cells = line.split()
        if not cells or not cells[0].isdigit():
            break
        rows[int(cells[0])] = (cells[columns.index("gear")], cells[columns.index("motor")])
    assert rows, f"no selection table in {text!r}"
    return rows


def _sizes(selection):
    """Per joint, the gear's size and the motor's frame number (CSG-17-100 → 17, TBMS-6013 → 6013)."""
    return {joint: (int(re.search(r"-(\d+)-", gear).group(1)), int(re.search(r"(\d{3,})", motor).group(1)))
            for joint, (gear, motor) in selection.items()}


def test_sizing_panel(lab, lab_server, shots, request, redraw_samples, artifacts, layout_log):
    name = "08-actuator-sizing.ipynb"
    panel = _run_notebook(lab, lab_server, name, request, shots)
    timer = RedrawTimer(lab, name)
    timer.start(panel)
    payload = slider(panel, "payload")
    tables = [_selection(panel_text(panel))]
    text = _change(lab, panel, timer, "keyboard", lambda: press(payload, "PageUp"))  # five steps at once
    assert readout(payload) == pytest.approx(0.5)
    tables.append(_selection(text))
    shots(lab, "payload-0.5")
    assert tables[-1] != tables[0], f"the selection at 0.5 kg is the one at 0 kg: {tables[0]}"
    for step in (1, 2):  # more samples of the redraw: one arrow step each
        tables.append(_selection(_change(lab, panel, timer, "keyboard", lambda: press(payload, "ArrowRight"))))
        assert readout(payload) == pytest.approx(0.5 + 0.1 * step)
    text = _change(lab, panel, timer, "drag", lambda: drag(lab, payload, 0.3))
    shots(lab, "payload-dragged")
    assert readout(payload) >= 1.5
    tables.append(_selection(text))
    assert tables[-1] != tables[-2], f"the selection at {readout(payload)} kg is the one at 0.7 kg: {tables[-1]}"
    for lighter, heavier in itertools.pairwise(tables):
        assert all(h >= w for joint in lighter for h, w in zip(_sizes(heavier)[joint], _sizes(lighter)[joint],
                                                               strict=True)), f"a drive got smaller: {tables}"
    redraw_samples.extend(timer.samples)
    layout = _screens(lab, panel, name, artifacts, layout_log)
    assert not layout, f"{name}: the panel's controls collide: {layout}"
