"""Closed-form inverse kinematics of the paper's arm, with joint rates, batched over samples.

The arm (:func:`ledlib.paper_arm`, or any robot of the same structure) has a vertical joint 1
(DH ``a_1 = 0, α_1 = +90°, d_1``) and three parallel pitch joints 2–4 (``a_2, a_3, a_4``,
``α = d = 0``). In the vertical plane of the arm (radial coordinate ``r = √(x² + y²)``, height
``z``) the links 2, 3, 4 point along the absolute angles ``q2``, ``q2 + q3`` and
``φ = q2 + q3 + q4`` (positive raises them). Two inverse problems are solved in closed form:

* :func:`solve_oriented` — all four joints for the tool point (x, y, z) **and** the tool pitch
  φ (e.g. −90°, pointing straight down): ``q1 = atan2(y, x)``, then the wrist point
  (frame 3 origin) ``(r − a4 cos φ, z − d1 − a4 sin φ)`` is a planar two-link problem for
  joints 2, 3. Branch ``elbow="up"`` (default) puts the elbow above the shoulder–wrist line
  (``q3 ≤ 0``); ``"down"`` mirrors it.
* :func:`solve_locked` — joint 2 held at ``q2_0``: joints 1, 3, 4 reach the position only, the
  elbow stays where the lock holds it and the tool pitch varies: a planar two-link problem for
  joints 3, 4 from the elbow. Branch ``wrist="down"`` (default, ``q4 ≤ 0``: link 4 bent down
  from link 3, as in the tool-down elbow-up posture) or ``"up"``.

Both take the path's velocities and accelerations too and return exact joint rates
(``q̇ = J⁻¹ ẋ``, ``q̈ = J⁻¹ (ẍ − J̇ q̇)`` from the planar Jacobians), so a trajectory's q̇, q̈
come with it, not from finite differences. Joints are numbered 1..4 in text; arrays are
0-based (``q[:, 1]`` is q2).
"""

from dataclasses import dataclass

import numpy as np

from ..amounts import amount
from ..errors import LedlibError
from ..validate import real_number, sample_array

_XYZ = ("x", "y", "z")


@dataclass(frozen=True)
class ArmGeometry:
    """The lengths the closed-form IK needs, m.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> arm_geometry(paper_arm())
    ArmGeometry(d1=0.4, a2=0.4, a3=0.35, a4=0.15)
    """

    d1: float
    a2: float
    a3: float
    a4: float


def arm_geometry(robot):
    """Check that ``robot`` has the paper arm's structure and return its :class:`ArmGeometry`.

    Parameters
    ----------
    robot : Manipulator
        Four revolute links: ``a_1 = 0, α_1 = +90°``; ``α_i = d_i = 0`` for i = 2..4; no joint
        offsets (``θ_i = 0``).

    Returns
    -------
    ArmGeometry

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> arm_geometry(paper_arm(lengths=(0.5, 0.4, 0.3, 0.1))).a3
    0.3
    """
    links = robot.links
    if len(links) != 4 or any(link.joint != "revolute" for link in links) or robot.is_symbolic:
        raise LedlibError(f"ik: needs the paper arm's structure (4 numeric revolute links), got {robot!r}")
    checks = [("link 1", "a", links[0].a, 0.0), ("link 1", "alpha", links[0].alpha, np.pi / 2)]
    for i in (1, 2, 3):
        checks += [(f"link {i + 1}", "alpha", links[i].alpha, 0.0), (f"link {i + 1}", "d", links[i].d, 0.0)]
    checks += [(f"link {i + 1}", "theta", link.theta, 0.0) for i, link in enumerate(links)]
    for where, field, value, wanted in checks:
        if abs(value - wanted) > 1e-9:
            raise LedlibError(f"ik: {where}: field '{field}' is {value:.6g}, the closed-form IK needs {wanted:.6g} "
                              f"(paper arm structure: vertical joint 1, parallel pitch joints 2-4)")
    return ArmGeometry(float(links[0].d), float(links[1].a), float(links[2].a), float(links[3].a))


def _sample_name(names, k, count):
    if names is None:
        return f"sample {k}"
    if isinstance(names, str):
        return names if count == 1 else f"{names}, sample {k}"
    if callable(names):
        return str(names(k))
    return str(names[k])


def _planar_2r(u, v, la, lb, sign, names, where, p, solver):
    """Angles (θa, θb) of a planar two-link chain reaching (u, v); θb absolute.

    ``sign`` = −1 bends the second link clockwise from the first (relative angle ≤ 0).
    """
    dist2 = u * u + v * v
    cos_rel = (dist2 - la * la - lb * lb) / (2 * la * lb)
    bad = np.flatnonzero(np.abs(cos_rel) > 1 + 1e-12)
    if bad.size:
        k = int(bad[0])
        dist = float(np.sqrt(dist2[k]))
        why = (f"too far: {amount(dist, 4)} m > {amount(la + lb, 4)} m" if cos_rel[k] > 0
               else f"too near: {amount(dist, 4)} m < {amount(abs(la - lb), 4)} m")
        x, y, z = p[k]
        more = f" ({bad.size} samples out of reach)" if bad.size > 1 else ""
        raise LedlibError(f"{where}: {_sample_name(names, k, len(p))} at ({x:.4f}, {y:.4f}, {z:.4f}) m "
                          f"is out of reach: {solver} {why}{more}")
    rel = sign * np.arccos(np.clip(cos_rel, -1.0, 1.0))
    theta_a = np.arctan2(v, u) - np.arctan2(lb * np.sin(rel), la + lb * np.cos(rel))
    return theta_a, theta_a + rel


#: Below this |sin| of the relative angle between the two links of a planar pair the pair is
#: taken as singular (in line: fully stretched or folded); 1e-6 rad is about 1e-13 m of reach
#: short of full stretch for the paper arm, where the joint rates would be ~10⁶ times the tool speed.
SINGULAR_SIN = 1e-6


def _planar_rates(theta_a, theta_b, la, lb, ud, vd, udd, vdd, names, where, p, links):
    """θ̇ and θ̈ (absolute angles) of the planar two-link chain for given tip rates.

    Raises a :class:`LedlibError` naming the first sample where the two links are in line
    (``|sin(θb − θa)| < SINGULAR_SIN``): the Jacobian is singular and the rates undefined.
    """
    sin_rel = np.sin(theta_b - theta_a)
    bad = np.flatnonzero(np.abs(sin_rel) < SINGULAR_SIN)
    if bad.size:
        k = int(bad[0])
        x, y, z = p[k]
        shape = "fully stretched" if np.cos(theta_b[k] - theta_a[k]) > 0 else "fully folded"
        more = f" ({bad.size} singular samples)" if bad.size > 1 else ""
        raise LedlibError(f"{where}: {_sample_name(names, k, len(p))} at ({x:.4f}, {y:.4f}, {z:.4f}) m is singular: "
                          f"the arm is {shape} ({links} in line, |sin| of their angle {abs(sin_rel[k]):.1e} "
                          f"< {SINGULAR_SIN:g}), so its joint rates are undefined{more}")
    sa, ca, sb, cb = np.sin(theta_a), np.cos(theta_a), np.sin(theta_b), np.cos(theta_b)
    det = la * lb * sin_rel  # J = [[-la sa, -lb sb], [la ca, lb cb]]

    def solve(bu, bv):
        return (lb * cb * bu + lb * sb * bv) / det, (-la * ca * bu - la * sa * bv) / det

    wa, wb = solve(ud, vd)
    aa, ab = solve(udd + la * ca * wa**2 + lb * cb * wb**2, vdd + la * sa * wa**2 + lb * sb * wb**2)
    return wa, wb, aa, ab


def _base_yaw(p, pd, pdd):
    """q1 = atan2(y, x), r, and their first and second time derivatives."""
    x, y = p[:, 0], p[:, 1]
    xd, yd, xdd, ydd = pd[:, 0], pd[:, 1], pdd[:, 0], pdd[:, 1]
    r2 = x * x + y * y
    r = np.sqrt(r2)
    q1 = np.arctan2(y, x)
    cross = x * yd - y * xd
    dot = x * xd + y * yd
    with np.errstate(divide="ignore", invalid="ignore"):
        q1d = cross / r2
        q1dd = (x * ydd - y * xdd) / r2 - 2 * dot * cross / r2**2
        rd = dot / r
        rdd = (xd * xd + yd * yd + x * xdd + y * ydd) / r - rd * rd / r
    return q1, q1d, q1dd, r, rd, rdd


def _rates_or_zero(rates, p, name, where):
    if rates is None:
        return np.zeros_like(p)
    array, _ = sample_array(rates, 3, name, columns=_XYZ, where=where)
    if array.shape != p.shape:
        raise LedlibError(f"{where}: {name} has {len(array)} samples, p has {len(p)}: give one rate per point")
    return array


def _check_axis(r, p, names, where):
    near = np.flatnonzero(r < 1e-9)
    if near.size:
        k = int(near[0])
        x, y, z = p[k]
        raise LedlibError(f"{where}: {_sample_name(names, k, len(p))} at ({x:.4f}, {y:.4f}, {z:.4f}) m is on the "
                          f"joint-1 axis: q1 is undefined there (too near)")


def _tool_samples(robot, p, pd, pdd, names, where):
    """What both solvers start from: the arm's geometry, the tool samples (N, 3) with their
    rates, whether one sample was given, and joint 1's solution with the horizontal reach."""
    geo = arm_geometry(robot)
    p, single = sample_array(p, 3, "p", columns=_XYZ, where=where)
    pd, pdd = _rates_or_zero(pd, p, "pd", where), _rates_or_zero(pdd, p, "pdd", where)
    yaw = _base_yaw(p, pd, pdd)
    _check_axis(yaw[3], p, names, where)
    return geo, p, single, pd, pdd, yaw


def solve_oriented(robot, p, pitch, pd=None, pdd=None, elbow="up", names=None):
    """All four joints for tool position (x, y, z) and tool pitch φ = q2 + q3 + q4.

    Parameters
    ----------
    robot : Manipulator
        Of the paper arm's structure (see :func:`arm_geometry`).
    p : array_like, (3,) or (N, 3)
        Tool point (frame 4 origin) in the base frame, m.
    pitch : float
        Tool pitch φ, rad, held constant (−π/2: pointing straight down).
    pd, pdd : array_like, same shape as p, optional
        Tool velocity, m/s, and acceleration, m/s²; zero if omitted.
    elbow : {"up", "down"}
        ``"up"``: q3 ≤ 0, the elbow above the shoulder–wrist line.
    names : str, sequence of str or callable, optional
        How an unreachable sample is named in the error (e.g. ``"point 7"``); a callable gets
        the sample index and returns its name (only called for the sample that fails).

    Returns
    -------
    q, qd, qdd : numpy.ndarray, (4,) or (N, 4)
        rad, rad/s, rad/s².

    Raises
    ------
    LedlibError
        A sample out of reach (it names the sample, where it is, and too far or too near), or
        singular: links 2 and 3 in line (arm fully stretched or folded), where the joint rates
        are undefined (``|sin q3| < SINGULAR_SIN``).

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> robot = paper_arm()
    >>> q, _, _ = solve_oriented(robot, [0.5, 0.2, 0.1], pitch=-np.pi / 2)
    >>> robot.fkine(q)[-1][:3, 3].round(6).tolist(), round(float(q[1:].sum()), 6)
    ([0.5, 0.2, 0.1], -1.570796)
    >>> solve_oriented(robot, [1.2, 0.0, 0.1], -np.pi / 2, names="point 3")
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: ik: point 3 at (1.2000, 0.0000, 0.1000) m is out of reach: \
wrist point from joint 2 too far: 1.2093 m > 0.7500 m
    >>> stretched = np.sqrt(0.75**2 - 0.15**2)  # wrist 0.75 m = a2 + a3 from joint 2: links 2, 3 in line
    >>> solve_oriented(robot, [stretched, 0.0, 0.1], -np.pi / 2, names="point P")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: ik: point P at (0.7348, 0.0000, 0.1000) m is singular: the arm is fully stretched ...
    """
    where = "ik"
    if elbow not in ("up", "down"):
        raise LedlibError(f"{where}: elbow {elbow!r} is not 'up' or 'down'")
    pitch = real_number(pitch, "pitch", where)
    geo, p, single, pd, pdd, (q1, q1d, q1dd, r, rd, rdd) = _tool_samples(robot, p, pd, pdd, names, where)
    u = r - geo.a4 * np.cos(pitch)
    v = p[:, 2] - geo.d1 - geo.a4 * np.sin(pitch)
    sign = -1.0 if elbow == "up" else 1.0
    th2, th3 = _planar_2r(u, v, geo.a2, geo.a3, sign, names, where, p, "wrist point from joint 2")
    w2, w3, a2, a3 = _planar_rates(th2, th3, geo.a2, geo.a3, rd, pd[:, 2], rdd, pdd[:, 2], names, where, p,
                                   "links 2 and 3")
    q = np.stack([q1, th2, th3 - th2, pitch - th3], axis=1)
    qd = np.stack([q1d, w2, w3 - w2, -w3], axis=1)
    qdd = np.stack([q1dd, a2, a3 - a2, -a3], axis=1)
    return (q[0], qd[0], qdd[0]) if single else (q, qd, qdd)


def solve_locked(robot, p, q2_locked, pd=None, pdd=None, wrist="down", names=None):
    """Joints 1, 3, 4 for tool position (x, y, z) with joint 2 held at ``q2_locked``.

    With joint 2 locked the arm has three joints for a three-dimensional position task, so the
    tool pitch is no longer free to hold: it follows from the position.

    Parameters
    ----------
    robot : Manipulator
        The full four-joint arm of the paper arm's structure (not the locked model).
    p : array_like, (3,) or (N, 3)
        Tool point in the base frame, m.
    q2_locked : float
        The joint-2 value the lock holds, rad.
    pd, pdd : array_like, same shape as p, optional
        Tool velocity, m/s, and acceleration, m/s²; zero if omitted.
    wrist : {"down", "up"}
        ``"down"``: q4 ≤ 0 (link 4 bent down from link 3).
    names : str, sequence of str or callable, optional
        How an unreachable sample is named in the error (see :func:`solve_oriented`).

    Returns
    -------
    q, qd, qdd : numpy.ndarray, (4,) or (N, 4)
        All four joints, rad, rad/s, rad/s²; column 1 (q2) is ``q2_locked`` and its rates are
        exactly zero.

    Raises
    ------
    LedlibError
        A sample out of reach from the locked elbow, or singular: links 3 and 4 in line
        (``|sin q4| < SINGULAR_SIN``), where the joint rates are undefined.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> robot = paper_arm()
    >>> p = np.array([[0.5, -0.2, 0.1], [0.45, 0.0, 0.1]])
    >>> q, qd, qdd = solve_locked(robot, p, q2_locked=0.2, pd=[[0, 0.1, 0], [0, 0.1, 0]])
    >>> bool(np.allclose(robot.fkine(q)[:, -1, :3, 3], p)), q[:, 1].tolist(), qd[:, 1].tolist()
    (True, [0.2, 0.2], [0.0, 0.0])
    """
    where = "ik (joint 2 locked)"
    if wrist not in ("up", "down"):
        raise LedlibError(f"{where}: wrist {wrist!r} is not 'up' or 'down'")
    geo, p, single, pd, pdd, (q1, q1d, q1dd, r, rd, rdd) = _tool_samples(robot, p, pd, pdd, names, where)
    th2 = real_number(q2_locked, "q2_locked", where)
    u = r - geo.a2 * np.cos(th2)
    v = p[:, 2] - geo.d1 - geo.a2 * np.sin(th2)
    sign = -1.0 if wrist == "down" else 1.0
    th3, th4 = _planar_2r(u, v, geo.a3, geo.a4, sign, names, where, p, "tool point from the locked elbow")
    w3, w4, a3, a4 = _planar_rates(th3, th4, geo.a3, geo.a4, rd, pd[:, 2], rdd, pdd[:, 2], names, where, p,
                                   "links 3 and 4")
    zero = np.zeros_like(q1)
    q = np.stack([q1, np.full_like(q1, th2), th3 - th2, th4 - th3], axis=1)
    qd = np.stack([q1d, zero, w3, w4 - w3], axis=1)
    qdd = np.stack([q1dd, zero, a3, a4 - a3], axis=1)
    return (q[0], qd[0], qdd[0]) if single else (q, qd, qdd)


def tool_pitch(q):
    """Tool pitch φ = q2 + q3 + q4 of the paper arm, rad.

    Parameters
    ----------
    q : array_like, (4,) or (N, 4)
        rad.

    Returns
    -------
    float or numpy.ndarray, () or (N,)
        rad; −π/2 points the tool straight down.

    Examples
    --------
    >>> round(float(tool_pitch([0.3, 0.5, -1.2, -0.8708])), 4)
    -1.5708
    """
    q = np.asarray(q, dtype=float)
    return q[..., 1:].sum(axis=-1)
