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
sample: durations are rounded up to whole sample periods (:func:`snap_durations`). Sample
counts are checked before anything is allocated (:mod:`~ledlib.workcell.sampling`): a count a
float64 cannot hold exactly, or a table that would not fit in memory, is a one-line
:class:`~ledlib.errors.LedlibError` with the estimate, never an overflow.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError
from .sampling import MAX_SAMPLE_COUNT, TIME_GRID_BYTES_PER_SAMPLE, check_sample_budget

#: Peak |ds/dτ| and |d²s/dτ²| of the quintic law.
QUINTIC_PEAK_SPEED = 15.0 / 8.0
QUINTIC_PEAK_ACCELERATION = 10.0 / np.sqrt(3.0)
#: Where |d²s/dτ²| peaks first (accelerating): τ = 1/2 − √3/6 ≈ 0.211; again at 1 − that (braking).
QUINTIC_PEAK_ACCELERATION_TAU = 0.5 - np.sqrt(3.0) / 6.0
#: Fewest sample periods a segment may have for its samples to be trusted (a workcell case
#: refuses fewer: :func:`ledlib.cases.route_durations`). With via points on samples, 10 or more
#: periods keep the sampled peak |ds/dτ| within 1.7 % and the sampled peak |d²s/dτ²| within
#: 2.6 % of the true peaks (the inertial torques follow them), and the trapezoid rule's
#: ∫(d²s/dτ²)² dτ (RMS of the inertial torque) within 0.21 %; at 7 periods the peak acceleration
#: is missed by 9.1 %.
MIN_SAMPLES_PER_SEGMENT = 10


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


def quintic_inverse(s):
    """The normalised time τ at which the quintic law reaches path fraction s.

    ``s(τ)`` rises monotonically from 0 to 1, so the inverse is unique; it is found by bisection
    (60 halvings of [0, 1]: to 1e-18, below float resolution), batched over s.

    Parameters
    ----------
    s : array_like
        Path fraction, 0..1 (values outside are clipped).

    Returns
    -------
    numpy.ndarray, shape of s
        τ, 0..1 (dimensionless): ``t = t_i + τ T_i`` on segment i.

    Examples
    --------
    >>> tau = quintic_inverse([0.0, 0.5, 0.103515625, 1.0])  # s(0.25) = 0.103515625
    >>> tau.round(12).tolist()
    [0.0, 0.5, 0.25, 1.0]
    >>> bool(np.allclose(quintic(quintic_inverse([0.3, 0.9]))[0], [0.3, 0.9], atol=1e-15))
    True
    """
    target = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
    low, high = np.zeros_like(target), np.ones_like(target)
    for _ in range(60):
        mid = 0.5 * (low + high)
        below = quintic(mid)[0] < target
        low, high = np.where(below, mid, low), np.where(below, high, mid)
    return np.where(target <= 0.0, 0.0, np.where(target >= 1.0, 1.0, 0.5 * (low + high)))


def _rate(rate_hz):
    if isinstance(rate_hz, bool) or not isinstance(rate_hz, (int, float, np.number)) or not np.isfinite(rate_hz) \
            or rate_hz <= 0:
        raise LedlibError(f"trajectory: rate_hz {rate_hz!r} must be a positive finite number (Hz)")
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
        Durations, s, multiples of ``1/rate_hz``: at least one period each (a positive duration
        never snaps to zero).

    Raises
    ------
    LedlibError
        A duration that is not a positive finite number, or one whose sample-period count
        exceeds :data:`MAX_SAMPLE_COUNT` (named with its segment, duration and rate).

    Examples
    --------
    >>> snap_durations([0.123, 1.0], 100).tolist()
    [0.13, 1.0]
    >>> snap_durations([1e-12], 100).tolist()  # less than a period: one period
    [0.01]
    >>> snap_durations([1e20], 100)
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: trajectory: segment 0 (0-based) lasts 1e+20 s: at rate_hz = 100 Hz that is 1e+22 \
sample periods, more than a sample count can hold (2**53 = 9.01e+15)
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
    with np.errstate(over="ignore"):  # an overflow gives inf, refused below with the numbers
        periods = durations * rate
    big = np.flatnonzero(~(periods <= MAX_SAMPLE_COUNT))
    if big.size:
        k = int(big[0])
        raise LedlibError(f"trajectory: segment {k} (0-based) lasts {durations[k]:.6g} s: at rate_hz = {rate:g} Hz "
                          f"that is {periods[k]:.3g} sample periods, more than a sample count can hold "
                          f"(2**53 = {MAX_SAMPLE_COUNT:.3g})")
    return np.maximum(np.ceil(periods - 1e-9), 1.0) / rate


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
    if not (max_speed > 0 and max_acceleration > 0 and np.isfinite(max_speed) and np.isfinite(max_acceleration)):
        raise LedlibError(f"trajectory: max speed {max_speed} and acceleration {max_acceleration} must be finite "
                          f"and > 0")
    with np.errstate(over="ignore"):  # an overflow gives inf, refused below by name
        by_speed = QUINTIC_PEAK_SPEED * lengths / max_speed
        by_acceleration = np.sqrt(QUINTIC_PEAK_ACCELERATION * lengths / max_acceleration)
    for name, value, unit, times in (("max_speed", max_speed, "m/s", by_speed),
                                     ("max_acceleration", max_acceleration, "m/s²", by_acceleration)):
        bad = np.flatnonzero(~np.isfinite(times))
        if bad.size:
            raise LedlibError(f"trajectory: segment {int(bad[0])} (0-based), of length {lengths[bad[0]]:.6g}, "
                              f"would last longer than a float can hold at {name} = {value:g} {unit}")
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


def time_grid(durations_s, rate_hz, bytes_per_sample=None):
    """Sample a chain of quintic segments at a fixed rate.

    Parameters
    ----------
    durations_s : array_like, (M,)
        Segment durations, s; rounded up to whole sample periods first.
    rate_hz : float
        Sample rate, Hz.
    bytes_per_sample : float, optional
        What the caller will spend per sample (its tables and work), bytes; at least
        :data:`TIME_GRID_BYTES_PER_SAMPLE`. The total is checked against the memory available
        before anything is allocated (:func:`check_sample_budget`).

    Returns
    -------
    TimeGrid

    Raises
    ------
    LedlibError
        Bad durations or rate, or too many samples (see :func:`snap_durations`,
        :func:`check_sample_budget`).

    Examples
    --------
    >>> grid = time_grid([0.5, 0.25], 4)
    >>> grid.t.tolist(), grid.segment.tolist(), grid.s.round(3).tolist()
    ([0.0, 0.25, 0.5, 0.75], [0, 0, 1, 1], [0.0, 0.5, 0.0, 1.0])
    >>> time_grid([3600.0], 1e12)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: trajectory: 3.6e+03 s at rate_hz = 1e+12 Hz is 3.6e+15 samples of about 96 B each, ...
    """
    rate = _rate(rate_hz)
    durations = snap_durations(durations_s, rate)
    periods = np.rint(durations * rate)
    per_sample = max(float(bytes_per_sample or 0.0), TIME_GRID_BYTES_PER_SAMPLE)
    check_sample_budget(periods.sum() + 1, per_sample, f"trajectory: {durations.sum():.3g} s at rate_hz = {rate:g} Hz")
    counts = periods.astype(np.int64)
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
    s : numpy.ndarray, (K,)
        Path fraction within the segment, 0..1: ``x = points[segment] + s · step``.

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
    s: np.ndarray


def _lines(points, durations_s, rate_hz, what, bytes_per_sample):
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or len(points) < 2:
        raise LedlibError(f"trajectory: {what} needs at least two via points as an (M + 1, d) array, "
                          f"got shape {points.shape}")
    durations = np.atleast_1d(np.asarray(durations_s, dtype=float))
    if durations.shape != (len(points) - 1,):
        raise LedlibError(f"trajectory: {what} has {len(points)} via points, so {len(points) - 1} durations, "
                          f"got {durations.shape[0]}")
    own = TIME_GRID_BYTES_PER_SAMPLE + 8 * 5 * points.shape[1]  # x, xd, xdd and two temporaries
    grid = time_grid(durations, rate_hz, max(own, float(bytes_per_sample or 0.0)))
    start, step = points[grid.segment], np.diff(points, axis=0)[grid.segment]
    x = start + grid.s[:, None] * step
    return Path(t=grid.t, x=x, xd=grid.sd[:, None] * step, xdd=grid.sdd[:, None] * step,
                segment=grid.segment, starts=grid.starts, s=grid.s)


def cartesian_path(points, durations_s, rate_hz, bytes_per_sample=None):
    """Straight lines in Cartesian space between via points, quintic in time on each.

    Parameters
    ----------
    points : array_like, (M + 1, 3)
        Via points, m (base frame).
    durations_s : array_like, (M,)
        Segment durations, s (rounded up to whole sample periods).
    rate_hz : float
        Sample rate, Hz.
    bytes_per_sample : float, optional
        What the caller spends per sample, bytes (see :func:`time_grid`).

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
    return _lines(points, durations_s, rate_hz, "cartesian_path", bytes_per_sample)


def joint_path(q_points, durations_s, rate_hz, bytes_per_sample=None):
    """Straight lines in joint space between joint vectors, quintic in time on each.

    Parameters
    ----------
    q_points : array_like, (M + 1, n)
        Joint vectors at the via points, rad.
    durations_s : array_like, (M,)
        Segment durations, s.
    rate_hz : float
        Sample rate, Hz.
    bytes_per_sample : float, optional
        What the caller spends per sample, bytes (see :func:`time_grid`).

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
    return _lines(q_points, durations_s, rate_hz, "joint_path", bytes_per_sample)
