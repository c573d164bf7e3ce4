"""Energies of the arm with its drives, for checking the simulation (an unforced, frictionless
arm must keep its total energy).

Kinetic energy ``½ q̇ᵀ (D(q) + N² J_m) q̇`` (the rotors spin N times faster than their joints);
potential energy ``V = −Σ_i m_i G·p_ci`` with p_ci the centre of mass of link i in the base
frame, from the forward kinematics and the links' own ``com`` — computed independently of the
gravity vector C(q) that drives the simulation, so a check of ``T + V`` is a check of C too.
"""

import numpy as np

from ..validate import joint_arrays


def kinetic_energy(robot, q, qd, drives=None):
    """``½ q̇ᵀ (D(q) + N² J_m) q̇``, J, per sample.

    Parameters
    ----------
    robot : Manipulator
    q, qd : array_like, (n,) or (N, n)
        rad, rad/s.
    drives : Drives, optional
        Add the rotors' kinetic energy ``½ Σ N² J_m q̇²``.

    Returns
    -------
    float or numpy.ndarray, (N,)
        J.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.control import load_drives
    >>> round(float(kinetic_energy(paper_arm(), [0, 0, 0, 0], [1, 0, 0, 0], load_drives())), 3)  # ½ (D11 + N²J_m)
    1.323
    """
    (q, qd), single = joint_arrays((q, qd), ("q", "qd"), robot.n, where="kinetic_energy")
    D = robot.inertia_matrix(q)
    if drives is not None:
        drives.check_joints(robot.n, "kinetic_energy")
        D = D + drives.reflected_inertia_kg_m2[:, None] * np.eye(robot.n)
    energy = 0.5 * np.einsum("ni,nij,nj->n", qd, D, qd)
    return float(energy[0]) if single else energy


def potential_energy(robot, q):
    """``V = −Σ_i m_i G·p_ci``, J, per sample: every link's centre of mass against gravity G.

    Parameters
    ----------
    robot : Manipulator
    q : array_like, (n,) or (N, n)
        rad.

    Returns
    -------
    float or numpy.ndarray, (N,)
        J, zero for centres of mass at the height of the base origin.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> V = potential_energy(paper_arm(), [[0, 0, 0, 0], [0, np.pi / 2, 0, 0]])   # arm out, then straight up
    >>> round(float(V[1] - V[0]), 3)   # (5 kg × 0.2 m + 3 kg × 0.575 m + 1.5 kg × 0.825 m) × 9.81 m/s²
    38.872
    """
    (q,), single = joint_arrays((q,), ("q",), robot.n, where="potential_energy")
    frames = robot.fkine(q)                                     # (N, L + 1, 4, 4)
    masses = np.array([link.mass for link in robot.links], dtype=float)
    com = np.array([[*link.com, 1.0] for link in robot.links], dtype=float)   # homogeneous, in frame i
    centres = np.einsum("nlab,lb->nla", frames[:, 1:], com)[..., :3]            # (N, L, 3), base frame
    energy = -np.einsum("l,nla,a->n", masses, centres, np.asarray(robot.gravity, dtype=float))
    return float(energy[0]) if single else energy
