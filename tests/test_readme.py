"""The README's two commands and .ci/run stay in step."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _bash_blocks(text):
    return [block.strip() for block in re.findall(r"```bash\n(.*?)```", text, flags=re.S)]


def test_ci_runs_the_readme_test_command_exactly():
    readme = (ROOT / "README.md").read_text()
    quickstart = readme.split("## Quickstart", 1)[1].split("\n## ", 1)[0]
    open_command, test_command = _bash_blocks(quickstart)
    assert "jupyter lab" in open_command and "environment.txt" in open_command
    assert "pytest" in test_command and "environment.txt" in test_command
    ci_lines = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()]
    assert ci_lines[-1] == test_command  # the last line, so its status is the script's


def test_ci_script_stops_on_failure():
    script = (ROOT / ".ci" / "run").read_text()
    assert "set -euo pipefail" in script


def test_environment_pins_every_requirement():
    lines = [line.strip() for line in (ROOT / "environment.txt").read_text().splitlines()]
    requirements = [line for line in lines if line and not line.startswith("#")]
    assert "-e ." in requirements
    names = set()
    for line in requirements:
        if line == "-e .":
            continue
        name, sep, version = line.partition("==")
        assert sep and version, f"{line!r} is not pinned with =="
        names.add(name.lower())
    assert {"jupyterlab", "ipywidgets", "numpy", "sympy", "matplotlib", "pandas", "nbval", "pytest"} <= names


def test_readme_python_tour_runs():
    readme = (ROOT / "README.md").read_text()
    (tour,) = re.findall(r"```python\n(.*?)```", readme, flags=re.S)
    namespace = {}
    exec(compile(tour, "README.md", "exec"), namespace)
    assert namespace["locked"].joint_numbers == (1, 3, 4)
    assert namespace["cf"].D.shape == (4, 4)
