"""Standard Denavit–Hartenberg link transforms A_i and the paper's derivative matrices Q_j.

``A_i = Rot_z(θ_i) · Trans_z(d_i) · Trans_x(a_i) · Rot_x(α_i)``; frame i sits at the distal
end of link i; ``T_0^i = A_1 ⋯ A_i`` is built by :meth:`ledlib.dynamics.chain.NumericChain.frames`
(``Manipulator.fkine``). :func:`dh_matrix` is batched: its arguments broadcast.
"""

import numpy as np

#: Q_j for a revolute joint: ∂A/∂θ = Q A (paper's U_ij = T_0^{j-1} Q_j T_{j-1}^i).
Q_REVOLUTE = np.array([[0.0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]])
#: Q_j for a prismatic joint: ∂A/∂d = Q A.
Q_PRISMATIC = np.array([[0.0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1], [0, 0, 0, 0]])


def dh_matrix(a, alpha, d, theta):
    """The DH link transform A_i, batched.

    Parameters
    ----------
    a, alpha, d, theta : float or array_like
        Link length a_i (m), twist α_i (rad), offset d_i (m) and angle θ_i (rad); they
        broadcast to a common shape ``S``.

    Returns
    -------
    numpy.ndarray, shape ``S + (4, 4)``
        Homogeneous transform from frame i to frame i−1.

    Examples
    --------
    >>> dh_matrix(0.5, 0.0, 0.0, np.pi / 2).round(3)[:3, 3]
    array([0. , 0.5, 0. ])
    >>> dh_matrix(0.5, 0.0, 0.0, np.zeros(7)).shape
    (7, 4, 4)
    """
    a, alpha, d, theta = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (a, alpha, d, theta)))
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    A = np.zeros((*theta.shape, 4, 4))
    A[..., 0, 0], A[..., 0, 1], A[..., 0, 2], A[..., 0, 3] = ct, -st * ca, st * sa, a * ct
    A[..., 1, 0], A[..., 1, 1], A[..., 1, 2], A[..., 1, 3] = st, ct * ca, -ct * sa, a * st
    A[..., 2, 1], A[..., 2, 2], A[..., 2, 3] = sa, ca, d
    A[..., 3, 3] = 1.0
    return A
