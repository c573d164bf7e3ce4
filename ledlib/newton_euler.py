"""Recursive Newton–Euler inverse dynamics: the O(n) check on (and fast path beside) L-E.

Independent of the U-matrix machinery: it propagates angular velocity, angular acceleration
and linear acceleration outwards from the base, then forces and moments inwards, all in base
coordinates, with moments taken about the base origin. Gravity enters as an upward
acceleration of the base. Every operation acts on all samples at once.
"""

import numpy as np

from .lagrange_euler import inertia_matrix


def _cross(a, b):
    """Row-wise cross product of (N, 3) arrays (faster than numpy.cross for small rows)."""
    return np.stack([
        a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
        a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
        a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0],
    ], axis=1)


def inverse_dynamics(chain, q, qd, qdd):
    """Joint forces T (N, n), N·m / N, for joint values, rates and accelerations (N, n).

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> chain = paper_arm(masses=(0, 1, 0, 0), lengths=(0.5, 1.0, 1.0, 1.0)).chain()
    >>> tau = inverse_dynamics(chain, np.zeros((1, 4)), np.zeros((1, 4)), np.zeros((1, 4)))
    >>> round(float(tau[0, 1]), 4)  # 1 kg rod of 1 m held horizontal: m g l / 2
    4.905
    """
    N, n = q.shape
    frames = chain.frames(q)
    T = frames[:, chain.moving + 1]  # frame of moving link p
    M = frames[:, chain.moving]      # frame in which joint p acts
    axis, pivot = M[:, :, :3, 2], M[:, :, :3, 3]
    origin, R = T[:, :, :3, 3], T[:, :, :3, :3]
    com = origin + np.einsum("npab,pb->npa", R, chain.com)
    inertia = R @ chain.inertia[None] @ np.swapaxes(R, -1, -2)

    w = np.zeros((N, 3))
    wd = np.zeros((N, 3))
    acc, ref = np.tile(-chain.gravity, (N, 1)), np.zeros((N, 3))  # acceleration of point `ref`
    force, moment = np.empty((N, n, 3)), np.empty((N, n, 3))
    for p in range(n):
        z, o = axis[:, p], pivot[:, p]
        acc_o = acc + _cross(wd, o - ref) + _cross(w, _cross(w, o - ref))  # point o on link p-1
        if chain.revolute[p]:
            w_new = w + z * qd[:, p:p + 1]
            wd = wd + z * qdd[:, p:p + 1] + _cross(w, z * qd[:, p:p + 1])
            w = w_new
        else:
            acc_o = acc_o + 2 * _cross(w, z * qd[:, p:p + 1]) + z * qdd[:, p:p + 1]
        acc, ref = acc_o, o
        r = com[:, p] - o
        acc_com = acc + _cross(wd, r) + _cross(w, _cross(w, r))
        force[:, p] = chain.mass[p] * acc_com
        Iw = np.einsum("nab,nb->na", inertia[:, p], w)
        moment[:, p] = (np.einsum("nab,nb->na", inertia[:, p], wd) + _cross(w, Iw)
                        + _cross(com[:, p], force[:, p]))  # about the base origin

    tau = np.empty((N, n))
    f, m = np.zeros((N, 3)), np.zeros((N, 3))
    for p in range(n - 1, -1, -1):
        f, m = f + force[:, p], m + moment[:, p]
        z = axis[:, p]
        if chain.revolute[p]:
            tau[:, p] = np.einsum("na,na->n", z, m - _cross(pivot[:, p], f))
        else:
            tau[:, p] = np.einsum("na,na->n", z, f)
    return tau


def forward_dynamics(chain, q, qd, tau):
    """Joint accelerations q̈ = D⁻¹ (T − h − C), (N, n).

    The bias ``h + C`` comes from Newton–Euler at q̈ = 0, D from the trace formula.
    """
    bias = inverse_dynamics(chain, q, qd, np.zeros_like(q))
    D = inertia_matrix(chain, q)
    return np.linalg.solve(D, (tau - bias)[..., None])[..., 0]
