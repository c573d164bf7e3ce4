"""Properties of the L-E model that hold for every physically consistent robot.

Random robots of 1–6 links mixing revolute, prismatic and fixed joints (``strategies.robots``).
Derivatives are checked against central differences; each tolerance is stated next to the
step it goes with. With step δ the central difference of a smooth f has truncation error
``δ²/6 · |f'''|`` and rounding error about ``ε |f| / δ`` (ε = 2.2e-16): for δ = 1e-5 both
are ~1e-11 relative to the size of f and its derivatives, and for δ = 1e-6 ~1e-13 and
~2e-10. The tolerances below (1e-7) leave three orders of magnitude of margin for the
factors of order ten that joint coupling puts in the higher derivatives.
"""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from strategies import (
    Q_BOUND,
    assert_close_rel,
    joint_states,
    robots,
    robots_and_states,
    term_scale,
)

from ledlib import Link, Manipulator

FD_RTOL = 1e-7
#: T is compared relative to max|T|, or to 1e-3 of the size of its terms if cancellation
#: leaves T smaller than that (strategies.term_scale).
CANCELLATION = 1e-3


def moving_frames(robot):
    """fkine indices of the frames of the moving links (frame k sits at the end of link k)."""
    return np.array([k + 1 for k, link in enumerate(robot.links) if link.joint != "fixed"])


def central_differences(f, q, step):
    """``out[m] = (f(q + δ e_m) − f(q − δ e_m)) / 2δ`` from one batched call of ``f``."""
    n = len(q)
    E = step * np.eye(n)
    values = f(np.concatenate([q + E, q - E]))
    return (values[:n] - values[n:]) / (2 * step)


def directional_difference(f, q, direction, step):
    """Derivative of f along ``direction`` v: |v| (f(q + δ u) − f(q − δ u)) / 2δ, u = v / |v|.

    Stepping along the unit vector keeps the rounding error relative to the size of the
    derivative, however small |v| is.
    """
    norm = np.linalg.norm(direction)
    if norm == 0:
        return np.zeros_like(f(q[None])[0])
    unit = direction / norm
    values = f(np.stack([q + step * unit, q - step * unit]))
    return norm * (values[0] - values[1]) / (2 * step)


def potential_energy(robot, q):
    """P = −Σ_j m_j gᵀ p_j over every link, p_j = T_0^j r̄_j; (N,) for q (N, n)."""
    frames = robot.fkine(q)  # (N, L + 1, 4, 4)
    P = np.zeros(len(q))
    for j, link in enumerate(robot.links, start=1):
        p = frames[:, j, :3, :3] @ link.com + frames[:, j, :3, 3]
        P -= link.mass * p @ robot.gravity
    return P


def kinetic_energy(robot, q, qd, step=1e-6):
    """½ Σ_j Tr(Ṫ_j J_j Ṫ_jᵀ) over every link, Ṫ_j by central difference of fkine along q̇."""
    Tdot = directional_difference(robot.fkine, q, qd, step)
    return 0.5 * sum(np.trace(Tdot[j] @ link.pseudo_inertia() @ Tdot[j].T)
                     for j, link in enumerate(robot.links, start=1))


# -- D ----------------------------------------------------------------------------------------
@given(robots_and_states())
def test_inertia_matrix_is_symmetric_positive_definite(case):
    robot, q, _, _ = case
    D = robot.inertia_matrix(q)
    assert_close_rel(D, D.T, 1e-13, what="D − Dᵀ")
    eigenvalues = np.linalg.eigvalsh(D)
    # every body has a positive-definite spatial inertia (strategies module docstring), so
    # D is positive definite, well away from rounding (1e-16 · λ_max)
    assert eigenvalues[0] > 1e-10 * eigenvalues[-1], eigenvalues


@given(robots_and_states())
def test_kinetic_energy_from_every_links_motion(case):
    # ½ q̇ᵀ D q̇ = ½ Σ_j Tr(Ṫ_j J_j Ṫ_jᵀ) over all links, fixed ones with their own J_j: checks
    # D and the lumping of fixed links against fkine and Link.pseudo_inertia alone
    robot, q, qd, _ = case
    K = 0.5 * qd @ robot.inertia_matrix(q) @ qd
    scale = max(abs(K), 1e-3 * np.abs(robot.inertia_matrix(q)).max() * (qd @ qd))
    assert abs(K - kinetic_energy(robot, q, qd)) <= FD_RTOL * max(scale, 1e-12)


@given(robots_and_states(batch=3), st.data())
def test_inertia_diagonals_of_many_mass_sets_are_each_robots_own(case, data):
    # one kinematics, the masses of another random robot of as many links: U made once serves both
    from ledlib.dynamics.lagrange_euler import inertia_diagonals

    robot, q, _, _ = case
    other = data.draw(robots(min_links=len(robot.links), max_links=len(robot.links)), label="masses")
    moved = Manipulator([link.replace(mass=o.mass, com=o.com, inertia=o.inertia)
                         for link, o in zip(robot.links, other.links, strict=True)], gravity=robot.gravity)
    both = inertia_diagonals(robot.chain(), q, np.stack([robot.chain().J, moved.chain().J]))
    for k, each in enumerate((robot, moved)):
        D = each.inertia_matrix(q)
        assert_close_rel(both[..., k], np.diagonal(D, axis1=1, axis2=2), 1e-12, what=f"D_jj of mass set {k}")


# -- L-E against N-E --------------------------------------------------------------------------
@given(robots_and_states())
def test_lagrange_euler_equals_newton_euler(case):
    robot, q, qd, qdd = case
    ne = robot.inverse_dynamics(q, qd, qdd, method="newton-euler")
    le = robot.inverse_dynamics(q, qd, qdd, method="lagrange-euler")
    assert_close_rel(le, ne, 1e-9, floor=CANCELLATION * term_scale(robot, q, qd, qdd), what="L-E − N-E")


@given(robots_and_states())
def test_coefficients_are_the_newton_euler_responses(case):
    # N-E with q̇ = q̈ = 0 is C; adding q̇ gives h; unit accelerations in zero gravity give D
    robot, q, qd, _ = case
    n, zero = robot.n, np.zeros(robot.n)
    ne = lambda *args: robot.inverse_dynamics(*args, method="newton-euler")  # noqa: E731
    floor = CANCELLATION * term_scale(robot, q, qd, zero)
    assert_close_rel(robot.gravity_terms(q), ne(q, zero, zero), 1e-9, floor=floor, what="C")
    assert_close_rel(robot.velocity_terms(q, qd), ne(q, qd, zero) - ne(q, zero, zero), 1e-9, floor=floor, what="h")
    weightless = Manipulator(robot.links, gravity=(0.0, 0.0, 0.0))
    columns = weightless.inverse_dynamics(np.tile(q, (n, 1)), np.zeros((n, n)), np.eye(n), method="newton-euler")
    assert_close_rel(robot.inertia_matrix(q), columns.T, 1e-9, what="D")


# -- h and the Christoffel symbols ------------------------------------------------------------
@given(robots_and_states())
def test_christoffel_symmetric_and_contracts_to_velocity_terms(case):
    robot, q, qd, _ = case
    H = robot.christoffel(q)
    assert_close_rel(H, H.transpose(0, 2, 1), 1e-12, what="h_ikm − h_imk")
    h = robot.velocity_terms(q, qd)
    contracted = np.einsum("ikm,k,m->i", H, qd, qd)
    floor = np.abs(robot.inertia_matrix(q)).max() * np.abs(qd).sum() ** 2 + 1e-12  # size of h's terms
    assert_close_rel(h, contracted, 1e-10, floor=CANCELLATION * floor, what="h − Σ h_ikm q̇_k q̇_m")


@given(robots_and_states())
def test_christoffel_are_the_christoffel_symbols_of_D(case):
    # h_ikm = ½ (∂D_ik/∂q_m + ∂D_im/∂q_k − ∂D_km/∂q_i); central differences, δ = 1e-5
    robot, q, _, _ = case
    dD = central_differences(robot.inertia_matrix, q, 1e-5)  # [m, i, k] = ∂D_ik/∂q_m
    expected = 0.5 * (dD.transpose(1, 2, 0) + dD.transpose(1, 0, 2) - dD)
    scale = np.abs(robot.inertia_matrix(q)).max()
    assert_close_rel(robot.christoffel(q), expected, FD_RTOL, floor=scale, what="h_ikm")


@given(robots_and_states())
def test_power_balance(case):
    # q̇ᵀ (T − C) = dK/dt = q̇ᵀ D q̈ + ½ q̇ᵀ Ḋ q̇, Ḋ by central difference along q̇, δ = 1e-5
    robot, q, qd, qdd = case
    D = robot.inertia_matrix(q)
    Ddot = directional_difference(robot.inertia_matrix, q, qd, 1e-5)
    dKdt = qd @ D @ qdd + 0.5 * qd @ Ddot @ qd
    speed = np.abs(qd).sum()
    C = robot.gravity_terms(q)
    # the size of the terms, and rounding in T − C when gravity dominates T
    scale = speed * (np.abs(D).max() * (np.abs(qdd).sum() + speed**2) + 1e-6 * np.abs(C).max()) + 1e-12
    for method in ("lagrange-euler", "newton-euler"):
        power = qd @ (robot.inverse_dynamics(q, qd, qdd, method=method) - C)
        assert abs(power - dKdt) <= FD_RTOL * scale, (method, power, dKdt)


# -- C ----------------------------------------------------------------------------------------
@given(robots_and_states())
def test_gravity_terms_are_the_gradient_of_potential_energy(case):
    # P from fkine and each link's mass and centre of mass; central differences, δ = 1e-5
    robot, q, _, _ = case
    gradient = central_differences(lambda Q: potential_energy(robot, Q), q, 1e-5)
    frames = robot.fkine(q)
    reach = np.abs(frames[:, :3, 3]).max() + 1.0
    scale = np.linalg.norm(robot.gravity) * sum(link.mass for link in robot.links) * reach + 1e-12
    assert_close_rel(robot.gravity_terms(q), gradient, FD_RTOL, floor=scale, what="C − ∂P/∂q")


# -- U_ij, U_ijk ------------------------------------------------------------------------------
@given(robots_and_states())
def test_u_matrices_are_derivatives_of_fkine(case):
    robot, q, _, _ = case
    frames = moving_frames(robot)
    dT = central_differences(robot.fkine, q, 1e-6)  # [j, frame]
    expected = dT[:, frames].transpose(1, 0, 2, 3)  # [i, j]: ∂T_i/∂q_j
    reach = np.abs(robot.fkine(q)).max()
    U = robot.u_matrices(q)
    assert_close_rel(U, expected, FD_RTOL, floor=reach, what="U_ij")
    upper = np.triu(np.ones((robot.n, robot.n), bool), 1)
    assert not U[upper].any(), "U_ij must be exactly zero for j > i"


@given(robots_and_states())
def test_u2_matrices_are_derivatives_of_u(case):
    robot, q, _, _ = case
    dU = central_differences(robot.u_matrices, q, 1e-6)  # [k, i, j]
    expected = dU.transpose(1, 2, 0, 3, 4)  # [i, j, k]: ∂U_ij/∂q_k
    reach = np.abs(robot.fkine(q)).max()
    U2 = robot.u2_matrices(q)
    assert_close_rel(U2, expected, FD_RTOL, floor=reach, what="U_ijk")
    assert_close_rel(U2, U2.transpose(0, 2, 1, 3, 4), 1e-12, floor=reach, what="U_ijk − U_ikj")


# -- model changes ----------------------------------------------------------------------------
@given(robots_and_states(), st.data())
def test_lock_equals_the_full_model_held_still(case, data):
    robot, q, qd, qdd = case
    joint = data.draw(st.integers(1, robot.n), label="joint")
    at = data.draw(st.floats(-Q_BOUND, Q_BOUND), label="at")
    locked = robot.lock(joint, at)
    rest = np.array([k for k in range(robot.n) if k != joint - 1], dtype=int)
    assert locked.n == robot.n - 1
    assert locked.joint_numbers == tuple(k + 1 for k in rest)
    if locked.n == 0:
        return
    full = [x.copy() for x in (q, qd, qdd)]
    full[0][joint - 1], full[1][joint - 1], full[2][joint - 1] = at, 0.0, 0.0
    floor = CANCELLATION * term_scale(robot, *full)
    for method in ("lagrange-euler", "newton-euler"):
        expected = robot.inverse_dynamics(*full, method=method)[rest]
        actual = locked.inverse_dynamics(q[rest], qd[rest], qdd[rest], method=method)
        assert_close_rel(actual, expected, 1e-9, floor=floor, what=f"locked T ({method})")
    D = robot.inertia_matrix(full[0])
    assert_close_rel(locked.inertia_matrix(q[rest]), D[np.ix_(rest, rest)], 1e-11, what="locked D")
    assert_close_rel(locked.gravity_terms(q[rest]), robot.gravity_terms(full[0])[rest], 1e-11, floor=floor,
                     what="locked C")


@given(robots_and_states(), st.floats(0.0, 5.0), st.tuples(*[st.floats(-0.5, 0.5)] * 3))
def test_with_payload_equals_a_fixed_link_carrying_a_point_mass(case, mass, com):
    robot, q, qd, qdd = case
    loaded = robot.with_payload(mass, com)
    carried = Manipulator([*robot.links, Link(joint="fixed", mass=mass, com=com)], gravity=robot.gravity)
    point = np.append(com, 1.0)
    J = robot.links[-1].pseudo_inertia() + mass * np.outer(point, point)  # pseudo-inertias add
    assert_close_rel(loaded.links[-1].pseudo_inertia(), J, 1e-12, what="payload J")
    floor = CANCELLATION * term_scale(carried, q, qd, qdd)
    for method in ("lagrange-euler", "newton-euler"):
        assert_close_rel(loaded.inverse_dynamics(q, qd, qdd, method=method),
                         carried.inverse_dynamics(q, qd, qdd, method=method), 1e-9, floor=floor,
                         what=f"payload T ({method})")
    assert_close_rel(loaded.inertia_matrix(q), carried.inertia_matrix(q), 1e-11, what="payload D")


# -- forward dynamics -------------------------------------------------------------------------
@given(robots_and_states())
def test_forward_dynamics_inverts_inverse_dynamics(case):
    robot, q, qd, qdd = case
    tau = robot.inverse_dynamics(q, qd, qdd)
    back = robot.forward_dynamics(q, qd, tau)
    # the residual is well conditioned ...
    scale = term_scale(robot, q, qd, qdd)
    assert_close_rel(robot.inverse_dynamics(q, qd, back), tau, 1e-9, floor=CANCELLATION * scale,
                     what="T(q̈ from FD) − T")
    # ... and |Δq̈| ≤ ‖D⁻¹‖ |Δτ|, with |Δτ| rounding: 1e-12 of the size of the terms of T
    lam_min = np.linalg.eigvalsh(robot.inertia_matrix(q))[0]
    assert np.abs(back - qdd).max() <= 1e-12 * scale / lam_min, (np.abs(back - qdd).max(), scale / lam_min)


# -- batching ---------------------------------------------------------------------------------
@given(robots().flatmap(lambda robot: st.tuples(st.just(robot), joint_states(robot.n, batch=3))))
def test_batched_equals_per_sample(case):
    robot, (Q, Qd, Qdd) = case
    # each result with a floor for all-but-zero samples: frames (m), D (kg·m²), forces (N·m)
    # and accelerations (rad/s²), each the size of what it is made of
    checks = [
        ("fkine", lambda q, qd, qdd: robot.fkine(q), "frames"),
        ("U", lambda q, qd, qdd: robot.u_matrices(q), "frames"),
        ("U2", lambda q, qd, qdd: robot.u2_matrices(q), "frames"),
        ("D", lambda q, qd, qdd: robot.inertia_matrix(q), "inertia"),
        ("christoffel", lambda q, qd, qdd: robot.christoffel(q), "inertia"),
        ("h", lambda q, qd, qdd: robot.velocity_terms(q, qd), "force"),
        ("C", lambda q, qd, qdd: robot.gravity_terms(q), "force"),
        ("T L-E", lambda q, qd, qdd: robot.inverse_dynamics(q, qd, qdd), "force"),
        ("T N-E", lambda q, qd, qdd: robot.inverse_dynamics(q, qd, qdd, method="newton-euler"), "force"),
        ("FD", lambda q, qd, qdd: robot.forward_dynamics(q, qd, qdd), "acceleration"),
    ]
    batched = {name: f(Q, Qd, Qdd) for name, f, _ in checks}
    for s in range(len(Q)):
        floors = {"frames": 1.0 + np.abs(robot.fkine(Q[s])).max(),
                  "inertia": np.abs(robot.inertia_matrix(Q[s])).max(),
                  "force": term_scale(robot, Q[s], Qd[s], Qdd[s]), "acceleration": 1.0}
        for name, f, kind in checks:
            assert batched[name].shape[0] == len(Q), name
            assert_close_rel(batched[name][s], f(Q[s], Qd[s], Qdd[s]), 1e-12, floor=floors[kind],
                             what=f"{name}, sample {s}")
