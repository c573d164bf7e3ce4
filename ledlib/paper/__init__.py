"""What belongs to the paper alone: its arm (:mod:`~ledlib.paper.arm`), the arm's closed-form
inverse kinematics (:mod:`~ledlib.paper.ik`, which only an arm of that structure has), its
printed equations transcribed as sympy data (:mod:`~ledlib.paper.equations`) and the engine
that sets each beside ledlib's derivation (:mod:`~ledlib.paper.verdicts`).
"""
