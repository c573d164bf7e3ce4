"""How many samples a sampled motion may have: counts that a float64 holds exactly, in tables
that fit in the memory available (:func:`check_sample_budget`), checked before anything is
allocated.
"""


from ..errors import LedlibError
from ..validate import available_memory_bytes

#: Assumed where the available memory cannot be read (not Linux), bytes.
FALLBACK_MEMORY_BYTES = 8 * 2**30

#: Largest sample count accepted: float64 holds every integer up to 2**53, so ``k / rate`` and
#: the counts stay exact (an int64 would hold 2**63 − 1, but the counts are computed in float).
MAX_SAMPLE_COUNT = 2**53
#: What :func:`ledlib.workcell.trajectory.time_grid` alone needs per sample, bytes: its five
#: float64 and one int64 arrays and about as many temporaries.
TIME_GRID_BYTES_PER_SAMPLE = 96


def _bytes(count):
    """``"1.6 PB"`` for a byte count (powers of 1000)."""
    units = ("B", "kB", "MB", "GB", "TB", "PB", "EB")
    power = 0
    while count >= 999.5 and power < len(units) - 1:
        count, power = count / 1000.0, power + 1
    return f"{count:.3g} {units[power]}"


def check_sample_budget(count, bytes_per_sample, what):
    """Refuse, before allocating, a sample count too large to hold or to fit in memory.

    Parameters
    ----------
    count : float
        Number of samples (a float: it may be beyond any integer type).
    bytes_per_sample : float
        What each sample will cost, bytes (the caller's estimate, work arrays included).
    what : str
        What is being sampled and where, the start of the message (e.g.
        ``"trajectory: 7.13 s at rate_hz = 1e+12 Hz"``).

    Returns
    -------
    int
        ``count``.

    Raises
    ------
    LedlibError
        ``count`` above :data:`MAX_SAMPLE_COUNT`, or ``count × bytes_per_sample`` above
        :func:`ledlib.validate.available_memory_bytes`; the message gives the estimate.

    Examples
    --------
    >>> check_sample_budget(748, 2000, "case I")
    748
    >>> check_sample_budget(7.13e12, 2000, "trajectory: 7.13 s at rate_hz = 1e+12 Hz")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: trajectory: 7.13 s at rate_hz = 1e+12 Hz is 7.13e+12 samples of about 2 kB each, \
14.3 PB in all: more than the ... of memory available
    """
    if not count <= MAX_SAMPLE_COUNT:
        raise LedlibError(f"{what} is {count:.3g} samples, more than a sample count can hold "
                          f"(2**53 = {MAX_SAMPLE_COUNT:.3g})")
    need, have = float(count) * float(bytes_per_sample), available_memory_bytes() or FALLBACK_MEMORY_BYTES
    if need > have:
        raise LedlibError(f"{what} is {count:.3g} samples of about {_bytes(bytes_per_sample)} each, "
                          f"{_bytes(need)} in all: more than the {_bytes(have)} of memory available")
    return int(count)
