"""A student's path: the `course` extra brings what the chapters import, the repository address is
written once, and every notebook can install itself on Colab.

That every chapter really executes in a fresh ``pip install -e ".[course]"`` environment is
shown by ``make course-check``, which CI (``.ci/run``) runs in its fresh venv after the student's
install and before the developer tools are added (see the README).
"""

from __future__ import annotations

import ast
import functools
import json
import re
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parent.parent
CHAPTERS = sorted((ROOT / "chapters").glob("*.ipynb"))
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())


def _repository_url() -> str:
    config = (ROOT / "_config.yml").read_text()
    return re.search(r"^repository:\n  url: (\S+)", config, re.M).group(1)


def _code_cells(path: Path):
    return [("".join(c["source"]), c) for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"]


def _extra_closure(extra: str) -> set[str]:
    """Normalised names of every distribution ``pip install elastolab[extra]`` brings."""
    todo = [Requirement(r) for r in PYPROJECT["project"]["dependencies"]]
    todo += [Requirement(r) for r in PYPROJECT["project"]["optional-dependencies"][extra]]
    seen = set()
    while todo:
        requirement = todo.pop()
        name = requirement.name.lower().replace("_", "-")
        if name == "elastolab":
            todo += [Requirement(r) for e in requirement.extras
                     for r in PYPROJECT["project"]["optional-dependencies"][e]]
            continue
        if name in seen:
            continue
        seen.add(name)
        for text in metadata.requires(requirement.name) or []:
            sub = Requirement(text)
            if sub.marker is None or sub.marker.evaluate({"extra": ""}):
                todo.append(sub)
    return seen


@functools.lru_cache(maxsize=None)
def _packages_distributions() -> dict:
    return metadata.packages_distributions()  # scans every installed distribution: once


def _distributions_of(module: str) -> set[str]:
    return {d.lower().replace("_", "-") for d in _packages_distributions().get(module, [])}


def test_course_extra_brings_every_module_the_chapters_import():
    closure = _extra_closure("course")
    assert {"jupyterlab", "ipywidgets", "plotly", "torch", "gymnasium", "myst-nb"} <= closure
    for path in CHAPTERS:
        for source, _ in _code_cells(path):
            if source.lstrip().startswith("# Colab only"):
                continue  # its imports run on Colab only
            tree = ast.parse("\n".join(line for line in source.splitlines() if not line.lstrip().startswith("%")))
            for node in ast.walk(tree):
                names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                         else [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0 else [])
                for name in names:
                    top = name.split(".")[0]
                    if top == "elastolab" or top in sys.stdlib_module_names:
                        continue
                    assert _distributions_of(top) & closure, f"{path.name} imports {top}, not in the course extra"


def test_torch_is_capped_below_2_14():
    learning = [Requirement(r) for r in PYPROJECT["project"]["optional-dependencies"]["learning"]]
    torch = next(r for r in learning if r.name == "torch")
    assert "2.13.0" in torch.specifier and "2.14.0" not in torch.specifier


def test_repository_url_is_written_once_and_used_everywhere():
    url = _repository_url()
    assert url.startswith("https://github.com/")
    assert PYPROJECT["project"]["urls"]["Repository"] == url
    for path in CHAPTERS:
        source, _ = _code_cells(path)[0]
        assert f"git+{url}" in source, path.name
    config = (ROOT / "_config.yml").read_text()
    assert config.count(url) == 1  # and the launch/repository buttons stay off while it is not public
    assert re.search(r"use_repository_button: false", config) and re.search(r'binderhub_url: ""', config)


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_first_cell_installs_on_colab_only_and_is_hidden(path):
    cell = json.loads(path.read_text())["cells"][0]  # the very first cell
    source = "".join(cell["source"])
    assert 'if "google.colab" in sys.modules:' in source
    assert "remove-cell" in cell["metadata"].get("tags", [])
    assert '"elastolab[course] @ git+' in source


def test_readme_and_intro_give_the_two_line_setup():
    for page in ("README.md", "book/intro.md"):
        text = (ROOT / page).read_text()
        assert 'python -m venv .venv && .venv/bin/pip install -e ".[course]"' in text, page
        assert ".venv/bin/jupyter lab chapters/" in text, page


def test_binder_installs_the_course_extra():
    lines = (ROOT / "binder" / "requirements.txt").read_text().split("\n")
    assert "-e .[course]" in lines
