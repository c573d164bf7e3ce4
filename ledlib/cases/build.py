"""Building a case: the inverse kinematics on every sample of the route (timed by
:mod:`~ledlib.cases.timing`), the dynamics and the clearance (:func:`build_case`,
:func:`paper_case`), and the route's geometry as a function of the path fraction
(:class:`RouteGeometry`), which the clearance refinement (:mod:`~ledlib.cases.refine`)
evaluates between samples.

The dynamics and the tables are generic in the number of joints ``robot.n``; what only the
paper's arm can do is its closed-form inverse kinematics (:mod:`ledlib.paper.ik`), which
every case needs to follow its Cartesian route.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError
from ..paper.ik import arm_geometry, solve_locked, solve_oriented
from ..workcell.cell import CASES, load_workcell
from ..workcell.geometry import Obstacle, clearance
from ..workcell.trajectory import cartesian_path
from .table import DEFAULT_ROBOT, DEFAULT_WORKCELL, CaseTable
from .timing import case_bytes_per_sample, route_durations

__all__ = ["RouteGeometry", "build_case", "case_bytes_per_sample", "paper_case", "route_durations"]

@dataclass(frozen=True, eq=False)
class RouteGeometry:
    """The arm's configuration as a function of the path fraction on each segment of a route.

    Along a straight Cartesian segment the tool point is ``p(s) = a + s (b − a)`` and the IK
    finds the configuration from p alone, so the arm's pose depends only on the path fraction
    s, not on time (the time law only says *when* the tool is at s). This is what lets
    :func:`ledlib.cases.min_clearance` evaluate the clearance between samples.

    Attributes
    ----------
    robot : Manipulator
        Of the paper arm's structure (the closed-form IK).
    points : numpy.ndarray, (M + 1, 3)
        The route's via points, m.
    pitch_rad : float
        Tool pitch the all-joint IK holds, rad.
    locked : numpy.ndarray of bool, (M,)
        Segments on which joint 2 is locked (case II's 7->9).
    q2_locked_rad : float
        The angle the lock holds, rad (nan when no segment is locked).
    wrist : {"down", "up"}
        Branch of the locked IK.
    link_radii_m : numpy.ndarray, (L,)
        Capsule radius of each link, m.
    obstacle : Obstacle
    where : str
        What to call the route in messages (``"data/workcell.toml: route of case 1"``).
    route : list of str
        The route's point names.

    Examples
    --------
    >>> table = build_case("direct")
    >>> geo = table.geometry
    >>> q = geo.solve(table.segment, table.s, table.locked)[0]
    >>> bool(np.allclose(q, table.q, atol=1e-12))  # the samples are this function at their s
    True
    >>> c, origins = geo.link_clearance([6], [0.5])  # segment 6 (7->9) half way: over point 8
    >>> (c * 1000).round(1).tolist(), origins.shape
    ([[216.2, -37.2, 22.8, 341.0]], (1, 5, 3))
    """

    robot: object
    points: np.ndarray
    pitch_rad: float
    locked: np.ndarray
    q2_locked_rad: float
    wrist: str
    link_radii_m: np.ndarray
    obstacle: Obstacle
    where: str
    route: list

    def tool_point(self, segment, s):
        """Tool point at path fraction s of segment, (K, 3), m (the arithmetic of the sampled path).

        >>> build_case("1").geometry.tool_point([6], [1.0]).tolist()  # end of 7->P: P
        [[0.71, 0.0, 0.1]]
        """
        segment, s = np.atleast_1d(segment), np.atleast_1d(np.asarray(s, dtype=float))
        start, step = self.points[segment], np.diff(self.points, axis=0)[segment]
        return start + s[:, None] * step

    def solve(self, segment, s, locked=None, pd=None, pdd=None, names=None):
        """Joint positions and rates at path fraction s of each segment, batched.

        Parameters
        ----------
        segment : array_like of int, (K,)
            0-based segment of each point.
        s : array_like, (K,)
            Path fraction, 0..1.
        locked : array_like of bool, (K,), optional
            Rows solved with joint 2 locked; by default those on a locked segment.
        pd, pdd : array_like, (K, 3), optional
            Tool velocity, m/s, and acceleration, m/s² (zero if omitted: only q is wanted).
        names : callable, optional
            Row index → its name in an error; by default the segment and s.

        Returns
        -------
        q, qd, qdd : numpy.ndarray, (K, n)
            rad, rad/s, rad/s².

        Examples
        --------
        >>> q = build_case("2").geometry.solve([6, 6], [0.0, 1.0])[0]  # segment 6, 7->9, locked: q2 held
        >>> bool(q[0, 1] == q[1, 1])
        True
        """
        segment, s = np.atleast_1d(segment), np.atleast_1d(np.asarray(s, dtype=float))
        p = self.tool_point(segment, s)
        pd = np.zeros_like(p) if pd is None else np.asarray(pd, dtype=float)
        pdd = np.zeros_like(p) if pdd is None else np.asarray(pdd, dtype=float)
        locked = self.locked[segment] if locked is None else np.asarray(locked, dtype=bool)
        if names is None:
            def names(k):
                return (f"{self.where} (segment {self.route[segment[k]]}->{self.route[segment[k] + 1]}, "
                        f"path fraction s = {s[k]:.6f})")
        q, qd, qdd = (np.empty((len(s), self.robot.n)) for _ in range(3))
        free, held = np.flatnonzero(~locked), np.flatnonzero(locked)
        if free.size:
            q[free], qd[free], qdd[free] = solve_oriented(self.robot, p[free], self.pitch_rad, pd[free], pdd[free],
                                                          names=lambda k: names(free[k]))
        if held.size:
            q[held], qd[held], qdd[held] = solve_locked(self.robot, p[held], self.q2_locked_rad, pd[held], pdd[held],
                                                        wrist=self.wrist, names=lambda k: names(held[k]))
        return q, qd, qdd

    def link_clearance(self, segment, s):
        """Clearance of every link, and the frame origins, at path fraction s of each segment.

        Parameters
        ----------
        segment : array_like of int, (K,)
        s : array_like, (K,)

        Returns
        -------
        clearance : numpy.ndarray, (K, L)
            m; column i−1 is link i, negative where it overlaps the obstacle.
        origins : numpy.ndarray, (K, L + 1, 3)
            Frame origins 0..L, m.

        Examples
        --------
        >>> c, _ = build_case("1").geometry.link_clearance([6, 7], [0.0, 1.0])  # at 7 and at 9
        >>> bool(np.allclose(c[0], c[1]))  # 9 is the mirror of 7
        True
        """
        frames = self.robot.fkine(self.solve(segment, s)[0])
        return clearance(frames, self.link_radii_m, self.obstacle), frames[:, :, :3, 3]


def build_case(case, robot=None, workcell=None, move_time_s=None):
    """Sample one case along its route with the full dynamics and clearance.

    Parameters
    ----------
    case : {"1", "2", "direct"}
    robot : Manipulator, optional
        ``data/robots/paper_arm.toml`` by default. The dynamics and the table are generic in
        ``robot.n``, but following a Cartesian route needs the closed-form IK, which only an
        arm of the paper's structure has (:func:`ledlib.paper.ik.arm_geometry` says why not).
    workcell : Workcell, optional
        ``data/workcell.toml`` by default.
    move_time_s : float, optional
        Duration of the case-specific part (7 → … → 9), s; from the time law if omitted. Not
        checked against the tool limits (a what-if): :func:`tool_peaks` reports the excess.
        It must leave every segment at least 10 sample periods at the workcell's rate
        (:func:`route_durations`).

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
        Unknown case, a robot without the closed-form IK, a route point or sample out of reach
        or singular (named), a release posture that does not match the all-joint posture at the
        release point, or a time law the workcell's rate cannot sample (:func:`route_durations`).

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
    arm_geometry(robot)  # the one thing only the paper's arm can do: fail before any work
    workcell = load_workcell(DEFAULT_WORKCELL) if workcell is None else workcell
    names = workcell.route_points(case)
    first = len(workcell.route["before"]) - 1
    last = first + len(workcell.route[case]) - 2
    per_sample = case_bytes_per_sample(robot.n)
    durations = route_durations(workcell, names, (first, last), move_time_s, per_sample)
    path = cartesian_path(workcell.xyz(names), durations, workcell.time_law.rate_hz, per_sample)
    pitch = workcell.tool_pitch_rad

    def label(k):
        s = path.segment[k]
        return f"{workcell.source}: route of case {case}, t = {path.t[k]:.2f} s (segment {names[s]}->{names[s + 1]})"

    for name in names:  # name the point itself if a via point is out of reach
        solve_oriented(robot, workcell.points[name], pitch, names=f"{workcell.source}: point {name!r}")
    locked = np.zeros(len(path.t), dtype=bool)
    locked_segments = np.zeros(len(names) - 1, dtype=bool)
    q2_lock, wrist = np.nan, "down"
    if case == "2":
        lock_at, release_at = path.starts[first], path.starts[last + 1]
        tol = 0.25 / workcell.time_law.rate_hz
        locked = (path.t >= lock_at - tol) & (path.t <= release_at + tol)
        locked_segments[first:last + 1] = True
        q_lock = solve_oriented(robot, workcell.points[names[first]], pitch)[0]  # = the sample at arrival at 7
        q2_lock, wrist = float(q_lock[1]), "down" if q_lock[3] <= 0 else "up"
    geometry = RouteGeometry(robot=robot, points=workcell.xyz(names), pitch_rad=pitch, locked=locked_segments,
                             q2_locked_rad=q2_lock, wrist=wrist, link_radii_m=np.asarray(workcell.link_radii_m),
                             obstacle=workcell.obstacle, where=f"{workcell.source}: route of case {case}",
                             route=list(names))
    q, qd, qdd = geometry.solve(path.segment, path.s, locked, path.xd, path.xdd, names=label)
    if case == "2":
        release = names[last + 1]
        q_free = solve_oriented(robot, workcell.points[release], pitch)[0]
        if not np.allclose(q[locked][-1], q_free, atol=1e-6):
            raise LedlibError(
                f"{workcell.source}: case 2 releases joint 2 at point {release!r} in posture "
                f"{np.degrees(q[locked][-1]).round(2).tolist()} deg, not the all-joint posture "
                f"{np.degrees(q_free).round(2).tolist()} deg: put the release point at the same distance "
                f"from the joint-1 axis as the lock point {names[first]!r}")
    D, h, C = robot.coefficients(q, qd)
    T = np.einsum("nij,nj->ni", D, qdd) + h + C
    link_clearance = clearance(robot.fkine(q), workcell.link_radii_m, workcell.obstacle)
    held = robot.locked_joints
    q_held = np.array([float(at) for _, at in robot.locked_from.held]) if held else np.zeros(0)
    T_held = robot.held_torques(q, qd, qdd) if held else np.zeros((len(q), 0))
    return CaseTable(case=case, t=path.t, p=path.x, pd=path.xd, pdd=path.xdd, q=q, qd=qd, qdd=qdd, T=T, D=D, h=h, C=C,
                     link_clearance=link_clearance, locked=locked, segment=path.segment, route=names,
                     starts=path.starts, points=dict(workcell.points),
                     case_span=(float(path.starts[first]), float(path.starts[last + 1])),
                     time_law=workcell.time_law, s=path.s, geometry=geometry, held_joints=held, q_held=q_held,
                     T_held=T_held)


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
