"""A design's drives over its joints' gear stiffness levels: the lightest drives that keep the arm stiff enough.

The sizing's selection takes each joint's lightest pair passing the drive checks. A stiffer, heavier
gear can make an arm pass its deflection or frequency check where the lightest drives fail it, and so
a design lighter than any the lightest drives allow. A joint's **level** is the least stiffness its
gear must have (``min_gear_stiffness_Nm_per_rad`` of a ``[[sizing.drives]]`` seat): the selection
then takes the lightest pair among the gears at least that stiff. Any catalog pairs that pass every
check are matched by the levels at their gears' stiffnesses at no more mass: from the distal joint
in, the selection at those levels takes pairs at least as stiff and no heavier (the drive checks are
monotone in the load, the load in the distal masses), so the arm deflects no more and its natural
frequency is no lower. The lightest design over the levels is the lightest over the catalog.

Only designs whose lightest drives pass every check but the deflection or the frequency need more
than level 0: a design that passes is lightest with its lightest drives, and heavier drives fail what
the lightest fail of the other checks. For those, per joint, the levels between two stiffnesses of
the pairs that may drive it (:func:`ledlib.design.bound.may_drive`) give the same choice: those few
are tried, every combination in one evaluation; joint 1, off the pitch chain, keeps level 0.
"""

import numpy as np

from .compliances import combinations, unit_responses
from .evaluate import STRUCTURAL, evaluate_designs, pitch_chain, thetas


def lightest_over_levels(problem, designs, cutoff=np.inf):
    """``(objective, feasible, least)`` of designs (C, 3n): exact over the levels where
    ``problem.stiffer_gears`` (else at the lightest drives), with each design's levels (C, n), N·m/rad.
    A design whose levels cannot get below ``cutoff`` (a search's incumbent) is called infeasible.

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> p = design_problem(s, space_from_dict({}, s), max_deflection_m=0.002)   # the paper's arm sags 2.27 mm
    >>> objective, feasible, least = lightest_over_levels(p, [[0] * 12])
    >>> round(float(objective[0]), 3), bool(feasible[0]), bool(least[0, 1:].any())   # stiffer gears
    (12.591, True, True)
    """
    designs = np.atleast_2d(np.asarray(designs, dtype=int))
    e = evaluate_designs(problem, designs)
    objective, feasible, least = e.objective.copy(), e.feasible.copy(), np.zeros(e.choice.shape)
    stiffen = np.flatnonzero(too_compliant(e)) if problem.stiffer_gears else []
    if len(stiffen):
        objective[stiffen], least[stiffen] = _best_levels(problem, designs[stiffen], cutoff)
        feasible[stiffen] = np.isfinite(objective[stiffen])
    return objective, feasible, least


def _least_mass(problem, designs, e, rows, j, options):
    """For evaluated ``rows`` (R,) of designs (R, 3n): the least moving mass of every row they lead to, kg, and
    the levels (R, n) of the combination that has it (inf and zeros: none keeps the deflection within its limit).

    Joints 2..j (indices 1..j − 1) free, each one of its ``options`` (per row, per joint: the pairs that may
    drive it, lightest first, each stiffer than the lighter ones: ``(gear K, mass kg, compliance)``), every
    combination tried (:mod:`.compliances`): its mass at least the row's with each carried drive raised to its
    pair's, its deflection at least ``δ_0 + Σ a_i c_i`` at the row's masses (its joints' lightest drives)."""
    options_, lengths, placements = problem.split(designs)
    base = problem.base(placements)
    d0, a = np.zeros(len(rows)), np.zeros((len(rows), j - 1))
    keys, groups = np.unique(lengths, axis=0, return_inverse=True)
    for g, key in enumerate(keys):
        at = np.flatnonzero(groups.ravel() == g)
        geometry = problem.geometry[tuple(int(k) for k in key)]
        theta, tubes = thetas(problem, geometry, options_[at], e.drive_kg[rows[at]], base[at])
        chain = pitch_chain(problem, geometry, options_[at], theta, tubes)
        d0[at], a[at] = unit_responses(*chain, 1 / e.stiffness_Nm_per_rad[rows[at], 1:], range(j - 1))
    carried = np.array([seat.on_link > 0 for seat in problem.structure.drives])[None, :] & ~base
    gears, masses, compliances = [], [], []
    for i in range(1, j):  # each row's options, padded to one width with infinite masses
        width = max([1] + [len(o[i][0]) for o in options])
        K, m, c = (np.array([np.pad(o[i][k], (0, width - len(o[i][k])), constant_values=fill) for o in options])
                   .reshape(len(options), width)
                   for k, fill in ((0, 0.0), (1, np.inf), (2, 0.0)))
        gears.append(K)
        masses.append(np.where(carried[:, i, None], np.maximum(0.0, m - e.drive_kg[rows, i, None]),
                               np.where(np.isfinite(m), 0.0, np.inf)))
        compliances.append(c)
    mass, deflection = combinations(d0, a, masses, compliances)
    mass = np.where(deflection <= problem.max_deflection_m, mass, np.inf)
    k = np.argmin(mass, axis=1)
    least, levels = e.moving_mass_kg[rows] + mass[np.arange(len(rows)), k], np.zeros((len(rows), problem.n))
    picks = np.unravel_index(k, [K.shape[1] for K in gears]) if gears else ()
    for i, (K, pick) in enumerate(zip(gears, picks, strict=True)):
        levels[:, i + 1] = np.where(np.isfinite(least), K[np.arange(len(rows)), pick], 0.0)
    return least, levels


def _options(problem, designs, allowed):
    """Per design and joint the pairs that may drive it, lightest first, each stiffer than the lighter ones:
    ``(gear K N·m/rad, mass + housing kg, compliance rad/N·m (belt in series))``."""
    placements = problem.split(designs)[2]
    out = []
    for c in range(len(designs)):
        per_joint = []
        for j in range(problem.n):
            pairs = problem.pairs[j][placements[c, j]]
            K = pairs.drive["stiffness_Nm_per_rad"]
            take = np.flatnonzero(allowed[c, j] & np.isfinite(K) & np.isfinite(pairs.mass_kg))
            take = take[np.lexsort((-K[take], pairs.mass_kg[take]))]
            take = take[K[take] > np.maximum.accumulate(np.r_[-np.inf, K[take]])[:-1]]
            per_joint.append((problem.stiffness_Nm_per_rad[take], pairs.mass_kg[take] + problem.housing_kg[j],
                              1 / K[take]))
        out.append(per_joint)
    return out


def lowest_levels(problem, design, least):
    """``least`` (n,) of one feasible design (3n) with each level lowered to the lowest (0, or a catalog gear's
    stiffness) that keeps it feasible and no heavier: a stiffer gear than it needs is no requirement of it.

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> p = design_problem(s, space_from_dict({}, s), max_deflection_m=0.002)
    >>> lowest_levels(p, [0] * 12, [0.0, 29000.0, 16000.0, 7100.0]).tolist()   # joints 2 and 4 need no level
    [0.0, 0.0, 13000.0, 0.0]
    """
    least = np.array(least, dtype=float)
    objective = evaluate_designs(problem, [design], [least]).objective[0]
    K = problem.stiffness_Nm_per_rad
    for j in range(1, problem.n):
        lower = np.r_[0.0, np.unique(K[np.isfinite(K) & (K < least[j])]), least[j]]
        tries = np.tile(least, (len(lower), 1))
        tries[:, j] = lower
        e = evaluate_designs(problem, np.tile(design, (len(tries), 1)), tries)
        least[j] = tries[np.argmax(e.feasible & (e.objective <= objective)), j]
    return least


def too_compliant(evaluation):
    """Designs (C,) whose drives all pass and whose every structural check passes but deflection or frequency,
    one of those failing."""
    e = evaluation
    ok = (e.choice >= 0).all(axis=1) & e.converged & ~e.feasible
    for key in STRUCTURAL:
        if key not in ("deflection", "frequency"):
            fails = np.atleast_1d(e.margins[key] < 0)
            ok &= ~(fails.any(axis=1) if fails.ndim == 2 else fails)
    return ok


def _best_levels(problem, designs, cutoff=np.inf):
    """The least moving mass over the levels of designs (C, 3n), and their levels (C, n) (inf and zeros: none
    passes); of equal masses the lowest levels (a stiffer gear than a design needs is no requirement of it).

    From the distal joint in, all designs in one evaluation per joint: a joint's pair depends on its
    level and the pairs distal to it (their masses load it), so of its levels that give the same pairs
    so far one (the lowest) is kept. A row evaluated with the joints proximal to it at level 0 has the
    least mass of every row it leads to (their drives are the lightest): one that passes ends its branch,
    one failing a check other than deflection or frequency fails in every row it leads to, and one whose
    rows cannot be lighter than its design's best so far (:func:`_least_mass`: the lightest pairs of its
    free joints that keep the deflection within the limit) is dropped — as is one that cannot get below
    ``cutoff``. The first best: each design with the pairs of that bound at every pitch joint.
    """
    from .bound import may_drive

    allowed, K = may_drive(problem, designs), problem.stiffness_Nm_per_rad
    C, n = len(designs), problem.n
    options = _options(problem, designs, allowed)
    lightest = evaluate_designs(problem, designs)
    least, guess = _least_mass(problem, designs, lightest, np.arange(C), n, options)
    e = evaluate_designs(problem, designs, guess)  # a first incumbent: the bound's pairs at every pitch joint
    best, best_least = np.where(e.feasible, e.objective, np.inf), np.where(e.feasible[:, None], guess, 0.0)
    owner = np.flatnonzero(least < np.minimum(best, cutoff))
    kept = np.zeros((len(owner), n))
    for j in range(n - 1, 0, -1):
        if not len(owner):
            break
        levels = [np.unique(np.r_[0.0, K[allowed[c, j] & np.isfinite(K)]]) for c in owner]
        owner = np.repeat(owner, [len(v) for v in levels])
        kept = np.repeat(kept, [len(v) for v in levels], axis=0)
        kept[:, j] = np.concatenate(levels)
        e = evaluate_designs(problem, designs[owner], kept)
        _, first = np.unique(np.column_stack([owner, e.choice[:, j:]]), axis=0, return_index=True)  # lowest level
        ranked = first[np.lexsort((kept[first].sum(axis=1), e.objective[first]))]
        top = ranked[np.unique(owner[ranked], return_index=True)[1]]  # each design's best of this joint's rows
        top = top[e.objective[top] < best[owner[top]]]
        best[owner[top]], best_least[owner[top]] = e.objective[top], kept[top]
        bar = np.minimum(best, cutoff)  # what a branch must get below
        go = first[too_compliant(e)[first] & (e.moving_mass_kg[first] < bar[owner[first]])]
        go = go[_least_mass(problem, designs[owner[go]], e, go, j, [options[o] for o in owner[go]])[0]
                < bar[owner[go]]]
        owner, kept = owner[go], kept[go]
    beaten = best >= cutoff  # pruned there in part: what it holds may not be the design's best
    return np.where(beaten, np.inf, best), np.where(beaten[:, None], 0.0, best_least)
