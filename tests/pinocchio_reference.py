"""An independent model of a ledlib Manipulator in pinocchio, the reference library.

Test-only: pinocchio (PyPI package ``pin``) builds its own kinematic tree from the DH rows
and computes the dynamics by its own algorithms (RNEA, CRBA).
"""

import numpy as np
import pinocchio as pin


def _se3(R=None, p=None):
    return pin.SE3(np.eye(3) if R is None else R, np.zeros(3) if p is None else np.asarray(p, float))


def _rot_z(t):
    return _se3(pin.utils.rotate("z", t))


def _rot_x(t):
    return _se3(pin.utils.rotate("x", t))


def _trans(x=0.0, z=0.0):
    return _se3(p=(x, 0.0, z))


def pinocchio_model(robot):
    """A ``pinocchio.Model`` equivalent to ``robot`` (numeric parameters)."""
    model = pin.Model()
    model.gravity.linear = np.asarray(robot.gravity, dtype=float)
    parent, pending = 0, pin.SE3.Identity()  # last joint, and its frame -> current frame
    for i, link in enumerate(robot.links, start=1):
        body = pin.Inertia(float(link.mass), np.asarray(link.com, float), np.asarray(link.inertia, float))
        tail = _trans(x=link.a) * _rot_x(link.alpha)
        if link.joint == "revolute":
            placement = pending * _rot_z(link.theta)
            parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i}")
            pending = _trans(z=link.d) * tail
        elif link.joint == "prismatic":
            placement = pending * _rot_z(link.theta) * _trans(z=link.d)
            parent = model.addJoint(parent, pin.JointModelPZ(), placement, f"joint{i}")
            pending = tail
        else:
            pending = pending * _rot_z(link.theta) * _trans(z=link.d) * tail
        model.appendBodyToJoint(parent, pending.act(body), pin.SE3.Identity())
    return model


def pinocchio_inverse_dynamics(model, q, qd, qdd):
    """RNEA, one sample at a time: (N, n) arrays -> (N, n) joint forces."""
    data = model.createData()
    return np.array([pin.rnea(model, data, a, b, c).copy() for a, b, c in zip(q, qd, qdd)])


def pinocchio_inertia_matrix(model, q):
    """CRBA mass matrix (N, n, n), symmetrised (pinocchio fills the upper triangle)."""
    data = model.createData()
    out = []
    for x in q:
        M = pin.crba(model, data, x).copy()
        out.append(np.triu(M) + np.triu(M, 1).T)
    return np.array(out)
