"""The symbolic layer — closed-form dynamic coefficients D(q), h(q, q̇), C(q) in sympy, and fast numpy code from them.

The paper (eqs 3, 4, 11–15) defines the coefficients by trace sums over the 4×4 matrices
U_ij. Expanding those sums and then simplifying them is slow (about a minute for D of the
four-joint paper arm) and the result reads like nothing a textbook prints. This module
derives the same coefficients from the energies instead, keeping every piece small:

1. **Body-frame velocity Jacobians.** Walking out along the chain, the angular velocity ω and
   the velocity v of frame j's origin produced by a unit rate of joint k are carried into
   frame j by the single link transform A_j = [R t; 0 1]:
   ``ω ← Rᵀω``, ``v ← Rᵀ(v + ω × t)``, and the new joint adds ``ω = Rᵀz``, ``v = Rᵀ(z × t)``
   (revolute) or ``v = Rᵀz`` (prismatic). In its own frame a link's Jacobian does not depend on
   the joints before it that merely turn the whole chain, and each entry is a short sum of
   ``cos``/``sin`` of angle sums: every step is expanded and its products merged back into
   angle sums (``c_2 c_3 − s_2 s_3 → c_23``, sympy's ``fu.TR10i``) before the next one.
2. **Kinetic energy, link by link.** With v_c = v + ω × r̄ the velocity of the centre of mass,
   ``D = Σ_links m v_cᵀ v_c + ωᵀ I_c ω`` (I_c about the centre of mass, link axes). Each
   link's share of each D_ik is simplified on its own, keeping the shorter of the product
   form (D_11 stays a sum of squared horizontal reaches) and the expanded, angle-summed form.
   A fixed link (``joint="fixed"``, e.g. a locked joint) is a body carried by the link before
   it: its Jacobian is that link's, transported by the constant A; that is the same as
   lumping ``J ← J + A J_fixed Aᵀ`` into the previous link's pseudo-inertia.
3. **h from D.** The paper's ``h_ikm = Σ_j Tr(U_jkm J_j U_jiᵀ)`` equals the Christoffel symbol
   of the first kind, ``h_ikm = ½(∂D_ik/∂q_m + ∂D_im/∂q_k − ∂D_km/∂q_i)``, formed per link from
   the compact D and simplified per term; ``h_i = Σ_k Σ_m h_ikm q̇_k q̇_m``.
4. **C from the potential energy.** ``V = −Σ_links m G·p_c`` with the height of each centre of
   mass carried along the chain like the velocities; ``C_i = ∂V/∂q_i``, the paper's
   ``C_i = −Σ_j m_j G U_ji r̄_j``. **C is the gravity vector** (paper notation), not the Coriolis
   matrix of many other libraries; Coriolis and centrifugal terms are h.

:meth:`ClosedForm.numeric` turns the result into vectorised numpy code (common subexpressions
eliminated once, then evaluated on blocks of samples that stay in cache).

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
