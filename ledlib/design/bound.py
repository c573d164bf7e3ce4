"""A rigorous lower bound of the objective over a box of designs, exact on a single design.

A box gives each variable a range of indices: per link a range of options (sorted by mass per
metre), of lengths and of placements. The bound takes each length combination inside the box
(the duty cycles change with it) and the least of their bounds; within one, for every design of
the box:

* each body mass θ_k lies in ``[lo_k, hi_k]``: a tube between the box's lightest and heaviest
  option, a carried drive between the lightest and heaviest catalog pair (+ housing) — or the
  belt's mass where the box also holds the base placement;
* so each joint torque ``τ(t) = Σ θ_k Y_k(t)`` lies in an interval (interval arithmetic over
  columns of either sign), and ``|τ(t)|`` is at least the interval's distance from 0; D_jj is at
  least its value at the least masses. The transmitted torque and the motor torque are increasing
  in τ at every sample, so the gear's peak and cube-mean torque and the motor's peak and RMS are at
  least those of the least torque;
* the energy is at least the sum of each sample's least positive work over the box (exact in θ,
  :mod:`ledlib.design.blocks`), divided by the belt's efficiency only where the box holds the base
  placement alone;
* the checks that grow with the load (:func:`ledlib.sizing.selection` runs them before the time
  series: gear torques, life, inertia ratio, natural frequency) and the motor's peak, RMS and
  current-limit torques then rule out pairs: the lightest pair left bounds the drive's mass from
  below. That raises the least masses; the bound iterates from below (``ROUNDS`` times). The
  lightest pair sure to pass bounds it from above — among the stiffest gears where stiffer gears
  are tried (``problem.stiffer_gears``): at no level is a heavier one taken; not at all for the
  energy over every drive set (``problem.every_drive_set``), where any pair that passes may be taken.

A box is infeasible for sure when a joint has no pair left, or even its most favourable corner
fails a structural check: stress with the least moments and the strongest section factors,
the wall with no option passing, deflection and natural frequency with the least masses, the
stiffest sections and the stiffest pairs left. A single design's box that is not ruled out is
evaluated exactly, over its gear levels (:func:`ledlib.design.levels.lightest_over_levels`), or
for the energy over every drive set by :func:`ledlib.design.energy.energy_values`.
"""

import numpy as np

from ..sizing.seats import stiff_enough
from ..sizing.selection import _cheap_feasible
from .compliances import combinations, covered, unit_responses
from .evaluate import G_M_S2
from .interval_drives import joint_load, motor_passes, scaled
from .problem import range_query
from .structural import lowest_natural_frequency_rad_s, lumped_compliance, tool_deflection_m

ROUNDS = 3
#: The lightest candidates per joint whose motor torques are bounded (the rest bound the mass by the next one).
MOTOR_CANDIDATES = 4


def box_bound(problem, lo, hi, cutoff=np.inf):
    """``(lower (B,), infeasible (B,))`` for boxes lo..hi (B, 3n) of ``problem``: the bound of
    :func:`ledlib.design.search.branch_and_bound`, exact on a single design (for the energy over every drive
    set, where its lightest drives' energy is proven least: :func:`ledlib.design.energy.energy_values`) — or,
    where ``cutoff`` is given, infeasible for a single design that cannot get below it.

    Examples
    --------
    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> p = design_problem(s, space_from_dict({}, s), max_deflection_m=0.003)
    >>> low, infeasible = box_bound(p, np.zeros((1, 12), int), np.zeros((1, 12), int))
    >>> round(float(low[0]), 3), bool(infeasible[0])
    (12.431, False)
    """
    lo, hi = np.atleast_2d(np.asarray(lo, dtype=int)), np.atleast_2d(np.asarray(hi, dtype=int))
    low, infeasible = relaxed_bound(problem, lo, hi)
    single = np.flatnonzero(np.all(lo == hi, axis=1) & ~infeasible)
    if len(single) and problem.every_drive_set:
        from .energy import energy_values

        low[single], feasible = energy_values(problem, lo[single], low[single])
        infeasible[single] = ~feasible
    elif len(single):
        from .levels import lightest_over_levels

        low[single], feasible, _ = lightest_over_levels(problem, lo[single], cutoff)
        infeasible[single] = ~feasible
    return low, infeasible


def relaxed_bound(problem, lo, hi):
    """The relaxation alone (see the module text): a lower bound and infeasible-for-sure, (B,) each."""
    best, _, infeasible = relaxed_bounds(problem, lo, hi)
    return best, infeasible


def relaxed_bounds(problem, lo, hi, front=None, floor=None, ceiling=None):
    """The relaxation's lower bound of the objective, of the tool's static deflection, m (what the
    deflection check of the most favourable corner computes), and infeasible-for-sure, (B,) each.

    ``front`` given — ``(masses kg, deflections m)``, masses rising, of feasible designs — a box is also
    called infeasible where each combination of its drives (:func:`_coupled_drives`) is no better than a
    point of it in both, and its bounds are the least over the other combinations. ``floor`` and ``ceiling``
    (B, n): each joint's least and greatest gear stiffness in the box, N·m/rad (default 0 and inf: any gear).
    """
    n = problem.n
    best, deflection = np.full(len(lo), np.inf), np.full(len(lo), np.inf)
    for key, geometry in problem.geometry.items():
        inside = np.all((lo[:, n:2 * n] <= key) & (np.array(key) <= hi[:, n:2 * n]), axis=1)
        if inside.any() and geometry.blocks and geometry.reach_m >= 0:
            rows = np.flatnonzero(inside)
            value, least, _ = _scenario(problem, geometry, lo[rows], hi[rows], front,
                                        *(None if x is None else x[rows] for x in (floor, ceiling)))
            best[rows], deflection[rows] = np.minimum(best[rows], value), np.minimum(deflection[rows], least)
    return best, deflection, ~np.isfinite(best)


def may_drive(problem, designs):
    """Which pairs may drive each joint of single designs (C, 3n), by the relaxation: (C, n, P).

    Every pair the exact selection takes (at the lightest drives, or at any gear stiffness level where
    ``problem.stiffer_gears``) is among them.

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> p = design_problem(s, space_from_dict({}, s))
    >>> from ledlib.design.evaluate import evaluate_designs
    >>> allowed, chosen = may_drive(p, [[0] * 12])[0], evaluate_designs(p, [[0] * 12]).choice[0]
    >>> bool(allowed[np.arange(4), chosen].all()), allowed.sum(axis=1).tolist()   # of 81 pairs
    (True, [52, 58, 65, 71])
    """
    designs, n = np.atleast_2d(np.asarray(designs, dtype=int)), problem.n
    out = np.zeros((len(designs), n, len(problem.stiffness_Nm_per_rad)), bool)
    keys, groups = np.unique(designs[:, n:2 * n], axis=0, return_inverse=True)
    for g, key in enumerate(keys):
        rows = np.flatnonzero(groups.ravel() == g)
        geometry = problem.geometry[tuple(int(k) for k in key)]
        if geometry.blocks:
            out[rows] = _scenario(problem, geometry, designs[rows], designs[rows])[2]
    return out


def _interval(ranges, theta_lo, theta_hi):
    """Least and greatest ``Σ θ_k W_k`` over θ in the box (θ >= 0) and over a block, whose columns lie in
    ``ranges = (min, max)`` (..., K): against θ (R, K) -> two (R, ...) arrays."""
    low_w, high_w = (r.reshape(-1, r.shape[-1]) for r in ranges)
    low = theta_lo @ np.maximum(low_w, 0.0).T + theta_hi @ np.minimum(low_w, 0.0).T
    high = theta_hi @ np.maximum(high_w, 0.0).T + theta_lo @ np.minimum(high_w, 0.0).T
    shape = (len(theta_lo), *ranges[0].shape[:-1])
    return low.reshape(shape), high.reshape(shape)


def _least(low, high):
    """The signed value of least magnitude in [low, high] (0 where it holds 0)."""
    return np.where(low > 0, low, np.where(high < 0, high, 0.0))


def _placements(problem, lo, hi):
    """(can be at the joint, can be on the base) per box and joint, each (R, n)."""
    joint, base = np.zeros(lo.shape, bool), np.zeros(lo.shape, bool)
    for j, names in enumerate(problem.space.placements):
        for k, name in enumerate(names):
            inside = (lo[:, j] <= k) & (k <= hi[:, j])
            (base if name == "base" else joint)[:, j] |= inside
    return joint, base


def _scenario(problem, geometry, lo, hi, front=None, floor=None, ceiling=None):
    """The bound of boxes (R,) restricted to one length combination (inf: infeasible for sure, or, with
    ``front``, no better than it; ``floor``, ``ceiling`` each joint's gear stiffness range: :func:`relaxed_bounds`)."""
    n, s = problem.n, geometry.structure
    ol, oh, pl, ph = lo[:, :n], hi[:, :n], lo[:, 2 * n:3 * n], hi[:, 2 * n:3 * n]
    R = len(lo)
    floor = np.zeros((R, n)) if floor is None else floor
    ceiling = np.full((R, n), np.inf) if ceiling is None else ceiling
    can_joint, can_base = _placements(problem, pl, ph)
    only_base = can_base & ~can_joint
    tubes = [np.stack([t.mass_per_m[o[:, i]] * s.lengths_m[i] for i, t in enumerate(problem.tables)], axis=1)
             for o in (ol, oh)]
    belts = problem.space.belts
    belt_kg = np.array([0.0 if b is None else b.mass_kg for b in belts])
    belt_J = np.array([0.0 if b is None else b.inertia_kgm2 for b in belts])
    belt_eta = np.array([1.0 if b is None else b.efficiency for b in belts])
    mass = problem.pairs[0][0].mass_kg
    d_lo = np.tile(np.nanmin(mass) + problem.housing_kg, (R, 1))
    d_hi = np.tile(np.nanmax(mass) + problem.housing_kg, (R, 1))
    allowed = np.zeros((R, n, len(problem.stiffness_Nm_per_rad)), bool)
    fixed = np.tile([b.mass_kg for b in s.bodies], (R, 1))
    dead = np.zeros(R, bool)  # a joint no pair can drive: infeasible for sure (its masses kept finite)
    for _ in range(ROUNDS):
        tips_lo, tips_hi = np.zeros((R, n)), np.zeros((R, n))
        for j, seat in enumerate(s.drives):
            if seat.on_link:
                tips_lo[:, seat.on_link - 1] += np.minimum(np.where(can_joint[:, j], d_lo[:, j], np.inf),
                                                           np.where(can_base[:, j], belt_kg[j], np.inf))
                tips_hi[:, seat.on_link - 1] += np.maximum(np.where(can_joint[:, j], d_hi[:, j], 0.0),
                                                           np.where(can_base[:, j], belt_kg[j], 0.0))
        tips_lo[:, -1] += s.payload_kg
        tips_hi[:, -1] += s.payload_kg
        theta_lo = np.concatenate([tubes[0], tips_lo, fixed], axis=1)
        theta_hi = np.concatenate([tubes[1], tips_hi, fixed], axis=1)
        intervals, D_range = [], []
        for blocks in geometry.blocks:
            t_lo, t_hi = _interval(blocks.torque, theta_lo, theta_hi)  # (R, nb, n)
            belt = [belt_J * q for q in blocks.qdd]  # I q̈ over the block, where the drive is on the base
            t_lo = t_lo + np.where(can_base[:, None, :], np.minimum(belt[0], 0), 0) + np.where(
                only_base[:, None, :], np.maximum(belt[0], 0), 0)
            t_hi = t_hi + np.where(can_base[:, None, :], np.maximum(belt[1], 0), 0) + np.where(
                only_base[:, None, :], np.minimum(belt[1], 0), 0)
            intervals.append((t_lo, t_hi))
            d_low, d_high = _interval(blocks.inertia, theta_lo, theta_hi)
            D_range.append((d_low + (only_base * belt_J)[:, None, :], d_high + (can_base * belt_J)[:, None, :]))
        new, cap = np.full((R, n), np.inf), np.full((R, n), np.inf)
        for j in range(n):
            for pattern in ((True, False), (False, True), (True, True)):
                rows = np.flatnonzero((can_joint[:, j] == pattern[0]) & (can_base[:, j] == pattern[1]))
                if len(rows):
                    new[rows, j], cap[rows, j], allowed[rows, j] = _lightest(problem, geometry, j, pattern, rows,
                                                                             intervals, D_range, belt_eta[j],
                                                                             floor[rows, j], ceiling[rows, j])
        dead |= ~np.isfinite(new).all(axis=1)
        raised = np.where(dead[:, None], d_lo, np.maximum(d_lo, new + problem.housing_kg))
        lowered = np.where(dead[:, None], d_hi, np.minimum(d_hi, cap + problem.housing_kg))
        if np.array_equal(raised, d_lo) and np.array_equal(lowered, d_hi):
            break
        d_lo, d_hi = raised, lowered
    carried = np.array([seat.on_link > 0 for seat in s.drives])
    arm_drive = np.minimum(np.where(can_joint, d_lo, np.inf), np.where(can_base, belt_kg, np.inf))
    value = tubes[0].sum(1) + np.where(carried, arm_drive, 0.0).sum(1) + fixed.sum(1)  # inf x 0 would be NaN
    if problem.objective == "energy":  # each sample's least work over the box (R, N, n), at the last round's masses
        value = np.zeros(R)
        for blocks in geometry.blocks:
            work = _interval((blocks.work, blocks.work), theta_lo, theta_hi)[0]
            belt = belt_J * blocks.inertia_work
            work += np.where(only_base[:, None, :], belt, np.where(can_base[:, None, :], np.minimum(belt, 0), 0))
            value += (np.maximum(work, 0.0) / np.where(only_base, belt_eta, 1.0)[:, None, :]).sum(axis=(1, 2))
    K = problem.stiffness_Nm_per_rad
    stiff = np.where(allowed, K, -np.inf).max(axis=2)
    belt_c = np.array([0.0 if b is None else 1 / b.stiffness_Nm_per_rad for b in belts])
    fails = dead | ~np.isfinite(stiff).all(axis=1)
    stiff = np.where(np.isfinite(stiff), stiff, 1.0)  # (those boxes fail already)
    structure_fails, deflection = _structure_fails(problem, geometry, ol, oh, theta_lo, theta_hi, tubes[0], tips_lo,
                                                   fixed, 1 / (1 / stiff + only_base * belt_c))
    fails |= structure_fails
    drives, reach = _coupled_drives(problem, geometry, ol, oh, tubes[0], tips_lo, fixed, allowed, can_joint, can_base,
                                    arm_drive, belt_kg, belt_c)
    drives += (tubes[0].sum(1) + fixed.sum(1))[:, None]
    alive = (reach <= problem.max_deflection_m) & np.isfinite(drives)
    if front is not None:  # combinations no better than a front point in both are no part of the front
        alive &= ~covered(front, drives, reach)
        deflection = np.maximum(deflection, np.where(alive, reach, np.inf).min(axis=1))
    if problem.objective == "mass":
        value = np.maximum(value, np.where(alive, drives, np.inf).min(axis=1))
    fails |= ~alive.any(axis=1)
    return np.where(fails, np.inf, value), np.where(fails, np.inf, deflection), allowed


def _coupled_drives(problem, geometry, ol, oh, tubes_lo, tips_lo, fixed, allowed, can_joint, can_base, arm_drive,
                    belt_kg, belt_c):
    """The arm's drives and belts over combinations of the pitch joints' options: their least mass, kg, and the
    tool's least deflection, m, (R, Z) each (one combination, the drives' least masses, where there are too many).

    Per pitch joint and stiffness level the lightest allowed pair at least that stiff (compliance ``1 / K``),
    or on the base its stiffest pair and the belt in series; the deflection with the least masses and the
    stiffest sections (:mod:`.compliances`): no design of the box is lighter and less compliant at once.
    """
    n, s = problem.n, geometry.structure
    L = np.tile(s.lengths_m[1:], (len(ol), 1))
    load = (L, _greatest_EI(problem, ol, oh), tubes_lo[:, 1:], _lumped_tips(s, tips_lo, fixed))
    K = problem.stiffness_Nm_per_rad
    levels = np.unique(K[np.isfinite(K)])
    carried = np.array([seat.on_link > 0 for seat in s.drives])
    others = np.where(carried, arm_drive, 0.0)[:, [0]]  # joint 1's drive (on the base in the paper's arm)
    if len(levels) ** (n - 1) > 20_000:  # too many combinations: the drives' least masses alone
        stiff = np.where(allowed, K, -np.inf).max(axis=2)[:, 1:]
        c = 1 / stiff + (can_base & ~can_joint)[:, 1:] * belt_c[1:]
        return np.where(carried, arm_drive, 0.0).sum(1)[:, None], unit_responses(*load, c, [])[0][:, None]
    d0, a = unit_responses(*load, np.zeros(L.shape), range(n - 1))
    masses, compliances = [], []
    for j in range(1, n):  # options of joint j: each level at the joint, or on the base (its stiffest pair)
        at_level = allowed[:, j, :, None] & (K[None, :, None] >= levels[None, None, :])  # (R, P, z)
        m = np.where(at_level, problem.pairs[0][0].mass_kg[None, :, None], np.inf).min(axis=1) + problem.housing_kg[j]
        m = np.where(can_joint[:, j, None], m if carried[j] else np.zeros_like(m), np.inf)
        stiffest = np.where(allowed[:, j], K, -np.inf).max(axis=1)
        masses.append(np.concatenate([m, np.where(can_base[:, j], belt_kg[j], np.inf)[:, None]], axis=1))
        compliances.append(np.concatenate([np.tile(1 / levels, (len(ol), 1)), (1 / stiffest + belt_c[j])[:, None]],
                                          axis=1))
    mass, deflection = combinations(d0, a, masses, compliances)
    return mass + others, deflection


def _greatest_EI(problem, ol, oh):
    """The stiffest section's E I in each box, links 2..n (R, n − 1), N·m²."""
    return np.stack([range_query(problem.tables[i].ranges["EI"], ol[:, i], oh[:, i], np.maximum)
                     for i in range(1, problem.n)], axis=1)


def _lumped_tips(structure, tips, fixed):
    """The point masses at the distal ends of links 2..n (R, n − 1): tips, and the frozen bodies lumped there."""
    out = tips[:, 1:].copy()
    for b, mass in zip(structure.bodies, fixed.T, strict=True):
        if b.link > 1:
            out[:, b.link - 2] += mass
    return out


def _lightest(problem, geometry, j, pattern, rows, intervals, D_range, belt_eta, floor, ceiling):
    """For joint j and the boxes ``rows``: the lightest pair mass that may drive it (kg; inf: none), the
    heaviest it may have (the lightest pair sure to pass for every design of the box: the selection
    never takes a heavier one; inf: none sure), and which pairs may (R', P): of the gears at least
    ``floor`` and at most ``ceiling`` (R',) stiff, N·m/rad.

    The gear torque of a joint torque T is ``T / η`` driving, ``T η`` driven back, whatever q̇'s sign
    within a block: it lies between the least and the greatest of those at the interval's ends.
    """
    rules = problem.rules
    joint, base = pattern
    names = list(problem.space.placements[j])
    pairs = problem.pairs[j][names.index("joint" if joint else "base")]  # gear alone: the most favourable, to rule out
    sure_pairs = problem.pairs[j][names.index("base" if base else "joint")]  # belt in series: the least, to be sure
    etas = np.array([1.0] * joint + [belt_eta] * base)
    gear = [(scaled(lo[rows, :, j], 1 / etas.min(), etas.min()), scaled(hi[rows, :, j], etas.min(), 1 / etas.min()))
            for lo, hi in intervals]  # per cycle the gear torque's interval (R', nb)
    loads = [joint_load(geometry.blocks, j, [f(lo, hi) for lo, hi in gear], [D[side][rows, :, j] for D in D_range])
             for side, f in ((0, lambda lo, hi: np.abs(_least(lo, hi))),
                             (1, lambda lo, hi: np.maximum(np.abs(lo), np.abs(hi))))]
    order = np.argsort(pairs.mass_kg, kind="stable")
    mass = pairs.mass_kg[order]
    ok, sure = (_cheap_feasible(load, p, rules)[:, order] for load, p in zip(loads, (pairs, sure_pairs), strict=True))
    sure &= ~(pairs.drive["electrical_model"] | pairs.drive["derates"])[order][None, :]  # monotone checks only
    K = problem.stiffness_Nm_per_rad[order]
    ok &= stiff_enough(K, floor) & ~(K[None, :] > ceiling[:, None])  # the selection's rule at the levels
    ranged = np.isfinite(ceiling)[:, None]  # gears of one stiffness (a front's point): never one heavier than its sure
    sure &= np.where(ranged, (floor == ceiling)[:, None] & (K[None, :] == ceiling[:, None]), True)
    if problem.every_drive_set:  # the least energy may take any pair that passes: none is heavier than taken
        sure[:] = False
    elif problem.stiffer_gears:  # the lightest sure pair at the top level: at no level is one heavier taken
        sure &= ranged | (K >= np.nanmax(K))[None, :]
    found = []
    for side, mask in enumerate((ok, sure)):
        ranked = np.argsort(~mask, axis=1, kind="stable")[:, :MOTOR_CANDIDATES + 1]
        valid = np.arange(ranked.shape[1])[None, :] < mask.sum(axis=1)[:, None]
        c = min(MOTOR_CANDIDATES, ranked.shape[1])
        passes = valid[:, :c] & motor_passes(geometry.blocks, j, gear, pairs, order[ranked[:, :c]], rules, side)
        np.put_along_axis(mask, ranked[:, :c], passes, axis=1)
        first = np.where(passes, mass[ranked[:, :c]], np.inf).min(axis=1)
        beyond = np.where(valid[:, c], mass[ranked[:, c]], np.inf) if ranked.shape[1] > c else np.inf
        found.append(np.minimum(first, beyond) if side == 0 else first)
    ok &= mass[None, :] <= found[1][:, None] + 1e-12
    unsorted = np.empty_like(ok)
    unsorted[:, order] = ok
    return found[0], found[1], unsorted


def _structure_fails(problem, geometry, ol, oh, theta_lo, theta_hi, tubes_lo, tips_lo, fixed, stiff):
    """Boxes (R,) whose most favourable corner fails a structural check (see the module text), and that
    corner's tool deflection, m (R,): at most every design's of the box."""
    n = problem.n
    least = np.zeros((len(ol), n, 3))
    for blocks in geometry.blocks:  # (nb, n, 3, K)
        low, high = _interval(blocks.moment, theta_lo, theta_hi)
        least = np.maximum(least, np.abs(_least(low, high)).max(axis=1))
    fails = np.zeros(len(ol), bool)
    for i, t in enumerate(problem.tables):
        f = [range_query(t.ranges[k], ol[:, i], oh[:, i], np.minimum) for k in range(4)]
        Mh, Ml, T = least[:, i, 0], least[:, i, 1], least[:, i, 2]
        fails |= np.hypot(Mh * f[0] + Ml * f[1], np.sqrt(3) * T * f[2]) > 1
        fails |= T * f[3] > 1
        fails |= t.ranges["wall_ok"][oh[:, i] + 1] - t.ranges["wall_ok"][ol[:, i]] == 0
    s = geometry.structure
    L = np.tile(s.lengths_m[1:], (len(ol), 1))
    EI = _greatest_EI(problem, ol, oh)
    tips = _lumped_tips(s, tips_lo, fixed)
    K = stiff[:, 1:]
    deflection = tool_deflection_m(L, EI, G_M_S2 * tubes_lo[:, 1:], G_M_S2 * tips, 1 / K)
    frequency = lowest_natural_frequency_rad_s(L, tubes_lo[:, 1:], tips, lumped_compliance(L, EI, K))
    return fails | (deflection > problem.max_deflection_m) | (frequency < problem.frequency_rad_s), deflection
