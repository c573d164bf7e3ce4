"""Paper section 5: case I (7-P-9), case II (joint 2 locked, 7->9) and the colliding direct move.

Every case is the same route (``data/workcell.toml``): from point 1 at rest through the common
points to 7, then the case-specific part to 9, each segment a straight line in the horizontal
working plane with the quintic time law (:mod:`ledlib.trajectory`):

* ``"1"`` — case I, non-redundant: all four joints, tool pitch held (pointing down), round the
  obstacle 7 → P → 9 (paper Fig. 4, torques Figs. 6–15).
* ``"2"`` — case II, redundant: joint 2 is locked on arrival at 7 and released at 9; joints 1, 3,
  4 take the tool straight 7 → 9 and the tool pitch varies (Fig. 3, Figs. 16–27). While locked,
  q̇2 = q̈2 = 0 exactly and T2 is the torque the lock (brake) must hold.
* ``"direct"`` — all joints straight 7 → 9: link 2 strikes the obstacle (Fig. 5).

Each sample carries the full four-joint dynamics ``T = D(q) q̈ + h(q, q̇) + C(q)`` (paper eq 4;
**C is gravity**, h Coriolis and centrifugal) and the clearance to the obstacle.

Command line: ``python -m ledlib case {1,2,direct} [--robot F] [--workcell F] [--move-time S] [--csv PATH]``
prints a summary (with the peak tool speed and acceleration against the workcell's limits: a
``--move-time`` that breaks them is flagged, not refused — it is a what-if); ``--csv`` writes
one row per sample (atomically, mode 0666 less the umask) with the columns :data:`CSV_COLUMNS`:
t_s (s); q1..q4 (rad); qd1..qd4 (rad/s); qdd1..qdd4 (rad/s²); T1..T4 (N·m); D11..D44 row-major
(kg·m²); h1..h4, C1..C4 (N·m); clearance_m (m, the smallest over the links, negative =
collision); joint2_locked (1 while joint 2 is locked, else 0).
"""

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import LedlibError
from .ik import solve_locked, solve_oriented, tool_pitch
from .trajectory import cartesian_path, limited_durations
from .workcell import CASES, TimeLaw, clearance, load_workcell

DEFAULT_ROBOT = "data/robots/paper_arm.toml"
DEFAULT_WORKCELL = "data/workcell.toml"
CASE_TITLES = {"1": "case I (non-redundant, 7-P-9)", "2": "case II (redundant, joint 2 locked 7->9)",
               "direct": "direct 7->9 with all joints (collides)"}
CSV_COLUMNS = (["t_s"] + [f"{k}{i}" for k in ("q", "qd", "qdd", "T") for i in range(1, 5)]
               + [f"D{i}{j}" for i in range(1, 5) for j in range(1, 5)]
               + [f"{k}{i}" for k in ("h", "C") for i in range(1, 5)] + ["clearance_m", "joint2_locked"])


@dataclass(frozen=True)
class CaseTable:
    """One case sampled along its route. Arrays have N rows (samples); joint j is column j−1.

    Attributes
    ----------
    case : str
        ``"1"``, ``"2"`` or ``"direct"``.
    t : (N,)
        s.
    p, pd, pdd : (N, 3)
        Tool point, m, its velocity, m/s, and acceleration, m/s² (base frame).
    q, qd, qdd : (N, 4)
        rad, rad/s, rad/s².
    T : (N, 4)
        Joint torques, N·m: ``D q̈ + h + C``; T2 while locked is the lock's holding torque.
    D : (N, 4, 4)
        Inertia matrix, kg·m² (paper eq 15).
    h, C : (N, 4)
        Velocity (Coriolis + centrifugal) and gravity terms, N·m (paper eqs 3, 11–14).
    link_clearance : (N, 4)
        Clearance of links 1..4 to the obstacle, m.
    locked : (N,) bool
        Joint 2 locked (case II from arrival at the lock point to the release point, inclusive).
    segment : (N,) int
        0-based index into ``route``'s segments.
    route : list of str
        Point names in order; segment k runs from ``route[k]`` to ``route[k + 1]``.
    starts : (len(route),)
        Time at each route point, s.
    points : dict
        All named points of the workcell, m.
    case_span : tuple of (float, float)
        Start and end of the case-specific part (arrival at 7, arrival at 9), s.
    time_law : ledlib.workcell.TimeLaw
        The workcell's tool limits (:func:`tool_peaks` checks the route against them).

    Examples
    --------
    >>> table = build_case("1")
    >>> table.q.shape, table.D.shape, table.route[-3:], round(table.case_span[1] - table.case_span[0], 2)
    ((748, 4), (748, 4, 4), ['7', 'P', '9'], 3.76)
    """

    case: str
    t: np.ndarray
    p: np.ndarray
    pd: np.ndarray
    pdd: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    T: np.ndarray
    D: np.ndarray
    h: np.ndarray
    C: np.ndarray
    link_clearance: np.ndarray
    locked: np.ndarray
    segment: np.ndarray
    route: list
    starts: np.ndarray
    points: dict
    case_span: tuple
    time_law: TimeLaw

    @property
    def clearance(self):
        """Smallest clearance over the links per sample, (N,), m.

        >>> bool(build_case("direct").clearance.min() < 0)
        True
        """
        return self.link_clearance.min(axis=1)

    @property
    def inertial(self):
        """Inertial torque ``D q̈`` per joint, (N, 4), N·m.

        >>> table = build_case("1")
        >>> bool(np.allclose(table.inertial + table.h + table.C, table.T))
        True
        """
        return np.einsum("nij,nj->ni", self.D, self.qdd)

    @property
    def pitch(self):
        """Tool pitch φ = q2 + q3 + q4, (N,), rad.

        >>> round(float(np.degrees(build_case("2").pitch.min())), 1)
        -143.0
        """
        return tool_pitch(self.q)

    def segment_name(self, k):
        """``"7->9"`` for segment k (0-based).

        >>> build_case("1").segment_name(6)
        '7->P'
        """
        return f"{self.route[k]}->{self.route[k + 1]}"

    def sample_at(self, name):
        """Index of the sample at which the tool arrives at route point ``name``.

        >>> table = build_case("1")
        >>> k = table.sample_at("P")
        >>> table.p[k].round(3).tolist(), float(table.t[k])
        ([0.71, 0.0, 0.1], 5.59)
        """
        if name not in self.route:
            raise LedlibError(f"point {name!r} is not on the route {'-'.join(self.route)}")
        return int(np.argmin(np.abs(self.t - self.starts[self.route.index(name)])))

    def frame_origins(self, robot, k):
        """Frame origins of the arm at sample k, (L + 1, 3), m, for drawing.

        >>> from ledlib import paper_arm
        >>> build_case("1").frame_origins(paper_arm(), 0).shape
        (5, 3)
        """
        return robot.fkine(self.q[k])[:, :3, 3]


def route_durations(workcell, names, case_part=None, move_time_s=None):
    """Segment durations of a route from the workcell's time law, s.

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

    Returns
    -------
    numpy.ndarray, (len(names) − 1,)
        s.

    Examples
    --------
    >>> from ledlib.workcell import load_workcell
    >>> cell = load_workcell()
    >>> route_durations(cell, ["7", "P", "9"], (0, 1), move_time_s=4.0).tolist()
    [2.0, 2.0]
    """
    xyz = workcell.xyz(names)
    lengths = np.linalg.norm(np.diff(xyz, axis=0), axis=1)
    law = workcell.time_law
    durations = limited_durations(lengths, law.max_speed_m_s, law.max_acceleration_m_s2, law.min_segment_s)
    if move_time_s is not None:
        if not np.isfinite(move_time_s) or move_time_s <= 0:
            raise LedlibError(f"move time {move_time_s!r} s must be a positive number")
        first, last = case_part
        part = lengths[first:last + 1]
        durations[first:last + 1] = move_time_s * part / part.sum()
    return durations


def build_case(case, robot=None, workcell=None, move_time_s=None):
    """Sample one case along its route with the full four-joint dynamics and clearance.

    Parameters
    ----------
    case : {"1", "2", "direct"}
    robot : Manipulator, optional
        Of the paper arm's structure; ``data/robots/paper_arm.toml`` by default.
    workcell : Workcell, optional
        ``data/workcell.toml`` by default.
    move_time_s : float, optional
        Duration of the case-specific part (7 → … → 9), s; from the time law if omitted. Not
        checked against the tool limits (a what-if): :func:`tool_peaks` reports the excess.

    Returns
    -------
    CaseTable

    Notes
    -----
    The all-joint IK (tool pitch held) is solved on every sample *not* locked; case II's locked
    samples (arrival at the lock point to arrival at the release point) are solved by the
    locked IK only, from the lock posture (the all-joint posture at the lock point). So a route
    that only the locked arm can follow builds for case II.

    Raises
    ------
    LedlibError
        Unknown case, a route point or sample out of reach or singular (named), or a release
        posture that does not match the all-joint posture at the release point.

    Examples
    --------
    >>> table = build_case("2")
    >>> bool(np.all(table.qd[table.locked, 1] == 0)), bool(np.all(table.qdd[table.locked, 1] == 0))
    (True, True)
    >>> bool(np.allclose(table.T, table.inertial + table.h + table.C))
    True
    """
    from .data import load_robot

    case = str(case)
    if case not in CASES:
        raise LedlibError(f"unknown case {case!r}: choose from {', '.join(CASES)}")
    robot = load_robot(DEFAULT_ROBOT) if robot is None else robot
    workcell = load_workcell(DEFAULT_WORKCELL) if workcell is None else workcell
    names = workcell.route_points(case)
    first = len(workcell.route["before"]) - 1
    last = first + len(workcell.route[case]) - 2
    durations = route_durations(workcell, names, (first, last), move_time_s)
    path = cartesian_path(workcell.xyz(names), durations, workcell.time_law.rate_hz)
    pitch = workcell.tool_pitch_rad

    def label(k):
        s = path.segment[k]
        return f"{workcell.source}: route of case {case}, t = {path.t[k]:.2f} s (segment {names[s]}->{names[s + 1]})"

    for name in names:  # name the point itself if a via point is out of reach
        solve_oriented(robot, workcell.points[name], pitch, names=f"{workcell.source}: point {name!r}")
    n = len(path.t)
    locked = np.zeros(n, dtype=bool)
    if case == "2":
        lock_at, release_at = path.starts[first], path.starts[last + 1]
        tol = 0.25 / workcell.time_law.rate_hz
        locked = (path.t >= lock_at - tol) & (path.t <= release_at + tol)
    q, qd, qdd = np.empty((n, 4)), np.empty((n, 4)), np.empty((n, 4))
    free = np.flatnonzero(~locked)
    q[free], qd[free], qdd[free] = solve_oriented(robot, path.x[free], pitch, path.xd[free], path.xdd[free],
                                                  names=lambda k: label(free[k]))
    if case == "2":
        held = np.flatnonzero(locked)
        q_lock = solve_oriented(robot, workcell.points[names[first]], pitch)[0]  # = the sample at arrival at 7
        wrist = "down" if q_lock[3] <= 0 else "up"
        ql, qdl, qddl = solve_locked(robot, path.x[held], float(q_lock[1]), path.xd[held], path.xdd[held],
                                     wrist=wrist, names=lambda k: label(held[k]))
        release = names[last + 1]
        q_free = solve_oriented(robot, workcell.points[release], pitch)[0]
        if not np.allclose(ql[-1], q_free, atol=1e-6):
            raise LedlibError(
                f"{workcell.source}: case 2 releases joint 2 at point {release!r} in posture "
                f"{np.degrees(ql[-1]).round(2).tolist()} deg, not the all-joint posture "
                f"{np.degrees(q_free).round(2).tolist()} deg: put the release point at the same distance "
                f"from the joint-1 axis as the lock point {names[first]!r}")
        q[held], qd[held], qdd[held] = ql, qdl, qddl
    D = robot.inertia_matrix(q)
    h = robot.velocity_terms(q, qd)
    C = robot.gravity_terms(q)
    T = np.einsum("nij,nj->ni", D, qdd) + h + C
    link_clearance = clearance(robot.fkine(q), workcell.link_radii_m, workcell.obstacle)
    return CaseTable(case=case, t=path.t, p=path.x, pd=path.xd, pdd=path.xdd, q=q, qd=qd, qdd=qdd, T=T, D=D, h=h, C=C,
                     link_clearance=link_clearance, locked=locked, segment=path.segment, route=names,
                     starts=path.starts, points=dict(workcell.points),
                     case_span=(float(path.starts[first]), float(path.starts[last + 1])),
                     time_law=workcell.time_law)


def paper_case(case, masses=None, lengths=None, payload=0.0, move_time_s=None, workcell=None):
    """:func:`build_case` on :func:`ledlib.paper_arm` with changed masses, lengths, payload.

    Parameters
    ----------
    case : {"1", "2", "direct"}
    masses, lengths : sequence of 4, optional
        kg, m (defaults from ``data/robots/paper_arm.toml``).
    payload : float
        Point mass at the tool, kg.
    move_time_s : float, optional
        Duration of the case-specific part, s (a what-if: see :func:`tool_peaks`).
    workcell : Workcell, optional

    Returns
    -------
    CaseTable

    Examples
    --------
    >>> light, heavy = paper_case("1"), paper_case("1", payload=2.0)
    >>> bool(np.abs(heavy.T).max() > np.abs(light.T).max())
    True
    """
    from .paper import paper_arm

    return build_case(case, paper_arm(masses=masses, lengths=lengths, payload=payload), workcell, move_time_s)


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


def summary(table):
    """A short text summary: duration, peak |T_i|, tool speed and acceleration, minimum clearance and where.

    A broken tool limit (a short ``move_time_s``) gets its own ``WARNING:`` line.

    Examples
    --------
    >>> print(summary(build_case("2")).splitlines()[0])
    case II (redundant, joint 2 locked 7->9): route 1-2-3-4-5-6-7-9, 714 samples, duration 7.13 s
    >>> print(summary(build_case("2", move_time_s=0.5)).splitlines()[3])
    WARNING: peak tool speed 3.413 m/s at t = 3.96 s exceeds the workcell limit of 0.5 m/s
    """
    stats, where, tool = torque_stats(table), min_clearance(table), tool_peaks(table)
    law = table.time_law
    lines = [f"{CASE_TITLES[table.case]}: route {'-'.join(table.route)}, {len(table.t)} samples, "
             f"duration {stats['duration_s']:.2f} s"]
    lines.append("peak |T| (N·m): " + ", ".join(
        f"T{j + 1} {stats['peak_Nm'][j]:.1f} at {stats['peak_t_s'][j]:.2f} s" for j in range(4)))
    lines.append(f"tool: peak speed {tool['speed_m_s']:.3f} m/s at {tool['speed_t_s']:.2f} s, peak acceleration "
                 f"{tool['acceleration_m_s2']:.3f} m/s² at {tool['acceleration_t_s']:.2f} s (workcell limits "
                 f"{law.max_speed_m_s:g} m/s, {law.max_acceleration_m_s2:g} m/s², segments >= {law.min_segment_s:g} s)")
    lines += [f"WARNING: {text}" for text in tool["warnings"]]
    verdict = "COLLISION" if where["clearance_m"] < 0 else "clear"
    lines.append(f"minimum clearance {where['clearance_m'] * 1000:.1f} mm ({verdict}) at t = {where['t_s']:.2f} s, "
                 f"link {where['link']}, segment {where['segment']} ({describe_nearest(where)})")
    if table.locked.any():
        t_locked = table.t[table.locked]
        lines.append(f"joint 2 locked from {t_locked[0]:.2f} s to {t_locked[-1]:.2f} s at "
                     f"q2 = {np.degrees(table.q[table.locked, 1][0]):.2f} deg; peak holding torque "
                     f"{np.abs(table.T[table.locked, 1]).max():.1f} N·m")
    return "\n".join(lines)


def csv_rows(table):
    """The CSV table as an (N, 43) array in :data:`CSV_COLUMNS` order.

    >>> csv_rows(build_case("1")).shape[1] == len(CSV_COLUMNS)
    True
    """
    n = len(table.t)
    rows = np.column_stack([table.t, table.q, table.qd, table.qdd, table.T, table.D.reshape(n, 16),
                            table.h, table.C, table.clearance, table.locked.astype(float)])
    return rows + 0.0  # no "-0" in the file


def _umask():
    """The process umask, read without changing it where Linux allows (``/proc/self/status``).

    Elsewhere it is set and restored at once (``os.umask`` can only be read by setting it).

    >>> 0 <= _umask() <= 0o777
    True
    """
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_csv(table, path):
    """Write the case table as CSV, atomically: a temp file in the same folder, then ``os.replace``.

    An error on the way leaves no new file at ``path`` (an old one stays as it was) and no temp
    file. The file gets the mode a plain ``open()`` would give it (``0o666`` less the umask),
    not the temp file's 0600. Columns: :data:`CSV_COLUMNS`; ``joint2_locked`` is 0 or 1.

    Parameters
    ----------
    table : CaseTable
    path : str or pathlib.Path

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> out = write_csv(build_case("1"), folder / "case1.csv")
    >>> out.read_text().splitlines()[0].split(",")[:3]
    ['t_s', 'q1', 'q2']
    """
    path = Path(path)
    rows = csv_rows(table)
    mode = 0o666 & ~_umask()  # what open() would give a new file; NamedTemporaryFile makes it 0600
    formats = ["%.12g"] * (rows.shape[1] - 1) + ["%d"]
    handle = tempfile.NamedTemporaryFile("w", dir=path.parent, prefix=f".{path.name}.", suffix=".tmp",
                                         delete=False, newline="")
    try:
        with handle:
            np.savetxt(handle, rows, delimiter=",", header=",".join(CSV_COLUMNS), comments="", fmt=formats)
        os.chmod(handle.name, mode)
        os.replace(handle.name, path)
    except BaseException:
        Path(handle.name).unlink(missing_ok=True)
        raise
    return path


def add_arguments(parser):
    """Options of ``python -m ledlib case`` (see the module docstring).

    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> args = parser.parse_args(["2", "--csv", "out.csv"])
    >>> args.case, args.robot, args.workcell, args.csv
    ('2', 'data/robots/paper_arm.toml', 'data/workcell.toml', 'out.csv')
    """
    parser.add_argument("case", choices=CASES, help="1: 7-P-9 all joints; 2: joint 2 locked 7->9; "
                        "direct: all joints 7->9 (collides)")
    parser.add_argument("--robot", default=DEFAULT_ROBOT, help=f"robot TOML (default {DEFAULT_ROBOT})")
    parser.add_argument("--workcell", default=DEFAULT_WORKCELL, help=f"workcell TOML (default {DEFAULT_WORKCELL})")
    parser.add_argument("--move-time", type=float, default=None, metavar="S",
                        help="duration of the case-specific part 7..9, s (default: from the time law); "
                        "a what-if: the summary flags any tool limit it breaks")
    parser.add_argument("--csv", default=None, metavar="PATH", help="write one row per sample to this CSV file")


def run(args):
    """Build the case, print its summary, write the CSV if asked; returns the exit status 0.

    Raises :class:`LedlibError` (or ``OSError``) for a bad file or argument; ``python -m ledlib``
    turns it into a one-line ``error: ...`` and exit status 2.

    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> run(parser.parse_args(["direct"]))  # doctest: +ELLIPSIS
    direct 7->9 with all joints (collides): ...
    minimum clearance -37.2 mm (COLLISION) at t = 5.42 s, link 2, segment 7->9 (tool over point 8)
    0
    """
    from .data import load_robot

    robot = load_robot(args.robot)
    workcell = load_workcell(args.workcell)
    table = build_case(args.case, robot, workcell, move_time_s=args.move_time)
    if args.csv:
        target = Path(args.csv)
        if target.is_dir():
            raise LedlibError(f"--csv {args.csv}: is a directory, not a file path")
        if not target.parent.is_dir():
            raise LedlibError(f"--csv {args.csv}: folder {target.parent} does not exist")
    print(summary(table))
    if args.csv:
        out = write_csv(table, args.csv)
        print(f"wrote {len(table.t)} rows x {len(CSV_COLUMNS)} columns to {out}")
    return 0
