"""The energy objective over every drive set: the work's subgradient, a heavier drive that does less work, the proof."""

import dataclasses
import itertools

import numpy as np
import pytest
from test_design_command import SPACE
from test_design_optimum import _small_problem

from ledlib.cli import main
from ledlib.design.energy import energy_values, work_gradient
from ledlib.design.evaluate import _energy, evaluate_designs, thetas
from ledlib.design.levels import lightest_over_levels, too_compliant
from ledlib.design.problem import design_problem
from ledlib.design.solve import solve
from ledlib.design.space import space_from_dict
from ledlib.sizing import load_structure
from ledlib.sizing.trajectory import Trajectory


def test_the_work_gradient_lies_between_the_energys_one_sided_differences():
    # E is convex in each mass: its backward difference <= any subgradient <= its forward difference
    small = _small_problem("energy")
    designs = np.random.default_rng(5).integers(0, small.sizes, (24, len(small.sizes)))
    e = evaluate_designs(small, designs)
    g = work_gradient(small, designs, e)
    options, lengths, placements = small.split(designs)
    base, h, checked = small.base(placements), 1e-3, 0
    for c in np.flatnonzero(e.feasible):
        geometry = small.geometry[tuple(int(k) for k in lengths[c])]
        theta, _ = thetas(small, geometry, options[[c]], e.drive_kg[[c]], base[[c]])
        for j, seat in enumerate(small.structure.drives):
            if not seat.on_link or base[c, j]:  # no drive mass carried: none to change
                assert g[c, j] == 0
                continue
            step = np.zeros_like(theta)
            step[0, small.n + seat.on_link - 1] = h
            back, here, ahead = (float(_energy(small, geometry, theta + k * step, base[[c]])[0]) for k in (-1, 0, 1))
            assert (here - back) / h - 1e-7 <= g[c, j] <= (ahead - here) / h + 1e-7, (c, j)
            checked += 1
    assert checked > 10 and (g[e.feasible] > 0.1).any()


def _counterweight_cycle():
    """A slow cycle where the paper arm's upper arm lifts the tool ahead of the shoulder and lowers the elbow
    behind it: the elbow's mass (drive 3's) is a counterweight."""
    t = np.linspace(0.0, 2.0, 201)
    q, qd, qdd = (np.zeros((len(t), 4)) for _ in range(3))
    amplitude, w = 0.4, np.pi
    q[:, 1] = -1.5 + amplitude * (1 - np.cos(w * t)) / 2
    qd[:, 1] = amplitude * w * np.sin(w * t) / 2
    qdd[:, 1] = amplitude * w**2 * np.cos(w * t) / 2
    q[:, 2] = -2.5
    return Trajectory("counterweight", t, q, qd, qdd, np.zeros(q.shape, bool))


def _counterweight_problem():
    """The paper's arm alone on :func:`_counterweight_cycle`."""
    s, cycle = load_structure(), _counterweight_cycle()
    problem = design_problem(s, space_from_dict({}, s), objective="energy", duty_cycles=lambda robot: [cycle],
                             max_deflection_m=1.0)
    return dataclasses.replace(problem, frequency_rad_s=0.0)  # a slow cycle: no bandwidth asked


def test_a_heavier_drive_that_does_less_work_leaves_the_energy_unproven():
    problem, design = _counterweight_problem(), [0] * 12
    lightest = evaluate_designs(problem, [design])
    assert lightest.feasible[0] and work_gradient(problem, [design], lightest)[0, 2] < 0
    K = problem.stiffness_Nm_per_rad
    grid = np.array([(0.0, 0.0, k3, k4) for k3, k4 in itertools.product(np.r_[0.0, np.unique(K[np.isfinite(K)])],
                                                                           repeat=2)])
    every = evaluate_designs(problem, np.tile(design, (len(grid), 1)), grid)
    heavier = every.feasible & (every.drive_kg[:, 2] > lightest.drive_kg[0, 2])
    assert (every.objective[heavier] < lightest.objective[0]).any()  # the lightest drives are not the least work
    found = solve(problem)
    assert not found.proven and found.gap > 0.1
    assert found.objective <= every.objective.min()  # the least found over those drives, at least
    attained = evaluate_designs(problem, [design], [found.gear_levels]).objective[0]
    assert attained == found.objective
    lower = found.objective - found.gap
    assert lower <= every.objective[every.feasible].min()  # the bound holds under every drive set tried


@pytest.mark.parametrize("deflection_mm", [4.0, 2.5])
def test_the_least_energy_over_every_drive_set_by_brute_force(deflection_mm):
    # every design of a small space, each at its lightest drives and at stiffer gears (heavier drives): none does
    # less work than the proven optimum, which its design attains with the drives it says
    problem = dataclasses.replace(_small_problem("energy"), max_deflection_m=deflection_mm / 1000)
    designs = np.array(list(itertools.product(*(range(k) for k in problem.sizes))))
    lightest = evaluate_designs(problem, designs)
    compliant = too_compliant(lightest)
    levels = np.array([(0.0, *k) for k in itertools.product([0.0, 23000.0, 230000.0], repeat=3)])
    rows = np.flatnonzero(lightest.feasible | compliant)
    tried = evaluate_designs(problem, np.repeat(designs[rows], len(levels), axis=0), np.tile(levels, (len(rows), 1)))
    found = solve(problem)
    assert found.proven
    assert found.objective <= tried.objective.min() * (1 + 1e-12)
    assert found.objective <= lightest.objective.min() * (1 + 1e-12)
    e = evaluate_designs(problem, [found.design], [found.gear_levels] if found.gear_levels else None)
    assert e.feasible[0] and e.objective[0] == found.objective
    value, _ = energy_values(problem, designs[rows], np.zeros(len(rows)))
    assert (value <= tried.objective.reshape(len(rows), -1).min(axis=1) * (1 + 1e-12)).all()
    if deflection_mm == 2.5:  # here stiffer gears make designs pass that the lightest drives leave too compliant
        assert compliant.sum() > 0 and np.isfinite(tried.objective.reshape(len(rows), -1)[compliant[rows]]).any()


def test_the_command_says_the_energy_is_unproven_and_why_its_drive_is_heavier(tmp_path, capsys):

    cycle = _counterweight_cycle()
    columns = ["t_s", *(f"{k}{j}" for k in ("q", "qd", "qdd") for j in range(1, 5))]
    rows = np.column_stack([cycle.t_s, cycle.q, cycle.qd, cycle.qdd])
    lines = [",".join(columns), *(",".join(f"{v:.17g}" for v in r) for r in rows)]
    (tmp_path / "cycle.csv").write_text("\n".join(lines) + "\n")
    (tmp_path / "space.toml").write_text(SPACE)
    assert main(["design", "--objective", "energy", "--space", str(tmp_path / "space.toml"), "--trajectory",
                 str(tmp_path / "cycle.csv"), "--bandwidth-rad-s", "1", "--max-deflection-mm", "100"]) == 0
    out = capsys.readouterr().out
    assert "least-energy design of" in out and "not proven (gap " in out
    assert "(that heavier drive does less work)" in out


def test_the_energy_and_the_mass_call_the_same_designs_feasible():
    # a design too compliant with its lightest drives counts where stiffer gears make it pass, and only there
    problem = dataclasses.replace(_small_problem("energy"), max_deflection_m=0.0025)
    designs = np.array(list(itertools.product(*(range(k) for k in problem.sizes))))
    _, by_mass, _ = lightest_over_levels(dataclasses.replace(problem, objective="mass"), designs)
    _, by_energy = energy_values(problem, designs, np.zeros(len(designs)))
    np.testing.assert_array_equal(by_energy, by_mass)
    assert too_compliant(evaluate_designs(problem, designs)).any() and by_mass.any() and not by_mass.all()
    s = load_structure()
    for objective in ("mass", "energy"):  # 0.3 mm: the paper's arm passes with no drive set
        found = solve(design_problem(s, space_from_dict({}, s), objective=objective, max_deflection_m=0.0003))
        assert found.design is None and found.proven
