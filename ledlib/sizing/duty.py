"""Duty-cycle requirements at the joints: peak, RMS and cube-mean torque, speeds, power, energy.

Over a sampled cycle every time integral is the trapezoid rule on the sample times
(:func:`time_weights`), so a cycle may be sampled unevenly. The figures, per joint:

* peak torque ``max |T|`` and RMS torque ``√(∫T² dt / ∫dt)`` (the thermal load, dwell
  included: a robot joint holding against gravity carries torque at rest);
* the **cube-mean average torque** of Harmonic Drive's dimensioning (SHG engineering data,
  eq. 30.2): ``T_av = (∫|n| |T|³ dt / ∫|n| dt)^(1/3)`` — weighted by speed, so standstill drops
  out (:func:`cube_mean_torque` takes load phases as in the catalogue);
* peak speed ``max |q̇|`` and average speed ``∫|q̇| dt / (∫dt + t_pause)`` (eq. 30.4);
* peak mechanical power ``max |T q̇|`` and regenerated energy ``∫ max(0, −T q̇) dt`` (the
  energy the load drives back into the joint);
* the peak of the joint's own inertia D_jj(q) along the cycle (for the inertia ratio).

Torques may carry leading axes (variants of a design sweep): ``(..., N, n)`` gives fields of
shape ``(..., n)``.
"""

from dataclasses import dataclass, fields

import numpy as np

from ..errors import LedlibError
from ..validate import real_array


def time_weights(t_s):
    """Trapezoid-rule weights w (N,) with ``Σ w f ≈ ∫ f dt``; they sum to the duration, s.

    >>> time_weights([0.0, 1.0, 3.0]).tolist()
    [0.5, 1.5, 1.0]
    """
    t = real_array(t_s, "t_s", "time_weights")
    if t.ndim != 1 or len(t) < 2 or np.any(np.diff(t) <= 0):
        raise LedlibError("time_weights: t_s must be 2 or more strictly increasing times, s")
    w = np.zeros_like(t)
    dt = np.diff(t)
    w[:-1] += dt / 2
    w[1:] += dt / 2
    return w


def rms(values, t_s):
    """Root mean square over time of ``values`` (..., N, n), trapezoid rule: (..., n).

    >>> t = np.linspace(0.0, 2 * np.pi, 201)
    >>> round(float(rms(np.sin(t)[:, None], t)[0]) ** 2, 12)
    0.5
    """
    w = time_weights(t_s)
    return np.sqrt(np.einsum("s,...sn->...n", w, np.square(values)) / w.sum())


def cube_mean_torque(torque_Nm, speed, duration_s):
    """Cube-mean average torque of a load cycle, Harmonic Drive eq. 30.2, N·m.

    ``T_av = (Σ |n_i T_i³| t_i / Σ |n_i| t_i)^(1/3)`` over the phases (last axis). Phases at
    standstill drop out; a cycle that never moves has T_av = 0.

    Parameters
    ----------
    torque_Nm : array_like (..., k)
        Output torque of each phase.
    speed : array_like (..., k)
        Output speed of each phase, any unit (it cancels): rpm in the catalogue, rad/s here.
    duration_s : array_like (..., k)
        Phase durations, s (or sample weights).

    Examples
    --------
    The worked example of the reference (Honpine's walk-through; the article reports 89 N·m):

    >>> round(float(cube_mean_torque([150, 82, 130, 0], [10, 20, 10, 0], [0.2, 3, 0.3, 0.2])), 1)
    89.4
    """
    T, n, t = (np.asarray(x, dtype=float) for x in (torque_Nm, speed, duration_s))
    weight = np.abs(n) * t
    total = weight.sum(axis=-1)
    cubes = (weight * np.abs(T) ** 3).sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, np.cbrt(cubes / np.where(total > 0, total, 1.0)), 0.0)


def average_speed(speed, duration_s, pause_s=0.0):
    """Average output speed of a load cycle, eq. 30.4: ``Σ |n_i| t_i / (Σ t_i + t_p)``.

    >>> round(float(average_speed([10, 20, 10, 0], [0.2, 3, 0.3, 0.2])), 1)   # rpm
    17.6
    """
    n, t = np.asarray(speed, dtype=float), np.asarray(duration_s, dtype=float)
    return (np.abs(n) * t).sum(axis=-1) / (t.sum(axis=-1) + pause_s)


def transmitted_torque(torque_Nm, qd, efficiency):
    """Torque before a transmission of efficiency η that delivers ``torque_Nm`` to the joint.

    Driving (``T q̇ >= 0``, power into the joint): ``T / η``; back-driving (the load drives the
    drive): ``T η``. η = 1 gives T unchanged.

    >>> transmitted_torque(np.array([[10.0], [10.0]]), np.array([[1.0], [-1.0]]), np.array([0.8])).tolist()
    [[12.5], [8.0]]
    """
    eta = np.asarray(efficiency, dtype=float)
    driving = torque_Nm * qd >= 0
    return np.where(driving, torque_Nm / eta, torque_Nm * eta)


@dataclass(frozen=True)
class JointRequirements:
    """What a duty cycle asks of each joint; each figure has shape (..., n), joint j at j − 1.

    Attributes
    ----------
    joint_numbers : tuple of int
    cycle : str
        The trajectory (or trajectories, for an envelope) it comes from.
    duration_s : float
    peak_torque_Nm, rms_torque_Nm, average_torque_Nm : numpy.ndarray
        ``max |T|``, RMS, cube-mean (eq. 30.2).
    peak_speed_rad_s, average_speed_rad_s : numpy.ndarray
    peak_power_W, regenerated_energy_J : numpy.ndarray
    peak_inertia_kgm2 : numpy.ndarray
        ``max D_jj(q)`` along the cycle (NaN if not given).
    """

    joint_numbers: tuple
    cycle: str
    duration_s: float
    peak_torque_Nm: np.ndarray  # noqa: N815 (the unit's symbol)
    rms_torque_Nm: np.ndarray  # noqa: N815 (the unit's symbol)
    average_torque_Nm: np.ndarray  # noqa: N815 (the unit's symbol)
    peak_speed_rad_s: np.ndarray
    average_speed_rad_s: np.ndarray
    peak_power_W: np.ndarray  # noqa: N815 (the unit's symbol)
    regenerated_energy_J: np.ndarray  # noqa: N815 (the unit's symbol)
    peak_inertia_kgm2: np.ndarray

    def table(self):
        """One row per joint (pandas.DataFrame), joints numbered from 1 (single-variant figures).

        >>> from ledlib.sizing.trajectory import Trajectory
        >>> t = np.linspace(0.0, 1.0, 11)[:, None]
        >>> cycle = Trajectory("c", t[:, 0], t, 1 + 0 * t, 0 * t, np.zeros(t.shape, bool))
        >>> joint_requirements(cycle, 2 + 0 * t).table()[["joint", "peak_torque_Nm", "peak_power_W"]].values.tolist()
        [[1.0, 2.0, 2.0]]
        """
        import pandas as pd

        rows = {"joint": list(self.joint_numbers)}
        for f in fields(self)[3:]:
            rows[f.name] = np.asarray(getattr(self, f.name), dtype=float).reshape(-1, len(self.joint_numbers))[0]
        return pd.DataFrame(rows)


#: The figures of :class:`JointRequirements`, in order.
FIGURES = tuple(f.name for f in fields(JointRequirements)[3:])


def joint_requirements(trajectory, torque_Nm, inertia_kgm2=None):
    """The requirements of one duty cycle from its joint torques.

    Parameters
    ----------
    trajectory : ledlib.sizing.trajectory.Trajectory
        Times and joint rates (N samples, n joints).
    torque_Nm : array_like (..., N, n)
        Joint torques along it (e.g. ``D q̈ + h + C``); leading axes are design variants.
    inertia_kgm2 : array_like (..., N, n), optional
        D_jj(q) along it, kg·m².

    Returns
    -------
    JointRequirements

    Examples
    --------
    A constant 10 N·m at 2 rad/s for 1 s: peak = RMS = cube mean = 10 N·m, 20 W, no regeneration.

    >>> from ledlib.sizing.trajectory import Trajectory
    >>> t = np.linspace(0.0, 1.0, 101)[:, None]
    >>> cycle = Trajectory("constant", t[:, 0], 2 * t, 2 + 0 * t, 0 * t, np.zeros(t.shape, bool))
    >>> r = joint_requirements(cycle, 10 + 0 * t)
    >>> [round(float(getattr(r, f)[0]), 9) for f in FIGURES[:7]]
    [10.0, 10.0, 10.0, 2.0, 2.0, 20.0, 0.0]
    """
    T = real_array(torque_Nm, "torque_Nm", "joint_requirements")
    if T.shape[-2:] != trajectory.q.shape:
        raise LedlibError(f"joint_requirements: torque_Nm has shape {T.shape}; the trajectory "
                          f"{trajectory.name!r} needs (..., {len(trajectory.t_s)}, {trajectory.n})")
    w = time_weights(trajectory.t_s)
    speed = np.abs(trajectory.qd)
    power = T * trajectory.qd
    if inertia_kgm2 is None:
        peak_inertia = np.full((*T.shape[:-2], trajectory.n), np.nan)
    else:
        peak_inertia = np.max(inertia_kgm2, axis=-2)
    weights = w[:, None] * speed
    total = weights.sum(axis=0)
    cubes = np.einsum("sn,...sn->...n", weights, np.abs(T) ** 3)
    with np.errstate(invalid="ignore", divide="ignore"):
        average_torque = np.where(total > 0, np.cbrt(cubes / np.where(total > 0, total, 1.0)), 0.0)
    return JointRequirements(
        joint_numbers=tuple(range(1, trajectory.n + 1)), cycle=trajectory.name, duration_s=trajectory.duration_s,
        peak_torque_Nm=np.abs(T).max(axis=-2), rms_torque_Nm=rms(T, trajectory.t_s),
        average_torque_Nm=average_torque, peak_speed_rad_s=speed.max(axis=0),
        average_speed_rad_s=total / w.sum(), peak_power_W=np.abs(power).max(axis=-2),
        regenerated_energy_J=np.einsum("s,...sn->...n", w, np.maximum(-power, 0.0)), peak_inertia_kgm2=peak_inertia)


def envelope(requirements):
    """The joint-by-joint worst of several cycles' requirements (each figure's maximum).

    >>> from ledlib.sizing.trajectory import Trajectory
    >>> t = np.linspace(0.0, 1.0, 11)[:, None]
    >>> cycle = Trajectory("c", t[:, 0], t, 1 + 0 * t, 0 * t, np.zeros(t.shape, bool))
    >>> both = envelope([joint_requirements(cycle, 3 + 0 * t), joint_requirements(cycle, -5 + 0 * t)])
    >>> both.cycle, both.peak_torque_Nm.tolist()
    ('c + c', [5.0])
    """
    requirements = list(requirements)
    if not requirements:
        raise LedlibError("envelope: no requirements given")
    first = requirements[0]
    values = {name: np.max([getattr(r, name) for r in requirements], axis=0) for name in FIGURES}
    return JointRequirements(joint_numbers=first.joint_numbers, cycle=" + ".join(r.cycle for r in requirements),
                             duration_s=max(r.duration_s for r in requirements), **values)
