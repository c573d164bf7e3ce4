"""Lagrange–Euler dynamic coefficients by the paper's trace formulas (eqs 3, 4, 11–15).

With T_i = T_0^i the frame of moving link i and M_j = T_0^{j−1} the frame in which joint j
acts, the paper's derivative matrices are

    U_ij  = T_0^{j−1} Q_j T_{j−1}^i = Δ_j T_i                (j ≤ i, else 0)
    U_ijk = Δ_min(j,k) Δ_max(j,k) T_i                        (j, k ≤ i, else 0)

where ``Δ_j = M_j Q_j M_j^{-1}`` is joint j's derivative operator in the base frame: for a
revolute joint with axis z through point p, ``Δ = [[skew(z), p × z], [0, 0]]``; for a
prismatic one ``Δ = [[0, z], [0, 0]]``. Then

    D_ik  = Σ_{j≥max(i,k)}   Tr(U_jk  J_j U_ji^T)
    h_ikm = Σ_{j≥max(i,k,m)} Tr(U_jkm J_j U_ji^T),   h_i = Σ_k Σ_m h_ikm q̇_k q̇_m
    C_i   = −Σ_{j≥i} m_j G U_ji r̄_j,                   G = (g_x, g_y, g_z, 0)

All functions take a :class:`~ledlib.dynamics.chain.NumericChain` and inputs of shape (N, n) and work
on every sample at once (no Python loop over samples). Indices in the returned arrays are
0-based: ``D[:, i-1, k-1]`` is D_ik.
"""

import numpy as np


def joint_operators(chain, frames):
    """Moving-link frames T_i and joint operators Δ_j, both (N, n, 4, 4), from all frames."""
    T = frames[:, chain.moving + 1]
    M = frames[:, chain.moving]
    z, p = M[..., :3, 2], M[..., :3, 3]
    delta = np.zeros(T.shape)
    for j, revolute in enumerate(chain.revolute):
        if revolute:
            zj = z[:, j]
            delta[:, j, 0, 1], delta[:, j, 0, 2], delta[:, j, 1, 2] = -zj[:, 2], zj[:, 1], -zj[:, 0]
            delta[:, j, 1, 0], delta[:, j, 2, 0], delta[:, j, 2, 1] = zj[:, 2], -zj[:, 1], zj[:, 0]
            delta[:, j, :3, 3] = np.cross(p[:, j], zj)
        else:
            delta[:, j, :3, 3] = z[:, j]
    return T, delta


def _u_from(T, delta):
    U = delta[:, None] @ T[:, :, None]  # [n, i, j] = Δ_j T_i
    return U * np.tri(T.shape[1], dtype=bool)[None, :, :, None, None]


def u_matrices(chain, q):
    """U_ij for every moving link i and joint j: (N, n, n, 4, 4), ``[:, i-1, j-1]``."""
    return _u_from(*joint_operators(chain, chain.frames(q)))


def _pair_operators(delta):
    """Δ_min(j,k) Δ_max(j,k) for every pair (j, k): (N, n, n, 4, 4)."""
    n = delta.shape[1]
    j, k = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    return delta[:, np.minimum(j, k)] @ delta[:, np.maximum(j, k)]


def _u2_from(T, delta):
    U2 = _pair_operators(delta)[:, None] @ T[:, :, None, None]
    n = T.shape[1]
    i, j, k = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    return U2 * ((j <= i) & (k <= i))[None, ..., None, None]


def u2_matrices(chain, q):
    """U_ijk = ∂U_ij/∂q_k: (N, n, n, n, 4, 4), ``[:, i-1, j-1, k-1]``."""
    return _u2_from(*joint_operators(chain, chain.frames(q)))


def _trace_products(A, UJ):
    """Σ_j Tr(A_j… J_j U_ji^T) given A (N, j, …, 4, 4) and UJ = U J (N, j, i, 4, 4)."""
    N, n = UJ.shape[:2]
    A = A.reshape(N, n, int(np.prod(A.shape[2:-2])), 16)
    return np.einsum("njxa,njia->nix", A, UJ.reshape(N, n, n, 16))


def inertia_matrix(chain, q):
    """D(q): (N, n, n), kg·m² (paper eq 15)."""
    U = u_matrices(chain, q)
    return _trace_products(U, U @ chain.J[None, :, None])


def inertia_diagonals(chain, q, pseudo_inertias):
    """D_jj(q) of the chain's kinematics with each of K sets of pseudo-inertias: (N, n, K), kg·m².

    D is linear in the J_i, so the U_ij are made once for all K sets (``pseudo_inertias``
    (K, n, 4, 4), each set lumped as ``chain.J`` is): ``D_jj = Σ_{i≥j} Tr(U_ij J_i U_ij^T)``.
    """
    U = u_matrices(chain, q)
    return np.einsum("nijab,kibc,nijac->njk", U, pseudo_inertias, U, optimize=True)


def christoffel(chain, q):
    """h_ikm: (N, n, n, n), ``[:, i-1, k-1, m-1]``, kg·m² (paper eq 3)."""
    T, delta = joint_operators(chain, chain.frames(q))
    UJ = _u_from(T, delta) @ chain.J[None, :, None]
    return _trace_products(_u2_from(T, delta), UJ).reshape((len(q),) + (chain.n,) * 3)


def _velocity_products(delta, qd):
    """W_i = Σ_{j,k≤i} q̇_j q̇_k Δ_min(j,k) Δ_max(j,k), (N, n, 4, 4), by a recursion over i.

    ``W_i = S_i + 2 P_i`` with ``S_i = Σ_{j≤i} q̇_j² Δ_j²`` and ``P_i = Σ_{j<k≤i} q̇_j q̇_k Δ_j Δ_k``;
    ``Ω_i = Σ_{j≤i} q̇_j Δ_j`` carries the sum of the earlier joints.
    """
    W = np.empty(delta.shape)
    omega = S = P = 0.0
    for i in range(delta.shape[1]):
        rate = qd[:, i, None, None]
        Di = delta[:, i]
        P = P + (omega @ Di if i else 0.0) * rate
        S = S + (Di @ Di) * rate**2
        omega = omega + Di * rate
        W[:, i] = S + 2 * P
    return W


def _gravity(chain, U):
    G = np.append(chain.gravity, 0.0)
    return -np.einsum("njib,jb->ni", np.einsum("a,njiab->njib", G, U), chain.J[:, :, 3])


def _velocity_terms(T, delta, UJ, qd):
    # Σ_km U_ikm q̇_k q̇_m = W_i T_i: the velocities contracted before the trace (O(n³), not O(n⁴))
    accel_like = _velocity_products(delta, qd) @ T
    return _trace_products(accel_like[:, :, None], UJ)[..., 0]


def velocity_terms(chain, q, qd):
    """h(q, q̇): (N, n), N·m.

    Contracts the velocities before the trace, ``h_i = Σ_j Tr((Σ_km U_jkm q̇_k q̇_m) J_j U_ji^T)``,
    which equals ``Σ_km h_ikm q̇_k q̇_m`` at O(n³) instead of O(n⁴) cost per sample.
    """
    T, delta = joint_operators(chain, chain.frames(q))
    return _velocity_terms(T, delta, _u_from(T, delta) @ chain.J[None, :, None], qd)


def gravity_terms(chain, q):
    """C(q): (N, n), N·m (paper eqs 11–14). Uses ``m_j r̄_j = J_j[:3, 3]``."""
    return _gravity(chain, u_matrices(chain, q))


def coefficients(chain, q, qd):
    """D, h and C side by side from one evaluation of the frames and U_ij: (N, n, n + 2).

    ``[..., :n]`` is D (kg·m²), ``[..., n]`` h and ``[..., n + 1]`` C (N·m): one array, so the
    kernel runs in blocks like the others (:meth:`ledlib.dynamics.chain.NumericChain.in_blocks`).
    """
    T, delta = joint_operators(chain, chain.frames(q))
    U = _u_from(T, delta)
    UJ = U @ chain.J[None, :, None]
    return np.concatenate([_trace_products(U, UJ), _velocity_terms(T, delta, UJ, qd)[..., None],
                           _gravity(chain, U)[..., None]], axis=2)


def inverse_dynamics(chain, q, qd, qdd):
    """T = D q̈ + h + C: (N, n), N·m (paper eq 4), from one evaluation of the frames and U_ij."""
    n = chain.n
    terms = coefficients(chain, q, qd)
    return (terms[..., :n] @ qdd[:, :, None])[..., 0] + terms[..., n] + terms[..., n + 1]
