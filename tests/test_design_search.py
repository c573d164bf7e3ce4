"""Branch and bound against brute-force enumeration on synthetic arm-like monotone problems."""

import itertools
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from ledlib import LedlibError
from ledlib.design.search import branch_and_bound


class ArmLike:
    """V links, each with ``k`` sections sorted by weight; section strength rises with weight; link i must
    bear ``base_i + Σ_{j>i} weight_j`` (a heavier distal link loads the proximal ones: mixed monotonicity)."""

    def __init__(self, seed, V=4, k=6, slack=1.0):
        rng = np.random.default_rng(seed)
        self.weight = np.cumsum(rng.uniform(0.2, 1.0, (V, k)), axis=1)
        self.strength = np.cumsum(rng.uniform(0.5, 2.5, (V, k)), axis=1)
        self.base = rng.uniform(0.5, 2.0, V) * slack
        self.V, self.k = V, k

    def bound(self, lo, hi):
        rows = np.arange(self.V)
        w_lo = self.weight[rows, lo]                       # the lightest of each range
        load = self.base + np.cumsum(w_lo[:, ::-1], axis=1)[:, ::-1] - w_lo    # the least loads
        return w_lo.sum(axis=1), np.any(self.strength[rows, hi] < load, axis=1)   # the strongest sections

    def brute_force(self):
        designs = np.array(list(itertools.product(range(self.k), repeat=self.V)))
        value, infeasible = self.bound(designs, designs)
        if infeasible.all():
            return None, np.inf
        best = np.flatnonzero(~infeasible)[np.argmin(value[~infeasible])]
        return tuple(int(i) for i in designs[best]), float(value[best])


@pytest.mark.parametrize("dives", [0, 1, 32])
@pytest.mark.parametrize("seed", range(12))
def test_the_proven_optimum_is_the_brute_force_optimum(seed, dives):
    problem = ArmLike(seed)
    design, value = problem.brute_force()
    result = branch_and_bound([problem.k] * problem.V, problem.bound, batch=8, chunk=4, dives=dives)
    assert (result.dived > 0) == (dives > 0)
    assert result.proven and result.objective == value
    if design is not None:
        assert result.gap == 0.0
        # ties aside, the design itself: its objective is the optimum and it is feasible
        lo = np.array([result.design])
        v, bad = problem.bound(lo, lo)
        assert v[0] == value and not bad[0]
    assert result.evaluated + result.pruned == result.total == problem.k**problem.V
    assert result.evaluated < result.total          # it did prune


def test_no_feasible_design_is_proven_too():
    problem = ArmLike(3, slack=50.0)
    assert problem.brute_force() == (None, np.inf)
    result = branch_and_bound([problem.k] * problem.V, problem.bound)
    assert result.design is None and result.proven and result.gap == np.inf
    assert result.pruned + result.evaluated == result.total


def test_an_executor_gives_the_same_result_as_the_serial_run():
    problem = ArmLike(7, V=5, k=7)
    serial = branch_and_bound([problem.k] * problem.V, problem.bound, batch=16, chunk=5)
    with ThreadPoolExecutor(2) as pool:
        parallel = branch_and_bound([problem.k] * problem.V, problem.bound, executor=pool, batch=16, chunk=5)
    assert parallel == serial


def test_a_search_stopped_early_reports_its_gap():
    problem = ArmLike(5, V=5, k=8)
    full = branch_and_bound([problem.k] * problem.V, problem.bound, batch=4)
    early = branch_and_bound([problem.k] * problem.V, problem.bound, batch=4, max_boxes=260)
    assert not early.proven and early.boxes >= 260 and early.design is not None
    assert early.gap > 0 and early.gap >= early.objective - full.objective >= 0.0
    nothing_yet = branch_and_bound([problem.k] * problem.V, problem.bound, batch=4, max_boxes=60, dives=0)
    assert nothing_yet.design is None and nothing_yet.gap == np.inf and not nothing_yet.proven


def test_sizes_are_checked():
    with pytest.raises(LedlibError, match="at least one choice"):
        branch_and_bound([3, 0], lambda lo, hi: (lo.sum(axis=1), lo[:, 0] < 0))


def test_a_flat_objective_is_proven_within_its_tolerance_not_enumerated():
    # the first variable alone sets the objective (as a section that does no work sets no energy), and
    # the bound of a box is rounded below it by 1e-13 per choice left, as interval sums are: ties everywhere
    def bound(lo, hi):
        return lo[:, 0] + 1.0 - 1e-13 * (hi - lo).sum(axis=1), hi[:, 0] < 2

    sizes = [6] * 6
    proven = branch_and_bound(sizes, bound, batch=8)
    assert proven.proven and proven.objective == 3.0 and proven.design[0] == 2
    assert 0 < proven.gap <= 1e-9 * 3.0
    exact = branch_and_bound(sizes, bound, batch=8, rtol=0.0, max_boxes=2_000)
    assert not exact.proven and exact.gap > 0   # without the tolerance it enumerates the 6**5 ties
    assert exact.boxes > 10 * proven.boxes


def test_the_variables_named_first_are_split_first():
    # the bound of a box holding both choices of variable 0 is 10 too low; split first, it is met at once
    def bound(lo, hi):
        return 1.0 * lo[:, 1] + 5.0 * lo[:, 0] - 10.0 * (hi[:, 0] > lo[:, 0]), np.zeros(len(lo), bool)

    late = branch_and_bound([2, 64], bound, batch=1, dives=0)
    early = branch_and_bound([2, 64], bound, batch=1, dives=0, first=[0])
    assert late.objective == early.objective == 0.0 and late.proven and early.proven
    assert early.boxes < late.boxes
