"""A motion checked against a model's joint limits (an imported URDF's position, velocity and effort).

:func:`check_joint_limits` takes joint values, speeds and torques along a motion (a trajectory and
its inverse dynamics) and says, joint by joint, what the motion needs against what the arm's
limits allow: "the stock UR5 cannot do this task: joint 2 needs 162 N·m, its effort limit is
150 N·m". A limit the model does not know (``inf``) is reported as unknown, never as met.
"""

from dataclasses import dataclass

import numpy as np

from ..validate import joint_arrays


@dataclass(frozen=True)
class LimitCheck:
    """What a motion needs of each joint and what the model's limits allow, SI units.

    Attributes
    ----------
    joint_names : tuple of str
    revolute : numpy.ndarray of bool, (n,)
        Revolute joints: rad, rad/s, N·m; prismatic: m, m/s, N.
    q_range : numpy.ndarray, (n, 2)
        Smallest and largest joint value of the motion; ``position_limits`` the model's.
    peak_speed, velocity_limits : numpy.ndarray, (n,)
        Largest |q̇| of the motion; the model's limit (inf: not known).
    peak_effort, effort_limits : numpy.ndarray, (n,)
        Largest |T|; the model's limit (inf: not known).
    """

    joint_names: tuple
    revolute: np.ndarray
    q_range: np.ndarray
    position_limits: np.ndarray
    peak_speed: np.ndarray
    velocity_limits: np.ndarray
    peak_effort: np.ndarray
    effort_limits: np.ndarray

    @property
    def within(self):
        """(n,) bool: every known limit of the joint is met (unknown limits do not count either way)."""
        low, high = self.position_limits.T
        position = (self.q_range[:, 0] >= low) & (self.q_range[:, 1] <= high)
        return position & (self.peak_speed <= self.velocity_limits) & (self.peak_effort <= self.effort_limits)

    def lines(self, robot_name="the arm", digits=4, motion="motion"):
        """A verdict and one line per joint: what it needs, its limits, and which it breaks.

        ``digits``: significant digits of the needs and limits; ``motion``: what the verdict calls
        the motion ("task"). A model with no effort and no speed limit gets one line saying so.

        >>> from ledlib import Link, Manipulator
        >>> check_joint_limits(Manipulator([Link(a=0.5, mass=2.0)]), [[0.0]], [[1.0]], [[4.9]]).lines("it")
        ['it gives no effort or speed limits: nothing to check the motion against']
        """
        if not (np.isfinite(self.effort_limits).any() or np.isfinite(self.velocity_limits).any()):
            return [f"{robot_name} gives no effort or speed limits: nothing to check the {motion} against"]
        verdict = "can" if self.within.all() else "cannot"
        lines = [f"{robot_name} {verdict} do this {motion} within its joint limits"]
        for k, name in enumerate(self.joint_names):
            angle, speed, force = ("rad", "rad/s", "N·m") if self.revolute[k] else ("m", "m/s", "N")
            parts = []
            for what, need, limit, unit in (("effort", self.peak_effort[k], self.effort_limits[k], force),
                                            ("speed", self.peak_speed[k], self.velocity_limits[k], speed)):
                known = f"its {what} limit is {limit:.{digits}g} {unit}" if np.isfinite(limit) else \
                    f"no {what} limit known"
                flag = " (over)" if need > limit else ""
                parts.append(f"needs {need:.{digits}g} {unit}{flag}, {known}")
            low, high = self.q_range[k]
            if low < self.position_limits[k, 0] or high > self.position_limits[k, 1]:
                parts.append(f"moves over [{low:.4g}, {high:.4g}] {angle}, outside its limits "
                             f"[{self.position_limits[k, 0]:.4g}, {self.position_limits[k, 1]:.4g}]")
            lines.append(f"  joint {k + 1} ({name}): " + "; ".join(parts))
        return lines


def check_joint_limits(robot, q, qd, tau):
    """Peak joint values, speeds and torques of a motion against ``robot``'s limits.

    Parameters
    ----------
    robot : Manipulator
    q, qd, tau : array_like, (N, n)
        Joint values (rad / m), speeds (rad/s / m/s) and torques (N·m / N) along the motion.

    Returns
    -------
    LimitCheck

    Examples
    --------
    >>> from ledlib import Link, Manipulator
    >>> arm = Manipulator([Link(a=0.5, mass=2.0, com=(-0.25, 0, 0), joint_name="shoulder", effort_limit=5.0)])
    >>> q, qd, tau = [[0.0], [0.5]], [[1.0], [-2.0]], [[6.2], [3.0]]    # rad, rad/s, N·m
    >>> check = check_joint_limits(arm, q, qd, tau)
    >>> check.within.tolist()
    [False]
    >>> for line in check.lines("this arm"):
    ...     print(line)
    this arm cannot do this motion within its joint limits
      joint 1 (shoulder): needs 6.2 N·m (over), its effort limit is 5 N·m; needs 2 rad/s, no speed limit known
    """
    (q, qd, tau), _ = joint_arrays((q, qd, tau), ("q", "qd", "tau"), robot.n,
                                   columns=[f"joint {j}" for j in robot.joint_numbers], where="check_joint_limits")
    revolute = np.array([link.joint == "revolute" for link in robot.links if link.moves])
    return LimitCheck(robot.joint_names, revolute, np.stack([q.min(axis=0), q.max(axis=0)], axis=1),
                      robot.position_limits, np.abs(qd).max(axis=0), robot.velocity_limits,
                      np.abs(tau).max(axis=0), robot.effort_limits)
