"""The arm's exact Pareto fronts: moving mass against the tool's static deflection, and against the cycle time.

Both run :func:`ledlib.design.front.pareto_front` with a bound on boxes that holds for every design
in the box and is exact on a single design (:func:`~ledlib.design.evaluate.evaluate_designs`):

* **mass – deflection** over the problem's feasible designs (every check passes, the deflection
  within ``problem.max_deflection_m``: raise that limit to see more of the front) and **every drive set
  of the catalog**: one more variable per pitch joint, its gear's stiffness (:func:`gear_levels`), the
  drive there the lightest pair that passes of the gears of that stiffness. Any drive set that passes
  is matched so at no more mass and the same stiffnesses, so deflects no more (the argument of
  :mod:`ledlib.design.levels`): the front over designs × stiffnesses is the front over designs × drive
  sets — a stiffer, heavier carried gear is a point of its own, and a drive on the base (no moving
  mass) is on the front with its stiffest gear that passes. A box's mass bound is the relaxation's
  (:func:`~ledlib.design.bound.relaxed_bounds`) with each joint's gears restricted to the box's
  stiffnesses, its deflection bound the deflection of its most favourable corner (the lightest masses,
  the stiffest sections and the stiffest pairs left): the deflection grows with every mass and
  compliance and falls with every E I, so no design of the box deflects less. The search splits a
  design's variables before its gears' (a single design's bound is tighter than a mix's) and passes
  the front met so far: each combination of the box's drives (a gear at least so stiff and the
  lightest allowed pair that is, per pitch joint) gives a least mass and a least deflection
  together, and a box whose every combination is no better than a point met is pruned.
* **mass – cycle time** over the space × a list of move times (the case-specific part of both
  cases, 7 → … → 9, :func:`ledlib.cases.build_case`'s ``move_time_s``): one more variable, the
  move-time level, fastest first; one :class:`~ledlib.design.problem.DesignProblem` per level (the
  duty cycles, hence the drives, change with it). Objective 2 is the cycle's duration, s: both
  cases' trajectories end to end. The front is exact over those designs × levels: each design's
  fastest feasible level is the one it can do, a slower level only appears where lighter drives
  make it lighter.
"""

import csv
import dataclasses
import functools
import io

import numpy as np

from .bound import box_bound, relaxed_bounds
from .evaluate import evaluate_designs
from .front import pareto_front
from .problem import design_problem

#: The columns of the front's CSV after each link's and joint's choices (units in the names).
OBJECTIVE_COLUMNS = {"deflection": ("moving_mass_kg", "tool_deflection_m"),
                     "cycle": ("moving_mass_kg", "cycle_time_s", "move_time_s")}


def gear_levels(problem):
    """The stiffnesses a pitch joint's gear may have on the mass – deflection front, N·m/rad (Z,): the catalog's,
    rising (a front point's drive at a joint is the lightest that passes of the gears of its stiffness).

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> gear_levels(design_problem(s, space_from_dict({}, s)))[:3].round(1).tolist()
    [5700.0, 7100.0, 13000.0]
    """
    K = problem.stiffness_Nm_per_rad
    return np.unique(K[np.isfinite(K)])


def front_sizes(problem):
    """The front's choices per variable: the space's, then a gear stiffness per pitch joint (joints 2..n)."""
    return (*problem.sizes, *(len(gear_levels(problem)),) * (problem.n - 1))


def gear_range(problem, lo, hi):
    """Each joint's least and greatest gear stiffness, N·m/rad, ``(floor, ceiling)`` (B, n) each, in boxes lo..hi
    (B, :func:`front_sizes`): joint 1, off the pitch chain, any gear (its lightest)."""
    levels, V, B = gear_levels(problem), 3 * problem.n, len(lo)
    return (np.column_stack([np.zeros(B), levels[lo[:, V:]]]), np.column_stack([np.full(B, np.inf), levels[hi[:, V:]]]))


def deflection_bounds(problem, lo, hi, front=None):
    """``(mass, deflection m, infeasible)`` (B,) each for boxes lo..hi (B, :func:`front_sizes`): the bounds of the
    mass – deflection front (see the module text), exact on single designs; with the ``front`` met so far,
    infeasible where no design can be better than its points (:func:`~ledlib.design.bound.relaxed_bounds`).

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> p = design_problem(s, space_from_dict({}, s))
    >>> point = np.array([[0] * 12 + [5, 1, 0], [0] * 12 + [11] * 3])   # joints 2-4: 29,000, 7,100, 5,700 N·m/rad;
    >>> mass, deflection, infeasible = deflection_bounds(p, point, point)  # then each at 230,000
    >>> mass.round(3).tolist(), (deflection * 1000).round(3).tolist(), infeasible.tolist()   # its lightest drives
    ([12.431, 25.912], [2.269, 0.515], [False, False])
    """
    lo, hi = np.atleast_2d(np.asarray(lo, dtype=int)), np.atleast_2d(np.asarray(hi, dtype=int))
    problem, V = dataclasses.replace(problem, objective="mass"), 3 * problem.n
    floor, ceiling = gear_range(problem, lo, hi)
    mass, deflection, infeasible = relaxed_bounds(problem, lo[:, :V], hi[:, :V], front, floor, ceiling)
    single = np.flatnonzero(np.all(lo == hi, axis=1) & ~infeasible)
    if len(single):
        e = evaluate_designs(problem, lo[single, :V], floor[single], ceiling[single])
        mass[single], deflection[single], infeasible[single] = e.objective, e.deflection_m, ~e.feasible
    return mass, np.where(infeasible, np.inf, deflection), infeasible


def deflection_front(problem, executor=None, **search):
    """The exact front of moving mass, kg, against the tool's deflection, m (a :class:`~ledlib.design.front.Front`).

    ``search``: :func:`~ledlib.design.front.pareto_front`'s ``batch``, ``chunk``, ``max_boxes``, ``progress``.
    """
    mass_problem = dataclasses.replace(problem, objective="mass")
    first = range(3 * problem.n)  # the design before its gears: a design's bound is tighter than a mix's
    return pareto_front(front_sizes(problem), functools.partial(deflection_bounds, mass_problem), executor,
                        **{"first": first, "with_front": True} | search)


@dataclasses.dataclass(frozen=True)
class TimedProblem:
    """One design problem per move-time level (fastest first), ``move_times_s`` (L,), and per level
    the cycle's duration of each length combination, s (dicts like ``DesignProblem.geometry``)."""

    problems: tuple
    move_times_s: tuple
    cycles_s: tuple

    @property
    def sizes(self):
        """The space's choices per variable, then the levels."""
        return (*self.problems[0].sizes, len(self.problems))


def timed_problem(structure, space, move_times_s, **options):
    """A :class:`TimedProblem`: :func:`~ledlib.design.problem.design_problem` (with ``options``) per move time, s."""
    times = tuple(sorted(float(t) for t in move_times_s))
    problems = tuple(design_problem(structure, space, move_time_s=t, **options | {"objective": "mass"})
                     for t in times)
    cycles = tuple({key: sum(float(c.t_s[-1] - c.t_s[0]) for c in g.trajectories) if g.trajectories else np.inf
                    for key, g in p.geometry.items()} for p in problems)
    return TimedProblem(problems, times, cycles)


def cycle_bounds(timed, lo, hi):
    """``(mass, cycle time s, infeasible)`` (B,) each for boxes lo..hi (B, 3n + 1) of a :class:`TimedProblem`:
    per level in the box its :func:`~ledlib.design.bound.box_bound` and its shortest cycle, the least over
    the levels; exact on single designs."""
    lo, hi = np.atleast_2d(np.asarray(lo, dtype=int)), np.atleast_2d(np.asarray(hi, dtype=int))
    mass, cycle = np.full(len(lo), np.inf), np.full(len(lo), np.inf)
    n = timed.problems[0].n
    for k, (problem, cycles) in enumerate(zip(timed.problems, timed.cycles_s, strict=True)):
        rows = np.flatnonzero((lo[:, -1] <= k) & (k <= hi[:, -1]))
        if not len(rows):
            continue
        low, infeasible = box_bound(problem, lo[rows, :-1], hi[rows, :-1])
        single = np.all(lo[rows] == hi[rows], axis=1)
        shortest = np.array([cycles[tuple(int(i) for i in d[n:2 * n])] if s else min(cycles.values())
                             for d, s in zip(lo[rows], single, strict=True)])
        mass[rows] = np.minimum(mass[rows], np.where(infeasible, np.inf, low))
        cycle[rows] = np.minimum(cycle[rows], np.where(infeasible, np.inf, shortest))
    return mass, cycle, ~np.isfinite(mass)


def cycle_front(timed, executor=None, **search):
    """The exact front of moving mass, kg, against the cycle time, s, over the designs × levels of ``timed``."""
    return pareto_front(timed.sizes, functools.partial(cycle_bounds, timed), executor, **search)


def front_rows(problem, front, timed=None):
    """One dict per front point: each link's material, section, length, each joint's placement, the objectives,
    and for a deflection front each joint's gear level, N·m/rad (its ``min_gear_stiffness_Nm_per_rad``: 0, the
    lightest drive), which with the design gives the point's drives.

    ``problem`` the space's problem (for a cycle front, any level's: the choices are the same) and
    ``timed`` the :class:`TimedProblem` of a cycle front (None: a deflection front).
    """
    rows, levels = [], np.zeros((len(front.designs), problem.n))
    if timed is None and front.designs:  # each point's gear levels
        levels = gear_range(problem, np.array(front.designs), np.array(front.designs))[0]
    for design, first, second, least in zip(front.designs, front.objective_1, front.objective_2, levels, strict=True):
        options, lengths, placements = (part[0] for part in problem.split([design[:3 * problem.n]]))
        row = {"point": len(rows) + 1}
        for i, table in enumerate(problem.tables):
            o = table.options[options[i]]
            row |= {f"link{i + 1}_material": o.material, f"link{i + 1}_section": o.section.describe(),
                    f"link{i + 1}_length_m": problem.space.lengths_m[i][lengths[i]]}
        row |= {f"joint{j + 1}_placement": p[placements[j]] for j, p in enumerate(problem.space.placements)}
        values = (first, second) if timed is None else (first, second, timed.move_times_s[design[-1]])
        row |= dict(zip(OBJECTIVE_COLUMNS["deflection" if timed is None else "cycle"], map(float, values),
                        strict=True))
        if timed is None:
            row |= {f"joint{j + 1}_min_gear_stiffness_Nm_per_rad": float(k) for j, k in enumerate(least)}
        rows.append(row)
    return rows


def front_csv(rows):
    """CSV text of :func:`front_rows` (text cells that a spreadsheet would read as a formula quoted).

    >>> print(front_csv([{"point": 1, "link1_material": "=steel", "moving_mass_kg": 3.5}]), end="")
    point,link1_material,moving_mass_kg
    1,'=steel,3.5
    """
    out = io.StringIO()
    writer = csv.DictWriter(out, list(rows[0]) if rows else ["point"], lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: "'" + v if isinstance(v, str) and v[:1] in ("=", "+", "-", "@", "\t", "\r") else v
                         for k, v in row.items()})
    return out.getvalue()
