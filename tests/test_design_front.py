"""The Pareto front by one bounded search against brute force on small spaces."""

import pytest
from toy_design import every_design, toy

from ledlib import LedlibError
from ledlib.design.front import pareto_front


def brute_force_front(problem):
    """The non-dominated (mass, compliance) pairs of the feasible designs, by comparing every pair."""
    _, mass, compliance, feasible = every_design(problem)
    points = set(zip(mass[feasible].tolist(), compliance[feasible].tolist(), strict=True))
    return sorted(p for p in points
                  if not any(q[0] <= p[0] and q[1] <= p[1] and q != p for q in points))


@pytest.mark.parametrize("seed", range(4))
def test_the_front_is_the_brute_force_front(seed):
    problem = toy(seed, parts=4, k=5)
    expected = brute_force_front(problem)
    front = pareto_front(problem.sizes, problem.two_bounds(), batch=16, chunk=8)
    assert front.proven and len(expected) >= 3          # a front, not a single point
    assert list(zip(front.objective_1.tolist(), front.objective_2.tolist(), strict=True)) == expected
    assert front.evaluated + front.pruned == front.total
    # each design is feasible and has the objectives reported, by the plain sums
    designs, mass, compliance, feasible = every_design(problem)
    index = {tuple(d): n for n, d in enumerate(designs.tolist())}
    for design, m, c in zip(front.designs, front.objective_1, front.objective_2, strict=True):
        n = index[design]
        assert feasible[n] and (mass[n], compliance[n]) == (m, c)


def test_nothing_feasible_gives_an_empty_proven_front():
    problem = toy(1, parts=3, k=4, share=1.01)
    assert not every_design(problem)[3].any()
    front = pareto_front(problem.sizes, problem.two_bounds())
    assert front.designs == () and front.proven and front.boxes == 1


def test_a_search_stopped_early_marks_the_front_unproven():
    problem = toy(2, parts=4, k=5)
    front = pareto_front(problem.sizes, problem.two_bounds(), batch=4, max_boxes=20)
    assert not front.proven


def test_sizes_are_checked():
    with pytest.raises(LedlibError, match="at least one choice"):
        pareto_front([3, 0], toy(1, parts=2, k=3).two_bounds())
