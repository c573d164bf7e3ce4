"""Gear stiffness levels: the staged search against every combination, the B&B over levels against all designs,
the bound against the exact value over levels, and ``size`` reproducing a design that needs a stiffer gear."""

import csv
import functools
import io
import itertools
import tomllib
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from test_design_command import SPACE
from test_design_fronts import assert_is_the_brute_force_front, narrow_pairs

from ledlib.cli import main
from ledlib.design.bound import box_bound, relaxed_bound
from ledlib.design.compliances import combinations
from ledlib.design.evaluate import evaluate_designs
from ledlib.design.fronts import deflection_front
from ledlib.design.levels import lightest_over_levels
from ledlib.design.problem import design_problem
from ledlib.design.search import branch_and_bound
from ledlib.design.solve import solve
from ledlib.design.space import space_from_dict
from ledlib.sizing import load_structure

LEVEL_LINE = '"min_gear_stiffness_Nm_per_rad" = 13000.0'
LIMIT_M = 0.0025  # the lightest drives of this space keep 1 of its 8 designs within it; stiffer gears all 8


@pytest.fixture(scope="module")
def tiny():
    s = load_structure()
    problem = design_problem(s, space_from_dict(tomllib.loads(SPACE)["design"], s), max_deflection_m=LIMIT_M)
    designs = np.array(list(itertools.product(*(range(k) for k in problem.sizes))))
    return problem, designs, lightest_over_levels(problem, designs)


def every_level(problem):
    """Every combination of the catalog's gear stiffnesses (and 0) at joints 2..n, joint 1 at 0: (L, n)."""
    K = problem.stiffness_Nm_per_rad
    levels = np.r_[0.0, np.unique(K[np.isfinite(K)])]
    return np.array([(0.0, *c) for c in itertools.product(levels, repeat=problem.n - 1)])


@pytest.mark.parametrize("k", [0, 6])
def test_the_staged_levels_give_the_least_mass_of_every_combination(tiny, k):
    problem, designs, (objective, feasible, least) = tiny
    combos = every_level(problem)
    e = evaluate_designs(problem, np.tile(designs[k], (len(combos), 1)), combos)
    assert e.feasible.any() and not e.feasible[0]  # the lightest drives fail, stiffer gears pass
    assert feasible[k] and objective[k] == e.objective.min()
    again = evaluate_designs(problem, designs[k:k + 1], least[k:k + 1])
    assert again.feasible[0] and again.objective[0] == objective[k]


def test_the_search_over_levels_finds_the_least_over_every_design(tiny):
    problem, designs, (objective, feasible, _) = tiny
    lightest = evaluate_designs(problem, designs)
    assert feasible.all() and lightest.feasible.sum() == 1
    assert objective.min() < lightest.objective.min() - 0.5  # a stiffer gear saves a kilogram here
    result = branch_and_bound(problem.sizes, functools.partial(box_bound, problem))
    assert result.proven and result.objective == objective.min()
    assert list(result.design) in designs[objective == objective.min()].tolist()
    with ThreadPoolExecutor(2) as pool:  # the incumbent passed to each chunk's bound: the same optimum
        again = branch_and_bound(problem.sizes, functools.partial(box_bound, problem), executor=pool, batch=2,
                                 chunk=1, dives=0, with_cutoff=True)
    assert again.proven and again.objective == objective.min()
    found = solve(problem)
    assert found.proven and found.objective == objective.min()
    e = evaluate_designs(problem, [found.design], [found.gear_levels])
    assert e.feasible[0] and e.objective[0] == found.objective


def test_the_relaxation_never_exceeds_the_lightest_over_levels_of_a_box(tiny):
    problem, designs, (objective, _, _) = tiny
    ranges = [list(itertools.combinations_with_replacement(range(k), 2)) for k in problem.sizes]
    for box in itertools.product(*ranges):
        lo, hi = np.array([b[0] for b in box]), np.array([b[1] for b in box])
        inside = np.all((designs >= lo) & (designs <= hi), axis=1)
        low, infeasible = relaxed_bound(problem, lo[None], hi[None])
        assert not infeasible[0] and low[0] <= objective[inside].min() + 1e-12


def test_the_mass_deflection_front_holds_the_designs_only_stiffer_gears_make_feasible(tmp_path):
    s = load_structure()
    problem = design_problem(s, space_from_dict(tomllib.loads(SPACE)["design"], s), narrow_pairs(tmp_path),
                             max_deflection_m=LIMIT_M)
    designs = np.array(list(itertools.product(*(range(k) for k in problem.sizes))))
    objective, feasible, _ = lightest_over_levels(problem, designs)
    assert evaluate_designs(problem, designs).feasible.sum() < feasible.sum()  # stiffer gears make designs pass
    front = deflection_front(problem)
    assert_is_the_brute_force_front(problem, front)
    assert front.objective_1[0] == objective.min() and len(front.designs) >= 2


def test_size_reproduces_a_design_that_needs_a_stiffer_gear(tmp_path, capsys):
    (tmp_path / "space.toml").write_text(SPACE)
    paths = {k: tmp_path / f"design.{k}" for k in ("toml", "csv")}
    assert main(["design", "--space", str(tmp_path / "space.toml"), "--max-deflection-mm", str(LIMIT_M * 1000),
                 "--toml", str(paths["toml"]), "--csv", str(paths["csv"])]) == 0
    assert "its gear at least 13,000 N·m/rad stiff" in capsys.readouterr().out
    drives = tomllib.loads(paths["toml"].read_text())["sizing"]["drives"]
    assert [d.get("min_gear_stiffness_Nm_per_rad", 0) for d in drives] == [0, 0, 13000.0, 0]
    rows = [r for r in csv.DictReader(io.StringIO(paths["csv"].read_text())) if r["row"] == "joint"]
    assert [float(r["min_gear_stiffness_Nm_per_rad"]) for r in rows] == [0, 0, 13000.0, 0]
    assert main(["size", "--robot", str(paths["toml"]), "--csv", str(tmp_path / "size.csv")]) == 0
    sized = list(csv.DictReader(io.StringIO((tmp_path / "size.csv").read_text())))
    assert [(r["gear"], r["motor"]) for r in sized] == [(r["gear"], r["motor"]) for r in rows]
    unlimited = paths["toml"].read_text().replace(LEVEL_LINE, "")
    assert unlimited != paths["toml"].read_text()
    (tmp_path / "soft.toml").write_text(unlimited)  # without the level the sizing takes joint 3's softer gear
    assert main(["size", "--robot", str(tmp_path / "soft.toml"), "--csv", str(tmp_path / "soft.csv")]) == 0
    soft = list(csv.DictReader(io.StringIO((tmp_path / "soft.csv").read_text())))
    assert soft[2]["gear"] != sized[2]["gear"]


@pytest.mark.parametrize("value, message", [("-1.0", "min_gear_stiffness_Nm_per_rad"),
                                            ('"stiff"', "min_gear_stiffness_Nm_per_rad"),
                                            ("nan", "min_gear_stiffness_Nm_per_rad")])
def test_a_bad_least_gear_stiffness_is_one_line_naming_it(tmp_path, capsys, value, message):
    (tmp_path / "space.toml").write_text(SPACE)
    assert main(["design", "--space", str(tmp_path / "space.toml"), "--max-deflection-mm", str(LIMIT_M * 1000),
                 "--toml", str(tmp_path / "d.toml")]) == 0
    text = (tmp_path / "d.toml").read_text().replace(LEVEL_LINE, f'"min_gear_stiffness_Nm_per_rad" = {value}')
    assert LEVEL_LINE not in text
    (tmp_path / "bad.toml").write_text(text)
    capsys.readouterr()
    assert main(["size", "--robot", str(tmp_path / "bad.toml")]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1


def test_combinations_of_no_rows_are_empty_not_an_error():
    # a stage of the levels search whose branches are all pruned asks for none (a ValueError once)
    mass, deflection = combinations(np.zeros(0), np.zeros((0, 2)), [np.zeros((0, 3))] * 2, [np.zeros((0, 3))] * 2)
    assert mass.shape == deflection.shape == (0, 9)
