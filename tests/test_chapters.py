"""The chapters teach: the visible code is the method, every exercise has a hint and a solution.

Read from the notebooks as committed (no outputs); the browser suite checks the built pages.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from elastolab.course import EXERCISES, check

CHAPTERS = sorted((Path(__file__).resolve().parent.parent / "chapters").glob("*.ipynb"))
HIDDEN = {"remove-input", "remove-cell", "hide-input", "hide-cell"}
HARNESS = re.compile(r"^\s*(assert\b|glue\()")
MAX_HARNESS = 0.05


def _cells(notebook: Path) -> list[dict]:
    return json.loads(notebook.read_text())["cells"]


def _code_lines(cell: dict) -> list[str]:
    return [line for line in "".join(cell["source"]).splitlines()
            if line.strip() and not line.strip().startswith("#")]


def _visible_code(notebook: Path) -> list[str]:
    return [line for cell in _cells(notebook) if cell["cell_type"] == "code"
            and not HIDDEN & set(cell.get("metadata", {}).get("tags", []))
            for line in _code_lines(cell)]


def _markdown(notebook: Path) -> str:
    return "\n".join("".join(c["source"]) for c in _cells(notebook) if c["cell_type"] == "markdown")


def _chapter_number(notebook: Path) -> str:
    return str(int(notebook.name.split("_")[0]))


@pytest.mark.parametrize("notebook", CHAPTERS, ids=lambda p: p.stem)
def test_visible_code_is_the_method_not_the_harness(notebook):
    visible = _visible_code(notebook)
    harness = [line for line in visible if HARNESS.match(line)]
    assert visible, "a chapter shows some code"
    assert len(harness) <= MAX_HARNESS * len(visible), (
        f"{len(harness)} of {len(visible)} visible code lines are assert/glue: {harness[:5]}")


@pytest.mark.parametrize("notebook", CHAPTERS, ids=lambda p: p.stem)
def test_no_output_is_committed(notebook):
    for cell in _cells(notebook):
        if cell["cell_type"] == "code":
            assert not cell.get("outputs") and cell.get("execution_count") is None


def _exercises(text: str) -> list[str]:
    return re.findall(r"```\{exercise\}[^\n]*\n:label: (\S+)", text)


@pytest.mark.parametrize("notebook", CHAPTERS, ids=lambda p: p.stem)
def test_every_exercise_has_a_hint_and_a_solution(notebook):
    text = _markdown(notebook)
    labels = _exercises(text)
    assert len(labels) >= 3, f"{len(labels)} exercises; a chapter has at least 3"
    for label, following in zip(labels, labels[1:] + [None]):
        start = text.index(f":label: {label}")
        end = text.index(f":label: {following}") if following else len(text)
        block = text[start:end]
        assert re.search(r"```\{admonition\} Hint", block), f"{label} has no hint"
        solution = re.search(r"```\{solution\} " + re.escape(label) + r"\n(.*?)\n```", block, re.S)
        assert solution, f"{label} has no solution"
        body = "\n".join(line for line in solution.group(1).splitlines() if not line.startswith(":"))
        assert len(body.split()) >= 8, f"the solution of {label} does not state an answer"


@pytest.mark.parametrize("notebook", CHAPTERS, ids=lambda p: p.stem)
def test_answer_cells_start_blank_and_name_a_registered_exercise(notebook):
    for cell in _cells(notebook):
        source = "".join(cell["source"])
        if cell["cell_type"] != "code" or "check(" not in source:
            continue
        for key in re.findall(r"check\(\"([0-9.]+)\"", source):
            assert key in EXERCISES, f"check({key!r}) names no exercise"
            assert key.split(".")[0] == _chapter_number(notebook), f"{key} belongs to another chapter"
            assert check(key, None) is None
        assert re.search(r"^my_\w+ = None", source, re.M), f"an answer cell starts blank:\n{source}"


def test_every_registered_exercise_is_asked_in_its_chapter():
    asked = {key for notebook in CHAPTERS for cell in _cells(notebook)
             for key in re.findall(r"check\(\"([0-9.]+)\"", "".join(cell["source"]))}
    assert set(EXERCISES) <= asked
