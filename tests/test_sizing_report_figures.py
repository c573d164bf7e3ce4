"""The sizing report's drive figures (issue 21 item 7): torque–speed envelopes with the operating points,
current and voltage against time, winding temperatures, and the report that embeds them.

Expected values come from the trajectory (Newton–Euler joint torques) and the catalog files read here
with pandas, by the formulas of the selection procedure, not from the sizing's own series.
"""

import dataclasses
import html
import math

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from ledlib.files import DATA_DIR
from ledlib.sizing import case_trajectories, load_catalog, load_structure, size_arm
from ledlib.sizing.catalogs import load_catalogs
from ledlib.sizing.checks import Rules
from ledlib.sizing.report import figure_png, report_html
from ledlib.ui.sizing_figures import report_figures
from ledlib.viz.drive import plot_current_voltage, plot_torque_speed_envelope, plot_winding_temperatures

ALPHA_CU = 0.0039  # 1/K, copper (procedure §7)
MGDB_MAXON = DATA_DIR / "actuators" / "mgdb" / "Maxon" / "maxon_motors.csv"


@pytest.fixture(scope="module")
def todays():
    """The paper arm as its robot file has it (no drive-mass loop), on today's catalog: frameless motors."""
    robot = load_structure().robot
    cycles = case_trajectories(robot)
    return robot, cycles, size_arm(None, cycles, load_catalog(), robot=robot)


@pytest.fixture(scope="module")
def whole():
    """The default arm on every catalog, unknown figures accepted: maxon motors with every electrical figure
    at joints 1 and 4, motors lacking some (no R_th2, no I_0) at 2 and 3."""
    s = load_structure()
    return size_arm(s, case_trajectories(s.robot), load_catalogs(), Rules(accept_unknown=True))


def _labels(artists):
    return [a.get_label() for a in artists]


def test_operating_points_drawn_are_the_motor_torques_and_speeds_of_the_trajectory(todays):
    """T_m = T/(N η) (T q̇ ≥ 0) or T η/N, + (J_m + J_in) N q̈; 0 while held; n_m = N q̇, from the catalog rows."""
    robot, cycles, result = todays
    gears = pd.read_csv(DATA_DIR / "actuators" / "strain_wave_gears.csv").set_index("id")
    motors = pd.read_csv(DATA_DIR / "actuators" / "servo_motors.csv").set_index("id")
    eta = Rules().strain_wave_efficiency
    for j, (series, sel) in enumerate(zip(result.series, result.selections, strict=True)):
        drawn = plot_torque_speed_envelope(Figure().subplots(), series, sel, result.rules.drive)
        gear, motor = gears.loc[sel.gear], motors.loc[sel.motor]
        N = float(gear["ratio"])
        J = (motor["rotor_inertia_kgcm2"] + np.nan_to_num(gear["input_inertia_kgcm2"])) * 1e-4
        for cycle, points in zip(cycles, drawn[:len(cycles)], strict=True):
            T = robot.inverse_dynamics(cycle.q, cycle.qd, cycle.qdd, method="newton-euler")[:, j]
            qd, qdd = cycle.qd[:, j], cycle.qdd[:, j]
            torque = np.where(cycle.holding[:, j], 0.0, np.where(T * qd >= 0, T / (N * eta), T * eta / N) + J * N * qdd)
            assert points.get_label() == cycle.name
            np.testing.assert_allclose(points.get_ydata(), np.abs(torque), rtol=1e-6, atol=1e-9)
            np.testing.assert_allclose(points.get_xdata(), np.abs(N * qd) * 30 / math.pi, rtol=1e-9, atol=1e-9)


def test_a_motor_lacking_electrical_figures_draws_no_invented_line(todays):
    """Frameless TBMS rows give no k_t, R, R_th or I_0: no thermal or voltage line, no current or voltage curve,
    and the axes say so; the printed peak, the continuous rating and the speed limit are drawn."""
    _, _, result = todays
    sel, series = result.selections[1], result.series[1]
    ax = Figure().subplots()
    labels = _labels(plot_torque_speed_envelope(ax, series, sel, result.rules.drive))
    motor = pd.read_csv(DATA_DIR / "actuators" / "servo_motors.csv").set_index("id").loc[sel.motor]
    assert not any(label.startswith(("thermal", "voltage")) for label in labels)
    assert f"peak {motor['peak_torque_Nm']:.3g} N·m" in labels
    assert f"continuous {motor['nominal_continuous_torque_Nm']:.3g} N·m, as printed" in labels
    assert f"speed limit {motor['nominal_speed_rpm']:.0f} rpm" in labels
    note = ax.get_legend().get_title().get_text()
    assert "thermal line unknown" in note and "voltage line unknown" in note and "R_th2_K_per_W" in note
    current, voltage = Figure().subplots(2, 1)
    drawn = plot_current_voltage(current, voltage, series, sel, result.rules.drive)
    assert _labels(drawn) == [f"current limit {sel.current_limit_A:.3g} A", "supply 48 V"]  # limits, no curves
    assert all("not computed" in ax.texts[0].get_text() for ax in (current, voltage))


def test_envelope_of_a_motor_with_every_figure_draws_thermal_and_voltage_lines_by_hand(whole):
    """maxon (MGDB) at joint 1: thermal line at standstill k_t √[(T_max − T_amb)/(R(T_max) R_th)], voltage line
    at standstill k_t (V/R(T_max) − I_0), both from the CSV row."""
    sel, rules = whole.selections[0], whole.rules.drive
    row = pd.read_csv(MGDB_MAXON).set_index("key").loc[sel.motor]
    hot = row["R"] * (1 + ALPHA_CU * (rules.max_winding_temperature_C - 25))
    lines = {a.get_label().split(" ")[0]: a for a in plot_torque_speed_envelope(Figure().subplots(), whole.series[0],
                                                                               sel, rules)}
    thermal = row["k_t"] * math.sqrt((rules.max_winding_temperature_C - rules.ambient_temperature_C)
                                     / (hot * (row["Rth1"] + row["Rth2"])))
    assert lines["thermal"].get_ydata()[0] == pytest.approx(thermal, rel=1e-9)
    assert lines["voltage"].get_ydata()[0] == pytest.approx(row["k_t"] * (row["V"] / hot - row["I_nl"]), rel=1e-9)
    assert "peak" not in lines  # MGDB gives no finite peak for it (Inf: not given)


def test_current_voltage_and_winding_temperature_against_hand_values(whole):
    """I = T_m/k_t + I_0 sgn ω at the peak-torque sample; the drawn maxima are the sizing's figures; the bar is
    T_w = [T_amb + k (1 − 25 α)] / (1 − k α), k = I_rms² R_25 R_th, of the hotter cycle."""
    sel, series, rules = whole.selections[0], whole.series[0], whole.rules.drive
    row = pd.read_csv(MGDB_MAXON).set_index("key").loc[sel.motor]
    current, voltage = Figure().subplots(2, 1)
    plot_current_voltage(current, voltage, series, sel, rules)
    curves = [line for line in current.get_lines() if line.get_label().startswith("case")]
    cycle = series[0]
    k = int(np.argmax(np.abs(cycle["motor_torque_Nm"])))
    omega = cycle["motor_speed_rpm"][k] * math.pi / 30
    by_hand = cycle["motor_torque_Nm"][k] / row["k_t"] + row["I_nl"] * np.sign(omega)
    assert curves[0].get_ydata()[k] == pytest.approx(abs(by_hand), rel=1e-9)
    assert max(c.get_ydata().max() for c in curves) == pytest.approx(sel.peak_current_A, rel=1e-9)
    volts = [line for line in voltage.get_lines() if line.get_label().startswith("case")]
    assert max(v.get_ydata().max() for v in volts) == pytest.approx(sel.peak_voltage_V, rel=1e-9)
    hottest = -np.inf
    for c in series:
        omega = c["motor_speed_rpm"] * math.pi / 30
        amps = c["motor_torque_Nm"] / row["k_t"] + np.where(omega != 0, row["I_nl"] * np.sign(omega), 0.0)
        dt = np.diff(c["t_s"])
        rms = math.sqrt(np.sum(dt * (amps[1:] ** 2 + amps[:-1] ** 2) / 2) / (c["t_s"][-1] - c["t_s"][0]))
        loss = rms**2 * row["R"] * (row["Rth1"] + row["Rth2"])
        hottest = max(hottest, (rules.ambient_temperature_C + loss * (1 - 25 * ALPHA_CU)) / (1 - loss * ALPHA_CU))
    bars = plot_winding_temperatures(Figure().subplots(), whole.selections, rules)
    assert bars[0].get_height() == pytest.approx(hottest, rel=1e-6)
    assert [b.get_height() for b in bars][1:3] == [0.0, 0.0]  # no R_th2 / no R_th: unknown, no bar


def test_the_report_embeds_the_drive_figures_and_the_assumptions(whole):
    figures = report_figures(whole)
    page = report_html(whole, figures)
    for caption, _ in figures:
        assert f"<figcaption>{html.escape(caption)}</figcaption>" in page
    assert page.count("data:image/png;base64,") == 6
    assert "torque–speed envelope" in page and "Current and voltage" in page and "Winding temperature" in page
    header = "".join(f"<th>{c}</th>" for c in ("gear_efficiency", "max_winding_temperature_C", "ambient_temperature_C",
                                               "supply_voltage_V", "stiffness_Nm_per_rad", "stiffness_model"))
    assert header in page.replace("\n", "").replace(" ", "")  # the assumptions table


def test_ids_are_drawn_as_written_never_as_mathtext(todays):
    """A catalog id with two $ (matplotlib's mathtext) draws literally in every drive figure."""
    _, _, result = todays
    odd = "TBMS-$\\undefinedcmd$"
    sel = dataclasses.replace(result.selections[0], motor=odd, gear=odd)
    fig = Figure(layout="constrained")
    envelope, winding = fig.subplots(1, 2)
    plot_torque_speed_envelope(envelope, result.series[0], sel, result.rules.drive)
    plot_winding_temperatures(winding, [sel], result.rules.drive)
    current, voltage = Figure().subplots(2, 1)
    plot_current_voltage(current, voltage, result.series[0], sel, result.rules.drive)
    figure_png(fig), figure_png(current.figure)  # would raise on "\\undefinedcmd" read as mathtext
    assert envelope.get_title().startswith("joint 1: TBMS-\\$") and current.get_title().endswith("\\$")
