"""``python -m ledlib bench``'s design rows: the paper arm's full space built and solved, beside NSGA-II.

The reference beside each proven solve is pymoo's NSGA-II on the same problem at the same number
of evaluations (:func:`ledlib.design.nsga.versus_nsga2`: every box the search bounded, diving
too, is one evaluation), so ``ratio_to_reference`` is the bounded search's time over NSGA-II's
on this machine — below 1: the proof cost less than the genetic search that proves nothing.
"""

import dataclasses
import time

import pandas as pd

from ..sizing import load_structure
from .nsga import versus_nsga2
from .problem import design_problem
from .space import load_space

SPACE = "data/design/paper_arm_space.toml"


def design_benchmark(space=SPACE, objectives=("mass", "energy")):
    """Time building the design problem of ``space`` and solving it per objective, beside NSGA-II.

    Returns
    -------
    pandas.DataFrame
        Rows ``task``, ``seconds``, ``evaluations`` (boxes bounded, dives included), ``ratio_to_reference``
        (the solve's time over NSGA-II's at as many evaluations) and ``note`` (objectives, proven).

    Examples
    --------
    >>> table = design_benchmark("data/design/paper_arm_small_space.toml", objectives=("mass",))
    >>> table["task"].tolist()
    ['design: build the problem (duty cycles per length)', 'design: proven optimum, mass', 'design: NSGA-II, mass']
    """
    start = time.perf_counter()
    structure = load_structure()
    problem = design_problem(structure, load_space(space, structure))
    rows = [{"task": "design: build the problem (duty cycles per length)", "seconds": time.perf_counter() - start,
             "evaluations": 0, "ratio_to_reference": float("nan"), "note": f"{problem.space.count():,} designs"}]
    for objective in objectives:
        c = versus_nsga2(dataclasses.replace(problem, objective=objective))
        ours, genetic = c.ours, c.genetic
        rows += [{"task": f"design: proven optimum, {objective}", "seconds": ours.seconds,
                  "evaluations": ours.boxes + ours.dived, "ratio_to_reference": ours.seconds / genetic.seconds,
                  "note": f"{ours.objective:.4g} ({'proven' if ours.proven else 'not proven'})"},
                 {"task": f"design: NSGA-II, {objective}", "seconds": genetic.seconds,
                  "evaluations": genetic.evaluations, "ratio_to_reference": 1.0,
                  "note": f"{genetic.objective:.4g} (the reference; proves nothing)"}]
    return pd.DataFrame(rows)
