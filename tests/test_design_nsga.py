"""pymoo's NSGA-II on the toy problem: deterministic, and never better than the proven optimum."""

import re

import numpy as np
import pytest
from toy_design import every_design, toy

from ledlib import LedlibError
from ledlib.design.front import pareto_front
from ledlib.design.nsga import nsga2_front, nsga2_search
from ledlib.design.search import branch_and_bound


def test_the_bounded_search_is_at_least_as_light_as_nsga2_at_equal_evaluations():
    problem = toy(5, parts=5, k=6)
    designs, mass, _, feasible = every_design(problem)
    optimum = mass[feasible].min()
    ours = branch_and_bound(problem.sizes, problem.mass_bound(), batch=16)
    assert ours.proven and ours.objective == optimum
    # NSGA-II gets as many design evaluations as the search bounded boxes (each box one bound call)
    theirs = nsga2_search(problem.sizes, problem.mass_bound(), evaluations=ours.boxes, seed=1)
    assert theirs.evaluations >= ours.boxes
    assert theirs.design is not None and theirs.objective >= ours.objective
    n = np.flatnonzero((designs == theirs.design).all(axis=1))[0]
    assert feasible[n] and mass[n] == theirs.objective          # what it reports is that design's own


def test_a_fixed_seed_gives_the_same_run():
    problem = toy(6, parts=5, k=6)
    first, second = (nsga2_search(problem.sizes, problem.mass_bound(), evaluations=200, seed=3) for _ in range(2))
    assert (first.design, first.objective, first.evaluations) == (second.design, second.objective,
                                                                  second.evaluations)


def test_no_feasible_design_met_is_reported_as_none():
    problem = toy(1, parts=3, k=6, share=1.01)
    found = nsga2_search(problem.sizes, problem.mass_bound(), evaluations=50, population=10)
    assert found.design is None and found.objective == np.inf and found.evaluations >= 50


def test_nsga2s_front_never_beats_the_exact_front():
    problem = toy(4, parts=4, k=6)
    exact = pareto_front(problem.sizes, problem.two_bounds(), batch=64)
    theirs = nsga2_front(problem.sizes, problem.two_bounds(), evaluations=400, seed=2)
    assert exact.proven and len(theirs.designs) >= 2 and theirs.evaluations >= 400
    points = list(zip(exact.objective_1, exact.objective_2, strict=True))
    for m, c in zip(theirs.objective_1, theirs.objective_2, strict=True):
        assert any(a <= m and b <= c for a, b in points)       # some exact point is at least as good in both
    designs, mass, compliance, feasible = every_design(problem)
    for design, m, c in zip(theirs.designs, theirs.objective_1, theirs.objective_2, strict=True):
        n = np.flatnonzero((designs == design).all(axis=1))[0]
        assert feasible[n] and (mass[n], compliance[n]) == (m, c)


@pytest.mark.parametrize("evaluations, message", [("x", "'x' is not a number"), (2.5, "2.5 must be a whole number"),
                                                  (1e300, "must be a whole number from 1 to")])
def test_a_bad_budget_is_a_one_line_error(evaluations, message):
    problem = toy(1, parts=3, k=6)
    with pytest.raises(LedlibError, match=rf"^evaluations: .*{re.escape(message)}"):
        nsga2_search(problem.sizes, problem.mass_bound(), evaluations=evaluations)
