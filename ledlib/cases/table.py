"""The sampled case: :class:`CaseTable`, its columns and titles.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError
from ..paper.ik import tool_pitch
from ..workcell.cell import TimeLaw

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
    time_law : ledlib.workcell.cell.TimeLaw
        The workcell's tool limits (:func:`tool_peaks` checks the route against them).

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
        """Inertial torque ``D q̈`` per joint, (N, 4), N·m.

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
