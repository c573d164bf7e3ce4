"""ledlib: Lagrange–Euler dynamics of open-chain manipulators, after "Computer simulation of
robot dynamics" — DH kinematics, pseudo-inertia J_i, the coefficients D, h, C, and a
Newton–Euler check.

>>> from ledlib import paper_arm
>>> paper_arm().n
4
"""

from .data import load_robot
from .errors import LedlibError
from .paper import paper_arm
from .robot import Link, Manipulator

__all__ = ["LedlibError", "Link", "Manipulator", "load_robot", "paper_arm"]
