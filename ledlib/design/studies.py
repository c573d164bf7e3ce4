"""The paper's section-6 advice as optimiser results: sub-spaces of a built design problem.

The duty cycles and their load columns — the costly part of :func:`~ledlib.design.problem.design_problem`
— depend on the lengths only, not on the sections, materials, placements or payload (θ carries
the masses, the payload among them), so a sub-space or another payload reuses them:
:func:`restricted` keeps some materials, placements or every k-th section option of each link,
:func:`with_payload` puts another payload on the tool. :func:`placement_payoff` asks the paper's
second question of the optimiser: the proven lightest arm with drives 3 and 4 at their joints
against the one free to move them to the base, payload by payload.
"""

import dataclasses

from ..sizing.catalog import load_materials
from .problem import _option_table
from .solve import solve
from .tables import load_strengths


def restricted(problem, materials=None, placements=None, every=1):
    """``problem`` on a sub-space: link options of the given ``materials`` only (names, None: all),
    each joint's ``placements`` among those given (None: all), then every ``every``-th option of each
    link (lightest per metre first, the heaviest kept). A material no link offers is a ValueError.

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> links = [{"sections": ["SHS 40x40x2 EN 10219"], "materials": ["cfrp_quasi_isotropic"], "section": "box_tube",
    ...           "outer_m": [0.04, 0.06], "step_m": 0.01, "wall_m": [0.002, 0.002], "wall_step_m": 0.001}] * 4
    >>> p = design_problem(s, space_from_dict({"links": links}, s))
    >>> p.sizes[:4], restricted(p, materials=["steel"]).sizes[:4], restricted(p, every=2).sizes[:4]
    ((4, 4, 4, 4), (1, 1, 1, 1), (2, 2, 2, 2))
    """
    space = problem.space
    options = []
    for table in problem.tables:  # its options are sorted by mass per metre already
        kept = [o for o in table.options if materials is None or o.material in materials]
        if not kept:
            raise ValueError(f"no option of materials {materials} on a link of {space.source}")
        options.append(tuple(kept[::-1][::every][::-1]))
    keep = [tuple(p for p in names if placements is None or p in placements) or names[:1]
            for names in space.placements]
    pairs = tuple(tuple(pj[names.index(p)] for p in k) for pj, names, k in zip(problem.pairs, space.placements, keep,
                                                                              strict=True))
    sub = dataclasses.replace(space, options=tuple(options), placements=tuple(keep),
                              source=f"{space.source} (restricted)")
    tables = tuple(_tables(list(o), problem.rules) for o in options)
    return dataclasses.replace(problem, space=sub, pairs=pairs, tables=tables)


def _tables(options, rules):
    return _option_table(options, load_materials(), load_strengths(), rules.torque_safety)


def with_payload(problem, payload_kg):
    """``problem`` with a payload at the tool point, kg (:meth:`~ledlib.sizing.structure.Structure.with_payload`)."""
    geometry = {k: dataclasses.replace(g, structure=g.structure.with_payload(payload_kg))
                for k, g in problem.geometry.items()}
    return dataclasses.replace(problem, structure=problem.structure.with_payload(payload_kg), geometry=geometry)


def placement_payoff(problem, payloads_kg):
    """Per payload, kg: the proven lightest moving mass, kg, with every drive at its joint and with the
    placements free (inf: no feasible design), as rows ``(payload, fixed, free)``."""
    rows = []
    for payload in payloads_kg:
        loaded = with_payload(problem, payload)
        fixed, free = (solve(restricted(loaded, placements=p)).objective for p in (["joint"], None))
        rows.append((float(payload), fixed, free))
    return rows
