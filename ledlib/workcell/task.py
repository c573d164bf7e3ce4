"""A task for any arm: waypoints in joint or Cartesian space, timed by the quintic law, sampled as q, q̇, q̈.

A task file (``data/tasks/*.toml``, see the examples there) lists waypoints, either all in joint
space (``q``: rad per revolute joint, m per prismatic one) or all in Cartesian space (``xyz_m``:
the tool position in the robot's base frame, and optionally ``rpy_deg`` or ``rotation``, its
orientation, on every waypoint or on none). The motion stops at every waypoint (the quintic law
of :mod:`ledlib.workcell.trajectory`: at rest at the ends of every segment), holds there for
the waypoint's ``dwell_s``, and goes on. A segment's time is the waypoint's ``duration_s`` if
given, else the shortest time the ``[time_law]`` allows (its peak speed and acceleration, in m/s
and m/s² on the tool path for a Cartesian task, in rad/s and rad/s² on the largest joint move
for a joint task, and at least ``min_segment_s``), rounded up to whole periods of the task's
``rate_hz``: the task's timing is its own, whatever rate it is then sampled at (a simulation's
half-step grid). A move of fewer than ``MIN_SAMPLES_PER_SEGMENT`` (10) periods is refused, as
the cases refuse one: its peak speed and acceleration would fall between the samples.

:func:`task_motion` samples the task for one :class:`~ledlib.model.manipulator.Manipulator`.
A joint task's lines are exact in q, q̇, q̈. A Cartesian task's tool moves on straight lines (its
orientation turning about a fixed axis, ``R_a exp(s · log(R_aᵀ R_b))``) and every sample is
solved by the numerical IK (:func:`ledlib.workcell.ik.solve_ik`), seeded from the sample before
(the first waypoint from the file's ``seed_q``); q̇ and q̈ are then second-order central
differences of q on the sample grid (one-sided at the ends), since a redundant arm's IK gives
q, not its rates. An unreachable waypoint or path sample is a one-line error naming it.
The paper's arm keeps its own workcell (:mod:`ledlib.workcell.cell`) as its default task.
"""

import itertools
from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError
from ..fields import file_fields, file_number, file_numbers
from ..files import read_toml
from ..model.urdf import rpy_rotation
from .cell import _metres, _require, _table
from .ik import rotation_from_vector, rotation_vector, solve_ik
from .trajectory import MIN_SAMPLES_PER_SEGMENT, cartesian_path, joint_path, limited_durations, snap_durations

SPACES = ("joint", "cartesian")
#: Most samples of a Cartesian task (each an IK solve of about a millisecond).
MAX_IK_SAMPLES = 200_000


@dataclass(frozen=True)
class Waypoint:
    """One waypoint: joint values, or a tool position with an optional orientation; its dwell and move time.

    Attributes: ``name``; ``q`` (n,) rad / m or None; ``position_m`` (3,) or None; ``rotation``
    (3, 3) or None; ``dwell_s`` (s at rest there); ``duration_s`` (s of the move arriving there,
    None: from the time law).
    """

    name: str
    q: np.ndarray = None
    position_m: np.ndarray = None
    rotation: np.ndarray = None
    dwell_s: float = 0.0
    duration_s: float = None


@dataclass(frozen=True)
class Task:
    """A parsed task file (:func:`load_task`).

    Attributes
    ----------
    name : str
    space : {"joint", "cartesian"}
    waypoints : tuple of Waypoint
    max_speed, max_acceleration : float
        Peak speed and acceleration of the time law: m/s and m/s² (Cartesian), rad/s and rad/s² (joint).
    min_segment_s, rate_hz : float
        Shortest move, s; sample rate, Hz.
    seed_q : numpy.ndarray, (n,), or None
        Where the IK starts at the first waypoint (Cartesian), rad / m.
    source : str
    """

    name: str
    space: str
    waypoints: tuple
    max_speed: float
    max_acceleration: float
    min_segment_s: float
    rate_hz: float
    seed_q: np.ndarray = None
    source: str = "task"


@dataclass(frozen=True)
class TaskMotion:
    """A task sampled for one arm: ``t_s`` (K,), s; ``q``, ``qd``, ``qdd`` (K, n), rad, rad/s, rad/s²
    (m for prismatic joints); ``starts_s`` (M + 1,), when each move (or dwell) starts and the last ends, s."""

    t_s: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    starts_s: np.ndarray


def _numbers_list(entry, key, where):
    value = entry[key]
    if not isinstance(value, list) or not value:
        raise LedlibError(f"{where}: field '{key}': expected a list of numbers, got {value!r}")
    return np.array(file_numbers(value, (len(value),), key, where))


def _waypoint(entry, space, where):
    if not isinstance(entry, dict):
        raise LedlibError(f"{where}: expected a table, got {entry!r}")
    pose = ("q",) if space == "joint" else ("xyz_m", "rpy_deg", "rotation")
    file_fields(entry, where, optional=("name", *pose, "dwell_s", "duration_s", "note"))
    name = entry.get("name", where.rsplit(" ", 1)[-1])
    if not isinstance(name, str) or not name.isprintable() or len(name) > 80:
        raise LedlibError(f"{where}: field 'name': expected a short printable text, got {str(name)[:80]!r}")
    where = f"{where.rsplit(': ', 1)[0]}: waypoint {name!r}"
    dwell = file_number(entry, "dwell_s", where, minimum=0.0, maximum=3600.0) if "dwell_s" in entry else 0.0
    duration = file_number(entry, "duration_s", where, positive=True, maximum=3600.0) if "duration_s" in entry \
        else None
    if space == "joint":
        _require(entry, "q", where)
        return Waypoint(name, q=_numbers_list(entry, "q", where), dwell_s=dwell, duration_s=duration)
    position = np.array(_metres(_require(entry, "xyz_m", where), 3, where, "xyz_m"))
    if "rpy_deg" in entry and "rotation" in entry:
        raise LedlibError(f"{where}: give the orientation as rpy_deg or as rotation, not both")
    rotation = None
    if "rpy_deg" in entry:
        rotation = rpy_rotation(*np.radians(file_numbers(entry["rpy_deg"], (3,), "rpy_deg", where)))
    elif "rotation" in entry:
        rotation = np.array(file_numbers(entry["rotation"], (3, 3), "rotation", where))
        if not (np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-6) and np.linalg.det(rotation) > 0):
            raise LedlibError(f"{where}: field 'rotation': not a rotation (orthonormal rows to 1e-6, determinant +1)")
        u, _, vt = np.linalg.svd(rotation)
        rotation = u @ vt   # the nearest rotation: a matrix typed to 6 digits is orthonormal to 1e-6 only
    return Waypoint(name, position_m=position, rotation=rotation, dwell_s=dwell, duration_s=duration)


def task_from_dict(doc, source="task"):
    """Build and validate a :class:`Task` from a parsed task document (see :mod:`ledlib.workcell.task`).

    Examples
    --------
    >>> doc = {"space": "joint", "time_law": {"kind": "quintic", "max_speed_rad_s": 1.0,
    ...        "max_acceleration_rad_s2": 2.0, "min_segment_s": 0.5, "rate_hz": 100},
    ...        "waypoints": [{"name": "a", "q": [0.0, 0.0]}, {"name": "b", "q": [1.0, "x"]}]}
    >>> task_from_dict(doc, "t.toml")
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: t.toml: waypoint 'b': field 'q': 'x' is not a number
    """
    file_fields(doc, source, optional=("name", "description", "space", "seed_q", "time_law", "waypoints"))
    space = _require(doc, "space", source)
    if space not in SPACES:
        raise LedlibError(f"{source}: field 'space': {str(space)[:40]!r} is not 'joint' or 'cartesian'")
    unit = "m" if space == "cartesian" else "rad"
    where = f"{source}: [time_law]"
    law = _table(doc, "time_law", source)
    speed, acceleration = f"max_speed_{unit}_s", f"max_acceleration_{unit}_s2"
    file_fields(law, where, optional=("kind", speed, acceleration, "min_segment_s", "rate_hz", "note"))
    if _require(law, "kind", where) != "quintic":
        raise LedlibError(f"{where}: field 'kind': {str(law['kind'])[:40]!r} is not 'quintic'")
    entries = doc.get("waypoints")
    if not isinstance(entries, list) or len(entries) < 2:
        raise LedlibError(f"{source}: needs two or more [[waypoints]] tables")
    waypoints = tuple(_waypoint(entry, space, f"{source}: waypoint {k}") for k, entry in enumerate(entries, 1))
    if space == "cartesian" and len({w.rotation is None for w in waypoints}) > 1:
        raise LedlibError(f"{source}: give an orientation (rpy_deg or rotation) on every waypoint or on none")
    seed = _numbers_list(doc, "seed_q", source) if "seed_q" in doc else None
    name = doc.get("name", "task")
    if not isinstance(name, str) or not name.isprintable() or len(name) > 80:
        raise LedlibError(f"{source}: field 'name': expected a short printable text, got {str(name)[:80]!r}")
    return Task(name=name, space=space, waypoints=waypoints,
                max_speed=file_number(law, speed, where, positive=True),
                max_acceleration=file_number(law, acceleration, where, positive=True),
                min_segment_s=file_number(law, "min_segment_s", where, minimum=0.0, maximum=3600.0),
                rate_hz=file_number(law, "rate_hz", where, positive=True, maximum=1e5), seed_q=seed, source=source)


def load_task(path):
    """Load and validate a task file (``--task FILE.toml``).

    Examples
    --------
    >>> task = load_task("data/tasks/so101_pick_and_place.toml")
    >>> task.space, [w.name for w in task.waypoints][:3]
    ('cartesian', ['home', 'above pick', 'pick'])
    """
    doc, path = read_toml(path)
    return task_from_dict(doc, source=str(path))


def _joint_waypoints(task, robot):
    low, high = robot.position_limits.T
    for w in task.waypoints:
        where = f"{task.source}: waypoint {w.name!r}"
        if w.q.shape != (robot.n,):
            raise LedlibError(f"{where}: field 'q': {w.q.size} values for a robot of {robot.n} joints")
        out = np.flatnonzero((w.q < low) | (w.q > high))
        if out.size:
            j = int(out[0])
            raise LedlibError(f"{where}: joint {j + 1} at {w.q[j]:.4g} is outside its limits "
                              f"[{low[j]:.4g}, {high[j]:.4g}]")
    return np.array([w.q for w in task.waypoints])


def _schedule(task, points, lengths):
    """Via points with each dwell as a zero move, and every segment's duration, s."""
    times = limited_durations(lengths, task.max_speed, task.max_acceleration, task.min_segment_s)
    rows, durations = [0], []
    for k, w in enumerate(task.waypoints):
        if k:
            duration = w.duration_s if w.duration_s is not None else times[k - 1]
            if not duration > 0:
                raise LedlibError(f"{task.source}: waypoint {w.name!r}: the move there has no length, so it "
                                  f"needs a duration_s or a [time_law] min_segment_s > 0")
            rows.append(k)
            durations.append(duration)
        if w.dwell_s > 0:
            rows.append(k)
            durations.append(w.dwell_s)
    snapped = snap_durations(durations, task.rate_hz)
    for k, (a, b) in enumerate(itertools.pairwise(rows)):
        periods = snapped[k] * task.rate_hz
        if a != b and periods < MIN_SAMPLES_PER_SEGMENT * (1 - 1e-9):
            raise LedlibError(f"{task.source}: waypoint {task.waypoints[b].name!r}: the move there lasts "
                              f"{snapped[k]:.4g} s, {periods:.0f} sample period{'s' * (round(periods) != 1)} at "
                              f"{task.rate_hz:g} Hz, "
                              f"fewer than the {MIN_SAMPLES_PER_SEGMENT} a move needs (its peak speed and acceleration "
                              f"fall between samples): a duration_s of {MIN_SAMPLES_PER_SEGMENT / task.rate_hz:.4g} s "
                              f"or more, or rate_hz >= {MIN_SAMPLES_PER_SEGMENT / durations[k]:.4g}")
    return np.asarray(points)[rows], np.array(rows), snapped


def _check_count(task, durations, rate, limit):
    count = np.rint(durations * rate).sum() + 1
    if count > limit:
        raise LedlibError(f"{task.source}: {durations.sum():.4g} s at {rate:g} Hz is {count:.0f} samples, more than "
                          f"the {limit} allowed here: lower the rate or the durations")


def task_motion(task, robot, rate_hz=None, max_samples=None):
    """Sample a task for one arm: q, q̇, q̈ at ``rate_hz`` (the task's rate by default).

    Parameters
    ----------
    task : Task
    robot : Manipulator
    rate_hz : float, optional
        Sample rate, Hz; segment times are rounded up to whole periods of it.
    max_samples : int, optional
        Refuse more samples than this (checked before any is made); a Cartesian task is
        refused beyond :data:`MAX_IK_SAMPLES` too.

    Returns
    -------
    TaskMotion

    Raises
    ------
    LedlibError
        Too many samples; joint waypoints of the wrong size or outside the position limits, or a Cartesian
        waypoint or path sample out of reach (named, with how far off it stays).

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> doc = {"space": "joint", "time_law": {"kind": "quintic", "max_speed_rad_s": 1.0,
    ...        "max_acceleration_rad_s2": 2.0, "min_segment_s": 0.5, "rate_hz": 10},
    ...        "waypoints": [{"q": [0, 0, 0, 0], "dwell_s": 0.3}, {"q": [0.5, 0, 0, -0.5]}]}
    >>> motion = task_motion(task_from_dict(doc), paper_arm())
    >>> motion.starts_s.tolist(), motion.q[-1].tolist()  # 0.5 rad: √(10/√3 · 0.5 / 2) = 1.20 s, 1.3 at 10 Hz
    ([0.0, 0.3, 1.6], [0.5, 0.0, 0.0, -0.5])
    """
    rate = task.rate_hz if rate_hz is None else rate_hz
    if task.space == "joint":
        points = _joint_waypoints(task, robot)
        vias, _, durations = _schedule(task, points, np.abs(np.diff(points, axis=0)).max(axis=1))
        _check_count(task, durations, rate, max_samples or np.inf)
        path = joint_path(vias, durations, rate, 8 * 6 * robot.n)
        return TaskMotion(path.t, path.x, path.xd, path.xdd, path.starts)
    positions = np.array([w.position_m for w in task.waypoints])
    rotations = None if task.waypoints[0].rotation is None else [w.rotation for w in task.waypoints]
    q = task.seed_q
    if q is not None and q.shape != (robot.n,):
        raise LedlibError(f"{task.source}: field 'seed_q': {q.size} values for a robot of {robot.n} joints")
    solved = []
    for w in task.waypoints:   # every waypoint first: an unreachable one is named as such
        q = solve_ik(robot, w.position_m, w.rotation, seed=q, where=f"{task.source}: waypoint {w.name!r}")
        solved.append(q)
    vias, rows, durations = _schedule(task, positions, np.linalg.norm(np.diff(positions, axis=0), axis=1))
    _check_count(task, durations, rate, min(max_samples or np.inf, MAX_IK_SAMPLES))
    path = cartesian_path(vias, durations, rate, 8 * 9 * robot.n)
    turns = None if rotations is None else [rotation_vector(rotations[a].T @ rotations[b])
                                            for a, b in itertools.pairwise(rows)]
    q, samples = solved[0], np.empty((len(path.t), robot.n))
    for i, (x, segment, s) in enumerate(zip(path.x, path.segment, path.s, strict=True)):
        a, b = rows[segment], rows[segment + 1]
        R = None if turns is None else rotations[a] @ rotation_from_vector(s * turns[segment])
        where = (f"{task.source}: the move from waypoint {task.waypoints[a].name!r} to "
                 f"{task.waypoints[b].name!r}, {100 * s:.0f} % of the way")
        q = solve_ik(robot, x, R, seed=q, where=where)
        samples[i] = q
    dt = 1.0 / rate
    qd = np.gradient(samples, dt, axis=0, edge_order=2)
    qdd = np.gradient(qd, dt, axis=0, edge_order=2)
    return TaskMotion(path.t, samples, qd, qdd, path.starts)

