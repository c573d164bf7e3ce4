"""ledlib: Lagrange–Euler dynamics of open-chain manipulators, after "Computer simulation of
robot dynamics" — DH kinematics, pseudo-inertia J_i, the coefficients D, h, C, and a
Newton–Euler check.

The package is cut in layers; each imports only from the layers before it (a test checks):

==============  ================================================================================
``errors``,     the one exception family; the one input validator (numbers and arrays; a data
``validate``,   file's fields); reading data files; writing outputs safely; how a figure is
``fields``,     printed (three digits once large)
``files``,
``streams``,
``outputs``,
``amounts``
``dynamics/``   DH transforms, the numeric chain, Lagrange–Euler trace formulas, Newton–Euler,
                the pinocchio bridge: kernels on plain arrays, which never import the model
``model/``      ``Link``, ``Manipulator`` (immutable; their methods call the kernels), pseudo-
                inertia and link shapes, robot files
``symbolic/``   sympy closed forms of D, h, C; simplification; code generation; notation
``paper/``      the paper's arm, its closed-form IK, its printed equations and their verdicts
``workcell/``   time laws, paths, the workcell file, obstacles and clearance
``cases/``      the paper's two cases: building, metrics, report and CSV
``control/``,   the arm under control (plant with drives, controllers, simulation); actuator
``sizing/``     sizing (catalog, duty-cycle requirements, checks, selection, studies, report)
``design/``     the lightest arm for a task: design space, structural checks, bounded search
``viz/``        figures by kind (Axes in, artists out)
``ui/``         ipywidgets panels over plain functions
``course/``     exercises: answers checked against ledlib's own, hints, student copies, grading
``bench``,      the benchmark and the command line (``python -m ledlib``)
``cli``
==============  ================================================================================

>>> from ledlib import paper_arm
>>> paper_arm().n
4
"""

from .errors import LedlibError
from .model.link import Link
from .model.manipulator import Manipulator
from .model.robot_file import load_robot
from .paper.arm import paper_arm

__all__ = ["LedlibError", "Link", "Manipulator", "load_robot", "paper_arm"]
