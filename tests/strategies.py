"""Random, physically consistent robots for the property and reference tests.

Two generators of the same family of robots:

* :func:`robots` and :func:`joint_states` — hypothesis strategies (shrinkable), for the
  property tests in ``test_dynamics_properties.py``;
* :func:`random_robot` — a seeded ``numpy`` generator, for the fixed sample of robots that
  ``test_pinocchio.py`` compares against pinocchio.

Every link gets a mass in [0.1, 5] kg, a centre of mass within 0.5 m of its frame origin
and an inertia tensor ``tr(S)·E − S`` built from a positive-definite second moment
``S = A Aᵀ + ε E`` about the centre of mass. Such a tensor obeys the triangle inequality by
construction (its principal moments are ``s_b + s_c`` etc. for the eigenvalues ``s`` of S),
and with ε > 0 every body has a positive-definite spatial inertia, so D(q) is positive
definite for every robot drawn (a body with zero kinetic energy is at rest, joint by joint).

Also here: :func:`assert_close_rel`, the comparison the brief asks for — the largest
absolute difference relative to the largest absolute reference value.

>>> robot = random_robot(np.random.default_rng(1), n_links=3)
>>> len(robot.links), robot.n >= 1
(3, True)
"""

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ledlib import Link, Manipulator

JOINT_KINDS = ("revolute", "prismatic", "fixed")
MASS_RANGE = (0.1, 5.0)  # kg
COM_BOUND = 0.5  # m
DH_LENGTH_BOUND = 1.0  # m, for a and d
SECOND_MOMENT_BOUND = 0.5  # entries of A, m·kg^½
SECOND_MOMENT_FLOOR = 0.01  # ε, kg·m²: keeps every body's inertia positive definite


def inertia_from_second_moment(S):
    """Inertia tensor about the centre of mass, kg·m², from the second moment S = ∫ r rᵀ dm."""
    S = np.asarray(S, dtype=float)
    return np.trace(S) * np.eye(3) - S


def assert_close_rel(actual, reference, rtol, floor=1e-12, what="value"):
    """``max|actual − reference| ≤ rtol · max(max|reference|, floor)``; returns the ratio.

    ``floor`` (> 0, in the unit of the values) only matters when the reference is all but
    zero, or cancelled far below the size of the terms it is made of: pass that size.
    """
    assert floor > 0, "floor must be positive"
    actual, reference = np.asarray(actual, dtype=float), np.asarray(reference, dtype=float)
    assert actual.shape == reference.shape, f"{what}: shape {actual.shape} != {reference.shape}"
    scale = max(float(np.abs(reference).max(initial=0.0)), floor)
    error = float(np.abs(actual - reference).max(initial=0.0))
    assert error <= rtol * scale, f"{what}: max |difference| {error:.3g} > {rtol:g} × {scale:.3g}"
    return error / scale


def relative_error(actual, reference, floor=1e-300):
    """``max|actual − reference| / max(max|reference|, floor)`` (for reporting)."""
    actual, reference = np.asarray(actual, dtype=float), np.asarray(reference, dtype=float)
    return float(np.abs(actual - reference).max()) / max(float(np.abs(reference).max()), floor)


def term_scale(robot, q, qd, qdd):
    """The size of the terms that make up T = D q̈ + h + C, N·m (or N): a floor for comparisons.

    ``max|D| (Σ|q̈| + (Σ|q̇|)²) + |g| Σ m_j (1 m + largest frame coordinate)``: rounding in T is
    a small multiple of ε times this, whatever cancellation leaves of T itself. At least
    1e-9 N·m: below that a force is zero for any robot (and floats go subnormal).
    """
    D = np.abs(robot.inertia_matrix(q)).max()
    reach = 1.0 + np.abs(robot.fkine(q)[..., :3, 3]).max()
    weight = np.linalg.norm(robot.gravity) * sum(link.mass for link in robot.links)
    return max(float(D * (np.abs(qdd).sum() + np.abs(qd).sum() ** 2) + weight * reach), 1e-9)


# -- hypothesis ------------------------------------------------------------------------------
def _floats(low, high):
    return st.floats(low, high, allow_nan=False, allow_infinity=False, allow_subnormal=False)


TINY = 1e-6  # joint values and gravity components below this are zero for a robot


def _physical(bound):
    """Floats in [−bound, bound] that are 0 or at least TINY in size (no 1e-300 round-off games)."""
    return st.one_of(st.just(0.0), _floats(TINY, bound), _floats(-bound, -TINY))


@st.composite
def links(draw, joint=None):
    """One random :class:`ledlib.Link`; ``joint`` fixed or drawn from the three kinds."""
    joint = draw(st.sampled_from(JOINT_KINDS)) if joint is None else joint
    A = draw(arrays(np.float64, (3, 3), elements=_floats(-SECOND_MOMENT_BOUND, SECOND_MOMENT_BOUND)))
    S = A @ A.T + SECOND_MOMENT_FLOOR * np.eye(3)
    return Link(
        a=draw(_floats(-DH_LENGTH_BOUND, DH_LENGTH_BOUND)),
        alpha=draw(_floats(-np.pi, np.pi)),
        d=draw(_floats(-DH_LENGTH_BOUND, DH_LENGTH_BOUND)),
        theta=draw(_floats(-np.pi, np.pi)),
        joint=joint,
        mass=draw(_floats(*MASS_RANGE)),
        com=draw(arrays(np.float64, 3, elements=_floats(-COM_BOUND, COM_BOUND))),
        inertia=inertia_from_second_moment(S),
    )


def joint_kinds(min_links=1, max_links=6):
    """Lists of joint kinds with at least one moving joint."""
    return st.lists(st.sampled_from(JOINT_KINDS), min_size=min_links, max_size=max_links).filter(
        lambda kinds: any(kind != "fixed" for kind in kinds))


@st.composite
def robots(draw, min_links=1, max_links=6, gravity=None):
    """A random :class:`ledlib.Manipulator` of 1–6 links mixing revolute, prismatic and fixed.

    ``gravity`` None draws a gravity vector with components in [−10, 10] m/s².
    """
    kinds = draw(joint_kinds(min_links, max_links))
    body = [draw(links(joint=kind)) for kind in kinds]
    if gravity is None:
        gravity = draw(arrays(np.float64, 3, elements=_physical(10.0)))
    return Manipulator(body, gravity=gravity)


def joint_vectors(n, bound, batch=None):
    """Arrays (n,) — or (batch, n) — with entries 0 or TINY ≤ |x| ≤ bound."""
    shape = n if batch is None else (batch, n)
    return arrays(np.float64, shape, elements=_physical(bound))


Q_BOUND, QD_BOUND, QDD_BOUND = np.pi, 2.0, 2.0  # rad or m; rad/s or m/s; rad/s² or m/s²


@st.composite
def joint_states(draw, n, batch=None):
    """(q, q̇, q̈) for a robot with n moving joints, each (n,) or (batch, n)."""
    return (draw(joint_vectors(n, Q_BOUND, batch)), draw(joint_vectors(n, QD_BOUND, batch)),
            draw(joint_vectors(n, QDD_BOUND, batch)))


@st.composite
def robots_and_states(draw, batch=None, **kwargs):
    """A robot and one joint state (q, q̇, q̈) for it."""
    robot = draw(robots(**kwargs))
    return robot, *draw(joint_states(robot.n, batch))


# -- seeded numpy ----------------------------------------------------------------------------
def random_link(rng, joint):
    """One random link from a ``numpy.random.Generator`` (same family as :func:`links`)."""
    A = rng.uniform(-SECOND_MOMENT_BOUND, SECOND_MOMENT_BOUND, (3, 3))
    return Link(
        a=rng.uniform(-DH_LENGTH_BOUND, DH_LENGTH_BOUND), alpha=rng.uniform(-np.pi, np.pi),
        d=rng.uniform(-DH_LENGTH_BOUND, DH_LENGTH_BOUND), theta=rng.uniform(-np.pi, np.pi),
        joint=joint, mass=rng.uniform(*MASS_RANGE), com=rng.uniform(-COM_BOUND, COM_BOUND, 3),
        inertia=inertia_from_second_moment(A @ A.T + SECOND_MOMENT_FLOOR * np.eye(3)),
    )


def random_robot(rng, n_links=None, first=None, last=None, gravity=None):
    """A random Manipulator; ``first``/``last`` force the kind of the first/last link.

    Gravity is drawn with components in [−10, 10] m/s² unless given.
    """
    n_links = int(rng.integers(1, 7)) if n_links is None else n_links
    kinds = [str(k) for k in rng.choice(JOINT_KINDS, size=n_links)]
    if first is not None:
        kinds[0] = first
    if last is not None:
        kinds[-1] = last
    if all(kind == "fixed" for kind in kinds):  # make one link that was not forced a moving joint
        free = [i for i in range(n_links) if not (i == 0 and first) and not (i == n_links - 1 and last)]
        if not free:
            raise ValueError(f"{n_links} link(s), all forced fixed: no moving joint possible")
        kinds[free[len(free) // 2]] = str(rng.choice(("revolute", "prismatic")))
    gravity = rng.uniform(-10.0, 10.0, 3) if gravity is None else gravity
    return Manipulator([random_link(rng, kind) for kind in kinds], gravity=gravity)


def random_states(rng, n, samples):
    """(q, q̇, q̈), each (samples, n), with the bounds of :func:`joint_states`."""
    return (rng.uniform(-Q_BOUND, Q_BOUND, (samples, n)), rng.uniform(-QD_BOUND, QD_BOUND, (samples, n)),
            rng.uniform(-QDD_BOUND, QDD_BOUND, (samples, n)))
