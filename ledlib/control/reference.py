"""Reference trajectories for the simulation: a case's motion on the integration grid, at a speed.

The reference is evaluated from the **case's own time law**, not interpolated between its
100 Hz samples: each segment of the route is a straight tool line with the quintic law
``s(τ)``, and the arm's configuration follows from the path fraction by the closed-form IK
(:meth:`ledlib.cases.build.RouteGeometry.solve`), with the joint rates and accelerations from
the IK's Jacobians. So the reference at any time is exact (at the case's sample times it equals
the table to rounding), and q, q̇ and q̈ are consistent with each other by construction.

A speed factor ``s`` runs the reference s times faster: ``q_ref(t) = q_case(t0 + s t)``,
``q̇_ref = s q̇_case``, ``q̈_ref = s² q̈_case`` — the same path in joint space, the time axis
squeezed. After its end the reference holds the final pose at rest (every case ends at rest).

The grid holds every half step ``t_k = k dt / 2``: RK4 evaluates the reference at the start,
middle and end of each step. Arrays are (2K + 1, S, n): half-step k, scenario, joint.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError
from ..validate import real_array, real_number, sample_array
from ..workcell.trajectory import quintic

#: The default integration step, s (see :mod:`ledlib.control.simulate` for its accuracy).
DEFAULT_STEP_S = 0.005
#: Largest number of half-step samples a reference may have (x scenarios x joints floats, x 3).
MAX_GRID_SAMPLES = 20_000_000


@dataclass(frozen=True)
class Reference:
    """Reference positions, rates and accelerations of S scenarios on the half-step grid.

    Attributes
    ----------
    t_s : numpy.ndarray, (2K + 1,)
        ``k dt / 2``, s.
    q, qd, qdd : numpy.ndarray, (2K + 1, S, n)
        rad, rad/s, rad/s².
    dt_s : float
        The integration step the grid is made for, s.
    duration_s : numpy.ndarray, (S,)
        How long each scenario's reference moves, s (then it holds the last pose at rest).

    Examples
    --------
    >>> ref = hold_reference([0.0, 0.5, -1.0, 0.5], duration_s=0.1, dt_s=0.01)
    >>> ref.q.shape, ref.steps, ref.S
    ((21, 1, 4), 10, 1)
    """

    t_s: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    dt_s: float
    duration_s: np.ndarray

    @property
    def steps(self):
        """Number of integration steps K."""
        return (len(self.t_s) - 1) // 2

    @property
    def S(self):
        """Number of scenarios."""
        return self.q.shape[1]

    @property
    def n(self):
        """Number of joints."""
        return self.q.shape[2]

    def take(self, rows):
        """The reference of some scenarios only (``rows``: indices or a boolean mask).

        >>> ref = hold_reference([0.0, 0.5, -1.0, 0.5], 0.1, 0.01)
        >>> stack_references([ref, ref]).take([1]).S
        1
        """
        return Reference(self.t_s, self.q[:, rows], self.qd[:, rows], self.qdd[:, rows], self.dt_s,
                         self.duration_s[rows])


def _check_step(dt_s, where):
    dt = real_number(dt_s, "dt_s", where)
    if dt <= 0:
        raise LedlibError(f"{where}: dt_s: the integration step {dt:g} s must be > 0")
    return dt


def _grid(duration, dt, where):
    steps = int(np.ceil(duration / dt - 1e-9))
    if steps < 1:
        raise LedlibError(f"{where}: {duration:g} s is shorter than one step of {dt:g} s")
    return steps


def case_reference(table, speed=1.0, dt_s=DEFAULT_STEP_S, part="route", horizon_s=None):
    """The reference of a case at one or several speed factors, on the half-step grid of ``dt_s``.

    Parameters
    ----------
    table : ledlib.cases.CaseTable
        From :func:`ledlib.cases.build_case`; its time law and IK are used directly.
    speed : float or array_like (S,)
        Speed factors, > 0: the reference runs s times faster (q̇ × s, q̈ × s²). One scenario
        per value.
    dt_s : float
        Integration step, s.
    part : {"route", "case"}
        The whole route from point 1 (``"route"``), or only the case-specific part from the
        arrival at 7 to 9 (``"case"``); both start and end at rest.
    horizon_s : float, optional
        Simulated time, s; by default the longest scenario's duration (the part's length over
        the smallest speed), rounded up to whole steps.

    Returns
    -------
    Reference

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> table = build_case("1")
    >>> ref = case_reference(table, speed=[1.0, 2.0], dt_s=0.01)
    >>> ref.q.shape, ref.duration_s.round(3).tolist()
    ((1495, 2, 4), [7.47, 3.735])
    >>> k = 2 * 300   # half steps: t = 3.00 s, which is case sample 300
    >>> bool(np.allclose(ref.q[k, 0], table.q[300])), bool(np.allclose(ref.qd[k, 0], table.qd[300]))
    (True, True)
    >>> bool(np.allclose(ref.qdd[k // 2, 1], 4 * table.qdd[300]))  # twice as fast: at 1.5 s, q̈ x 4
    True
    """
    where = "case_reference"
    dt = _check_step(dt_s, where)
    speeds = np.atleast_1d(real_array(speed, "speed", where))
    if speeds.ndim != 1 or not speeds.size or np.any(speeds <= 0):
        raise LedlibError(f"{where}: speed factors must be numbers > 0, got {np.asarray(speed).tolist()}")
    if part not in ("route", "case"):
        raise LedlibError(f"{where}: part {part!r} is not 'route' or 'case'")
    start, end = (0.0, float(table.t[-1])) if part == "route" else table.case_span
    durations = (end - start) / speeds
    horizon = float(durations.max()) if horizon_s is None else real_number(horizon_s, "horizon_s", where)
    steps = _grid(horizon, dt, where)
    if (2 * steps + 1) * speeds.size * table.n > MAX_GRID_SAMPLES:
        raise LedlibError(f"{where}: {steps} steps of {dt:g} s x {speeds.size} scenarios is more than the "
                          f"{MAX_GRID_SAMPLES} reference values allowed; use a larger step or fewer scenarios")
    t = np.arange(2 * steps + 1) * (dt / 2)
    case_t = np.minimum(start + speeds[None, :] * t[:, None], end).ravel()   # (2K + 1) * S
    q, qd, qdd = evaluate_case(table, case_t)
    shape = (len(t), speeds.size, table.n)
    scale = np.repeat(speeds, table.n).reshape(1, speeds.size, table.n)
    return Reference(t, q.reshape(shape), qd.reshape(shape) * scale, qdd.reshape(shape) * scale**2, dt, durations)


def evaluate_case(table, times_s):
    """A case's q, q̇, q̈ at any times on its own time axis, from its time law and IK.

    Parameters
    ----------
    table : ledlib.cases.CaseTable
    times_s : array_like, (K,)
        s, within ``[0, table.t[-1]]`` (clipped).

    Returns
    -------
    q, qd, qdd : numpy.ndarray, (K, n)
        rad, rad/s, rad/s².

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> table = build_case("2")
    >>> q, qd, qdd = evaluate_case(table, table.t[::50])
    >>> bool(np.allclose(q, table.q[::50], atol=1e-12)), bool(np.allclose(qdd, table.qdd[::50], atol=1e-9))
    (True, True)
    """
    times = np.clip(real_array(times_s, "times_s", "evaluate_case").ravel(), 0.0, float(table.t[-1]))
    starts = np.asarray(table.starts, dtype=float)
    segment = np.clip(np.searchsorted(starts, times, side="right") - 1, 0, len(starts) - 2)
    length = starts[segment + 1] - starts[segment]
    s, ds, dds = quintic((times - starts[segment]) / length)
    geometry = table.geometry
    step = np.diff(geometry.points, axis=0)[segment]
    pd, pdd = (ds / length)[:, None] * step, (dds / length**2)[:, None] * step
    return geometry.solve(segment, s, None, pd, pdd)


def hold_reference(q, duration_s, dt_s=DEFAULT_STEP_S):
    """A reference that holds one pose at rest (or one pose per scenario).

    Parameters
    ----------
    q : array_like, (n,) or (S, n)
        rad.
    duration_s : float
        s.
    dt_s : float
        Integration step, s.

    Returns
    -------
    Reference

    Examples
    --------
    >>> hold_reference([[0.0] * 4, [0.1] * 4], 1.0, 0.1).q.shape
    (21, 2, 4)
    """
    where = "hold_reference"
    dt = _check_step(dt_s, where)
    poses = sample_array(q, np.shape(q)[-1] if np.ndim(q) else 0, "q", where=where)[0]
    duration = real_number(duration_s, "duration_s", where)
    steps = _grid(duration, dt, where)
    t = np.arange(2 * steps + 1) * (dt / 2)
    q_grid = np.broadcast_to(poses, (len(t), *poses.shape)).copy()
    zeros = np.zeros_like(q_grid)
    return Reference(t, q_grid, zeros, zeros.copy(), dt, np.full(len(poses), duration))


def stack_references(references):
    """Several references on the same grid as one (their scenarios side by side).

    Parameters
    ----------
    references : sequence of Reference
        Same step and number of steps.

    Returns
    -------
    Reference

    Examples
    --------
    >>> a = hold_reference([0.0] * 4, 1.0, 0.1)
    >>> stack_references([a, a, a]).S
    3
    >>> stack_references([a, hold_reference([0.0] * 4, 2.0, 0.1)])
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: stack_references: reference 1 has 20 steps of 0.1 s, reference 0 has 10 steps of 0.1 s
    """
    references = list(references)
    first = references[0]
    for k, ref in enumerate(references[1:], start=1):
        if ref.steps != first.steps or ref.dt_s != first.dt_s or ref.n != first.n:
            raise LedlibError(f"stack_references: reference {k} has {ref.steps} steps of {ref.dt_s:g} s, "
                              f"reference 0 has {first.steps} steps of {first.dt_s:g} s")
    return Reference(first.t_s, *(np.concatenate([getattr(r, key) for r in references], axis=1)
                                  for key in ("q", "qd", "qdd")), first.dt_s,
                     np.concatenate([r.duration_s for r in references]))
