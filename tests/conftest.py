"""Shared test set-up: hypothesis profiles and fixtures of hand-checkable robots.

``tests/`` is on ``sys.path`` through ``pythonpath = ["tests"]`` in ``pyproject.toml``
(the pytest ini option, no ``sys.path`` edits), so test modules import the helpers as
``from strategies import robots``.

Hypothesis profiles (choose with ``LEDLIB_HYPOTHESIS_PROFILE``):

* ``ci`` (default): 40 examples per property, derandomized so every run — and CI — checks
  the same examples; no example database is written into the shared tree;
* ``explore``: 1000 fresh random examples per property, for hunting bugs locally.
"""

import os
from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

from ledlib import Link, Manipulator, paper_arm

settings.register_profile("ci", max_examples=40, deadline=None, derandomize=True, database=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("explore", max_examples=1000, deadline=None, database=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("LEDLIB_HYPOTHESIS_PROFILE", "ci"))

G = 9.81  # m/s²


@pytest.fixture
def rng():
    """A seeded numpy generator, fresh for every test."""
    return np.random.default_rng(20240601)


@dataclass(frozen=True)
class Planar2:
    """The textbook two-link planar arm (Spong, Hutchinson & Vidyasagar, §7.4).

    Link i: length l_i, mass m_i, centre of mass lc_i from joint i along the link, moment of
    inertia I_i about the axis through the centre of mass parallel to the joint axes.
    The arm moves in the vertical x0-y0 plane: gravity is −g along y0.
    """

    l1: float = 0.7
    l2: float = 0.5
    lc1: float = 0.3
    lc2: float = 0.2
    m1: float = 3.0
    m2: float = 2.0
    I1: float = 0.08
    I2: float = 0.05

    def robot(self):
        # frame i at the distal end of link i: the centre of mass is at lc_i − l_i on x_i.
        # Inertia diag(I/2, I/2, I) is a thin plate in the x-y plane: the triangle
        # inequality holds with equality.
        return Manipulator([
            Link(a=self.l1, mass=self.m1, com=(self.lc1 - self.l1, 0, 0),
                 inertia=np.diag([self.I1 / 2, self.I1 / 2, self.I1])),
            Link(a=self.l2, mass=self.m2, com=(self.lc2 - self.l2, 0, 0),
                 inertia=np.diag([self.I2 / 2, self.I2 / 2, self.I2])),
        ], gravity=(0.0, -G, 0.0))

    def D(self, q):
        c2 = np.cos(q[1])
        d11 = self.m1 * self.lc1**2 + self.m2 * (self.l1**2 + self.lc2**2 + 2 * self.l1 * self.lc2 * c2)
        d12 = self.m2 * (self.lc2**2 + self.l1 * self.lc2 * c2) + self.I2
        d22 = self.m2 * self.lc2**2 + self.I2
        return np.array([[d11 + self.I1 + self.I2, d12], [d12, d22]])

    def h(self, q, qd):
        k = self.m2 * self.l1 * self.lc2 * np.sin(q[1])
        return np.array([-k * (2 * qd[0] * qd[1] + qd[1] ** 2), k * qd[0] ** 2])

    def christoffel(self, q):
        k = self.m2 * self.l1 * self.lc2 * np.sin(q[1])
        H = np.zeros((2, 2, 2))
        H[0, 0, 1] = H[0, 1, 0] = H[0, 1, 1] = -k
        H[1, 0, 0] = k
        return H

    def C(self, q):
        c1, c12 = np.cos(q[0]), np.cos(q[0] + q[1])
        return np.array([(self.m1 * self.lc1 + self.m2 * self.l1) * G * c1 + self.m2 * self.lc2 * G * c12,
                         self.m2 * self.lc2 * G * c12])


@pytest.fixture
def planar2():
    """:class:`Planar2` with its default numbers."""
    return Planar2()


@pytest.fixture
def paper():
    """The paper's arm with the default numbers of ``data/robots/paper_arm.toml``."""
    return paper_arm()
