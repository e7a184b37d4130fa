"""Book build times: a clean full build (every notebook executed) and a rebuild with no change.

Side by side in one run: the clean build as ``make book`` makes it (``book/execute.py`` runs
the chapters one per core into the cache, then the strict ``jupyter-book build``), and as
Jupyter Book alone makes it (the chapters one after another while Sphinx reads them); then a
rebuild with no code change. Targets: the clean build <= 60 s on the 2-core machine (issue
15); the rebuild re-executes no notebook (``execute_notebooks: cache``). Both builds are
strict, with ``ELASTOLAB_STATIC_BOOK=1`` (the explorers' static version), each into its own
temporary folder, so the working ``_build`` (and its cache) is left alone. Run after
``make assets``::

    .venv/bin/python benchmarks/book_build.py           # the course's book, about 2.5 min
    .venv/bin/python benchmarks/book_build.py --smoke   # a one-notebook book (CI), about 20 s

``--smoke`` runs the clean build as ``make book`` makes it and the rebuild on a book written into
a temporary folder (a page and a notebook of one cell, the course's execution settings), so that
the benchmark cannot rot; its times say nothing of the course's book.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
JUPYTER_BOOK = Path(sys.executable).with_name("jupyter-book")
TARGET_SECONDS = 60.0
ENVIRONMENT = {**os.environ, "PYTHONWARNINGS": "ignore", "ELASTOLAB_STATIC_BOOK": "1"}


def _run(command: list[str], source: Path) -> str:
    result = subprocess.run(command, cwd=source, capture_output=True, text=True, env=ENVIRONMENT)
    log = result.stdout + result.stderr
    if result.returncode != 0:
        raise SystemExit(f"{command[1]} failed (exit {result.returncode}):\n{log[-3000:]}")
    return log


def build(source: Path, output: Path, side_by_side: bool) -> tuple[float, int]:
    """(wall seconds, notebooks executed) of one strict build of the book in ``source`` into
    ``output``; ``side_by_side``: the chapters first run by ``book/execute.py``, as ``make book``
    does."""
    start = time.perf_counter()
    log = ""
    if side_by_side:
        log += _run([sys.executable, str(ROOT / "book" / "execute.py"), "--source", str(source),
                     str(output / "_build")], source)
    log += _run([str(JUPYTER_BOOK), "build", "-W", "-n", "--keep-going", "--path-output",
                 str(output), "."], source)
    executed = len(re.findall(r"Executing notebook|book/execute.py: executed", log))
    return time.perf_counter() - start, executed


def smoke_book(folder: Path) -> Path:
    """A book of one page and one notebook (one code cell) in ``folder``, executed as the
    course's is (its ``execute`` settings)."""
    course = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
    timeout = course["execute"]["timeout"]
    (folder / "_config.yml").write_text(
        "title: smoke\nonly_build_toc_files: true\nexclude_patterns: [_build]\n"
        f"execute:\n  execute_notebooks: cache\n  timeout: {timeout}\n  allow_errors: false\n",
        encoding="utf-8")
    (folder / "_toc.yml").write_text(
        "format: jb-book\nroot: intro\nparts:\n  - caption: Chapters\n    chapters:\n"
        "      - file: chapter\n", encoding="utf-8")
    (folder / "intro.md").write_text("# Smoke\n\nA book of one chapter.\n", encoding="utf-8")
    cell = {"cell_type": "code", "execution_count": None, "id": "sum", "metadata": {},
            "outputs": [], "source": ["print(sum(range(10)))"]}
    notebook = {"cells": [{"cell_type": "markdown", "id": "title", "metadata": {},
                           "source": ["# Chapter"]}, cell],
                "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python",
                                            "name": "python3"}},
                "nbformat": 4, "nbformat_minor": 5}
    (folder / "chapter.ipynb").write_text(json.dumps(notebook), encoding="utf-8")
    return folder


def main(smoke: bool = False) -> None:
    with tempfile.TemporaryDirectory(prefix="elastolab-book-") as make_folder, \
            tempfile.TemporaryDirectory(prefix="elastolab-book-") as serial_folder, \
            tempfile.TemporaryDirectory(prefix="elastolab-smoke-") as smoke_folder:
        source = smoke_book(Path(smoke_folder)) if smoke else ROOT
        clean, executed = build(source, Path(make_folder), side_by_side=True)
        if not smoke:  # the same build() without book/execute.py: the smoke run spares its 10 s
            serial, serial_executed = build(source, Path(serial_folder), side_by_side=False)
        chapters = source.glob("*.ipynb") if smoke else (ROOT / "chapters").glob("*.ipynb")
        for notebook in chapters:
            notebook.touch()  # make Sphinx re-read every chapter: only the cache may answer
        again, re_executed = build(source, Path(make_folder), side_by_side=True)
    verdict = "target <= {:.0f} s: {}".format(TARGET_SECONDS,
                                              "met" if clean <= TARGET_SECONDS else "MISSED")
    if smoke:
        print("smoke run: a book of one notebook, not the course's book (no time target)")
        verdict = "smoke"
    print(f"clean full build, make book:       {clean:7.1f} s, {executed} notebooks executed "
          f"({verdict})")
    if not smoke:
        print(f"clean full build, jupyter-book alone: {serial:7.1f} s, {serial_executed} notebooks "
              f"executed one after another ({serial / clean:.2f}x make book's time)")
    print(f"rebuild, no code change:           {again:7.1f} s, {re_executed} notebooks executed "
          f"(target 0: {'met' if re_executed == 0 else 'MISSED'})")
    print(f"CPU cores: {os.cpu_count()}, load average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true",
                        help="make book's build and the rebuild of a one-notebook book (for CI)")
    main(parser.parse_args().smoke)
