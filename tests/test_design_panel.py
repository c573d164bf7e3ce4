"""Notebook 11's panel: its response against brute force, its cache on file stamps, bad values in one line."""

import itertools
import os

import numpy as np
import pytest

from ledlib import LedlibError
from ledlib.design.evaluate import evaluate_designs
from ledlib.ui.design_panels import design_panel, design_problem_for, design_response

SPACE = """[design]
[[design.links]]
sections = ["SHS 40x40x2 EN 10219"]
[[design.links]]
sections = ["SHS 40x40x2 EN 10219", "SHS 60x60x3 EN 10219"]
[[design.links]]
sections = ["SHS 40x40x2 EN 10219", "SHS 50x50x2 EN 10219"]
[[design.links]]
sections = ["SHS 40x40x2 EN 10219", "SHS 50x50x2 EN 10219"]
"""


@pytest.fixture()
def space(tmp_path):
    path = tmp_path / "space.toml"
    path.write_text(SPACE)
    return str(path)


def test_the_response_is_the_brute_force_optimum_and_a_payload_never_lightens_it(space):
    masses = []
    for payload in (0.0, 2.0):
        response = design_response(payload, 4.0, 20.0, space_file=space)
        problem = design_problem_for(payload, 4.0, 20.0, space_file=space)
        designs = np.array(list(itertools.product(*map(range, problem.sizes))))
        e = evaluate_designs(problem, designs)
        assert response.optimum.proven and e.feasible.any()
        assert response.moving_mass_kg == e.moving_mass_kg[e.feasible].min()
        assert problem.structure.payload_kg == payload and "proven" in response.text
        masses.append(response.moving_mass_kg)
    assert masses[1] >= masses[0]


def test_the_response_names_the_drives_on_the_base_and_the_stiffer_gears_it_needs():
    # the small space at 1 kg and 1.5 mm: drives 3 and 4 on the base, stiffer gears than the lightest drives'
    response = design_response(1.0, 1.5, 20.0, space_file="data/design/paper_arm_small_space.toml")
    found = response.optimum
    assert found.proven and any(found.gear_levels)
    assert "; drives on the base: 3, 4; gears at least: " in response.text
    for j, level in enumerate(found.gear_levels):
        assert (f"joint {j + 1} {level:,.0f} N·m/rad" in response.text) == (level > 0)
    assert "link 2 cfrp_quasi_isotropic box 60 x 60 x 2 mm, 0.4 m;" in response.text


def test_the_problem_is_kept_per_file_version(space):
    first = design_problem_for(0.0, 4.0, 20.0, space_file=space)
    assert design_problem_for(0.0, 4.0, 20.0, space_file=space) is first
    os.utime(space, ns=(1, 1))                     # a new stamp: read again
    assert design_problem_for(0.0, 4.0, 20.0, space_file=space) is not first


@pytest.mark.parametrize("values", [(float("nan"), 3.0, 20.0), (0.0, -1.0, 20.0), (0.0, 3.0, 1e300), ("x", 3, 20)])
def test_bad_values_are_one_line(values, space):
    with pytest.raises(LedlibError, match="design panel") as err:
        design_response(*values, space_file=space)
    assert "\n" not in str(err.value)


def test_the_panel_solves_on_its_button_only(space):
    panel = design_panel(space_file=space)
    sliders, button, answer = panel.children
    assert answer.value.startswith("press solve")
    sliders.children[1].value = 4.0
    assert answer.value.startswith("press solve")    # a slider alone does not re-solve
    button.click()
    assert answer.value.startswith("moving mass") and "proven" in answer.value


def test_the_answer_is_escaped_html(tmp_path):
    bad = tmp_path / "<b>space.toml"   # missing: its name comes back in the error, drawn as text
    panel = design_panel(space_file=str(bad))
    panel.children[1].click()
    answer = panel.children[2].value
    assert "&lt;b&gt;space.toml" in answer and "<b>" not in answer


def test_a_solve_stopped_by_the_panels_cap_says_it_proved_nothing(space, monkeypatch):
    import ledlib.ui.design_panels as panels

    monkeypatch.setattr(panels, "PANEL_MAX_BOXES", 1)   # one box: the root, no single design met
    response = design_response(0.0, 4.0, 20.0, space_file=space)
    assert not response.optimum.proven and response.optimum.design is None
    assert response.text.startswith("no feasible design found within 1 boxes and "), response.text
    assert "(not proven infeasible;" in response.text


def test_a_solve_stopped_by_the_panels_time_budget_says_it_proved_nothing(space, monkeypatch):
    import ledlib.ui.design_panels as panels

    monkeypatch.setattr(panels, "PANEL_MAX_SECONDS", 0.0)   # the root bounded, then out of time
    response = design_response(0.0, 4.0, 20.0, space_file=space)
    assert not response.optimum.proven and response.optimum.boxes == 1, response.text
