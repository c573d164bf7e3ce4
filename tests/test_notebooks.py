"""The committed notebooks: names, order, clean top-to-bottom outputs and navigation.

nbval (``--nbval-lax``) re-runs every notebook; these checks look at the files as committed:
what a reader opening them on GitHub sees.
"""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
NAME = re.compile(r"\d\d-[a-z0-9]+(-[a-z0-9]+)*\.ipynb")
PATHS = sorted(NOTEBOOKS.glob("*.ipynb"))


def cells(path, kind):
    notebook = json.loads(path.read_text(encoding="utf-8"))
    return [cell for cell in notebook["cells"] if cell["cell_type"] == kind]


def source(cell):
    text = cell["source"]
    return text if isinstance(text, str) else "".join(text)


def test_there_are_notebooks():
    assert PATHS, f"no notebooks in {NOTEBOOKS}"


def test_numbers_are_consecutive_from_00():
    numbers = [int(path.name[:2]) for path in PATHS if NAME.fullmatch(path.name)]
    assert numbers == list(range(len(numbers))), f"notebook numbers {numbers} are not 00, 01, 02, ..."


@pytest.mark.parametrize("path", PATHS, ids=lambda p: p.name)
def test_name_is_nn_kebab_title(path):
    assert NAME.fullmatch(path.name), f"{path.name} is not named NN-kebab-title.ipynb"


@pytest.mark.parametrize("path", PATHS, ids=lambda p: p.name)
def test_executed_top_to_bottom_in_order(path):
    counts = [cell.get("execution_count") for cell in cells(path, "code")]
    assert counts == list(range(1, len(counts) + 1)), (
        f"{path.name}: execution counts {counts}: run it top to bottom in a fresh kernel "
        f"(jupyter nbconvert --to notebook --execute --inplace)")


@pytest.mark.parametrize("path", PATHS, ids=lambda p: p.name)
def test_no_error_outputs(path):
    for k, cell in enumerate(cells(path, "code"), start=1):
        errors = [out for out in cell.get("outputs", []) if out.get("output_type") == "error"]
        assert not errors, f"{path.name}: code cell {k} has an error output: {errors[0].get('ename')}"


@pytest.mark.parametrize("path", PATHS, ids=lambda p: p.name)
def test_no_sys_path_edits(path):
    for k, cell in enumerate(cells(path, "code"), start=1):
        assert "sys.path" not in source(cell), f"{path.name}: code cell {k} touches sys.path; ledlib is installed"


@pytest.mark.parametrize("path", PATHS[:-1], ids=lambda p: p.name)
def test_links_to_the_next_notebook(path):
    following = PATHS[PATHS.index(path) + 1]
    text = "\n".join(source(cell) for cell in cells(path, "markdown"))
    assert f"]({following.name})" in text, f"{path.name} has no markdown link to the next notebook, {following.name}"


@pytest.mark.parametrize("path", PATHS, ids=lambda p: p.name)
def test_notebook_links_open(path):
    text = "\n".join(source(cell) for cell in cells(path, "markdown"))
    for target in re.findall(r"\]\(([^)#]+\.ipynb)", text):
        assert (path.parent / target).is_file(), f"{path.name} links to {target}, which does not exist"
