"""The arm's evaluator against the sizing itself, the bound against exact evaluations, B&B against brute force."""

import dataclasses
import functools
import itertools
import pickle
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from ledlib.design.bound import box_bound, relaxed_bound
from ledlib.design.evaluate import evaluate_designs
from ledlib.design.problem import design_problem
from ledlib.design.search import branch_and_bound
from ledlib.design.space import load_space, space_from_dict
from ledlib.sizing import load_structure
from ledlib.sizing.arm import case_trajectories, size_arm
from ledlib.sizing.catalogs import load_catalogs

SECTIONS = ["SHS 40x40x2 EN 10219", "SHS 60x60x3 EN 10219", "SHS 80x80x4 EN 10210"]


@pytest.fixture(scope="module", params=["mass", "energy"])
def small(request):
    """Steel sections or a CFRP tube per link, two upper-arm lengths, joint 4 at its joint or on the base."""
    return _small_problem(request.param)


def _small_problem(objective):
    structure = load_structure()
    cfrp = {"materials": ["cfrp_quasi_isotropic"], "section": "box_tube", "outer_m": [0.05, 0.05], "step_m": 0.01,
            "wall_m": [0.002, 0.002], "wall_step_m": 0.001}
    links = [{"sections": SECTIONS[:2]}, {"sections": SECTIONS} | cfrp, {"sections": SECTIONS[1:]},
             {"sections": SECTIONS[:1]} | cfrp]
    links[1] |= {"length_m": [0.35, 0.4], "length_step_m": 0.05}
    joints = [{"joint": 4, "placements": ["joint", "base"], "belt_efficiency": 0.95, "belt_mass_kg": 0.3,
               "belt_inertia_kgm2": 1e-4, "belt_stiffness_Nm_per_rad": 2e4}]
    space = space_from_dict({"links": links, "joints": joints}, structure)
    return design_problem(structure, space, max_deflection_m=0.004, objective=objective)


def test_the_paper_arm_as_given_is_sized_as_the_sizing_sizes_it():
    s = load_structure()
    problem = design_problem(s, space_from_dict({}, s))
    e = evaluate_designs(problem, [[0] * 12])
    result = size_arm(s, case_trajectories(s.robot), load_catalogs(["data/actuators"]))
    assert e.feasible[0]  # the evaluator's drives are the sizing's, with the same tightest margins
    gears = [sel.gear for sel in result.selections]
    assert [str(problem.pairs[j][0].gear[c]) for j, c in enumerate(e.choice[0])] == gears
    np.testing.assert_allclose(e.drive_margin[0], [sel.tightest_margin for sel in result.selections], rtol=1e-12)
    # moving mass by hand: the file's tubes, the carried drives of joints 2-4, the frozen bodies (0.8 + 0.3 kg)
    tubes = s.tube_masses_kg().sum()
    drives = sum(sel.drive_mass_kg for sel in result.selections[1:])
    assert e.moving_mass_kg[0] == pytest.approx(tubes + drives + 1.1, rel=1e-12)


def test_the_bound_never_exceeds_any_design_of_a_box(small):
    rng = np.random.default_rng(7)
    sizes = np.array(small.sizes)
    for _ in range(8):
        a, b = (rng.integers(0, sizes) for _ in range(2))
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        low, infeasible = relaxed_bound(small, lo[None], hi[None])
        box = np.array(list(itertools.product(*(range(x, y + 1) for x, y in zip(lo, hi, strict=True)))))
        exact = evaluate_designs(small, box)
        if exact.feasible.any():
            assert not infeasible[0]
            assert low[0] <= exact.objective[exact.feasible].min() + 1e-12
        single = box_bound(small, box[:5], box[:5])
        np.testing.assert_array_equal(single[1], ~exact.feasible[:5])  # exact on single designs
        np.testing.assert_array_equal(single[0], exact.objective[:5])


def test_the_energy_relaxation_of_a_single_design_is_its_energy():
    # every sample's least work is exact in the masses, so on one design at its lightest drives the bound
    # loses nothing (a bound over blocks of samples lost 0.4 % where the power changes sign, and proved nothing);
    # over every drive set (heavier drives in the box too) it may only be lower
    small = _small_problem("energy")
    designs = np.random.default_rng(3).integers(0, small.sizes, (64, len(small.sizes)))
    exact = evaluate_designs(small, designs)
    assert exact.feasible.sum() > 10
    low, _ = relaxed_bound(dataclasses.replace(small, gear_levels=False), designs, designs)
    np.testing.assert_allclose(low[exact.feasible], exact.objective[exact.feasible], rtol=1e-12)
    low, _ = relaxed_bound(small, designs, designs)
    assert (low[exact.feasible] <= exact.objective[exact.feasible] * (1 + 1e-12)).all()


def test_branch_and_bound_finds_the_brute_force_optimum(small):
    designs = np.array(list(itertools.product(*(range(k) for k in small.sizes))))
    exact = evaluate_designs(small, designs)
    assert 0 < exact.feasible.sum() < len(designs)  # the checks decide something here
    best = int(np.argmin(exact.objective))
    result = branch_and_bound(small.sizes, functools.partial(box_bound, small))
    assert result.proven and result.gap == 0
    assert result.objective == exact.objective[best]
    ties = designs[exact.objective == exact.objective[best]]  # energy: link 1 spins on its own axis, no work
    assert list(result.design) in ties.tolist()
    assert result.evaluated + result.pruned == result.total == len(designs)
    with ThreadPoolExecutor(2) as pool:  # batches shared out give the same optimum
        again = branch_and_bound(small.sizes, functools.partial(box_bound, small), executor=pool, batch=8, chunk=3)
    assert (again.objective, again.proven) == (result.objective, True) and list(again.design) in ties.tolist()


def test_the_bound_pickles_for_a_worker(small):
    bound = pickle.loads(pickle.dumps(functools.partial(box_bound, small)))
    lo, hi = np.zeros((1, 12), int), np.array([small.sizes]) - 1
    np.testing.assert_array_equal(bound(lo, hi)[0], box_bound(small, lo, hi)[0])


def test_the_paper_space_counts_its_designs():
    s = load_structure()
    space = load_space("data/design/paper_arm_space.toml", s)
    assert space.count() == 151**4 * 3 * 3 * 2 * 2
