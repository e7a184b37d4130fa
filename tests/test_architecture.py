"""The package's layers import downwards only, without cycles, and without optional extras on import.

Layers, lowest first: model -> designs -> evaluation -> presentation -> course -> cli.
``elastolab._validation`` (argument checks) and ``elastolab._output`` (output folders) sit
below them all; the package's
``__init__`` (the public API) and ``__main__`` sit on top.  Every import in
every module counts, also one inside a function.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "elastolab"

LAYERS = ["base", "model", "designs", "evaluation", "presentation", "course", "cli"]
BASE = {"_validation", "_output"}  # argument checks and output folders: below every layer


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _is_module(name: str) -> bool:
    return name in MODULES


def _imports(name: str) -> set[str]:
    """The elastolab modules ``name`` imports (relative imports resolved)."""
    path = MODULES[name]
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == "elastolab")
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "elastolab":
                continue
            for alias in node.names:  # "from pkg import module" imports that module
                sub = f"{target}.{alias.name}"
                found.add(sub if _is_module(sub) else target)
    return {m for m in found if _is_module(m)}


def _layer(name: str) -> int:
    """Index in LAYERS; the package root and __main__ are above every layer."""
    parts = name.split(".")
    if len(parts) == 1 or parts[1] == "__main__":
        return len(LAYERS)
    return 0 if parts[1] in BASE else LAYERS.index(parts[1])


GRAPH = {name: _imports(name) for name in MODULES}


def test_every_module_belongs_to_a_layer():
    for name in MODULES:
        parts = name.split(".")
        assert len(parts) == 1 or parts[1] in LAYERS + ["__main__"] + sorted(BASE), f"{name} is in no layer"


@pytest.mark.parametrize("name", sorted(MODULES))
def test_imports_point_down_only(name):
    upward = sorted(m for m in GRAPH[name] if _layer(m) > _layer(name))
    assert not upward, f"{name} (layer {LAYERS[_layer(name)] if _layer(name) < len(LAYERS) else 'top'}) imports {upward}"


def test_no_import_cycle():
    state, stack = {}, []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for other in sorted(GRAPH[node]):
            if other.startswith(node + "."):  # a package importing its own modules
                continue
            if state.get(other) == "open":
                cycle = stack[stack.index(other):] + [other]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if other not in state:
                visit(other)
        stack.pop()
        state[node] = "done"

    for name in sorted(GRAPH):
        if name not in state:
            visit(name)


def test_the_graph_sees_relative_imports():
    assert "elastolab.model.load" in GRAPH["elastolab.model.scenario"]
    assert "elastolab.designs.registry" in GRAPH["elastolab.evaluation.experiments"]


OPTIONAL = ["torch", "ipywidgets", "meshcat", "matplotlib", "tqdm"]


@pytest.fixture(scope="module")
def loaded_by_import_elastolab():
    """The top-level modules a fresh interpreter holds after ``import elastolab`` (one start-up)."""
    code = "import sys, elastolab; print(' '.join(sorted({m.split('.')[0] for m in sys.modules})))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return set(out.stdout.split())


@pytest.mark.parametrize("optional", OPTIONAL)
def test_import_elastolab_loads_no_optional_extra(optional, loaded_by_import_elastolab):
    assert "elastolab" in loaded_by_import_elastolab
    assert optional not in loaded_by_import_elastolab


def test_the_chapters_import_no_private_module():
    chapters = PACKAGE.parent / "chapters"
    for notebook in sorted(chapters.glob("*.ipynb")):
        text = notebook.read_text()
        assert "elastolab._" not in text and "from elastolab import _" not in text, notebook.name
