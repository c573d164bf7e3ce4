"""What a case's numbers mean, as typed results: torque statistics (:class:`TorqueStats`), the
minimum clearance and where (:class:`Clearance`), the tool's peaks (:class:`ToolPeaks`).

The tool peaks and the clearance hold between samples: the peaks come from the quintic law's
exact per-segment peaks, the clearance is refined along the path fraction
(:mod:`~ledlib.cases.refine`). The torque statistics are of the samples (at least 10 sample
periods per segment: :data:`~ledlib.workcell.trajectory.MIN_SAMPLES_PER_SEGMENT`).
"""

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError
from ..workcell.trajectory import QUINTIC_PEAK_ACCELERATION, QUINTIC_PEAK_ACCELERATION_TAU, QUINTIC_PEAK_SPEED
from .refine import CLEARANCE_TIE_M, REFINE_TOLERANCE_M, refine_clearance

__all__ = ["CLEARANCE_TIE_M", "Clearance", "FieldsByKey", "ToolPeaks", "TorqueStats", "describe_nearest",
           "min_clearance", "nearest_point", "tool_peaks", "torque_stats"]


class FieldsByKey:
    """``result["name"]`` is ``result.name``: read-only, for code written against the dict results.

    Shared by the typed results of :mod:`ledlib.cases` and :mod:`ledlib.ui.case_panels`. Not a
    mapping: it cannot be iterated or assigned to (use :func:`dataclasses.fields`).

    >>> from ledlib.cases import build_case
    >>> stats = torque_stats(build_case("1"))
    >>> stats["duration_s"] == stats.duration_s
    True
    >>> stats["peak"]
    Traceback (most recent call last):
    ...
    KeyError: "TorqueStats has no field 'peak' (fields: duration_s, peak_Nm, peak_t_s, rms_Nm, energy_J)"
    """

    __slots__ = ()
    __iter__ = None  # not iterable: keys are the dataclass fields

    def __getitem__(self, key):
        names = [field.name for field in dataclasses.fields(self)]
        if key not in names:
            raise KeyError(f"{type(self).__name__} has no field {key!r} (fields: {', '.join(names)})")
        return getattr(self, key)


@dataclass(frozen=True, eq=False)
class TorqueStats(FieldsByKey):
    """Torque statistics of a case (:func:`torque_stats`); arrays have one entry per joint.

    Attributes
    ----------
    duration_s : float
        Duration of the span, s.
    peak_Nm : numpy.ndarray, (n,)
        Peak |T_i| over the samples, N·m.
    peak_t_s : numpy.ndarray, (n,)
        When each peak is reached, s.
    rms_Nm : numpy.ndarray, (n,)
        RMS T_i, N·m.
    energy_J : numpy.ndarray, (n,)
        ``∫ |T_i q̇_i| dt``, J.

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> stats = torque_stats(build_case("1"))
    >>> round(stats.duration_s, 2), stats.peak_Nm.round(1).tolist()
    (7.47, [5.4, 38.0, 9.1, 0.2])
    """

    duration_s: float
    peak_Nm: np.ndarray  # noqa: N815 (the unit's symbol)
    peak_t_s: np.ndarray
    rms_Nm: np.ndarray  # noqa: N815 (the unit's symbol)
    energy_J: np.ndarray  # noqa: N815 (the unit's symbol)


def torque_stats(table, span=None):
    """Peak |T|, RMS T and actuator work per joint; duration.

    The work is ``E_i = ∫ |T_i q̇_i| dt`` (trapezoid rule): the energy joint i's actuator
    delivers or absorbs, counting braking as cost too (no regeneration). RMS is
    ``√(1/t_f ∫ T_i² dt)``.

    Parameters
    ----------
    table : CaseTable
    span : {None, "case"} or tuple of (float, float)
        The whole route (default), only the case-specific part (``"case"``: from arrival at 7
        to arrival at 9), or a time window, s.

    Returns
    -------
    TorqueStats

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> stats = torque_stats(build_case("1"))
    >>> stats.peak_Nm.shape, bool(stats.energy_J[1] > 0)
    ((4,), True)
    """
    keep = slice(None) if span is None else table.span_rows(span)
    t, T, qd = table.t[keep], table.T[keep], table.qd[keep]
    if len(t) < 2:
        raise LedlibError(f"torque_stats: span {span!r} holds fewer than two samples")
    duration = float(t[-1] - t[0])
    peak_index = np.argmax(np.abs(T), axis=0)
    peak = np.abs(T).max(axis=0)
    scale = np.where(peak > 0, peak, 1.0)   # T / peak squared: a huge torque's own square would overflow
    return TorqueStats(duration_s=duration, peak_Nm=peak, peak_t_s=t[peak_index],
                       rms_Nm=scale * np.sqrt(np.trapezoid((T / scale) ** 2, t, axis=0) / duration),
                       energy_J=np.trapezoid(np.abs(T * qd), t, axis=0))


@dataclass(frozen=True)
class Clearance(FieldsByKey):
    """Where a route comes closest to the obstacle, between samples included (:func:`min_clearance`).

    Attributes
    ----------
    clearance_m : float
        The smallest clearance found, m; negative is a collision.
    t_s : float
        When, s.
    link : int
        Which link, numbered from 1.
    segment : str
        On which segment, e.g. ``"7->9"``.
    nearest_point : str
        The point of that segment nearest the tool then (see :func:`nearest_point`).
    nearest_point_m : float
        Its distance in XY, m.
    index : int
        The sample nearest in time (the minimum's own sample when it is one).
    s : float
        Path fraction on the segment, 0..1.
    sampled_clearance_m : float
        The smallest clearance of the samples alone (the CSV column's minimum), m.
    bound_m : float
        The true minimum is at most this below ``clearance_m``, m (at most half of
        ``tolerance_m``: see :mod:`ledlib.cases.refine`).
    tolerance_m : float
        How close the frame origins of neighbouring evaluated points came, m.
    evaluations : int
        Points evaluated between samples.

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> where = min_clearance(build_case("direct"))
    >>> where.link, where.segment, round(where.clearance_m * 1000, 1), where.bound_m <= where.tolerance_m / 2
    (2, '7->9', -37.2, True)
    """

    clearance_m: float
    t_s: float
    link: int
    segment: str
    nearest_point: str
    nearest_point_m: float
    index: int
    s: float
    sampled_clearance_m: float
    bound_m: float
    tolerance_m: float
    evaluations: int


def _nearest_on_segment(table, seg, xy):
    a, b = (np.asarray(table.points[n][:2], dtype=float) for n in table.route[seg:seg + 2])
    points = {n: np.asarray(p[:2], dtype=float) for n, p in table.points.items()}
    step = b - a
    along = {n: np.clip(np.dot(p - a, step) / np.dot(step, step), 0.0, 1.0) for n, p in points.items()}
    names = [table.route[seg], table.route[seg + 1]] + [
        n for n, p in points.items() if n not in table.route[seg:seg + 2]
        and np.linalg.norm(a + along[n] * step - p) < 1e-6]
    distance = np.array([np.linalg.norm(points[n] - xy) for n in names])
    best = int(np.argmin(distance))
    return names[best], round(float(distance[best]), 6)


def nearest_point(table, k):
    """The point of the current segment nearest (in XY) to the tool at sample k, and its distance, m.

    The candidates are the named points *on the segment the tool is moving along* at sample k:
    its two ends and any other workcell point lying on it (within 1 µm) — such as point 8, on
    no route but on the direct line 7–9, where link 2 strikes the obstacle. So the answer reads
    "segment 7->P, 205 mm from P", never a point of another part of the route.

    Parameters
    ----------
    table : CaseTable
    k : int
        Sample index.

    Returns
    -------
    name : str
    distance : float
        m, rounded to 1 µm.

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> table = build_case("direct")
    >>> nearest_point(table, len(table.t) - 1), nearest_point(table, min_clearance(table).index)
    (('9', 0.0), ('8', 0.0))
    """
    return _nearest_on_segment(table, int(table.segment[k]), table.p[k, :2])


def min_clearance(table, tolerance_m=REFINE_TOLERANCE_M):
    """Where the route comes closest to the obstacle, between samples included.

    The samples are only where the search starts: along each straight segment the arm's
    configuration depends on the path fraction alone, so the clearance is evaluated between
    samples wherever they could hide a smaller one, until the frame origins of neighbouring
    evaluated points are less than ``tolerance_m`` apart (:func:`ledlib.cases.refine.refine_clearance`).
    The verdict therefore does not depend on the move time or the sample rate.

    Several points can share the minimum up to rounding (a route symmetric about the obstacle,
    like case I's 7-P-9, has mirror-image minima a few 1e-17 m apart): the **first** in time
    within :data:`CLEARANCE_TIE_M` (1e-12 m) of the minimum is reported, so the answer does
    not depend on floating-point noise.

    Parameters
    ----------
    table : CaseTable
    tolerance_m : float
        m; 0.5 mm by default.

    Returns
    -------
    Clearance

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> where = min_clearance(build_case("direct"))
    >>> where.link, where.segment, where.nearest_point, bool(where.clearance_m < 0)
    (2, '7->9', '8', True)
    >>> min_clearance(build_case("direct", move_time_s=0.13)).clearance_m < 0  # 13 periods, the same collision
    True
    >>> where = min_clearance(build_case("1"))  # mid-leg 7->P (its mirror on P->9 ties)
    >>> round(where.t_s, 2), where.segment, round(where.clearance_m, 4)
    (4.74, '7->P', 0.0347)
    """
    low = refine_clearance(table, tolerance_m)
    link = int(np.argmin(low.link_clearance))
    k = low.sample if low.sample is not None else int(np.argmin(np.abs(table.t - low.t_s)))
    xy = table.geometry.tool_point([low.segment], [low.s])[0, :2]
    name, distance = _nearest_on_segment(table, low.segment, xy)
    return Clearance(clearance_m=float(low.link_clearance[link]), t_s=low.t_s, link=link + 1,
                     segment=table.segment_name(low.segment), nearest_point=name, nearest_point_m=distance, index=k,
                     s=low.s, sampled_clearance_m=float(table.clearance.min()), bound_m=low.bound_m,
                     tolerance_m=float(tolerance_m), evaluations=low.evaluations)


@dataclass(frozen=True)
class ToolPeaks(FieldsByKey):
    """The tool's exact peak speed and acceleration on a route, against the workcell's limits (:func:`tool_peaks`).

    Attributes
    ----------
    speed_m_s : float
        Peak ``|ṗ|``, m/s.
    speed_t_s : float
        When (mid-segment), s.
    acceleration_m_s2 : float
        Peak ``|p̈|``, m/s².
    acceleration_t_s : float
        When (the first of the segment's two equal peaks, accelerating), s.
    shortest_segment : str
        The shortest segment in time, e.g. ``"5->6"``.
    shortest_segment_s : float
        Its duration, s.
    warnings : list of str
        One per workcell limit broken, each saying "exceeds the workcell limit of ..."; empty
        when the route respects them.
    speed_segment, acceleration_segment : str
        The segments of the two peaks.

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> peaks = tool_peaks(build_case("1"))
    >>> round(peaks.speed_m_s, 3), peaks.speed_segment, peaks.warnings
    (0.498, '7->P', [])
    """

    speed_m_s: float
    speed_t_s: float
    acceleration_m_s2: float
    acceleration_t_s: float
    shortest_segment: str
    shortest_segment_s: float
    warnings: list
    speed_segment: str = ""
    acceleration_segment: str = ""


def _first_peak(values):
    """Index of the first value within a relative 1e-12 of the largest (mirror segments tie)."""
    return int(np.flatnonzero(values >= values.max() * (1 - 1e-12))[0])


def tool_peaks(table):
    """Peak Cartesian tool speed and acceleration of the route, exact, against the workcell's limits.

    On a straight segment of length L and duration T the quintic law peaks at speed
    ``15/8 · L/T`` at mid-segment and at acceleration ``10/√3 · L/T²`` at τ = 1/2 ∓ √3/6
    (:mod:`ledlib.workcell.trajectory`), so the peaks are computed from the segments, not
    read off the samples (which can miss them), and hold at every instant.

    The workcell's time law sizes every segment so that the tool stays within ``max_speed_m_s``
    and ``max_acceleration_m_s2`` and lasts at least ``min_segment_s``; a ``move_time_s``
    override (a what-if) can break all three. Each excess is reported in ``warnings`` (a
    relative slack of 1e-9 allows for the rounding of durations to whole sample periods).

    Parameters
    ----------
    table : CaseTable

    Returns
    -------
    ToolPeaks

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> peaks = tool_peaks(build_case("1"))
    >>> round(peaks.speed_m_s, 3), round(peaks.acceleration_m_s2, 3), peaks.warnings
    (0.498, 1.996, [])
    >>> tool_peaks(build_case("1", move_time_s=1.0)).warnings[0]
    'peak tool speed 1.871 m/s at t = 3.96 s exceeds the workcell limit of 0.5 m/s'
    """
    law = table.time_law
    lengths, durations, starts = table.segment_lengths, table.segment_durations, table.starts
    speed = QUINTIC_PEAK_SPEED * lengths / durations
    acceleration = QUINTIC_PEAK_ACCELERATION * lengths / durations**2
    js, ja, short = _first_peak(speed), _first_peak(acceleration), int(np.argmin(durations))
    speed_t = float(starts[js] + 0.5 * durations[js])
    acceleration_t = float(starts[ja] + QUINTIC_PEAK_ACCELERATION_TAU * durations[ja])
    warnings = []
    if speed[js] > law.max_speed_m_s * (1 + 1e-9):
        warnings.append(f"peak tool speed {speed[js]:.3f} m/s at t = {speed_t:.2f} s exceeds the workcell "
                        f"limit of {law.max_speed_m_s:g} m/s")
    if acceleration[ja] > law.max_acceleration_m_s2 * (1 + 1e-9):
        warnings.append(f"peak tool acceleration {acceleration[ja]:.3f} m/s² at t = {acceleration_t:.2f} s exceeds "
                        f"the workcell limit of {law.max_acceleration_m_s2:g} m/s²")
    if durations[short] < law.min_segment_s * (1 - 1e-9):
        warnings.append(f"segment {table.segment_name(short)} lasts {durations[short]:.2f} s: below the "
                        f"workcell's min_segment_s (it exceeds the workcell limit of at least "
                        f"{law.min_segment_s:g} s per segment)")
    return ToolPeaks(speed_m_s=float(speed[js]), speed_t_s=speed_t, acceleration_m_s2=float(acceleration[ja]),
                     acceleration_t_s=acceleration_t, shortest_segment=table.segment_name(short),
                     shortest_segment_s=float(durations[short]), warnings=warnings,
                     speed_segment=table.segment_name(js), acceleration_segment=table.segment_name(ja))


def describe_nearest(where):
    """``"tool over point 8"`` or ``"tool 205 mm from point P"`` for a :func:`min_clearance` result.

    >>> from ledlib.cases import build_case
    >>> describe_nearest(min_clearance(build_case("1")))
    'tool 203 mm from point P'
    """
    if where.nearest_point_m < 0.0005:
        return f"tool over point {where.nearest_point}"
    return f"tool {where.nearest_point_m * 1000:.0f} mm from point {where.nearest_point}"
