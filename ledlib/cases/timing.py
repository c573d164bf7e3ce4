"""Timing a case's route: segment durations from the workcell's time law or a move time,
checked against the workcell's sample rate and the memory available (:func:`route_durations`).

A time law too fast to sample is refused, never trusted: every segment needs at least
:data:`~ledlib.workcell.trajectory.MIN_SAMPLES_PER_SEGMENT` (10) sample periods, and the
message says the shortest move time (or the rate) that would do. A route too long to count or
to hold in memory is refused before anything is allocated, naming the field or argument that
made it so.
"""

import itertools

import numpy as np

from ..errors import LedlibError
from ..workcell.sampling import MAX_SAMPLE_COUNT, check_sample_budget
from ..workcell.trajectory import (
    MIN_SAMPLES_PER_SEGMENT,
    QUINTIC_PEAK_ACCELERATION,
    QUINTIC_PEAK_SPEED,
    limited_durations,
    snap_durations,
)

#: Peak memory of building a case over the memory of its table (measured with tracemalloc on
#: the paper arm: about 4.2, from the IK work arrays, the frames of fkine and the batched
#: dynamics), rounded up for a margin.
WORK_FACTOR = 5.0


def case_bytes_per_sample(n):
    """Estimated peak memory of building (and reporting) one sample of a case, bytes.

    The table holds ``12 + 7n + n²`` float64 per sample for an n-joint arm (t, s, the tool's
    p, ṗ, p̈, then q, q̇, q̈, T, h, C, the link clearances and D, and the segment; 56 for the paper arm, of which
    the CSV writes 45); building it takes about :data:`WORK_FACTOR` times that.

    Parameters
    ----------
    n : int
        Number of joints.

    Returns
    -------
    float
        bytes.

    Examples
    --------
    >>> case_bytes_per_sample(4)
    2240.0
    """
    return WORK_FACTOR * 8.0 * (12 + 7 * n + n * n)


def _ceil_3(x):
    """x rounded up to three significant digits (a minimum that stays a minimum when printed)."""
    scale = 10.0 ** (np.floor(np.log10(x)) - 2)
    return float(np.ceil(x / scale * (1 - 1e-12)) * scale)


def _causes(law, lengths, case_part, move_time_s):
    """What set each segment's duration, as text naming the workcell field or the argument."""
    by = np.stack([QUINTIC_PEAK_SPEED * lengths / law.max_speed_m_s,
                   np.sqrt(QUINTIC_PEAK_ACCELERATION * lengths / law.max_acceleration_m_s2),
                   np.full_like(lengths, law.min_segment_s)])
    names = [f"[time_law] max_speed_m_s = {law.max_speed_m_s:g} m/s",
             f"[time_law] max_acceleration_m_s2 = {law.max_acceleration_m_s2:g} m/s²",
             f"[time_law] min_segment_s = {law.min_segment_s:g} s"]
    with np.errstate(invalid="ignore"):
        causes = [names[i] for i in np.argmax(np.nan_to_num(by, nan=np.inf), axis=0)]
    if move_time_s is not None:
        first, last = case_part
        causes[first:last + 1] = [f"move_time_s = {move_time_s:g} s"] * (last + 1 - first)
    return causes


def route_durations(workcell, names, case_part=None, move_time_s=None, bytes_per_sample=None):
    """Segment durations of a route from the workcell's time law, s, checked against its rate.

    Parameters
    ----------
    workcell : Workcell
    names : list of str
        Route point names.
    case_part : tuple of (int, int), optional
        First and last segment index (inclusive) of the case-specific part.
    move_time_s : float, optional
        If given, the case-specific segments together last this long, split in proportion to
        their lengths (the same peak tool speed on each); the others keep the time law. This
        what-if override does **not** respect the tool limits or ``min_segment_s``:
        :func:`tool_peaks` and :func:`summary` flag what it breaks.
    bytes_per_sample : float, optional
        What a sample will cost (:func:`case_bytes_per_sample`); if given, the route's samples
        are checked against the memory available before anything is built.

    Returns
    -------
    numpy.ndarray, (len(names) − 1,)
        s, before rounding to whole sample periods.

    Raises
    ------
    LedlibError
        One line naming the cause: ``move_time_s`` not a positive finite number; a segment with
        fewer than :data:`~ledlib.workcell.trajectory.MIN_SAMPLES_PER_SEGMENT` (10) sample
        periods at the workcell's ``rate_hz`` (a time law too fast to sample: the message gives
        the shortest move time the rate can sample, or the rate the route needs); a sample
        count that does not fit in a float64 or the route's samples in memory (with the
        estimate and the field or argument that made the route so long).

    Examples
    --------
    >>> from ledlib.workcell import load_workcell
    >>> cell = load_workcell()
    >>> route_durations(cell, ["7", "P", "9"], (0, 1), move_time_s=4.0).tolist()
    [2.0, 2.0]
    >>> route_durations(cell, ["7", "P", "9"], (0, 1), move_time_s=0.05)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: move time: move_time_s = 0.05 s is too fast to sample at ...rate_hz = 100 Hz: \
segment 7->P would last 0.025 s, 2.5 sample periods, fewer than the 10 each segment needs; the shortest move \
time this rate can sample is 0.2 s
    """
    source, law = workcell.source, workcell.time_law
    xyz = workcell.xyz(names)
    lengths = np.linalg.norm(np.diff(xyz, axis=0), axis=1)
    try:
        durations = limited_durations(lengths, law.max_speed_m_s, law.max_acceleration_m_s2, law.min_segment_s)
    except LedlibError as err:
        raise LedlibError(f"{source}: [time_law]: {err}") from None
    if move_time_s is not None:
        if (isinstance(move_time_s, bool) or not isinstance(move_time_s, (int, float, np.number))
                or not np.isfinite(move_time_s) or move_time_s <= 0):
            raise LedlibError(f"move time: move_time_s = {move_time_s!r} is not a positive finite number of seconds")
        if case_part is None:
            raise LedlibError("route_durations: move_time_s needs case_part, the segments it times")
        first, last = case_part
        part = lengths[first:last + 1]
        durations[first:last + 1] = move_time_s * part / part.sum()
    causes = _causes(law, lengths, case_part, move_time_s)
    segment = [f"{a}->{b}" for a, b in itertools.pairwise(names)]
    with np.errstate(over="ignore"):
        periods = durations * law.rate_hz
    big = np.flatnonzero(~(periods <= MAX_SAMPLE_COUNT))
    if big.size:
        k = int(big[0])
        raise LedlibError(f"{source}: segment {segment[k]} would last {durations[k]:.3g} s (set by {causes[k]}): "
                          f"at rate_hz = {law.rate_hz:g} Hz that is {periods[k]:.3g} samples, more than a sample "
                          f"count can hold (2**53 = {MAX_SAMPLE_COUNT:.3g})")
    short = np.flatnonzero(periods < MIN_SAMPLES_PER_SEGMENT * (1 - 1e-9))
    if short.size:
        k = int(short[0])
        few = (f"segment {segment[k]} would last {durations[k]:.3g} s, {periods[k]:.3g} sample periods, fewer "
               f"than the {MIN_SAMPLES_PER_SEGMENT} each segment needs")
        if causes[k].startswith("move_time_s"):
            part = lengths[case_part[0]:case_part[1] + 1]
            shortest = _ceil_3(MIN_SAMPLES_PER_SEGMENT / law.rate_hz * part.sum() / part.min())
            raise LedlibError(f"move time: move_time_s = {move_time_s:g} s is too fast to sample at the workcell's "
                              f"rate_hz = {law.rate_hz:g} Hz: {few}; the shortest move time this rate can sample "
                              f"is {shortest:g} s")
        need = _ceil_3(MIN_SAMPLES_PER_SEGMENT / durations.min())
        raise LedlibError(f"{source}: [time_law] rate_hz = {law.rate_hz:g} Hz is too low to sample the route: {few} "
                          f"(its duration set by {causes[k]}); the route needs rate_hz >= {need:g} Hz")
    if bytes_per_sample is not None:
        snapped = snap_durations(durations, law.rate_hz)
        k = int(np.argmax(snapped))
        what = (f"{source}: route {'-'.join(names)}, {snapped.sum():.3g} s at rate_hz = {law.rate_hz:g} Hz "
                f"(longest segment {segment[k]}, {snapped[k]:.3g} s, set by {causes[k]})")
        check_sample_budget(np.rint(snapped * law.rate_hz).sum() + 1, bytes_per_sample, what)
    return durations
