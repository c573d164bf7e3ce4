"""What a simulation means: typed tracking statistics per scenario, a table of them, and the CSV.

Statistics are taken over each scenario's own motion, ``0 ≤ t ≤ duration_s`` (a faster
reference ends sooner and then holds its pose; the hold is left out so that runs at different
speeds compare like with like).
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..errors import LedlibError


@dataclass(frozen=True)
class TrackingStats:
    """How one scenario went, per joint (arrays (n,), joint j at index j − 1).

    Attributes
    ----------
    label : str
    duration_s : float
        The reference's motion, s.
    rms_error_rad, peak_error_rad : numpy.ndarray, (n,)
        RMS and peak |q_ref − q|, rad.
    final_error_rad : numpy.ndarray, (n,)
        |q_ref − q| at the end of the motion, rad.
    peak_joint_torque_Nm : numpy.ndarray, (n,)
        Peak |N η τ_m|, N·m at the joint.
    peak_motor_torque_Nm, rms_motor_torque_Nm : numpy.ndarray, (n,)
        Peak and RMS |τ_m|, N·m at the motor.
    saturated_fraction : numpy.ndarray, (n,)
        Share of the steps at which the drive's torque limit cut the command, 0..1.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.control import PD, hold_reference, load_drives, pd_gains, simulate
    >>> robot, drives = paper_arm(), load_drives()
    >>> pose = [0.0, 0.5, -1.0, 0.5]
    >>> run = simulate(robot, drives, [PD(drives, *pd_gains(robot, drives, [pose]))], hold_reference(pose, 1.0))
    >>> stats = tracking_stats(run)[0]
    >>> bool(stats.peak_error_rad[1] > 0.005), stats.saturated_fraction.tolist()  # PD sags under gravity
    (True, [0.0, 0.0, 0.0, 0.0])
    """

    label: str
    duration_s: float
    rms_error_rad: np.ndarray
    peak_error_rad: np.ndarray
    final_error_rad: np.ndarray
    peak_joint_torque_Nm: np.ndarray  # noqa: N815 (the unit's symbol)
    peak_motor_torque_Nm: np.ndarray  # noqa: N815 (the unit's symbol)
    rms_motor_torque_Nm: np.ndarray  # noqa: N815 (the unit's symbol)
    saturated_fraction: np.ndarray


def _window(run, s):
    return run.t_s <= run.duration_s[s] + 1e-9 * max(1.0, run.duration_s[s])


def tracking_stats(run):
    """:class:`TrackingStats` of every scenario of a :class:`~ledlib.control.simulate.Simulation`.

    Parameters
    ----------
    run : Simulation

    Returns
    -------
    list of TrackingStats, (S,)

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.control import PD, hold_reference, load_drives, pd_gains, simulate
    >>> robot, drives = paper_arm(), load_drives()
    >>> run = simulate(robot, drives, [PD(drives, *pd_gains(robot, drives, [[0, 0, 0, 0]]))],
    ...                hold_reference([0, 0, 0, 0], 0.5))
    >>> [s.label for s in tracking_stats(run)]
    ['pd #0']
    """
    out = []
    for s in range(run.S):
        inside = _window(run, s)
        error = np.abs(run.error_rad[inside, s])
        tau = np.abs(run.motor_torque_Nm[inside, s])
        last = int(np.flatnonzero(inside)[-1])
        out.append(TrackingStats(
            label=run.labels[s], duration_s=float(run.duration_s[s]),
            rms_error_rad=np.sqrt((error**2).mean(axis=0)), peak_error_rad=error.max(axis=0),
            final_error_rad=np.abs(run.error_rad[last, s]),
            peak_joint_torque_Nm=np.abs(run.joint_torque_Nm[inside, s]).max(axis=0),
            peak_motor_torque_Nm=tau.max(axis=0), rms_motor_torque_Nm=np.sqrt((tau**2).mean(axis=0)),
            saturated_fraction=run.saturated[inside, s].mean(axis=0)))
    return out


def stats_table(run, **columns):
    """The statistics of every scenario and joint as one long table (one row per scenario and joint).

    Parameters
    ----------
    run : Simulation
    **columns : array_like, (S,)
        Extra columns describing the scenarios (``speed=...``, ``strategy=...``).

    Returns
    -------
    pandas.DataFrame
        Columns: the extra ones, ``label``, ``joint`` (from 1), ``rms_error_mrad``,
        ``peak_error_mrad``, ``peak_joint_torque_Nm``, ``peak_motor_torque_Nm``,
        ``saturated_pct``.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.control import PD, hold_reference, load_drives, pd_gains, simulate
    >>> robot, drives = paper_arm(), load_drives()
    >>> run = simulate(robot, drives, [PD(drives, *pd_gains(robot, drives, [[0, 0, 0, 0]]))],
    ...                hold_reference([0, 0, 0, 0], 0.5))
    >>> table = stats_table(run, speed=[1.0])
    >>> table.shape, list(table.columns[:4])
    ((4, 8), ['speed', 'label', 'joint', 'rms_error_mrad'])
    """
    stats = tracking_stats(run)
    rows = []
    for s, st in enumerate(stats):
        extra = {}
        for key, values in columns.items():
            values = list(values)
            if len(values) != run.S:
                raise LedlibError(f"stats_table: column {key!r} has {len(values)} values for {run.S} scenarios")
            extra[key] = values[s]
        for j in range(run.n):
            rows.append({**extra, "label": st.label, "joint": j + 1,
                         "rms_error_mrad": 1e3 * st.rms_error_rad[j], "peak_error_mrad": 1e3 * st.peak_error_rad[j],
                         "peak_joint_torque_Nm": st.peak_joint_torque_Nm[j],
                         "peak_motor_torque_Nm": st.peak_motor_torque_Nm[j],
                         "saturated_pct": 100 * st.saturated_fraction[j]})
    return pd.DataFrame(rows)


def csv_columns(n):
    """``t_s, q1..qn, q_ref1..q_refn, T1..Tn``: the CSV of one simulated scenario.

    >>> csv_columns(2)
    ['t_s', 'q1', 'q2', 'q_ref1', 'q_ref2', 'T1', 'T2']
    """
    joints = range(1, n + 1)
    return ["t_s"] + [f"q{j}" for j in joints] + [f"q_ref{j}" for j in joints] + [f"T{j}" for j in joints]


def write_run_csv(run, path, scenario=0):
    """Write one scenario's time series as CSV: t (s), q and q_ref (rad), joint torques T = N η τ_m (N·m).

    A file is written atomically through :func:`ledlib.outputs.write_text_safely` (an error or an
    interrupt leaves an old file as it was and no temp file); a text stream is written to as it
    is.

    Parameters
    ----------
    run : Simulation
    path : str, pathlib.Path or text stream
    scenario : int
        0-based scenario.

    Returns
    -------
    pathlib.Path or text stream

    Examples
    --------
    >>> import io
    >>> from ledlib import paper_arm
    >>> from ledlib.control import PD, hold_reference, load_drives, pd_gains, simulate
    >>> robot, drives = paper_arm(), load_drives()
    >>> run = simulate(robot, drives, [PD(drives, *pd_gains(robot, drives, [[0, 0, 0, 0]]))],
    ...                hold_reference([0, 0, 0, 0], 0.5))
    >>> lines = write_run_csv(run, io.StringIO()).getvalue().splitlines()
    >>> lines[0], len(lines)
    ('t_s,q1,q2,q3,q4,q_ref1,q_ref2,q_ref3,q_ref4,T1,T2,T3,T4', 102)
    """
    from ..outputs import write_text_safely

    if not isinstance(scenario, int | np.integer) or not 0 <= scenario < run.S:
        raise LedlibError(f"write_run_csv: scenario {scenario!r} is out of range 0..{run.S - 1}")
    rows = np.column_stack([run.t_s, run.q[:, scenario], run.q_ref[:, scenario], run.joint_torque_Nm[:, scenario]])
    rows = rows + 0.0  # no "-0" in the file

    def save(handle):
        np.savetxt(handle, rows, delimiter=",", header=",".join(csv_columns(run.n)), comments="", fmt="%.12g")

    if hasattr(path, "write"):
        save(path)
        return path
    return write_text_safely(path, save)
