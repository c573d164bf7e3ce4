"""Lagrange–Euler dynamic coefficients by the paper's trace formulas (eqs 3, 4, 11–15).

With T_i = T_0^i the frame of moving link i and M_j = T_0^{j−1} the frame in which joint j
acts, the paper's derivative matrices are

    U_ij  = T_0^{j−1} Q_j T_{j−1}^i = Δ_j T_i                (j ≤ i, else 0)
    U_ijk = Δ_min(j,k) Δ_max(j,k) T_i                        (j, k ≤ i, else 0)

where ``Δ_j = M_j Q_j M_j^{-1}`` is joint j's derivative operator in the base frame. Then

    D_ik  = Σ_{j≥max(i,k)}   Tr(U_jk  J_j U_ji^T)
    h_ikm = Σ_{j≥max(i,k,m)} Tr(U_jkm J_j U_ji^T),   h_i = Σ_k Σ_m h_ikm q̇_k q̇_m
    C_i   = −Σ_{j≥i} m_j G U_ji r̄_j,                   G = (g_x, g_y, g_z, 0)

All functions take a :class:`~ledlib.chain.NumericChain` and inputs of shape (N, n) and work
on every sample at once (no Python loop over samples; h_ikm is formed in blocks of samples
to bound memory). Indices in the returned arrays are 0-based: ``D[:, i-1, k-1]`` is D_ik.
"""

import numpy as np

from .dh import rigid_inverse

#: Samples per block when the (N, n, n, n, 4, 4) array of U_ijk would be large.
BLOCK = 2048


def _frames(chain, q):
    """Moving-link frames T_i (N, n, 4, 4) and joint operators Δ_j (N, n, 4, 4)."""
    frames = chain.frames(q)
    T = frames[:, chain.moving + 1]
    M = frames[:, chain.moving]
    delta = M @ chain.Q @ rigid_inverse(M)
    return T, delta


def _lower(n):
    """mask[i, j] = j ≤ i."""
    return np.tri(n, dtype=bool)


def _u_from(T, delta):
    U = np.einsum("njab,nibc->nijac", delta, T)
    return U * _lower(T.shape[1])[None, :, :, None, None]


def u_matrices(chain, q):
    """U_ij for every moving link i and joint j: (N, n, n, 4, 4), ``[:, i-1, j-1]``."""
    return _u_from(*_frames(chain, q))


def _pair_operators(delta):
    """Δ_min(j,k) Δ_max(j,k) for every pair (j, k): (N, n, n, 4, 4)."""
    n = delta.shape[1]
    j, k = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    return delta[:, np.minimum(j, k)] @ delta[:, np.maximum(j, k)]


def u2_matrices(chain, q):
    """U_ijk = ∂U_ij/∂q_k: (N, n, n, n, 4, 4), ``[:, i-1, j-1, k-1]``."""
    T, delta = _frames(chain, q)
    U2 = np.einsum("njkab,nibc->nijkac", _pair_operators(delta), T)
    n = chain.n
    i, j, k = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    mask = (j <= i) & (k <= i)
    return U2 * mask[None, ..., None, None]


def _weighted_u(chain, q):
    """U_ji and U_ji J_j, both (N, n, n, 4, 4)."""
    U = u_matrices(chain, q)
    return U, U @ chain.J[None, :, None]


def inertia_matrix(chain, q):
    """D(q): (N, n, n), kg·m² (paper eq 15)."""
    U, UJ = _weighted_u(chain, q)
    return np.einsum("njkab,njiab->nik", U, UJ)


def christoffel(chain, q):
    """h_ikm: (N, n, n, n), ``[:, i-1, k-1, m-1]``, kg·m² (paper eq 3)."""
    n = chain.n
    out = np.empty((q.shape[0], n, n, n))
    for start in range(0, q.shape[0], BLOCK):
        part = q[start:start + BLOCK]
        U2 = u2_matrices(chain, part).reshape(len(part), n, n * n, 16)  # [j, (k, m), ab]
        _, UJ = _weighted_u(chain, part)
        UJ = UJ.reshape(len(part), n, n, 16)  # [j, i, ab]
        out[start:start + BLOCK] = np.einsum("njxa,njia->nix", U2, UJ).reshape(len(part), n, n, n)
    return out


def velocity_terms(chain, q, qd):
    """h(q, q̇): (N, n), N·m.

    Contracts the velocities before the trace, ``h_i = Σ_j Tr((Σ_km U_jkm q̇_k q̇_m) J_j U_ji^T)``,
    which equals ``Σ_km h_ikm q̇_k q̇_m`` at O(n³) instead of O(n⁴) cost per sample.
    """
    T, delta = _frames(chain, q)
    n = chain.n
    pair = _pair_operators(delta)  # (N, j, k, 4, 4)
    weights = qd[:, :, None] * qd[:, None, :]
    # W_i = Σ_{j,k ≤ i} q̇_j q̇_k Δ_min Δ_max: cumulative over the leading block
    lower = _lower(n)
    W = np.einsum("ijk,njk,njkab->niab", lower[:, :, None] & lower[:, None, :], weights, pair)
    accel_like = W @ T  # Σ_jk U_ijk q̇_j q̇_k, (N, i, 4, 4)
    U = _u_from(T, delta)
    return np.einsum("njab,njiab->ni", accel_like @ chain.J[None], U)


def gravity_terms(chain, q):
    """C(q): (N, n), N·m (paper eqs 11–14). Uses ``m_j r̄_j = J_j[:, 3]``."""
    U = u_matrices(chain, q)
    G = np.append(chain.gravity, 0.0)
    return -np.einsum("a,njiab,jb->ni", G, U, chain.J[:, :, 3])


def inverse_dynamics(chain, q, qd, qdd):
    """T = D q̈ + h + C: (N, n), N·m (paper eq 4)."""
    D = inertia_matrix(chain, q)
    return np.einsum("nik,nk->ni", D, qdd) + velocity_terms(chain, q, qd) + gravity_terms(chain, q)
