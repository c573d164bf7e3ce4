"""The proven optimum of a design problem, and its description: text, robot TOML and CSV rows.

:func:`solve` runs :func:`ledlib.design.search.branch_and_bound` with :func:`ledlib.design.bound.box_bound`
(a module-level function bound to the problem by :func:`functools.partial`, so it pickles to a
Dask worker); :func:`describe` re-sizes the optimum with :func:`ledlib.sizing.arm.size_arm`
itself — the drives it prints, and every check's margin, are the sizing's.
"""

import functools
import time
from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError
from .bound import box_bound
from .energy import settle
from .evaluate import STRUCTURAL, evaluate_designs
from .levels import lightest_over_levels, lowest_levels
from .result import design_structure, design_toml
from .search import branch_and_bound


@dataclass(frozen=True)
class Optimum:
    """What :func:`solve` found: the design (3n indices, None if none is feasible), its objective,
    the search's counts (``total`` designs, ``evaluated``, ``pruned``, ``boxes``), ``gap``, ``proven``,
    the wall time, s, the boxes bounded by dives (``dived``) and each joint's least gear stiffness,
    N·m/rad (``gear_levels``, :mod:`ledlib.design.levels`; empty: none asked)."""

    design: tuple
    objective: float
    total: int
    evaluated: int
    pruned: int
    boxes: int
    gap: float
    proven: bool
    seconds: float
    dived: int = 0
    gear_levels: tuple = ()


#: Boxes split per round: a small batch dives to single designs soon (the first incumbent prunes), a large one
#: gives an executor more to share out. The paper's space: 32 proves it in about 2,000 boxes.
BATCH = 32
#: A box whose bound is within this part of the incumbent is pruned (:func:`ledlib.design.search.branch_and_bound`).
RTOL = 1e-9


def solve(problem, executor=None, max_boxes=10_000_000, batch=BATCH, progress=None, max_seconds=float("inf")):
    """The proven optimum of ``problem`` (an :class:`Optimum`); ``executor`` runs batches of boxes,
    ``progress(settled, boxes)`` is called after each (:func:`ledlib.design.cluster.search_progress`).

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> found = solve(design_problem(s, space_from_dict({}, s)))
    >>> found.design, round(found.objective, 3), found.proven, found.total
    ((0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0), 12.431, True, 1)
    """
    start = time.perf_counter()
    first = range(problem.n, 3 * problem.n)  # lengths and placements: few choices, the bound's loosest mixes
    r = branch_and_bound(problem.sizes, functools.partial(box_bound, problem), executor=executor, batch=batch,
                         max_boxes=max_boxes, progress=progress, first=first, with_cutoff=True, rtol=RTOL,
                         max_seconds=max_seconds)
    objective, gap, proven = r.objective, r.gap, r.proven
    if r.design is not None and problem.every_drive_set:  # the search's least bounds every design: is it attained?
        objective, levels = settle(problem, r.design)
        gap = objective - (r.objective - r.gap)
        proven &= gap <= RTOL * abs(objective)
    else:
        levels = () if r.design is None else lightest_over_levels(problem, [r.design])[2][0]
        levels = tuple(float(x) for x in (lowest_levels(problem, r.design, levels) if np.any(levels) else levels))
    return Optimum(r.design, objective, r.total, r.evaluated, r.pruned, r.boxes, gap, proven,
                   time.perf_counter() - start, r.dived, levels)


def evaluate_optimum(problem, found):
    """The exact :class:`~ledlib.design.evaluate.Evaluation` of ``found``'s design at its gear levels."""
    return evaluate_designs(problem, [found.design], [found.gear_levels] if found.gear_levels else None)


def resize(problem, found, catalog):
    """``(evaluation, structure, sized)`` of the optimum: its exact evaluation, its Structure, and its
    drives re-sized by :func:`ledlib.sizing.arm.size_arm` (the sizing's every check and margin),
    which must choose what the evaluation chose."""
    from ..sizing.arm import size_arm

    design, least = np.array([found.design]), found.gear_levels or None
    e = evaluate_optimum(problem, found)
    structure = design_structure(problem, design, e.drive_kg[0], least)
    geometry = problem.geometry[tuple(int(i) for i in problem.split(design)[1][0])]
    sized = size_arm(structure, list(geometry.trajectories), catalog, problem.rules)
    if [s.gear for s in sized.selections] != [str(problem.pairs[j][0].gear[c]) for j, c in enumerate(e.choice[0])]:
        raise LedlibError("design: the sizing re-sized the optimum to other drives than its evaluation chose")
    return e, structure, sized


def describe(problem, found, catalog, robot_path, resized=None):
    """``(text, toml, csv)`` of the optimum: the printed summary, the robot file, the rows.

    ``resized``: :func:`resize`'s output, when already computed.
    """
    from ..sizing import report
    from .command import csv_text

    e, structure, sized = resized or resize(problem, found, catalog)
    options, _, placements = problem.split(np.array([found.design]))
    drives = "" if problem.gear_levels else " (each design at its lightest drives alone)"
    lines = [f"the {'lightest' if problem.objective == 'mass' else 'least-energy'} design{drives} of "
             f"{problem.space.source}: "
             f"{'proven' if found.proven else 'not proven'} (gap {found.gap:.3g}); {found.total:,} designs, "
             f"{found.evaluated:,} evaluated, {found.pruned:,} pruned, {found.boxes:,} boxes (+{found.dived:,} diving) "
             f"in {found.seconds:.1f} s",
             f"moving mass {e.moving_mass_kg[0]:.4f} kg (links, carried drives, belts, frozen bodies)"
             + (f"; energy per cycle {found.objective:.4g} J" if problem.objective == "energy" else ""), "", "links:"]
    rows = []
    tubes = structure.tube_masses_kg()
    for i in range(problem.n):
        o = problem.tables[i].options[options[0, i]]
        margins = ", ".join(f"{k} {margin_text(e.margins[k][0, i])}" for k in STRUCTURAL[:3])
        lines.append(f"  link {i + 1}: {o.material}, {o.section.describe()} ({o.label}), length "
                     f"{structure.lengths_m[i]:g} m, {tubes[i]:.4f} kg; margins {margins}")
        rows.append({"row": "link", "number": i + 1, "material": o.material, "section": o.section.describe(),
                     "length_m": structure.lengths_m[i], "tube_mass_kg": tubes[i]})
    lines.append("joints:")
    lightest_pass = evaluate_designs(problem, [found.design]).feasible[0]  # else a level keeps the arm stiff enough
    why = "that heavier drive does less work" if lightest_pass else "with the lightest gear this arm is too compliant"
    for j, sel in enumerate(sized.selections):
        place = problem.space.placements[j][placements[0, j]]
        least = structure.drives[j].min_gear_stiffness_Nm_per_rad
        lines.append(f"  joint {j + 1}: drive {'on the base (belt)' if place == 'base' else 'at the joint'}, "
                     f"{sel.gear} + {sel.motor}, {sel.drive_mass_kg:.4f} kg; tightest {sel.tightest_check} "
                     f"{sel.tightest_margin:+.3g}" + (f"; its gear at least {least:,.0f} N·m/rad stiff ({why})"
                                                      if least > 0 else ""))
        rows.append({"row": "joint", "number": j + 1, "placement": place, "gear": sel.gear, "motor": sel.motor,
                     "drive_mass_kg": sel.drive_mass_kg, "tightest_margin": sel.tightest_margin,
                     "tightest_check": sel.tightest_check, "min_gear_stiffness_Nm_per_rad": least})
    arm = {k: float(e.margins[k][0]) for k in STRUCTURAL[3:]}
    lines += [f"arm: tool deflection {e.deflection_m[0] * 1000:.4g} mm (limit {problem.max_deflection_m * 1000:g}), "
              f"lowest natural frequency {e.frequency_rad_s[0]:.4g} rad/s (at least {problem.frequency_rad_s:g}), "
              f"reach margin {arm['reach']:.4g} m; margins " + ", ".join(f"{k} {v:+.3g}" for k, v in arm.items()),
              f"binding: {binding(e, sized)}", "", report.summary(sized)]
    for row in rows:
        row["moving_mass_kg"] = float(e.moving_mass_kg[0])
    header = (f"A design found by python -m ledlib design in {problem.space.source} from {robot_path}:\n"
              f"moving mass {e.moving_mass_kg[0]:.4f} kg; {'proven optimum' if found.proven else 'not proven'}.\n"
              "The [[links]] masses are the source file's lumped model; [sizing] is the design "
              "(python -m ledlib size reads it).")
    return "\n".join(lines), design_toml(robot_path, structure, header), csv_text(rows)


def margin_text(margin):
    """A margin as printed: unknown where NaN (no limit known: a CFRP wall's buckling), and no figure where
    the load is next to nothing (a wrist's torsion: its margin is a ratio of rounding errors).

    >>> margin_text(0.25), margin_text(float("nan")), margin_text(7e17)
    ('+0.25', 'unknown', 'over +1e6 (next to no load)')
    """
    return "unknown" if np.isnan(margin) else "over +1e6 (next to no load)" if margin > 1e6 else f"{margin:+.3g}"


def binding(evaluation, sized):
    """The tightest checks, in words: each joint's drive check and the smallest structural margin.

    >>> from types import SimpleNamespace as N
    >>> e = N(margins={"yield": np.array([[3.0]]), "deflection": np.array([0.1])})
    >>> binding(e, N(selections=[N(joint=2, tightest_check="gear_life", tightest_margin=0.05)]))
    'joint 2 gear_life +0.05; deflection +0.1'
    """
    drives = [f"joint {s.joint} {s.tightest_check} {s.tightest_margin:+.3g}" for s in sized.selections]
    structural = {k: float(np.min(v[0][~np.isnan(v[0])])) for k, v in evaluation.margins.items()
                  if not np.isnan(v[0]).all()}  # NaN: unknown (no local-buckling limit for a material)
    key = min(structural, key=structural.get)
    return "; ".join([*drives, f"{key} {structural[key]:+.3g}"])
