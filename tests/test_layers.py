"""ledlib's layers: every import runs down the stack, and every module stays small enough to read."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "ledlib"
#: Layers from the bottom; a module may import from its own layer and those before it.
LAYERS = [
    {"errors", "validate", "fields", "files", "streams", "outputs", "amounts"},
    {"dynamics"},
    {"model"},
    {"symbolic"},
    {"paper"},
    {"workcell"},
    {"cases"},
    {"control", "sizing"},
    {"design"},
    {"viz"},
    {"ui"},
    {"course"},
    {"bench", "cli", "__main__", "__init__"},
]
RANK = {name: rank for rank, names in enumerate(LAYERS) for name in names}
MODULES = sorted(PACKAGE.rglob("*.py"))
MAX_LINES = 400


def layer_of(path):
    """``"model"`` for ledlib/model/link.py, ``"cli"`` for ledlib/cli.py."""
    parts = path.relative_to(PACKAGE).with_suffix("").parts
    return parts[0]


def imported_layers(path):
    """The ledlib layers a module imports from, function-level imports included."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = path.relative_to(PACKAGE.parent).with_suffix("").parts[:-1]  # ("ledlib", "model")
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                target = (*base, *(node.module.split(".") if node.module else ()))
                names = [target] if node.module else [(*target, alias.name) for alias in node.names]
            elif node.module and node.module.split(".")[0] == "ledlib":
                names = [tuple(node.module.split("."))]
            else:
                continue
        elif isinstance(node, ast.Import):
            names = [tuple(a.name.split(".")) for a in node.names if a.name.split(".")[0] == "ledlib"]
        else:
            continue
        found |= {name[1] for name in names if len(name) > 1}
    return found


def test_every_module_is_in_a_layer():
    assert {layer_of(p) for p in MODULES} <= set(RANK)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_run_down_the_layers(path):
    mine = RANK[layer_of(path)]
    upward = {layer for layer in imported_layers(path) if RANK[layer] > mine}
    assert not upward, f"{path.relative_to(PACKAGE)} (layer {layer_of(path)}) imports from higher layers {upward}"


def test_the_checker_sees_imports():
    bad = PACKAGE / "model" / "link.py"
    assert "dynamics" in imported_layers(PACKAGE / "model" / "manipulator.py")
    assert not {"cases", "ui"} & imported_layers(bad)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_modules_are_small(path):
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES, f"{path.relative_to(PACKAGE)} has {lines} lines (limit {MAX_LINES})"


def test_every_layer_says_what_it_is_for():
    for folder in sorted(p for p in PACKAGE.iterdir() if p.is_dir() and not p.name.startswith("__")):
        doc = ast.get_docstring(ast.parse((folder / "__init__.py").read_text(encoding="utf-8")))
        assert doc and len(doc) > 80, f"ledlib/{folder.name}/__init__.py needs a docstring saying what the layer is for"
