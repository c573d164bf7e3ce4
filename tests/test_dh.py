"""ledlib.dynamics.dh: standard DH transforms, forward kinematics and rigid inverses.

Expected values are explicit products ``Rot_z(θ) · Trans_z(d) · Trans_x(a) · Rot_x(α)``
built here from elementary matrices, and hand geometry.
"""

import numpy as np

from ledlib.dynamics.dh import Q_PRISMATIC, Q_REVOLUTE, dh_matrix


def rot_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def rot_x(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def trans(x=0.0, y=0.0, z=0.0):
    T = np.eye(4)
    T[:3, 3] = x, y, z
    return T


def explicit_dh(a, alpha, d, theta):
    return rot_z(theta) @ trans(z=d) @ trans(x=a) @ rot_x(alpha)


def test_dh_matrix_equals_the_elementary_product(rng):
    for a, alpha, d, theta in rng.uniform(-3, 3, (50, 4)):
        np.testing.assert_allclose(dh_matrix(a, alpha, d, theta), explicit_dh(a, alpha, d, theta),
                                   rtol=0, atol=1e-15)


def test_dh_matrix_hand_values():
    # a = 0.5 along x rotated by θ = 90° about z ends up on y
    np.testing.assert_allclose(dh_matrix(0.5, 0.0, 0.0, np.pi / 2)[:3, 3], [0, 0.5, 0], atol=1e-15)
    # α = 90°: Rot_x(90°) maps z to −y and y to z, so z_i = −y_{i−1} and y_i = z_{i−1}
    A = dh_matrix(0.0, np.pi / 2, 0.3, 0.0)
    np.testing.assert_allclose(A[:3, 2], [0, -1, 0], atol=1e-15)
    np.testing.assert_allclose(A[:3, 1], [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(A[:3, 3], [0, 0, 0.3], atol=1e-15)
    np.testing.assert_array_equal(dh_matrix(0, 0, 0, 0), np.eye(4))


def test_dh_matrix_broadcasts(rng):
    theta = rng.uniform(-3, 3, (5, 3))
    d = rng.uniform(-1, 1, 3)
    A = dh_matrix(0.2, 0.4, d, theta)
    assert A.shape == (5, 3, 4, 4)
    for i in range(5):
        for k in range(3):
            np.testing.assert_allclose(A[i, k], explicit_dh(0.2, 0.4, d[k], theta[i, k]), atol=1e-15)
    assert dh_matrix(0.5, 0.0, 0.0, np.zeros(7)).shape == (7, 4, 4)


def test_dh_matrix_is_a_rigid_transform(rng):
    A = dh_matrix(*rng.uniform(-3, 3, (4, 20)))
    R = A[:, :3, :3]
    np.testing.assert_allclose(R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape), atol=1e-14)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, rtol=1e-14)
    np.testing.assert_array_equal(A[:, 3], np.broadcast_to([0, 0, 0, 1], (20, 4)))


def test_q_matrices_are_the_joint_derivatives(rng):
    # ∂A/∂θ = Q_revolute A and ∂A/∂d = Q_prismatic A (central differences, step 1e-6:
    # truncation ~ 1e-13, rounding ~ 1e-10)
    step = 1e-6
    for a, alpha, d, theta in rng.uniform(-2, 2, (10, 4)):
        A = dh_matrix(a, alpha, d, theta)
        dtheta = (dh_matrix(a, alpha, d, theta + step) - dh_matrix(a, alpha, d, theta - step)) / (2 * step)
        dd = (dh_matrix(a, alpha, d + step, theta) - dh_matrix(a, alpha, d - step, theta)) / (2 * step)
        np.testing.assert_allclose(Q_REVOLUTE @ A, dtheta, atol=1e-8)
        np.testing.assert_allclose(Q_PRISMATIC @ A, dd, atol=1e-8)
