"""Numeric dynamics kernels: DH transforms, the chain as arrays, Lagrange–Euler trace formulas,
Newton–Euler and forward dynamics, and the same robot in pinocchio.

Everything here works on plain numpy arrays (a :class:`~ledlib.dynamics.chain.NumericChain`
built from any object with the model's attributes) batched over samples, and never imports
:mod:`ledlib.model`: the model's methods are the checked entry points that call these kernels.
"""
