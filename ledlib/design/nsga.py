"""The comparison the issue asks for: pymoo's NSGA-II on the same integer design problem.

Published co-design of arm structure and drives samples its space with a genetic algorithm;
:func:`nsga2_search` runs pymoo's NSGA-II (integer random sampling, SBX crossover and polynomial
mutation rounded to integers, duplicates removed) on the problem the bounded search solves —
each variable an index ``0 .. sizes[v] − 1``, the objective and the feasibility those of the
search's ``bound`` on single designs (``lo == hi``, where it is exact) — for a budget of design
evaluations, and reports the best feasible design it met. A fixed seed makes it deterministic.
With one objective NSGA-II's ranking reduces to sorting by the objective, the feasible first.
"""

import time
from dataclasses import dataclass

import numpy as np

from ..validate import real_number


@dataclass(frozen=True)
class GeneticResult:
    """NSGA-II's best feasible design (indices, or None) and objective (inf: none feasible met),
    the designs it evaluated, and its run time, s."""

    design: tuple
    objective: float
    evaluations: int
    seconds: float


def _integer_problem(sizes, bound, log):
    from pymoo.core.problem import Problem

    class IntegerDesign(Problem):
        def _evaluate(self, x, out, *args, **kwargs):
            designs = np.rint(x).astype(int)
            value, infeasible = bound(designs, designs)
            value, infeasible = np.asarray(value, dtype=float), np.asarray(infeasible, dtype=bool)
            log.append((designs, value, infeasible))
            out["F"] = value
            out["G"] = np.where(infeasible, 1.0, -1.0)  # pymoo: feasible when G <= 0

    return IntegerDesign(n_var=len(sizes), n_obj=1, n_ieq_constr=1, xl=np.zeros(len(sizes)),
                         xu=np.asarray(sizes, dtype=float) - 1)


def nsga2_search(sizes, bound, evaluations, population=40, seed=0):
    """pymoo's NSGA-II on the integer problem of ``bound`` for about ``evaluations`` designs.

    Parameters
    ----------
    sizes : sequence of int
        Choices per variable. A space not much larger than the budget slows NSGA-II down: it
        retries its matings until their children are designs it has not met.
    bound : callable
        ``bound(lo, hi) -> (objective, infeasible)``, called on single designs only (``lo == hi``).
    evaluations : int
        The budget: NSGA-II stops after the generation that reaches it (so it may use up to
        ``population`` − 1 more; :attr:`GeneticResult.evaluations` is the count it used).
    population : int
        NSGA-II's population size.
    seed : int
        Its random seed.

    Returns
    -------
    GeneticResult

    Examples
    --------
    Objective ``i + 2 j``, feasible when ``i + j >= 3`` (the optimum is (3, 0), objective 3):

    >>> def bound(lo, hi):
    ...     return lo[:, 0] + 2 * lo[:, 1], hi.sum(axis=1) < 3
    >>> found = nsga2_search([16, 16], bound, evaluations=60, population=10)
    >>> found.design, found.objective, found.evaluations >= 60
    ((3, 0), 3.0, True)
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.config import Config
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.operators.repair.rounding import RoundingRepair
    from pymoo.operators.sampling.rnd import IntegerRandomSampling
    from pymoo.optimize import minimize

    budget = int(real_number(evaluations, "evaluations"))
    Config.warnings["not_compiled"] = False   # the pure-Python pymoo: say nothing at import
    log = []
    problem = _integer_problem(sizes, bound, log)
    algorithm = NSGA2(pop_size=int(population), sampling=IntegerRandomSampling(),
                      crossover=SBX(prob=1.0, eta=3.0, vtype=float, repair=RoundingRepair()),
                      mutation=PM(prob=1.0, eta=3.0, vtype=float, repair=RoundingRepair()),
                      eliminate_duplicates=True)
    start = time.perf_counter()
    minimize(problem, algorithm, ("n_eval", max(budget, 1)), seed=int(seed), verbose=False)
    seconds = time.perf_counter() - start
    designs, value, infeasible = (np.concatenate(parts) for parts in zip(*log, strict=True))
    if infeasible.all():
        return GeneticResult(None, np.inf, len(designs), seconds)
    best = np.flatnonzero(~infeasible)[np.argmin(value[~infeasible])]
    return GeneticResult(tuple(int(i) for i in designs[best]), float(value[best]), len(designs), seconds)
