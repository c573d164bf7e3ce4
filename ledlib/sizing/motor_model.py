"""The motor as an electrical and thermal machine: current, voltage, winding temperature, continuous torque.

Section 7 of the selection procedure (``reference/actuator_selection_procedure.md``, after maxon's
"the motor as an energy converter"), for a motor whose catalog gives k_t, R, V and R_th:

=================================  ===========================================================
current for a motor torque T_m     I = T_m / k_t + I_0 sgn ω   (I_0: no-load current, friction and iron losses)
terminal voltage                   U = R(T_w) I + k_e ω (+ L dI/dt), k_e = k_t in SI unless given
winding resistance                 R(T_w) = R_25 (1 + α_Cu (T_w − 25 °C)), α_Cu = 0.0039 1/K
steady winding temperature         T_w = T_amb + I_rms² R(T_w) (R_th1 + R_th2), linear in T_w:
                                   T_w = [T_amb + k (1 − 25 α)] / (1 − k α), k = I_rms² R_25 R_th;
                                   **thermal runaway** where k α ≥ 1 (no steady state)
maximum continuous current         I_cont = √[(T_max − T_amb) / (R(T_max) R_th)]
=================================  ===========================================================

Samples run along axis 0 (``(N,)`` or ``(N, k)``); catalog figures broadcast against them and
may be NaN (not given), which makes the result NaN (unknown), never a pass. Torques N·m, speeds
rad/s (motor side), currents A, voltages V, resistances Ω, temperatures °C, thermal resistances K/W.
The model is copper losses only: it leaves out the iron and friction losses at speed that a
printed rating includes (the EC 45 flat check figure of §7: 3.93 A modelled, 3.21 A printed), so
where a catalog prints a rating, the rating wins and the difference is shown.
"""

from dataclasses import dataclass

import numpy as np

from ..validate import real_array
from .duty import time_weights

#: Temperature coefficient of copper's resistance, 1/K (§7).
ALPHA_CU_PER_K = 0.0039
#: The temperature catalogs give the terminal resistance at, °C.
REFERENCE_TEMPERATURE_C = 25.0


def winding_current(torque_Nm, speed_rad_s, k_t_Nm_per_A, I_0_A=0.0):
    """Motor current per sample, A: ``I = T_m / k_t + I_0 sgn ω``.

    Parameters
    ----------
    torque_Nm, speed_rad_s : array_like (N,) or (N, k)
        Motor torque (electromagnetic, at the shaft) and motor speed per sample.
    k_t_Nm_per_A, I_0_A : float or array_like
        Torque constant and no-load current (0 where friction is in the torque already).

    Examples
    --------
    >>> winding_current([0.1, 0.1, -0.1], [0.0, 50.0, 50.0], 0.05, 0.2).round(6).tolist()
    [2.0, 2.2, -1.8]
    >>> winding_current([0.1, 0.1], [0.0, 50.0], 0.05, float("nan")).tolist()  # I_0 not given: unknown moving
    [2.0, nan]
    """
    torque = real_array(torque_Nm, "torque_Nm", "winding_current")
    speed = real_array(speed_rad_s, "speed_rad_s", "winding_current")
    friction = np.where(speed != 0, np.asarray(I_0_A, dtype=float) * np.sign(speed), 0.0)  # none at standstill
    return torque / k_t_Nm_per_A + friction


def resistance_at(temperature_C, R_25_ohm):
    """Winding resistance at a winding temperature, Ω: ``R_25 (1 + α_Cu (T_w − 25 °C))``.

    >>> round(float(resistance_at(125.0, 0.608)), 5)  # EC 45 flat at its 125 °C limit
    0.84512
    """
    return np.asarray(R_25_ohm, dtype=float) * (1 + ALPHA_CU_PER_K * (np.asarray(temperature_C, dtype=float)
                                                                       - REFERENCE_TEMPERATURE_C))


def back_emf_constant(voltage_V, R_ohm, I_0_A, omega_nl_rad_s):
    """k_e from the no-load point, V·s/rad: ``(V − R I_0) / ω_nl`` (k_e = k_t in SI is the fallback).

    >>> round(float(back_emf_constant(24.0, 0.608, 0.234, 639.837703781121)), 5)  # EC 45 flat; k_t 0.0369
    0.03729
    """
    return (np.asarray(voltage_V, dtype=float) - np.asarray(R_ohm, dtype=float) * I_0_A) / omega_nl_rad_s


def terminal_voltage(current_A, speed_rad_s, k_e_V_s_per_rad, R_ohm, L_H=0.0, t_s=None):
    """Terminal voltage per sample, V: ``U = R I + k_e ω + L dI/dt``.

    Parameters
    ----------
    current_A, speed_rad_s : array_like (N,) or (N, k)
        Current and motor speed per sample.
    k_e_V_s_per_rad, R_ohm : float or array_like
        Back-EMF constant and the resistance at the winding temperature (:func:`resistance_at`).
    L_H : float or array_like
        Inductance; its term needs the sample times.
    t_s : array_like (N,), optional
        Sample times, s (dI/dt by central differences); without them the L term is left out.

    Examples
    --------
    >>> terminal_voltage([2.0, 2.0], [100.0, 100.0], 0.05, 1.0).tolist()
    [7.0, 7.0]
    >>> terminal_voltage([0.0, 1.0, 2.0], [0.0, 0.0, 0.0], 0.05, 1.0, L_H=0.01, t_s=[0.0, 0.1, 0.2]).tolist()
    [0.1, 1.1, 2.1]
    """
    current = real_array(current_A, "current_A", "terminal_voltage")
    speed = real_array(speed_rad_s, "speed_rad_s", "terminal_voltage")
    voltage = np.asarray(R_ohm, dtype=float) * current + np.asarray(k_e_V_s_per_rad, dtype=float) * speed
    if t_s is not None:
        t = real_array(t_s, "t_s", "terminal_voltage")
        time_weights(t)  # strictly increasing, two or more
        rate = np.gradient(current, t, axis=0, edge_order=1)
        voltage = voltage + np.asarray(L_H, dtype=float) * rate
    return voltage


def voltage_limited_torque(speed_rad_s, supply_V, k_t_Nm_per_A, R_ohm, I_0_A=0.0, k_e_V_s_per_rad=None):
    """The speed–torque line of a supply voltage: the largest motor torque at each speed, N·m.

    From ``U = R I + k_e ω`` with ``I = T/k_t + I_0``: ``T(ω) = k_t [(U − k_e |ω|)/R − I_0]``, so at
    stall ``k_t (U/R − I_0)`` and zero at the no-load speed ``(U − R I_0)/k_e``; negative above it
    (the voltage cannot drive the motor that fast).

    Parameters
    ----------
    speed_rad_s : array_like
        Motor speeds.
    supply_V : float or array_like
        The supply (bus) voltage.
    k_t_Nm_per_A, R_ohm, I_0_A : float or array_like
        Torque constant, resistance (at the winding temperature), no-load current.
    k_e_V_s_per_rad : float or array_like, optional
        Back-EMF constant; ``k_t`` if not given.

    Examples
    --------
    maxon EC 45 flat 70 W at 24 V (R 0.608 Ω, k_t 0.0369 N·m/A): the stall torque its catalog
    prints, 1.46 N·m, with I_0 = 0:

    >>> round(float(voltage_limited_torque(0.0, 24.0, 0.0369, 0.608)), 3)
    1.457
    """
    speed = np.abs(real_array(speed_rad_s, "speed_rad_s", "voltage_limited_torque"))
    k_e = k_t_Nm_per_A if k_e_V_s_per_rad is None else k_e_V_s_per_rad
    return np.asarray(k_t_Nm_per_A, dtype=float) * ((supply_V - np.asarray(k_e, dtype=float) * speed) / R_ohm
                                                     - np.asarray(I_0_A, dtype=float))


def rms_current(current_A, t_s):
    """RMS of the current over the cycle (trapezoid rule on the sample times), A: (N,) -> scalar, (N, k) -> (k,).

    >>> round(float(rms_current([3.0, 3.0, -3.0, -3.0], [0.0, 1.0, 1.0 + 1e-9, 2.0])), 6)
    3.0
    """
    current = real_array(current_A, "current_A", "rms_current")
    w = time_weights(t_s)
    return np.sqrt(np.tensordot(w, current**2, axes=(0, 0)) / w.sum())


def steady_winding_temperature(rms_current_A, R_25_ohm, R_th_K_per_W, ambient_C):
    """Steady winding temperature of an RMS current, with the resistance at that temperature, °C.

    ``T_w = T_amb + I² R(T_w) R_th`` is linear in T_w: ``T_w = [T_amb + k (1 − 25 α)] / (1 − k α)``
    with ``k = I² R_25 R_th``. Where ``k α ≥ 1`` the losses grow faster with temperature than the
    motor can shed them: thermal runaway, no steady temperature.

    Parameters
    ----------
    rms_current_A : float or array_like
        The cycle's RMS current (valid where the cycle is much shorter than the winding's
        thermal time constant).
    R_25_ohm : float or array_like
        Terminal resistance at 25 °C.
    R_th_K_per_W : float or array_like
        R_th1 + R_th2 (NaN where either is not given: the temperature is then unknown).
    ambient_C : float or array_like

    Returns
    -------
    temperature_C : numpy.ndarray
        NaN where unknown or in runaway.
    runaway : numpy.ndarray of bool

    Examples
    --------
    >>> T, runaway = steady_winding_temperature([1.0, 20.0], 1.0, 10.0, 25.0)
    >>> T.round(3).tolist(), runaway.tolist()
    ([35.406, nan], [False, True])
    """
    k = np.square(np.asarray(rms_current_A, dtype=float)) * R_25_ohm * np.asarray(R_th_K_per_W, dtype=float)
    rest = 1 - k * ALPHA_CU_PER_K
    runaway = rest <= 0
    with np.errstate(divide="ignore", invalid="ignore"):
        temperature = (ambient_C + k * (1 - REFERENCE_TEMPERATURE_C * ALPHA_CU_PER_K)) / rest
    return np.where(runaway, np.nan, temperature), runaway


def max_continuous_current(max_winding_C, ambient_C, R_25_ohm, R_th_K_per_W):
    """The current that holds the winding at its limit in steady state, A: ``√[(T_max − T_amb) / (R(T_max) R_th)]``.

    Examples
    --------
    §7's check figure, maxon EC 45 flat 70 W (R 0.608 Ω, R_th 4.1 + 3.56 K/W, 125 °C, 25 °C):

    >>> round(float(max_continuous_current(125.0, 25.0, 0.608, 4.1 + 3.56)), 2)
    3.93
    """
    rise = np.asarray(max_winding_C, dtype=float) - ambient_C
    return np.sqrt(rise / (resistance_at(max_winding_C, R_25_ohm) * R_th_K_per_W))


def derated_continuous_torque(speed_rad_s, rating_Nm, rating, k_t_Nm_per_A=np.nan, I_0_A=np.nan,
                              rated_speed_rad_s=np.nan, rated_torque_Nm=np.nan):
    """The continuous torque a motor can give at each speed, from its catalog rating, N·m.

    - ``"rated"`` (at the rated point): the rating up to the rated speed (everywhere if the
      catalog gives none), unknown (NaN) above it;
    - ``"stall"`` with a rated point: the straight line from (0, rating) to (rated speed,
      rated torque), unknown above the rated speed;
    - ``"stall"`` without one, and ``"unknown"`` (taken as stall, the cautious reading): the
      thermal model — moving, the current carries I_0 more for the same torque, so the winding's
      current limit leaves ``rating − k_t I_0``; at standstill the rating itself.

    Parameters
    ----------
    speed_rad_s : array_like
        Motor speeds.
    rating_Nm : float or array_like
        The printed continuous torque.
    rating : str or array_like of str
        ``"stall"``, ``"rated"`` or ``"unknown"`` (:data:`ledlib.sizing.records.RATINGS`).
    k_t_Nm_per_A, I_0_A, rated_speed_rad_s, rated_torque_Nm : float or array_like
        NaN where not given.

    Examples
    --------
    >>> w = np.array([0.0, 100.0, 200.0, 300.0])
    >>> derated_continuous_torque(w, 1.0, "stall", rated_speed_rad_s=200.0, rated_torque_Nm=0.8).tolist()
    [1.0, 0.9, 0.8, nan]
    >>> derated_continuous_torque(w, 1.0, "stall", k_t_Nm_per_A=0.1, I_0_A=0.5).round(6).tolist()
    [1.0, 0.95, 0.95, 0.95]
    >>> derated_continuous_torque(w, 1.0, "rated", rated_speed_rad_s=200.0).tolist()
    [1.0, 1.0, 1.0, nan]
    """
    speed = np.abs(real_array(speed_rad_s, "speed_rad_s", "derated_continuous_torque"))
    rating_Nm, rated_speed = np.asarray(rating_Nm, dtype=float), np.asarray(rated_speed_rad_s, dtype=float)
    rated_torque = np.asarray(rated_torque_Nm, dtype=float)
    kind = np.asarray(rating)
    beyond = speed > rated_speed  # False where the rated speed is not given
    line = rating_Nm + (rated_torque - rating_Nm) * speed / rated_speed
    thermal = np.where(speed > 0, rating_Nm - np.asarray(k_t_Nm_per_A, dtype=float) * I_0_A, rating_Nm)
    has_point = ~np.isnan(rated_speed) & ~np.isnan(rated_torque)
    stall = np.where(has_point, np.where(beyond, np.nan, line), thermal)
    return np.where(kind == "rated", np.where(beyond, np.nan, rating_Nm), stall)


def thermal_utilisation(torque_Nm, continuous_torque_Nm, t_s):
    """How much of the winding's continuous capacity a cycle uses: ``√(mean over time of (T / T_cont)²)``.

    Losses grow with T², and the losses allowed at a speed with ``T_cont(ω)²``
    (:func:`derated_continuous_torque`), so the cycle fits where this is ≤ 1; at one speed it is
    ``T_rms / T_cont``. NaN where any sample's continuous torque is unknown.

    Parameters
    ----------
    torque_Nm, continuous_torque_Nm : array_like (N,) or (N, k)
        Motor torque and the continuous torque at that sample's speed.
    t_s : array_like (N,)

    Examples
    --------
    >>> round(float(thermal_utilisation([0.5, 0.5, 0.5], [1.0, 1.0, 1.0], [0.0, 1.0, 2.0])), 6)
    0.5
    """
    torque = real_array(torque_Nm, "torque_Nm", "thermal_utilisation")
    w = time_weights(t_s)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.square(torque / np.asarray(continuous_torque_Nm, dtype=float))
    return np.sqrt(np.tensordot(w, ratio, axes=(0, 0)) / w.sum())


@dataclass(frozen=True)
class ElectricalDuty:
    """A cycle's electrical and thermal figures for K motors (arrays (K,); NaN = unknown).

    Attributes
    ----------
    peak_current_A, rms_current_A : numpy.ndarray
        ``max |I|`` and the RMS of I over the cycle.
    winding_temperature_C : numpy.ndarray
        Steady winding temperature of the RMS current (NaN in runaway or without R_th).
    runaway : numpy.ndarray of bool
    temperature_margin : numpy.ndarray
        On the rise: ``(T_max − T_amb) / (T_w − T_amb) − 1``; −1 in runaway (an unbounded rise).
    peak_voltage_V, supply_voltage_V, voltage_margin : numpy.ndarray
        ``max |U|`` with R at the winding temperature (at T_max where that is unknown), the
        supply it is held to, and ``supply / max |U| − 1``.
    """

    peak_current_A: np.ndarray  # noqa: N815 (the unit's symbol)
    rms_current_A: np.ndarray  # noqa: N815 (the unit's symbol)
    winding_temperature_C: np.ndarray  # noqa: N815 (the unit's symbol)
    runaway: np.ndarray
    temperature_margin: np.ndarray
    peak_voltage_V: np.ndarray  # noqa: N815 (the unit's symbol)
    supply_voltage_V: np.ndarray  # noqa: N815 (the unit's symbol)
    voltage_margin: np.ndarray


def electrical_series(torque_Nm, speed_rad_s, t_s, motors, max_winding_C, ambient_C):
    """Per sample current and terminal voltage of K motors over one cycle, with R at the cycle's winding temperature.

    What :func:`electrical_duty` sums up (and the report draws against time): ``I`` by
    :func:`winding_current`, the steady winding temperature of its RMS, and ``U`` by
    :func:`terminal_voltage` with R at that temperature (at ``max_winding_C`` where it is
    unknown), k_e from the no-load point (else k_t) and the L dI/dt term.

    Parameters as :func:`electrical_duty`'s.

    Returns
    -------
    current_A, voltage_V : numpy.ndarray (N, K)
    rms_current_A, winding_temperature_C : numpy.ndarray (K,)
        NaN temperature where unknown or in runaway.
    runaway : numpy.ndarray of bool (K,)

    Examples
    --------
    A motor of k_t 0.05 N·m/A, R 1 Ω, no L or I_0, no-load speed 480 rad/s at 24 V (k_e 0.05),
    R_th 10 K/W, holding 0.05 N·m at 100 rad/s: I = 1 A, T_w = (25 + 0.9025 · 10) / (1 − 0.039) = 35.4 °C,
    U = R(35.4 °C) · 1 A + 0.05 · 100 = 6.04 V.

    >>> import pandas as pd
    >>> motor = pd.DataFrame({"k_t_Nm_per_A": [0.05], "I_0_A": [0.0], "R_ohm": [1.0], "L_H": [0.0],
    ...                       "R_th1_K_per_W": [4.0], "R_th2_K_per_W": [6.0], "voltage_V": [24.0],
    ...                       "omega_nl_rad_s": [480.0]})
    >>> I, U, I_rms, T_w, _ = electrical_series(np.full((2, 1), 0.05), np.full((2, 1), 100.0), [0.0, 1.0], motor,
    ...                                         125.0, 25.0)
    >>> I[:, 0].tolist(), round(float(T_w[0]), 1), U[:, 0].round(2).tolist()
    ([1.0, 1.0], 35.4, [6.04, 6.04])
    """
    col = {c: motors[c].to_numpy(dtype=float) for c in ("k_t_Nm_per_A", "I_0_A", "R_ohm", "L_H", "R_th1_K_per_W",
                                                         "R_th2_K_per_W", "voltage_V", "omega_nl_rad_s")}
    current = winding_current(torque_Nm, speed_rad_s, col["k_t_Nm_per_A"], col["I_0_A"])
    I_rms = rms_current(current, t_s)
    temperature, runaway = steady_winding_temperature(I_rms, col["R_ohm"], col["R_th1_K_per_W"] + col["R_th2_K_per_W"],
                                                      ambient_C)
    hot = resistance_at(np.where(np.isnan(temperature), max_winding_C, temperature), col["R_ohm"])
    k_e = back_emf_constant(col["voltage_V"], col["R_ohm"], col["I_0_A"], col["omega_nl_rad_s"])
    k_e = np.where(np.isnan(k_e), col["k_t_Nm_per_A"], k_e)
    voltage = terminal_voltage(current, speed_rad_s, k_e, hot, col["L_H"], t_s)
    return current, voltage, I_rms, temperature, runaway


def electrical_duty(torque_Nm, speed_rad_s, t_s, motors, max_winding_C, ambient_C, supply_V=None):
    """Current, winding temperature and voltage of K motors over one cycle.

    k_e is taken from the no-load point (:func:`back_emf_constant`) where the catalog gives it,
    else k_t; the L dI/dt term is included (an unknown L makes the voltage unknown).

    Parameters
    ----------
    torque_Nm, speed_rad_s : array_like (N, K)
        Motor torque and motor speed per sample, one column per motor.
    t_s : array_like (N,)
    motors : pandas.DataFrame
        K rows with the :data:`ledlib.sizing.records.MOTOR_COLUMNS` (``k_t_Nm_per_A``, ``I_0_A``,
        ``R_ohm``, ``L_H``, ``R_th1_K_per_W``, ``R_th2_K_per_W``, ``voltage_V``, ``omega_nl_rad_s``).
    max_winding_C, ambient_C : float
    supply_V : float, optional
        The supply voltage; each motor's nominal voltage if not given.

    Returns
    -------
    ElectricalDuty

    Examples
    --------
    maxon EC 45 flat (MGDB row) holding 0.1 N·m still for 2 s, 25 °C ambient: I = 0.1 / 0.0369 =
    2.71 A; k = 2.71² · 0.608 Ω · 7.66 K/W = 34.2 K, T_w = (25 + 0.9025 k) / (1 − 0.0039 k) = 64.5 °C;
    U = R(64.5 °C) · I = 0.7016 Ω · 2.71 A = 1.90 V of 24 V.

    >>> from ledlib.sizing.mgdb import load_mgdb
    >>> motors = load_mgdb().motors.set_index("key").loc[["MM_397172"]]
    >>> duty = electrical_duty(np.full((3, 1), 0.1), np.zeros((3, 1)), [0.0, 1.0, 2.0], motors, 125.0, 25.0)
    >>> round(float(duty.rms_current_A[0]), 3), round(float(duty.winding_temperature_C[0]), 1)
    (2.71, 64.5)
    >>> round(float(duty.peak_voltage_V[0]), 2), round(float(duty.voltage_margin[0]), 2)
    (1.9, 11.62)
    """
    current, voltage, I_rms, temperature, runaway = electrical_series(torque_Nm, speed_rad_s, t_s, motors,
                                                                      max_winding_C, ambient_C)
    voltage = np.abs(voltage).max(axis=0)
    supply = np.broadcast_to(motors["voltage_V"].to_numpy(dtype=float) if supply_V is None else float(supply_V),
                             voltage.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        margin = np.where(runaway, -1.0, (max_winding_C - ambient_C) / (temperature - ambient_C) - 1)
        voltage_margin = supply / voltage - 1
    return ElectricalDuty(peak_current_A=np.abs(current).max(axis=0), rms_current_A=I_rms,
                          winding_temperature_C=temperature, runaway=runaway, temperature_margin=margin,
                          peak_voltage_V=voltage, supply_voltage_V=supply, voltage_margin=voltage_margin)
