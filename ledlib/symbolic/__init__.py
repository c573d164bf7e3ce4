"""The symbolic layer: closed-form D(q), h(q, q̇), C(q) in sympy, and fast numpy code from them.

The paper defines the coefficients by trace sums over the 4×4 matrices U_ij (eqs 3, 4, 11–15);
expanding and simplifying those is slow and reads like nothing a textbook prints, so
:mod:`~ledlib.symbolic.derivation` derives the same coefficients from the energies instead,
simplifying every small piece as it is made (:mod:`~ledlib.symbolic.simplify`) from exact
parameters (:mod:`~ledlib.symbolic.exact`); without simplification (for the numeric code of
a general arm) it names every piece as an intermediate of a straight-line program
(:mod:`~ledlib.symbolic.program`). :mod:`~ledlib.symbolic.codegen` compiles a closed
form to vectorised numpy code, and :mod:`~ledlib.symbolic.notation` writes it in the paper's
c_23 notation for reading. **C is the gravity vector** (paper notation), h the Coriolis and
centrifugal terms.

Indexing: ``cf.D[i-1, k-1]`` is D_ik and ``cf.christoffel(i, k, m)`` is h_ikm, with i, k, m the
**positions** 1..n of the moving joints in the model. For a full robot they are the joint
numbers; after ``robot.lock(2, ...)`` position p is joint ``robot.joint_numbers[p-1]``
(positions 1, 2, 3 are joints 1, 3, 4), while the symbols keep the joint numbers
(``cf.q == (q1, q3, q4)``).
"""

from .codegen import NumericClosedForm
from .derivation import ClosedForm, closed_form
from .exact import exact
from .notation import paper_notation

__all__ = ["ClosedForm", "NumericClosedForm", "closed_form", "exact", "paper_notation"]
