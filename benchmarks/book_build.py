"""Book build times: a clean full build (every notebook executed) and a rebuild with no change.

Side by side in one run: the clean build as ``make book`` makes it (``book/execute.py`` runs
the chapters one per core into the cache, then the strict ``jupyter-book build``), and as
Jupyter Book alone makes it (the chapters one after another while Sphinx reads them); then a
rebuild with no code change. Targets: the clean build <= 60 s on the 2-core machine (issue
15); the rebuild re-executes no notebook (``execute_notebooks: cache``). Both builds are
strict, with ``ELASTOLAB_STATIC_BOOK=1`` (the explorers' static version), each into its own
temporary folder, so the working ``_build`` (and its cache) is left alone. Run after
``make assets``::

    .venv/bin/python benchmarks/book_build.py
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
JUPYTER_BOOK = Path(sys.executable).with_name("jupyter-book")
TARGET_SECONDS = 60.0
ENVIRONMENT = {**os.environ, "PYTHONWARNINGS": "ignore", "ELASTOLAB_STATIC_BOOK": "1"}


def _run(command: list[str]) -> str:
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, env=ENVIRONMENT)
    log = result.stdout + result.stderr
    if result.returncode != 0:
        raise SystemExit(f"{command[1]} failed (exit {result.returncode}):\n{log[-3000:]}")
    return log


def build(output: Path, side_by_side: bool) -> tuple[float, int]:
    """(wall seconds, notebooks executed) of one strict build into ``output``; ``side_by_side``:
    the chapters first run by ``book/execute.py``, as ``make book`` does."""
    start = time.perf_counter()
    log = ""
    if side_by_side:
        log += _run([sys.executable, str(ROOT / "book" / "execute.py"), str(output / "_build")])
    log += _run([str(JUPYTER_BOOK), "build", "-W", "-n", "--keep-going", "--path-output",
                 str(output), "."])
    executed = len(re.findall(r"Executing notebook|book/execute.py: executed", log))
    return time.perf_counter() - start, executed


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="elastolab-book-") as make_folder, \
            tempfile.TemporaryDirectory(prefix="elastolab-book-") as serial_folder:
        clean, executed = build(Path(make_folder), side_by_side=True)
        serial, serial_executed = build(Path(serial_folder), side_by_side=False)
        for notebook in (ROOT / "chapters").glob("*.ipynb"):
            notebook.touch()  # make Sphinx re-read every chapter: only the cache may answer
        again, re_executed = build(Path(make_folder), side_by_side=True)
    print(f"clean full build, make book:       {clean:7.1f} s, {executed} notebooks executed "
          f"(target <= {TARGET_SECONDS:.0f} s: {'met' if clean <= TARGET_SECONDS else 'MISSED'})")
    print(f"clean full build, jupyter-book alone: {serial:7.1f} s, {serial_executed} notebooks "
          f"executed one after another ({serial / clean:.2f}x make book's time)")
    print(f"rebuild, no code change:           {again:7.1f} s, {re_executed} notebooks executed "
          f"(target 0: {'met' if re_executed == 0 else 'MISSED'})")
    print(f"CPU cores: {os.cpu_count()}, load average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
