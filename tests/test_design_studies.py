"""Sub-spaces and payloads of a built problem against problems built from scratch."""

import itertools
from dataclasses import replace

import numpy as np

from ledlib.design.evaluate import evaluate_designs
from ledlib.design.problem import design_problem
from ledlib.design.space import space_from_dict
from ledlib.design.studies import restricted, with_payload
from ledlib.sizing import load_structure

STEEL = {"sections": ["SHS 40x40x2 EN 10219", "SHS 60x60x3 EN 10219"]}
CFRP = {"materials": ["cfrp_quasi_isotropic"], "section": "box_tube", "outer_m": [0.04, 0.05], "step_m": 0.01,
        "wall_m": [0.002, 0.002], "wall_step_m": 0.001}
JOINTS = [{"joint": 4, "placements": ["joint", "base"], "belt_efficiency": 0.95, "belt_mass_kg": 0.3,
           "belt_inertia_kgm2": 1e-4, "belt_stiffness_Nm_per_rad": 2e4}]


def every_design(problem):
    return evaluate_designs(problem, np.array(list(itertools.product(*map(range, problem.sizes)))))


def test_a_restricted_problem_evaluates_as_the_sub_space_built_from_scratch():
    s = load_structure()
    both = design_problem(s, space_from_dict({"links": [STEEL | CFRP] * 4, "joints": JOINTS}, s))
    for materials, placements, table in ((["steel"], ["joint"], {"links": [STEEL] * 4}),
                                         (["cfrp_quasi_isotropic"], None, {"links": [CFRP] * 4, "joints": JOINTS})):
        ours = every_design(restricted(both, materials=materials, placements=placements))
        scratch = every_design(design_problem(s, space_from_dict(table, s)))
        np.testing.assert_array_equal(ours.objective, scratch.objective)
        np.testing.assert_array_equal(ours.deflection_m, scratch.deflection_m)


def test_with_payload_evaluates_as_a_problem_built_with_that_payload():
    s = load_structure()
    space = space_from_dict({"links": [STEEL] * 4, "joints": JOINTS}, s)
    ours = every_design(with_payload(design_problem(s, space), 1.5))
    scratch = every_design(design_problem(replace(s, payload_kg=1.5), space))
    np.testing.assert_allclose(ours.objective, scratch.objective, rtol=1e-12)
    np.testing.assert_array_equal(ours.choice, scratch.choice)


def test_a_payload_no_drive_can_carry_is_infeasible_not_an_error():
    # joint 2 has no pair for 20 kg: its stiffness is unknown, so the arm's deflection and frequency are
    # (NaN), and the design is infeasible; the eigenvalue solver once raised on the NaN compliance
    s = load_structure()
    e = evaluate_designs(with_payload(design_problem(s, space_from_dict({}, s)), 20.0), [[0] * 12])
    assert not e.feasible[0] and e.choice[0, 1] == -1 and np.isnan(e.deflection_m[0])
