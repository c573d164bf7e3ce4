"""Building a case: the route's durations, the inverse kinematics on every sample, the dynamics
and the clearance (:func:`build_case`, :func:`paper_case`).
"""


import numpy as np

from ..errors import LedlibError
from ..paper.ik import solve_locked, solve_oriented
from ..workcell.cell import CASES, load_workcell
from ..workcell.geometry import clearance
from ..workcell.trajectory import cartesian_path, limited_durations
from .table import DEFAULT_ROBOT, DEFAULT_WORKCELL, CaseTable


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
    from ..model.robot_file import load_robot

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
    from ..paper.arm import paper_arm

    return build_case(case, paper_arm(masses=masses, lengths=lengths, payload=payload), workcell, move_time_s)
