"""The arm's Pareto fronts against brute force, the deflection bound against every design of a box,
``design --front``, and the bounded search against NSGA-II on a reduced space of the paper's arm."""

import csv
import io
import itertools
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from ledlib.cli import main
from ledlib.design.bound import relaxed_bounds
from ledlib.design.compliances import covered
from ledlib.design.evaluate import evaluate_designs
from ledlib.design.fronts import cycle_front, deflection_front, front_csv, front_rows, gear_levels, timed_problem
from ledlib.design.levels import lightest_over_levels, too_compliant
from ledlib.design.nsga import versus_nsga2
from ledlib.design.problem import design_problem
from ledlib.design.space import space_from_dict
from ledlib.sizing import load_structure
from ledlib.sizing.catalogs import load_catalogs
from ledlib.sizing.checks import pair_table

SECTIONS = ["SHS 40x40x2 EN 10219", "SHS 60x60x3 EN 10219", "SHS 80x80x4 EN 10210"]
CFRP = {"materials": ["cfrp_quasi_isotropic"], "section": "box_tube", "outer_m": [0.05, 0.05], "step_m": 0.01,
        "wall_m": [0.002, 0.002], "wall_step_m": 0.001}
BELT = {"belt_efficiency": 0.95, "belt_mass_kg": 0.3, "belt_inertia_kgm2": 1e-4, "belt_stiffness_Nm_per_rad": 2e4}


LINKS = [{"sections": SECTIONS[:2]}, {"sections": SECTIONS, "length_m": [0.40, 0.45], "length_step_m": 0.05} | CFRP,
         {"sections": SECTIONS[1:]}, {"sections": SECTIONS[:1]} | CFRP]
JOINTS = [{"joint": 4, "placements": ["joint", "base"]} | BELT]


def small_space(structure):
    """A few options per link, two upper-arm lengths, joint 4 at its joint or on the base: 128 designs."""
    return space_from_dict({"links": LINKS, "joints": JOINTS}, structure)


def toml_text(table):
    """A [design] table as TOML (lists of strings and numbers; a CFRP entry's material list)."""
    def value(v):
        return "[" + ", ".join(value(x) for x in v) + "]" if isinstance(v, list) else (
            f'"{v}"' if isinstance(v, str) else repr(v))
    return "[design]\n" + "".join(f"[[design.{key}]]\n" + "".join(f"{k} = {value(v)}\n" for k, v in entry.items())
                                  for key in ("links", "joints") for entry in table[key])


def brute_force_front(pairs):
    """The non-dominated objective pairs of a list, by comparing every pair with every other."""
    pairs = set(pairs)
    return sorted(a for a in pairs if not any(b[0] <= a[0] and b[1] <= a[1] and b != a for b in pairs))


def assert_no_dominated_point(front):
    points = list(zip(front.objective_1, front.objective_2, strict=True))
    for a, b in itertools.permutations(points, 2):
        assert not (a[0] <= b[0] and a[1] <= b[1]), f"{a} dominates {b}"


@pytest.fixture(scope="module")
def small():
    structure = load_structure()
    problem = design_problem(structure, small_space(structure), max_deflection_m=0.01)
    return structure, problem, deflection_front(problem)


def narrow_pairs(folder):
    """The pairs of the catalog's CSG gears of sizes 14 and 17 alone (four stiffnesses) and its motors, the catalog
    written to ``folder``: few enough gear stiffnesses per joint to try every combination."""
    header, *rows = Path("data/actuators/strain_wave_gears.csv").read_text().splitlines(keepends=True)
    (folder / "strain_wave_gears.csv").write_text(header + "".join(r for r in rows if re.match("CSG-(14|17)-", r)))
    shutil.copy("data/actuators/servo_motors.csv", folder)
    return pair_table(load_catalogs([str(folder)]))


@pytest.fixture(scope="module")
def narrow(tmp_path_factory):
    """The small space with :func:`narrow_pairs`, and its front."""
    structure = load_structure()
    problem = design_problem(structure, small_space(structure), narrow_pairs(tmp_path_factory.mktemp("catalog")),
                             max_deflection_m=0.01)
    return problem, deflection_front(problem)


def test_the_mass_deflection_front_is_the_brute_force_front(narrow):
    problem, front = narrow
    assert len(gear_levels(problem)) == 4
    assert_is_the_brute_force_front(problem, front)
    designs = [d[:12] for d in front.designs]
    assert len(designs) >= 3 and len(set(designs)) < len(designs)  # one design twice: a stiffer, heavier gear


def assert_is_the_brute_force_front(problem, front):
    """Every design at every gear stiffness of each pitch joint (its drive there the lightest pair that passes of
    the gears of that stiffness), compared with every other. A design that fails a check other than deflection or
    frequency at its lightest drives fails it with any (heavier drives load the arm more): those are left out."""
    designs = np.array(list(itertools.product(*map(range, problem.sizes))))
    lightest = evaluate_designs(problem, designs)
    designs = designs[lightest.feasible | too_compliant(lightest)]
    grid = np.array(list(itertools.product(gear_levels(problem), repeat=problem.n - 1)))
    least, most = (np.column_stack([np.full(len(grid), first), grid]) for first in (0.0, np.inf))
    C, G = len(designs), len(grid)
    e = evaluate_designs(problem, np.repeat(designs, G, axis=0), np.tile(least, (C, 1)), np.tile(most, (C, 1)))
    points = {}
    for c in range(C):
        ok = e.feasible[c * G:(c + 1) * G]
        points[tuple(designs[c])] = set(zip(e.moving_mass_kg[c * G:(c + 1) * G][ok].tolist(),
                                           e.deflection_m[c * G:(c + 1) * G][ok].tolist(), strict=True))
    expected = brute_force_front(set().union(*points.values()))
    assert front.proven
    assert list(zip(front.objective_1.tolist(), front.objective_2.tolist(), strict=True)) == expected
    assert_no_dominated_point(front)
    V = 3 * problem.n
    for design, m, d in zip(front.designs, front.objective_1, front.objective_2, strict=True):
        assert (m, d) in points[design[:V]]  # each point is its design's own figures


def test_the_deflection_bound_never_exceeds_a_design_of_its_box(small):
    _, problem, _ = small
    rng = np.random.default_rng(3)
    sizes = np.array(problem.sizes)
    for _ in range(10):
        a, b = (rng.integers(0, sizes) for _ in range(2))
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        mass, deflection, infeasible = relaxed_bounds(problem, lo[None], hi[None])
        box = np.array(list(itertools.product(*(range(x, y + 1) for x, y in zip(lo, hi, strict=True)))))
        e = evaluate_designs(problem, box)
        if infeasible[0]:
            assert not e.feasible.any()
        elif e.feasible.any():
            assert deflection[0] <= e.deflection_m[e.feasible].min() * (1 + 1e-12)
            assert mass[0] <= e.moving_mass_kg[e.feasible].min() * (1 + 1e-12)


def test_a_box_no_better_than_the_front_met_holds_no_design_better_than_it(small):
    """Bounded with a front, a box is called infeasible only when each of its designs (at its levels) is no
    better than a front point in both, and its bounds stay below every design that is better."""
    _, problem, front = small
    rng = np.random.default_rng(5)
    sizes, met = np.array(problem.sizes), (front.objective_1, front.objective_2)
    raised = 0
    for _ in range(12):
        a, b = (rng.integers(0, sizes) for _ in range(2))
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        box = np.array(list(itertools.product(*(range(x, y + 1) for x, y in zip(lo, hi, strict=True)))))
        mass, feasible, least = lightest_over_levels(problem, box)
        deflection = evaluate_designs(problem, box, least).deflection_m
        better = feasible & ~covered(met, mass, deflection)
        low_1, low_2, infeasible = relaxed_bounds(problem, lo[None], hi[None], met)
        plain = relaxed_bounds(problem, lo[None], hi[None])
        assert not (infeasible[0] and better.any())
        if better.any():
            assert low_1[0] <= mass[better].min() * (1 + 1e-12) and low_2[0] <= deflection[better].min() * (1 + 1e-12)
        raised += bool(infeasible[0] and not plain[2][0]) + bool(low_2[0] > plain[1][0])
    assert raised >= 1  # the front changed some box's bound: the test exercises it


def test_the_mass_cycle_time_front_is_the_brute_force_front_over_designs_and_move_times(small):
    """At 0.6 s no design is feasible (the gears' speed ratings: kinematic, whatever the masses), at 0.7 s
    8 of 128: here the lightest design is also the fastest, a front of one point, as brute force says."""
    structure, _, _ = small
    timed = timed_problem(structure, small_space(structure), [0.7, 0.6], max_deflection_m=0.01)
    points = []
    for level, (problem, cycles) in enumerate(zip(timed.problems, timed.cycles_s, strict=True)):
        designs = np.array(list(itertools.product(*map(range, problem.sizes))))
        e = evaluate_designs(problem, designs)
        for design, mass in zip(designs[e.feasible], e.moving_mass_kg[e.feasible], strict=True):
            points.append((float(mass), cycles[tuple(int(i) for i in design[4:8])]))
        assert level == 0 or min(cycles.values()) > min(timed.cycles_s[level - 1].values())  # slower levels
    expected = brute_force_front(points)
    front = cycle_front(timed)
    assert front.proven and len(points) == 8 and timed.move_times_s == (0.6, 0.7)
    assert list(zip(front.objective_1.tolist(), front.objective_2.tolist(), strict=True)) == expected
    assert_no_dominated_point(front)
    rows = front_rows(timed.problems[0], front, timed)
    assert [r["move_time_s"] for r in rows] == [timed.move_times_s[d[-1]] for d in front.designs]


def test_design_front_writes_one_row_per_front_point(small, tmp_path, capsys):
    _, problem, front = small
    space = tmp_path / "space.toml"
    space.write_text(toml_text({"links": LINKS, "joints": JOINTS}))
    out = tmp_path / "front.csv"
    assert main(["design", "--space", str(space), "--max-deflection-mm", "10", "--front", str(out)]) == 0
    assert "wrote the mass-deflection front to" in capsys.readouterr().out
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert len(rows) == len(front.designs) >= 3
    assert [float(r["moving_mass_kg"]) for r in rows] == front.objective_1.tolist()
    assert [float(r["tool_deflection_m"]) for r in rows] == front.objective_2.tolist()
    assert {r["link2_length_m"] for r in rows} <= {"0.4", "0.45"} and rows[0]["joint4_placement"] in ("joint", "base")
    assert front_csv(front_rows(problem, front)) == out.read_text()
    levels = [[float(r[f"joint{j}_min_gear_stiffness_Nm_per_rad"]) for j in range(1, 5)] for r in rows]
    e = evaluate_designs(problem, np.array(front.designs)[:, :12], levels)  # the design, its levels: the point
    assert e.feasible.all() and e.moving_mass_kg.tolist() == front.objective_1.tolist()
    assert e.deflection_m.tolist() == front.objective_2.tolist() and any(map(any, levels))


def test_the_bounded_search_is_proven_and_at_least_as_light_as_nsga2_on_a_reduced_paper_space():
    structure = load_structure()
    link = {"materials": ["aluminium_6061", "cfrp_quasi_isotropic"], "section": "box_tube", "outer_m": [0.04, 0.12],
            "step_m": 0.08, "wall_m": [0.002, 0.008], "wall_step_m": 0.002, "sections": SECTIONS}
    joints = [{"joint": j, "placements": ["joint", "base"]} | BELT for j in (3, 4)]
    problem = design_problem(structure, space_from_dict({"links": [link] * 4, "joints": joints}, structure))
    comparison = versus_nsga2(problem, population=20)
    assert problem.space.count() > 50 * comparison.ours.boxes   # a space NSGA-II cannot just enumerate
    assert comparison.ours.proven and comparison.ours.gap == 0
    assert comparison.genetic.evaluations >= comparison.ours.boxes
    assert comparison.genetic.objective >= comparison.ours.objective
    found = evaluate_designs(problem, [comparison.ours.design])
    assert found.feasible[0] and found.objective[0] == comparison.ours.objective
