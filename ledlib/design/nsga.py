"""The comparison the issue asks for: pymoo's NSGA-II on the same integer design problem.

Published co-design of arm structure and drives samples its space with a genetic algorithm;
:func:`nsga2_search` runs pymoo's NSGA-II (integer random sampling, SBX crossover and polynomial
mutation rounded to integers, duplicates removed) on the problem the bounded search solves —
each variable an index ``0 .. sizes[v] − 1``, the objective and the feasibility those of the
search's ``bound`` on single designs (``lo == hi``, where it is exact) — for a budget of design
evaluations, and reports the best feasible design it met. A fixed seed makes it deterministic.
With one objective NSGA-II's ranking reduces to sorting by the objective, the feasible first.
:func:`nsga2_front` runs it on two objectives (the problem of
:func:`~ledlib.design.front.pareto_front`) and returns the non-dominated designs it met.
:func:`versus_nsga2` runs both on an arm's design problem at equal evaluations.
"""

import dataclasses
import functools
import time

import numpy as np

from ..validate import whole_number


@dataclasses.dataclass(frozen=True)
class GeneticResult:
    """NSGA-II's best feasible design (indices, or None) and objective (inf: none feasible met),
    the designs it evaluated, and its run time, s."""

    design: tuple
    objective: float
    evaluations: int
    seconds: float


@dataclasses.dataclass(frozen=True)
class GeneticFront:
    """The non-dominated feasible designs NSGA-II met, by objective 1 rising: ``designs`` (P,)
    index tuples, ``objective_1``, ``objective_2`` (P,); the designs it evaluated, its time, s."""

    designs: tuple
    objective_1: np.ndarray
    objective_2: np.ndarray
    evaluations: int
    seconds: float


def _run(sizes, bound, objectives, evaluations, population, seed):
    """Every design NSGA-II evaluated (N, V), their objectives (N, objectives), infeasibility (N,);
    its run time, s."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.config import Config
    from pymoo.core.problem import Problem
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.operators.repair.rounding import RoundingRepair
    from pymoo.operators.sampling.rnd import IntegerRandomSampling
    from pymoo.optimize import minimize

    budget = whole_number(evaluations, "evaluations", 1, 10**8)
    population = whole_number(population, "population", 2, 10**5)
    log = []

    class IntegerDesign(Problem):
        def _evaluate(self, x, out, *args, **kwargs):
            designs = np.rint(x).astype(int)
            *values, infeasible = bound(designs, designs)
            values = np.column_stack([np.asarray(v, dtype=float) for v in values])
            infeasible = np.asarray(infeasible, dtype=bool)
            log.append((designs, values, infeasible))
            out["F"] = values
            out["G"] = np.where(infeasible, 1.0, -1.0)  # pymoo: feasible when G <= 0

    Config.warnings["not_compiled"] = False   # the pure-Python pymoo: say nothing at import
    problem = IntegerDesign(n_var=len(sizes), n_obj=objectives, n_ieq_constr=1, xl=np.zeros(len(sizes)),
                            xu=np.asarray(sizes, dtype=float) - 1)
    algorithm = NSGA2(pop_size=population, sampling=IntegerRandomSampling(),
                      crossover=SBX(prob=1.0, eta=3.0, vtype=float, repair=RoundingRepair()),
                      mutation=PM(prob=1.0, eta=3.0, vtype=float, repair=RoundingRepair()),
                      eliminate_duplicates=True)
    start = time.perf_counter()
    minimize(problem, algorithm, ("n_eval", budget), seed=whole_number(seed, "seed", 0, 2**32 - 1), verbose=False)
    seconds = time.perf_counter() - start
    designs, values, infeasible = (np.concatenate(parts) for parts in zip(*log, strict=True))
    return designs, values, infeasible, seconds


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
    designs, values, infeasible, seconds = _run(sizes, bound, 1, evaluations, population, seed)
    if infeasible.all():
        return GeneticResult(None, np.inf, len(designs), seconds)
    best = np.flatnonzero(~infeasible)[np.argmin(values[~infeasible, 0])]
    return GeneticResult(tuple(int(i) for i in designs[best]), float(values[best, 0]), len(designs), seconds)


def nsga2_front(sizes, bounds, evaluations, population=40, seed=0):
    """NSGA-II on two objectives: the non-dominated feasible designs among all it evaluated.

    ``bounds(lo, hi) -> (objective_1, objective_2, infeasible)`` as for
    :func:`~ledlib.design.front.pareto_front`, called on single designs only; the other
    arguments as for :func:`nsga2_search`. Designs with equal objective pairs appear once.

    Returns
    -------
    GeneticFront

    Examples
    --------
    >>> def bounds(lo, hi):
    ...     return lo.sum(axis=1), 2 * (15 - hi[:, 0]) + (15 - hi[:, 1]) ** 2, hi.sum(axis=1) < 1
    >>> front = nsga2_front([16, 16], bounds, evaluations=400, population=20)
    >>> bool(np.all(np.diff(front.objective_1) > 0) and np.all(np.diff(front.objective_2) < 0))
    True
    """
    designs, values, infeasible, seconds = _run(sizes, bounds, 2, evaluations, population, seed)
    feasible = np.flatnonzero(~infeasible)
    order = feasible[np.lexsort((values[feasible, 1], values[feasible, 0]))]   # objective 1, then 2
    kept, least_2 = [], np.inf
    for k in order:                     # by objective 1 rising: non-dominated when objective 2 falls
        if values[k, 1] < least_2:
            kept.append(k)
            least_2 = values[k, 1]
    return GeneticFront(tuple(tuple(int(i) for i in designs[k]) for k in kept), values[kept, 0], values[kept, 1],
                        len(designs), seconds)


@dataclasses.dataclass(frozen=True)
class Comparison:
    """The bounded search's :class:`~ledlib.design.solve.Optimum` beside NSGA-II's :class:`GeneticResult`
    at the same number of evaluations (every box the search bounded, diving too, counts as one)."""

    ours: object
    genetic: GeneticResult

    @property
    def excess_kg(self):
        """How much heavier NSGA-II's best is than the proven optimum (inf: it met no feasible design)."""
        return self.genetic.objective - self.ours.objective

    @property
    def speedup(self):
        """NSGA-II's run time over the bounded search's (both on the same evaluator, in this process)."""
        return self.genetic.seconds / self.ours.seconds


def versus_nsga2(problem, population=40, seed=0, executor=None):
    """Solve an arm's :class:`~ledlib.design.problem.DesignProblem` and run NSGA-II on it for as many
    evaluations as the search bounded boxes, its dives' too (its exact evaluations are single-design
    boxes; a box's bound costs about an evaluation), each NSGA-II evaluation the exact one
    (:func:`~ledlib.design.bound.box_bound` on a single design).

    Returns
    -------
    Comparison

    Examples
    --------
    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> links = [{"sections": ["SHS 40x40x2 EN 10219", "SHS 50x50x2 EN 10219", "SHS 60x60x3 EN 10219"]}] * 4
    >>> c = versus_nsga2(design_problem(s, space_from_dict({"links": links}, s)), population=4)
    >>> c.ours.proven, c.excess_kg >= 0, c.genetic.evaluations >= c.ours.boxes + c.ours.dived
    (True, True, True)
    """
    from .bound import box_bound
    from .energy import settle
    from .solve import solve

    ours = solve(problem, executor)
    genetic = nsga2_search(problem.sizes, functools.partial(box_bound, problem), ours.boxes + ours.dived, population,
                           seed)
    if problem.every_drive_set and genetic.design is not None:  # its value may be a bound: the energy it attains
        genetic = dataclasses.replace(genetic, objective=settle(problem, genetic.design)[0])
    return Comparison(ours, genetic)
