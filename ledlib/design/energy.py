"""The energy objective over every drive set of the catalog: each design's lightest drives, proven least by convexity.

The energy per cycle ``E = Σ_t Σ_j max(0, w_t q̇_j(t) τ_j(t)) / η_j`` (:mod:`ledlib.design.evaluate`) depends
on a design's drives only through the masses they add to the links, and the torques are linear in the
masses: ``E`` is convex in them. Every drive set that passes the drive checks carries, joint by joint, at
least the lightest drives' masses ``m_0`` (from the distal joint in, no lighter pair passes a joint's load,
and a heavier one loads the joints proximal to it no less: the argument of :mod:`ledlib.design.levels`), and
at most the catalog's heaviest drive ``M``. With ``g`` a subgradient of ``E`` at ``m_0`` (:func:`work_gradient`),
``E(m) >= E(m_0) + g · (m − m_0) >= E(m_0) + Σ_j min(0, g_j) (M_j − m_0j)``: where no component is negative,
no drive set does less work than the lightest.

A single design's value for the search (:func:`energy_values`) is that bound (or the relaxation's of the design
over every drive set, :mod:`ledlib.design.bound`, where higher) wherever some drive set passes every check: its
lightest drives, or stiffer, heavier gears where those leave it too compliant (then the value is a lower bound
of its least energy; it is that least itself where the lightest drives pass and ``g >= 0``). The search over
those values proves their least, a lower bound of every design's energy; :func:`settle` gives what the design
found attains (the proven optimum where the two agree; else the gap says by how much it may miss).
"""

import dataclasses

import numpy as np

from .evaluate import efficiencies, evaluate_designs, thetas
from .levels import lightest_over_levels, lowest_levels


def work_gradient(problem, designs, evaluation):
    """A subgradient of the energy per cycle in each joint's carried drive mass at the evaluated drives,
    J/kg (C, n): the energy's change per kg on the link that carries the drive (0 where the drive is on
    the base: no drive mass is carried there; NaN where the design has no drives).

    Each sample counts where its power is positive (at a sample of zero power, 0: in the subdifferential).

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> p = design_problem(s, space_from_dict({}, s), objective="energy")
    >>> e = evaluate_designs(p, [[0] * 12])
    >>> work_gradient(p, [[0] * 12], e).round(2).tolist()   # drive 1 on the base, drive 2 on link 1's axis
    [[0.0, 0.0, 3.58, 14.75]]
    """
    designs = np.atleast_2d(np.asarray(designs, dtype=int))
    options, lengths, placements = problem.split(designs)
    base, n = problem.base(placements), problem.n
    seats = problem.structure.drives
    out = np.full((len(designs), n), np.nan)
    known = np.isfinite(evaluation.drive_kg).all(axis=1) & (evaluation.choice >= 0).all(axis=1)
    keys, groups = np.unique(lengths, axis=0, return_inverse=True)
    for g, key in enumerate(keys):
        rows = np.flatnonzero((groups.ravel() == g) & known)
        geometry = problem.geometry[tuple(int(k) for k in key)]
        if not len(rows) or not geometry.blocks:
            continue
        theta, _ = thetas(problem, geometry, options[rows], evaluation.drive_kg[rows], base[rows])
        eta = efficiencies(problem, base[rows])
        belt_J = np.array([0.0 if b is None else b.inertia_kgm2 for b in problem.space.belts]) * base[rows]
        gradient = np.zeros(theta.shape)
        for blocks in geometry.blocks:
            power = np.einsum("snk,ck->csn", blocks.work, theta) + belt_J[:, None, :] * blocks.inertia_work[None]
            gradient += np.einsum("csn,snk->ck", (power > 0) / eta[:, None, :], blocks.work)
        for j, seat in enumerate(seats):
            out[rows, j] = 0.0 if not seat.on_link else np.where(base[rows, j], 0.0,
                                                                 gradient[:, n + seat.on_link - 1])
    return out


def energy_values(problem, designs, relaxed):
    """The search's values of single designs (C, 3n), J, and whether each may be feasible (C,) (see the module
    text); ``relaxed`` (C,): the relaxation's bound of each, J.

    The value is at least ``relaxed`` and ``E(m_0) + Σ_j min(0, g_j) (M_j − m_0j)``, ``M_j`` the catalog's
    heaviest drive: by convexity no drive set does less work (``E(m_0)`` where ``g >= 0``).

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> p = design_problem(s, space_from_dict({}, s), objective="energy", max_deflection_m=0.002)
    >>> value, feasible = energy_values(p, [[0] * 12], [0.0])   # too compliant: its lightest drives' energy
    >>> round(float(value[0]), 3), bool(feasible[0]), bool(evaluate_designs(p, [[0] * 12]).feasible[0])
    (61.51, True, False)
    """
    designs = np.atleast_2d(np.asarray(designs, dtype=int))
    e = evaluate_designs(_without_stiffness_limits(problem), designs)  # feasible: every check but those two passes
    feasible = e.feasible.copy()
    compliant = np.flatnonzero(feasible & ((e.deflection_m > problem.max_deflection_m)
                                           | (e.frequency_rad_s < problem.frequency_rad_s)))
    if len(compliant):  # feasible where stiffer gears make it pass (exact over the levels: no other drives do)
        feasible[compliant] = lightest_over_levels(dataclasses.replace(problem, objective="mass"),
                                                   designs[compliant])[1]
    heaviest = np.nanmax(problem.pairs[0][0].mass_kg) + problem.housing_kg  # (n,) no pair is heavier
    shortfall = (np.minimum(0.0, work_gradient(problem, designs, e)) * (heaviest - e.drive_kg)).sum(axis=1)
    value = np.maximum(np.asarray(relaxed, dtype=float), e.objective + shortfall)
    return np.where(feasible, value, np.inf), feasible


def _without_stiffness_limits(problem):
    """``problem`` with no deflection limit and no frequency requirement."""
    return dataclasses.replace(problem, max_deflection_m=np.inf, frequency_rad_s=0.0)


def settle(problem, design):
    """The least energy a design that :func:`energy_values` calls feasible is found to attain, J, and its gear
    levels (n,) N·m/rad (empty: its lightest drives). Its lightest drives where they pass every check and their
    energy is proven least (:func:`work_gradient`); else, from its lightest drives that pass (over the gear
    levels, :mod:`ledlib.design.levels`), each pitch joint's level in turn set to the one of least energy that
    passes, until none changes: an upper value (the gap to the search's bound says by how much it may miss).

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> p = design_problem(s, space_from_dict({}, s), objective="energy", max_deflection_m=0.002)
    >>> energy, levels = settle(p, [0] * 12)   # the stiffer gear the arm needs does more work
    >>> round(energy, 3), levels
    (62.083, (0.0, 0.0, 13000.0, 0.0))
    """
    e = evaluate_designs(problem, [design])
    if e.feasible[0] and work_gradient(problem, [design], e)[0].min() >= 0:
        return float(e.objective[0]), ()
    if e.feasible[0]:  # the lightest drives pass, but a heavier one may do less work
        least, energy = np.zeros(problem.n), float(e.objective[0])
    else:  # too compliant: the lightest drives that pass, no level higher than they need
        mass = dataclasses.replace(problem, objective="mass")
        least = lowest_levels(mass, design, lightest_over_levels(mass, [design])[2][0])
        energy = float(evaluate_designs(problem, [design], [least]).objective[0])
    K = problem.stiffness_Nm_per_rad
    levels = np.r_[0.0, np.unique(K[np.isfinite(K)])]
    changed = True
    while changed:
        changed = False
        for j in range(1, problem.n):
            tries = np.tile(least, (len(levels), 1))
            tries[:, j] = levels
            e = evaluate_designs(problem, np.tile(design, (len(levels), 1)), tries)
            k = int(np.argmin(e.objective))  # the lowest level of the least energy (inf: fails)
            if e.objective[k] < energy:
                least, energy, changed = tries[k], float(e.objective[k]), True
    return energy, tuple(float(x) for x in least) if least.any() else ()
