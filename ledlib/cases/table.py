"""The sampled case: :class:`CaseTable`, its columns and titles.
"""

from dataclasses import dataclass, field

import numpy as np

from ..errors import LedlibError
from ..paper.ik import tool_pitch
from ..workcell.cell import TimeLaw

DEFAULT_ROBOT = "data/robots/paper_arm.toml"
DEFAULT_WORKCELL = "data/workcell.toml"
CASE_TITLES = {"1": "case I (non-redundant, 7-P-9)", "2": "case II (redundant, joint 2 locked 7->9)",
               "direct": "direct 7->9 with all joints (collides)"}


def csv_columns(n, held=()):
    """The CSV columns of a case of an n-joint arm, in order (units in the README).

    ``t_s``; ``q1..qn``, ``qd1..``, ``qdd1..``, ``T1..``; ``D11..Dnn`` (row-major); ``h1..``,
    ``C1..``; ``clearance_m``; ``joint2_locked``; then for each frozen joint j of ``held``
    the angle it is frozen at, ``qj``, and after them the torque it holds, ``Tj``.

    Parameters
    ----------
    n : int
        Number of moving joints.
    held : sequence of int
        The frozen joints' numbers (``robot.locked_joints``: 5 and 6 for the paper's arm).

    Returns
    -------
    list of str
        ``6n + n² + 3 + 2k`` names for k frozen joints.

    Examples
    --------
    >>> csv_columns(2)
    ['t_s', 'q1', 'q2', 'qd1', 'qd2', 'qdd1', 'qdd2', 'T1', 'T2', 'D11', 'D12', 'D21', 'D22', 'h1', 'h2', \
'C1', 'C2', 'clearance_m', 'joint2_locked']
    >>> csv_columns(4, (5, 6))[-6:]
    ['clearance_m', 'joint2_locked', 'q5', 'q6', 'T5', 'T6']
    """
    joints = range(1, n + 1)
    return (["t_s"] + [f"{k}{i}" for k in ("q", "qd", "qdd", "T") for i in joints]
            + [f"D{i}{j}" for i in joints for j in joints]
            + [f"{k}{i}" for k in ("h", "C") for i in joints] + ["clearance_m", "joint2_locked"]
            + [f"q{j}" for j in held] + [f"T{j}" for j in held])


#: The CSV columns for the paper's four-joint arm with its frozen joints 5 and 6 (47).
CSV_COLUMNS = csv_columns(4, (5, 6))


@dataclass(frozen=True)
class CaseTable:
    """One case sampled along its route. Arrays have N rows (samples), n joints (4 for the paper
    arm); joint j is column j−1.

    Attributes
    ----------
    case : str
        ``"1"``, ``"2"`` or ``"direct"``.
    t : (N,)
        s.
    p, pd, pdd : (N, 3)
        Tool point, m, its velocity, m/s, and acceleration, m/s² (base frame).
    q, qd, qdd : (N, n)
        rad, rad/s, rad/s².
    T : (N, n)
        Joint torques, N·m: ``D q̈ + h + C``; T2 while locked is the lock's holding torque.
    D : (N, n, n)
        Inertia matrix, kg·m² (paper eq 15).
    h, C : (N, n)
        Velocity (Coriolis + centrifugal) and gravity terms, N·m (paper eqs 3, 11–14).
    link_clearance : (N, n)
        Clearance of links 1..n to the obstacle, m (per sample: the CSV's ``clearance_m`` is
        its row minimum; :func:`~ledlib.cases.min_clearance` refines between samples).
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
    time_law : ledlib.workcell.cell.TimeLaw
        The workcell's tool limits (:func:`tool_peaks` checks the route against them).
    s : (N,)
        Path fraction of each sample within its segment, 0..1: ``p = a + s (b − a)``.
    geometry : ledlib.cases.build.RouteGeometry
        The arm's configuration and clearance as functions of (segment, s), for evaluating the
        route between samples.
    held_joints : tuple of int
        The robot's frozen joints (``robot.locked_joints``: 5 and 6 for the paper's arm).
    q_held : (k,)
        The angle each is frozen at, rad.
    T_held : (N, k)
        The torque each holds, N·m (``robot.held_torques``; joint 5's is the paper's Fig. 10).

    Examples
    --------
    >>> from ledlib.cases import build_case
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
    s: np.ndarray
    geometry: object
    held_joints: tuple = ()
    q_held: np.ndarray = field(default_factory=lambda: np.zeros(0))
    T_held: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))

    @property
    def n(self):
        """Number of joints.

        >>> from ledlib.cases import build_case
        >>> build_case("1").n
        4
        """
        return self.q.shape[1]

    @property
    def segment_lengths(self):
        """Length of each segment of the route, (M,), m (straight lines between its points).

        >>> from ledlib.cases import build_case
        >>> round(float(build_case("direct").segment_lengths[-1]), 3)  # 7->9
        0.91
        """
        xyz = np.array([self.points[name] for name in self.route], dtype=float)
        return np.linalg.norm(np.diff(xyz, axis=0), axis=1)

    @property
    def segment_durations(self):
        """Duration of each segment, (M,), s (whole sample periods).

        >>> from ledlib.cases import build_case
        >>> round(float(build_case("direct").segment_durations[-1]), 2)  # 7->9
        3.42
        """
        return np.diff(self.starts)

    @property
    def clearance(self):
        """Smallest clearance over the links per sample, (N,), m.

        >>> from ledlib.cases import build_case
        >>> bool(build_case("direct").clearance.min() < 0)
        True
        """
        return self.link_clearance.min(axis=1)

    @property
    def inertial(self):
        """Inertial torque ``D q̈`` per joint, (N, n), N·m.

        >>> from ledlib.cases import build_case
        >>> table = build_case("1")
        >>> bool(np.allclose(table.inertial + table.h + table.C, table.T))
        True
        """
        return np.einsum("nij,nj->ni", self.D, self.qdd)

    @property
    def pitch(self):
        """Tool pitch φ = q2 + q3 + q4, (N,), rad.

        >>> from ledlib.cases import build_case
        >>> round(float(np.degrees(build_case("2").pitch.min())), 1)
        -143.0
        """
        return tool_pitch(self.q)

    def span_rows(self, span="case"):
        """The samples of a span, (N,) bool: ``"case"`` (arrival at 7 to arrival at 9) or (start, end), s.

        >>> from ledlib.cases import build_case
        >>> table = build_case("1")
        >>> rows = table.span_rows()
        >>> span = round(float(table.t[rows][0]), 2), round(float(table.t[rows][-1]), 2)
        >>> span, span == tuple(round(t, 2) for t in table.case_span)  # arrival at 7, at 9
        ((3.71, 7.47), True)
        """
        start, end = self.case_span if span == "case" else span
        tol = 0.25 * (self.t[1] - self.t[0])
        return (self.t >= start - tol) & (self.t <= end + tol)

    def segment_name(self, k):
        """``"7->9"`` for segment k (0-based).

        >>> from ledlib.cases import build_case
        >>> build_case("1").segment_name(6)
        '7->P'
        """
        return f"{self.route[k]}->{self.route[k + 1]}"

    def sample_at(self, name):
        """Index of the sample at which the tool arrives at route point ``name``.

        >>> from ledlib.cases import build_case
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

        >>> from ledlib.cases import build_case
        >>> from ledlib import paper_arm
        >>> build_case("1").frame_origins(paper_arm(), 0).shape
        (5, 3)
        """
        return robot.fkine(self.q[k])[:, :3, 3]
