"""What a case's numbers mean: torque statistics, the minimum clearance and where, tool peaks.
"""


import numpy as np

from ..errors import LedlibError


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
    dict
        ``"duration_s"`` float; ``"peak_Nm"``, ``"rms_Nm"``, ``"energy_J"`` arrays (4,);
        ``"peak_t_s"`` (4,) time of each peak.

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> stats = torque_stats(build_case("1"))
    >>> stats["peak_Nm"].shape, bool(stats["energy_J"][1] > 0)
    ((4,), True)
    """
    if span is None:
        keep = slice(None)
    else:
        start, end = table.case_span if span == "case" else span
        tol = 0.25 * (table.t[1] - table.t[0])
        keep = (table.t >= start - tol) & (table.t <= end + tol)
    t, T, qd = table.t[keep], table.T[keep], table.qd[keep]
    if len(t) < 2:
        raise LedlibError(f"torque_stats: span {span!r} holds fewer than two samples")
    duration = float(t[-1] - t[0])
    peak_index = np.argmax(np.abs(T), axis=0)
    return {"duration_s": duration,
            "peak_Nm": np.abs(T).max(axis=0),
            "peak_t_s": t[peak_index],
            "rms_Nm": np.sqrt(np.trapezoid(T**2, t, axis=0) / duration),
            "energy_J": np.trapezoid(np.abs(T * qd), t, axis=0)}


#: Samples whose clearance is within this of the minimum count as the minimum, m (see :func:`min_clearance`).
CLEARANCE_TIE_M = 1e-12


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
    >>> nearest_point(table, len(table.t) - 1), nearest_point(table, min_clearance(table)["index"])
    (('9', 0.0), ('8', 0.0))
    """
    seg = int(table.segment[k])
    a, b = (np.asarray(table.points[n][:2], dtype=float) for n in table.route[seg:seg + 2])
    xy = {n: np.asarray(p[:2], dtype=float) for n, p in table.points.items()}
    step = b - a
    along = {n: np.clip(np.dot(p - a, step) / np.dot(step, step), 0.0, 1.0) for n, p in xy.items()}
    names = [table.route[seg], table.route[seg + 1]] + [
        n for n, p in xy.items() if n not in table.route[seg:seg + 2]
        and np.linalg.norm(a + along[n] * step - p) < 1e-6]
    distance = np.array([np.linalg.norm(xy[n] - table.p[k, :2]) for n in names])
    best = int(np.argmin(distance))
    return names[best], round(float(distance[best]), 6)


def min_clearance(table):
    """Where the route comes closest to the obstacle.

    Several samples can share the minimum up to rounding (a route symmetric about the
    obstacle, like case I's 7-P-9, has mirror-image minima a few 1e-17 m apart): the **first**
    sample within :data:`CLEARANCE_TIE_M` (1e-12 m) of the minimum is reported, so the answer
    does not depend on floating-point noise.

    Returns
    -------
    dict
        ``"clearance_m"`` (m), ``"t_s"`` (s), ``"link"`` (numbered from 1), ``"segment"`` (e.g.
        ``"7->9"``), ``"nearest_point"`` (name of the point of that segment nearest the tool then,
        see :func:`nearest_point`) and ``"nearest_point_m"`` (its distance, m), ``"index"``.

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> where = min_clearance(build_case("direct"))
    >>> where["link"], where["segment"], where["nearest_point"], bool(where["clearance_m"] < 0)
    (2, '7->9', '8', True)
    >>> where = min_clearance(build_case("1"))  # mid-leg 7->P (its mirror on P->9 ties)
    >>> where["t_s"], where["segment"], round(where["clearance_m"], 4)
    (4.74, '7->P', 0.0347)
    """
    per_sample = table.clearance
    k = int(np.flatnonzero(per_sample <= per_sample.min() + CLEARANCE_TIE_M)[0])
    link = int(np.argmin(table.link_clearance[k]))
    name, distance = nearest_point(table, k)
    return {"clearance_m": float(table.link_clearance[k, link]), "t_s": float(table.t[k]), "link": link + 1,
            "segment": table.segment_name(int(table.segment[k])), "nearest_point": name,
            "nearest_point_m": distance, "index": k}


def tool_peaks(table):
    """Peak Cartesian tool speed and acceleration of the sampled route, against the workcell's limits.

    The workcell's time law sizes every segment so that the tool stays within ``max_speed_m_s``
    and ``max_acceleration_m_s2`` and lasts at least ``min_segment_s``; a ``move_time_s``
    override (a what-if) can break all three. Each excess is reported in ``"warnings"`` (a
    relative slack of 1e-9 allows for the rounding of durations to whole sample periods).

    Parameters
    ----------
    table : CaseTable

    Returns
    -------
    dict
        ``"speed_m_s"``, ``"speed_t_s"``: peak ``|ṗ|`` (m/s) and when (s);
        ``"acceleration_m_s2"``, ``"acceleration_t_s"``: peak ``|p̈|`` (m/s²) and when (s);
        ``"shortest_segment"`` (e.g. ``"5->6"``) and ``"shortest_segment_s"`` (s);
        ``"warnings"``: list of str, one per limit broken, each saying "exceeds the workcell
        limit of ..." (empty when the route respects them).

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> peaks = tool_peaks(build_case("1"))
    >>> round(peaks["speed_m_s"], 3), round(peaks["acceleration_m_s2"], 3), peaks["warnings"]
    (0.498, 1.994, [])
    >>> tool_peaks(build_case("1", move_time_s=1.0))["warnings"][0]
    'peak tool speed 1.871 m/s at t = 3.96 s exceeds the workcell limit of 0.5 m/s'
    """
    law = table.time_law
    speed, acceleration = np.linalg.norm(table.pd, axis=1), np.linalg.norm(table.pdd, axis=1)
    ks, ka = int(np.argmax(speed)), int(np.argmax(acceleration))
    durations = np.diff(table.starts)
    short = int(np.argmin(durations))
    warnings = []
    if speed[ks] > law.max_speed_m_s * (1 + 1e-9):
        warnings.append(f"peak tool speed {speed[ks]:.3f} m/s at t = {table.t[ks]:.2f} s exceeds the workcell "
                        f"limit of {law.max_speed_m_s:g} m/s")
    if acceleration[ka] > law.max_acceleration_m_s2 * (1 + 1e-9):
        warnings.append(f"peak tool acceleration {acceleration[ka]:.3f} m/s² at t = {table.t[ka]:.2f} s exceeds "
                        f"the workcell limit of {law.max_acceleration_m_s2:g} m/s²")
    if durations[short] < law.min_segment_s * (1 - 1e-9):
        warnings.append(f"segment {table.segment_name(short)} lasts {durations[short]:.2f} s: below the "
                        f"workcell's min_segment_s (it exceeds the workcell limit of at least "
                        f"{law.min_segment_s:g} s per segment)")
    return {"speed_m_s": float(speed[ks]), "speed_t_s": float(table.t[ks]),
            "acceleration_m_s2": float(acceleration[ka]), "acceleration_t_s": float(table.t[ka]),
            "shortest_segment": table.segment_name(short), "shortest_segment_s": float(durations[short]),
            "warnings": warnings}


def describe_nearest(where):
    """``"tool over point 8"`` or ``"tool 205 mm from point P"`` for a :func:`min_clearance` result.

    >>> describe_nearest({"nearest_point": "P", "nearest_point_m": 0.2051})
    'tool 205 mm from point P'
    """
    if where["nearest_point_m"] < 0.0005:
        return f"tool over point {where['nearest_point']}"
    return f"tool {where['nearest_point_m'] * 1000:.0f} mm from point {where['nearest_point']}"
