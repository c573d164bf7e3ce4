"""A sizing's tables, its CSV (one row per joint) and a self-contained HTML report.

The HTML report is one file an engineer can attach to a design review: the inputs and
assumptions, the requirements, the selected drives with the margin of every check, and the
figures embedded as base64 PNG (no external file, script or style sheet). The figures are
given to :func:`report_html` already drawn (:func:`ledlib.ui.sizing_figures.report_figures` draws
them: plotting lives in ``viz``, above this layer).
"""

import base64
import html
import io
import re

import numpy as np
import pandas as pd

from ..errors import LedlibError
from .alternatives import alternatives_table
from .checks import CHECK_KEYS, CHECKS
from .drive_checks import DRIVE_CHECK_KEYS

#: The CSV's columns, in order (joint-side figures are those of the arm carrying the selected drives).
CSV_COLUMNS = ("joint", "peak_torque_Nm", "rms_torque_Nm", "average_torque_Nm", "peak_speed_rad_s",
               "average_speed_rad_s", "peak_power_W", "regenerated_energy_J", "gear", "gear_ratio", "motor",
               "motor_peak_torque_Nm", "motor_rms_torque_Nm", "motor_peak_speed_rpm", "drive_mass_kg",
               "reflected_inertia_kgm2", "tightest_margin", "tightest_check", "feasible",
               *(f"margin_{key}" for key in CHECK_KEYS if key not in DRIVE_CHECK_KEYS), "infeasible_reason",
               # issue 21's drive figures and the drive checks' margins, after today's columns
               "current_limit_A", "peak_current_A", "rms_current_A", "peak_voltage_V", "winding_temperature_C",
               "natural_frequency_Hz", "source", *(f"margin_{key}" for key in DRIVE_CHECK_KEYS))
#: The drive figures of :class:`~ledlib.sizing.selection.JointSelection` the CSV carries (empty where unknown).
DRIVE_FIGURES = ("current_limit_A", "peak_current_A", "rms_current_A", "peak_voltage_V", "winding_temperature_C",
                 "natural_frequency_Hz", "source")
#: What a text cell may not start with in a CSV: a spreadsheet would run it as a formula (OWASP, CSV injection).
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def selection_table(result):
    """One row per joint: requirements, the selected pair, its tightest margin (the CSV's columns).

    Examples
    --------
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> table = selection_table(size_arm(s, case_trajectories(s.robot), load_catalog()))
    >>> tuple(table.columns) == CSV_COLUMNS, table["gear"].tolist()[1]
    (True, 'CSG-20-160-2UH')
    """
    req = result.requirements
    rows = []
    for k, sel in enumerate(result.selections):
        margins = {f"margin_{c.key}": c.margin for c in sel.checks} or {f"margin_{key}": np.nan for key in CHECK_KEYS}
        rows.append({"joint": sel.joint, "peak_torque_Nm": req.peak_torque_Nm[k], "rms_torque_Nm": req.rms_torque_Nm[k],
                     "average_torque_Nm": req.average_torque_Nm[k], "peak_speed_rad_s": req.peak_speed_rad_s[k],
                     "average_speed_rad_s": req.average_speed_rad_s[k], "peak_power_W": req.peak_power_W[k],
                     "regenerated_energy_J": req.regenerated_energy_J[k], "gear": sel.gear,
                     "gear_ratio": sel.gear_ratio,
                     "motor": sel.motor, "motor_peak_torque_Nm": sel.motor_peak_torque_Nm,
                     "motor_rms_torque_Nm": sel.motor_rms_torque_Nm, "motor_peak_speed_rpm": sel.motor_peak_speed_rpm,
                     "drive_mass_kg": sel.drive_mass_kg, "reflected_inertia_kgm2": sel.reflected_inertia_kgm2,
                     "tightest_margin": sel.tightest_margin, "tightest_check": sel.tightest_check,
                     "feasible": sel.feasible, **margins, "infeasible_reason": "" if sel.feasible else sel.reason,
                     **{name: getattr(sel, name) for name in DRIVE_FIGURES}})
    return pd.DataFrame(rows, columns=list(CSV_COLUMNS))


def braking_table(result):
    """Per cycle, what the drives return to a shared DC bus (:func:`~ledlib.sizing.drive_limits.bus_duty`).

    From the mechanical power at the motor shafts ``T_m ω_m`` (gear losses in T_m; the copper
    losses, which lessen what returns, left out: an upper bound), on a bus at the highest supply
    voltage of the selected drives, allowed to rise 10 %. ``drives_returned_energy_J``: what the
    drives return each on its own (summed); ``returned_energy_J``: what the bus gets back once
    one drive's braking feeds another. Empty when a joint has no pair.

    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> table = braking_table(size_arm(s, case_trajectories(s.robot), load_catalog()))
    >>> table["cycle"].tolist(), float(table["bus_voltage_V"].iloc[0])
    (['case 1', 'case 2'], 48.0)
    """
    from .drive_limits import DriveRules, bus_duty

    columns = ["cycle", "drives_returned_energy_J", "returned_energy_J", "peak_regenerative_W", "stored_energy_J",
               "capacitance_F", "resistor_average_W", "bus_voltage_V"]
    if not result.feasible or not result.series:
        return pd.DataFrame(columns=columns)
    voltage = max(sel.supply_voltage_V for sel in result.selections)
    rows = []
    for k, cycle in enumerate(result.series[0]):
        power = np.stack([s[k]["motor_torque_Nm"] * s[k]["motor_speed_rpm"] * np.pi / 30 for s in result.series], 1)
        duty = bus_duty(power, cycle["t_s"], voltage, DriveRules().bus_voltage_rise_fraction)
        rows.append({"cycle": cycle["cycle"], "drives_returned_energy_J": float(duty.drive_returned_energy_J.sum()),
                     "returned_energy_J": duty.returned_energy_J,
                     "peak_regenerative_W": duty.peak_regenerative_W, "stored_energy_J": duty.stored_energy_J,
                     "capacitance_F": duty.capacitance_F, "resistor_average_W": duty.resistor_average_W,
                     "bus_voltage_V": voltage})
    return pd.DataFrame(rows, columns=columns)


def assumptions_table(result):
    """Per joint what its drive's checks assumed: η, T_max, T_amb, supply, stiffness and its model, the rating.

    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> table = assumptions_table(size_arm(s, case_trajectories(s.robot), load_catalog()))
    >>> table.iloc[0, 1:5].tolist(), table.loc[0, "stiffness_model"].split(" (")[0]
    ([0.7, 125.0, 40.0, 48.0], 'K3')
    """
    d, rows = result.rules.drive, []
    for sel in result.selections:
        basis = {c.key: c.basis for c in sel.checks}
        motor = sel.motor_record or {}
        rows.append({"joint": sel.joint, "gear_efficiency": sel.gear_efficiency,
                     "max_winding_temperature_C": d.max_winding_temperature_C,
                     "ambient_temperature_C": d.ambient_temperature_C, "supply_voltage_V": sel.supply_voltage_V,
                     "stiffness_Nm_per_rad": sel.stiffness_Nm_per_rad,
                     "stiffness_model": basis.get("joint_natural_frequency", ""),
                     "continuous_rating": f"{motor['continuous_rating']}: {motor['continuous_torque_definition']}"
                     if motor else ""})
    return pd.DataFrame(rows)


def checks_table(result):
    """Every check of every selected pair: one row per joint and check (long format).

    Columns ``joint, check, what, required, limit, unit, margin, status, basis``; ``required``
    includes the safety factor.

    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> table = checks_table(size_arm(s, case_trajectories(s.robot), load_catalog()))
    >>> len(table), sorted(set(table["status"]))
    (60, ['pass'])
    """
    rows = [{"joint": sel.joint, "check": c.key, "what": c.what, "required": c.required, "limit": c.limit,
             "unit": c.unit, "margin": c.margin, "status": c.status, "basis": c.basis}
            for sel in result.selections for c in sel.checks]
    return pd.DataFrame(rows, columns=["joint", "check", "what", "required", "limit", "unit", "margin", "status",
                                       "basis"])


def history_table(result):
    """The mass loop round by round: the drive masses the arm carried and the pairs chosen.

    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> table = history_table(size_arm(s, case_trajectories(s.robot), load_catalog()))
    >>> table[table["joint"] == 3]["drive_kg_carried"].round(3).tolist()   # assumed, then selected
    [2.6, 1.393, 1.233]
    """
    rows = []
    for h in result.history:
        for k, (mass, gear, motor) in enumerate(zip(h["drive_kg"], h["gears"], h["motors"], strict=True)):
            rows.append({"round": h["round"], "joint": k + 1, "drive_kg_carried": mass, "gear": gear, "motor": motor})
    return pd.DataFrame(rows)


def shown_path(path):
    """A path inside the project as ``data/...`` (relative to the root), any other as given.

    >>> from ledlib.files import DATA_DIR
    >>> shown_path(DATA_DIR / "robots" / "paper_arm.toml")
    'data/robots/paper_arm.toml'
    """
    from pathlib import Path

    from ..files import DATA_DIR

    if not path:
        return ""
    try:
        return str(Path(path).resolve().relative_to(DATA_DIR.parent.resolve()))
    except (ValueError, OSError):
        return str(path)


def summary(result):
    """The text the command prints: status, requirements, selected pairs with margins, reasons.

    Examples
    --------
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> print(summary(size_arm(s, case_trajectories(s.robot), load_catalog())).splitlines()[0])  # doctest: +ELLIPSIS
    sizing of data/robots/paper_arm.toml against case 1 + case 2: converged in 3 rounds: round 3 chose ...
    """
    table = selection_table(result)
    number = lambda x: f"{x:.4g}"  # noqa: E731
    lines = [f"sizing of {shown_path(result.source) or 'the robot'} against {result.requirements.cycle}: "
             f"{result.status}", "",
             "requirements at the joints (arm carrying the selected drives):",
             table[["joint", "peak_torque_Nm", "rms_torque_Nm", "average_torque_Nm", "peak_speed_rad_s",
                    "peak_power_W", "regenerated_energy_J"]].to_string(index=False, float_format=number),
             "", "selected drives (lightest feasible pair; margin 0.2 = 20 % spare on the tightest check):",
             table[["joint", "gear", "gear_ratio", "motor", "motor_peak_torque_Nm", "motor_rms_torque_Nm",
                    "motor_peak_speed_rpm", "drive_mass_kg", "tightest_margin", "tightest_check"]]
             .to_string(index=False, float_format=number),
             "", "drive figures (empty: the catalog lacks what they need; margins as above):",
             table[["joint", "current_limit_A", "margin_drive_current_limit", "winding_temperature_C",
                    "margin_motor_winding_temperature", "peak_voltage_V", "margin_motor_voltage",
                    "natural_frequency_Hz", "margin_joint_natural_frequency"]]
             .to_string(index=False, float_format=number, na_rep="")]
    for sel in result.selections:
        if not sel.feasible:
            lines.append(f"joint {sel.joint}: {sel.reason or 'not feasible'}")
        unknown = [c.what for c in sel.checks if c.status == "unknown"]
        if unknown:
            lines.append(f"joint {sel.joint}: unknown (catalog figure missing): {', '.join(unknown)}")
    lines += ["", "assumptions:"] + [f"  {note}" for note in result.notes]
    return "\n".join(lines)


def write_csv(result, path):
    """Write :func:`selection_table` as CSV (atomically, :func:`ledlib.outputs.write_text_safely`);
    ``path`` may be a text stream. Returns ``path``. A text cell a spreadsheet would run as a
    formula gets a leading ``'`` (:func:`spreadsheet_text`).

    >>> import io
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> text = write_csv(size_arm(s, case_trajectories(s.robot), load_catalog()), io.StringIO()).getvalue()
    >>> text.splitlines()[0].split(",")[:3], len(text.splitlines())
    (['joint', 'peak_torque_Nm', 'rms_torque_Nm'], 5)
    """
    from ..outputs import write_text_safely

    table = selection_table(result)
    for column in ("gear", "motor", "tightest_check", "infeasible_reason", "source"):  # text: never a formula
        table[column] = table[column].map(spreadsheet_text)

    def save(handle):  # what write_text_safely calls with the open file
        table.to_csv(handle, index=False, lineterminator="\n", float_format="%.6g")

    if hasattr(path, "write"):
        save(path)
        return path
    return write_text_safely(path, save)


def write_table_csv(table, text_columns):
    """A table as CSV text, each of ``text_columns`` through :func:`spreadsheet_text` (never a formula).

    >>> write_table_csv(pd.DataFrame({"gear": ["=1+2"], "x": [0.5]}), ["gear"]).splitlines()
    ['gear,x', "'=1+2,0.5"]
    """
    table = table.copy()
    for column in text_columns:
        table[column] = table[column].map(spreadsheet_text)
    return table.to_csv(index=False, lineterminator="\n", float_format="%.6g")


def spreadsheet_text(cell):
    """A text cell as a spreadsheet shows it and never runs it: a leading ``'`` before :data:`FORMULA_STARTS`.

    >>> spreadsheet_text("=1+2"), spreadsheet_text("@SUM(A1)"), spreadsheet_text("CSG-20-160-2UH")
    ("'=1+2", "'@SUM(A1)", 'CSG-20-160-2UH')
    """
    return "'" + cell if isinstance(cell, str) and cell.startswith(FORMULA_STARTS) else cell


def figure_png(fig, dpi=100):
    """A matplotlib Figure as base64 PNG text (for an ``<img src="data:...">``).

    >>> from matplotlib.figure import Figure
    >>> base64.b64decode(figure_png(Figure(figsize=(1, 1))))[:4]
    b'\\x89PNG'
    """
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def png_text(figure):
    """:func:`figure_png` of a Figure, or a figure's PNG already as base64 text, checked to be only that.

    >>> png_text("iVBORw0KGgo=")
    'iVBORw0KGgo='
    >>> png_text('x" onerror="alert(1)')
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: png_text: a PNG given as text must be base64 (A-Z a-z 0-9 + / =), got 'x" onerror="'...
    """
    if not isinstance(figure, str):
        return figure_png(figure)
    if not re.fullmatch(r"[A-Za-z0-9+/=]*", figure):
        raise LedlibError(f"png_text: a PNG given as text must be base64 (A-Z a-z 0-9 + / =), got {figure[:12]!r}...")
    return figure


_STYLE = """body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}
table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0 1.5em}th,td{border:1px solid #bbb;padding:2px 6px}
th{background:#eee}td.fail{background:#f8d0d0}td.unknown{background:#fff2c0}img{max-width:100%}
.note{color:#555;font-size:0.9em}"""


def _table_html(frame, float_format="{:.4g}"):
    return frame.to_html(index=False, escape=True, float_format=float_format.format, na_rep="", border=0)


def report_html(result, figures=(), inputs=None, title="Actuator sizing report"):
    """The report as one self-contained HTML document (str).

    Parameters
    ----------
    result : SizingResult
    figures : sequence of (str, matplotlib.figure.Figure or str)
        Caption and figure, embedded as base64 PNG in this order; a figure already drawn may be
        given as its PNG (:func:`figure_png`'s text, :func:`png_text`).
    inputs : dict of str to str, optional
        What was sized (robot, workcell, trajectories, catalog...), listed first.

    Examples
    --------
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> page = report_html(size_arm(s, case_trajectories(s.robot), load_catalog()), inputs={"robot": "paper arm"})
    >>> page.startswith("<!DOCTYPE html>"), "CSG-20-160-2UH" in page, "<script" in page
    (True, True, False)
    """
    esc = html.escape
    parts = [f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{esc(title)}</title>"
             f"<style>{_STYLE}</style></head><body><h1>{esc(title)}</h1>"]
    if inputs:
        parts.append("<h2>Inputs</h2><ul>" + "".join(f"<li><b>{esc(k)}</b>: {esc(str(v))}</li>"
                                                     for k, v in inputs.items()) + "</ul>")
    parts.append(f"<p><b>Mass loop</b>: {esc(result.status)}. "
                 f"{'Every joint has a feasible pair.' if result.feasible else 'Some joint has no feasible pair.'}</p>")
    for sel in result.selections:
        if not sel.feasible:
            parts.append(f"<p class=\"note\">joint {sel.joint}: {esc(sel.reason)}</p>")
    table = selection_table(result)
    parts.append("<h2>Requirements at the joints</h2><p class=\"note\">Worst over the cycles, of the arm carrying the "
                 "selected drives.</p>" + _table_html(table[list(CSV_COLUMNS[:8])]))
    parts.append("<h2>Selected drives</h2><p class=\"note\">The lightest pair passing every check; margin = "
                 "limit / required − 1 (0.2 = 20 % spare), the required value including its safety factor.</p>"
                 + _table_html(table[["joint", "gear", "gear_ratio", "motor", "motor_peak_torque_Nm",
                                      "motor_rms_torque_Nm", "motor_peak_speed_rpm", "drive_mass_kg",
                                      "reflected_inertia_kgm2", "tightest_margin", "tightest_check"]]))
    parts.append("<h2>Drive figures</h2><p class=\"note\">Current limit (set the servo amplifier to it: it protects "
                 "the gear), the cycle's peak and RMS current, peak voltage, steady winding temperature and lowest "
                 "natural frequency; empty where the catalog lacks what they need (never invented).</p>"
                 + _table_html(table[["joint", *DRIVE_FIGURES[:-1], *(f"margin_{k}" for k in DRIVE_CHECK_KEYS)]])
                 + "<h3>Sources</h3>" + _table_html(table[["joint", "gear", "motor", "source"]]))
    braking = braking_table(result)
    if len(braking):
        parts.append("<h2>Braking on a shared DC bus</h2><p class=\"note\">" + esc(braking_table.__doc__.split(
            "\n\n")[1].replace("\n   ", "")) + "</p>" + _table_html(braking))
    others = alternatives_table(result)
    if len(others):
        parts.append("<h2>Runner-ups</h2><p class=\"note\">The next lightest feasible pairs per joint.</p>"
                     + _table_html(others))
    checks = checks_table(result)
    if len(checks):
        body = checks.to_html(index=False, escape=True, float_format="{:.4g}".format, na_rep="", border=0)
        for status in ("fail", "unknown"):  # mark the cells a reviewer must look at
            body = body.replace(f"<td>{status}</td>", f"<td class=\"{status}\">{status}</td>")
        parts.append("<h2>Every check</h2>" + body)
    if result.history:
        parts.append("<h2>The mass loop</h2>" + _table_html(history_table(result)))
    for caption, fig in figures:
        png = png_text(fig)
        parts.append(f"<figure><img alt=\"{esc(caption)}\" src=\"data:image/png;base64,{png}\">"
                     f"<figcaption>{esc(caption)}</figcaption></figure>")
    parts.append("<h2>Assumptions</h2><p class=\"note\">Per drive: the gear efficiency η, winding limit and ambient, "
                 "supply, the gear's torsional stiffness (motor side held) and the motor's continuous rating.</p>"
                 + _table_html(assumptions_table(result)) + "<ul>"
                 + "".join(f"<li>{esc(n)}</li>" for n in result.notes) + "</ul>")
    parts.append("<p class=\"note\">Checks: " + "; ".join(esc(what) for _, what, _ in CHECKS) + ".</p></body></html>\n")
    return "".join(parts)


def write_report(result, path, figures=(), inputs=None):
    """Write :func:`report_html` to ``path`` atomically; returns ``path``.

    >>> import pathlib, tempfile
    >>> from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
    >>> s = load_structure()
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "sizing.html"
    >>> write_report(size_arm(s, case_trajectories(s.robot), load_catalog()), out).read_text()[:15]
    '<!DOCTYPE html>'
    """
    from ..outputs import write_text_safely

    page = report_html(result, figures, inputs)
    return write_text_safely(path, lambda handle: handle.write(page))
