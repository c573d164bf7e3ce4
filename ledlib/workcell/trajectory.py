"""Time laws and paths through via points, sampled at a fixed rate.

Each segment between two via points follows the quintic time law
``s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`` (τ = (t − t_i)/T_i ∈ [0, 1]), which starts and ends at rest
with zero acceleration: ``s(0) = 0, s(1) = 1, s' = s'' = 0`` at both ends. Chaining segments
therefore gives a **C² motion**: position, velocity and acceleration are continuous everywhere,
and velocity and acceleration are exactly zero at every via point (the arm stops there; the
jerk jumps). Peak values per segment of length L: speed ``15/8 · L/T`` at mid-segment,
acceleration ``10/√3 · L/T²``.

A path is either Cartesian (straight lines between points, e.g. in the XY plane at the
working height: :func:`cartesian_path`) or in joint space (straight lines between joint
vectors: :func:`joint_path`). Samples are at ``t_k = k / rate`` and every via point falls on a
sample: durations are rounded up to whole sample periods (:func:`snap_durations`).
"""

from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError

#: Peak |ds/dτ| and |d²s/dτ²| of the quintic law.
QUINTIC_PEAK_SPEED = 15.0 / 8.0
QUINTIC_PEAK_ACCELERATION = 10.0 / np.sqrt(3.0)


def quintic(tau):
    """The quintic time law s(τ) and its first two derivatives with respect to τ.

    Parameters
    ----------
    tau : array_like
        Normalised time, 0..1 (values outside are clipped: at rest before and after).

    Returns
    -------
    s, ds, dds : numpy.ndarray, shape of tau
        Path fraction (0..1), ds/dτ and d²s/dτ² (dimensionless).

    Examples
    --------
    >>> s, ds, dds = quintic([0.0, 0.5, 1.0])
    >>> s.tolist(), ds.tolist(), dds.tolist()
    ([0.0, 0.5, 1.0], [0.0, 1.875, 0.0], [0.0, 0.0, 0.0])
    """
    tau = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    ds = 30.0 * tau**2 * (1.0 - tau) ** 2
    dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
    return s, ds, dds + 0.0  # + 0.0 turns -0.0 at τ = 1 into 0.0


def _rate(rate_hz):
    if isinstance(rate_hz, bool) or not np.isfinite(rate_hz) or rate_hz <= 0:
        raise LedlibError(f"trajectory: rate_hz {rate_hz!r} must be a positive number")
    return float(rate_hz)


def snap_durations(durations_s, rate_hz):
    """Round segment durations up to whole sample periods, so via points fall on samples.

    Parameters
    ----------
    durations_s : array_like, (M,)
        Segment durations, s, each > 0.
    rate_hz : float
        Sample rate, Hz.

    Returns
    -------
    numpy.ndarray, (M,)
        Durations, s, multiples of ``1/rate_hz``.

    Examples
    --------
    >>> snap_durations([0.123, 1.0], 100).tolist()
    [0.13, 1.0]
    >>> snap_durations([0.5, 0.0], 100)
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: trajectory: segment durations must be positive numbers, got [0.5, 0] s: \
segment 1 (0-based) has 0 s (a zero-length segment with no minimum duration?)
    """
    rate = _rate(rate_hz)
    durations = np.atleast_1d(np.asarray(durations_s, dtype=float))
    if durations.ndim != 1 or durations.size == 0:
        raise LedlibError(f"trajectory: segment durations must be a non-empty list of numbers, "
                          f"got shape {durations.shape}")
    bad = np.flatnonzero(~(np.isfinite(durations) & (durations > 0)))
    if bad.size:  # one line: the values, and the first bad segment (0-based)
        values = ", ".join(f"{d:.6g}" for d in durations)
        raise LedlibError(f"trajectory: segment durations must be positive numbers, got [{values}] s: "
                          f"segment {int(bad[0])} (0-based) has {durations[bad[0]]:.6g} s "
                          f"(a zero-length segment with no minimum duration?)")
    return np.ceil(durations * rate - 1e-9) / rate


def limited_durations(lengths, max_speed, max_acceleration, min_duration_s=0.0):
    """The shortest quintic segment times that respect a peak speed and acceleration.

    ``T = max(15/8 · L / v_max, √(10/√3 · L / a_max), T_min)``.

    Parameters
    ----------
    lengths : array_like, (M,)
        Segment lengths (m, or rad for a joint-space segment's largest joint move).
    max_speed : float
        Peak speed allowed, m/s (rad/s).
    max_acceleration : float
        Peak acceleration allowed, m/s² (rad/s²).
    min_duration_s : float
        Lower bound per segment, s.

    Returns
    -------
    numpy.ndarray, (M,)
        s.

    Examples
    --------
    >>> limited_durations([0.3, 0.01], max_speed=0.5, max_acceleration=2.0, min_duration_s=0.5).round(4).tolist()
    [1.125, 0.5]
    """
    lengths = np.abs(np.atleast_1d(np.asarray(lengths, dtype=float)))
    if max_speed <= 0 or max_acceleration <= 0:
        raise LedlibError(f"trajectory: max speed {max_speed} and acceleration {max_acceleration} must be > 0")
    by_speed = QUINTIC_PEAK_SPEED * lengths / max_speed
    by_acceleration = np.sqrt(QUINTIC_PEAK_ACCELERATION * lengths / max_acceleration)
    return np.maximum(np.maximum(by_speed, by_acceleration), float(min_duration_s))


@dataclass(frozen=True)
class TimeGrid:
    """Where every sample falls: its time, segment and path fraction with its rates.

    Attributes
    ----------
    t : numpy.ndarray, (K,)
        Sample times, s, ``k / rate``.
    segment : numpy.ndarray of int, (K,)
        0-based segment of each sample; a via point belongs to the segment it starts (the last
        sample to the last segment).
    s, sd, sdd : numpy.ndarray, (K,)
        Path fraction within the segment (0..1), ds/dt (1/s), d²s/dt² (1/s²).
    starts : numpy.ndarray, (M + 1,)
        Via-point times, s.

    Examples
    --------
    >>> time_grid([1.0], 2).sd.tolist()  # ds/dt at t = 0, 0.5, 1 s
    [0.0, 1.875, 0.0]
    """

    t: np.ndarray
    segment: np.ndarray
    s: np.ndarray
    sd: np.ndarray
    sdd: np.ndarray
    starts: np.ndarray


def time_grid(durations_s, rate_hz):
    """Sample a chain of quintic segments at a fixed rate.

    Parameters
    ----------
    durations_s : array_like, (M,)
        Segment durations, s; rounded up to whole sample periods first.
    rate_hz : float
        Sample rate, Hz.

    Returns
    -------
    TimeGrid

    Examples
    --------
    >>> grid = time_grid([0.5, 0.25], 4)
    >>> grid.t.tolist(), grid.segment.tolist(), grid.s.round(3).tolist()
    ([0.0, 0.25, 0.5, 0.75], [0, 0, 1, 1], [0.0, 0.5, 0.0, 1.0])
    """
    rate = _rate(rate_hz)
    durations = snap_durations(durations_s, rate)
    counts = np.rint(durations * rate).astype(int)
    starts = np.concatenate([[0.0], np.cumsum(counts) / rate])
    k = np.arange(counts.sum() + 1)
    segment = np.minimum(np.searchsorted(np.cumsum(counts), k, side="right"), len(counts) - 1)
    first = np.concatenate([[0], np.cumsum(counts)])[segment]
    tau = (k - first) / counts[segment]
    s, ds, dds = quintic(tau)
    T = durations[segment]
    return TimeGrid(t=k / rate, segment=segment, s=s, sd=ds / T, sdd=dds / T**2, starts=starts)


@dataclass(frozen=True)
class Path:
    """A sampled path: positions (Cartesian or joint) with their first two time derivatives.

    Attributes
    ----------
    t : numpy.ndarray, (K,)
        s.
    x, xd, xdd : numpy.ndarray, (K, d)
        Position (m or rad), velocity (/s), acceleration (/s²).
    segment : numpy.ndarray of int, (K,)
        0-based segment of each sample.
    starts : numpy.ndarray, (M + 1,)
        Via-point times, s.

    Examples
    --------
    >>> path = joint_path([[0.0], [1.0], [0.0]], [1.0, 1.0], 1)
    >>> path.x.ravel().tolist(), path.segment.tolist(), path.starts.tolist()
    ([0.0, 1.0, 0.0], [0, 1, 1], [0.0, 1.0, 2.0])
    """

    t: np.ndarray
    x: np.ndarray
    xd: np.ndarray
    xdd: np.ndarray
    segment: np.ndarray
    starts: np.ndarray


def _lines(points, durations_s, rate_hz, what):
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or len(points) < 2:
        raise LedlibError(f"trajectory: {what} needs at least two via points as an (M + 1, d) array, "
                          f"got shape {points.shape}")
    durations = np.atleast_1d(np.asarray(durations_s, dtype=float))
    if durations.shape != (len(points) - 1,):
        raise LedlibError(f"trajectory: {what} has {len(points)} via points, so {len(points) - 1} durations, "
                          f"got {durations.shape[0]}")
    grid = time_grid(durations, rate_hz)
    start, step = points[grid.segment], np.diff(points, axis=0)[grid.segment]
    x = start + grid.s[:, None] * step
    return Path(t=grid.t, x=x, xd=grid.sd[:, None] * step, xdd=grid.sdd[:, None] * step,
                segment=grid.segment, starts=grid.starts)


def cartesian_path(points, durations_s, rate_hz):
    """Straight lines in Cartesian space between via points, quintic in time on each.

    Parameters
    ----------
    points : array_like, (M + 1, 3)
        Via points, m (base frame).
    durations_s : array_like, (M,)
        Segment durations, s (rounded up to whole sample periods).
    rate_hz : float
        Sample rate, Hz.

    Returns
    -------
    Path
        ``x`` m, ``xd`` m/s, ``xdd`` m/s².

    Examples
    --------
    >>> path = cartesian_path([[0.5, 0, 0.1], [0.5, 0.2, 0.1]], [1.0], rate_hz=10)
    >>> path.x[[0, 5, 10], 1].round(3).tolist(), float(path.xd[5, 1].round(4))
    ([0.0, 0.1, 0.2], 0.375)
    """
    return _lines(points, durations_s, rate_hz, "cartesian_path")


def joint_path(q_points, durations_s, rate_hz):
    """Straight lines in joint space between joint vectors, quintic in time on each.

    Parameters
    ----------
    q_points : array_like, (M + 1, n)
        Joint vectors at the via points, rad.
    durations_s : array_like, (M,)
        Segment durations, s.
    rate_hz : float
        Sample rate, Hz.

    Returns
    -------
    Path
        ``x`` rad, ``xd`` rad/s, ``xdd`` rad/s².

    Examples
    --------
    >>> path = joint_path([[0, 0], [1, -1]], [2.0], rate_hz=2)
    >>> path.x.round(3).tolist()
    [[0.0, 0.0], [0.104, -0.104], [0.5, -0.5], [0.896, -0.896], [1.0, -1.0]]
    """
    return _lines(q_points, durations_s, rate_hz, "joint_path")
