"""Book build times: a clean full build (every notebook executed) and a rebuild with no change.

Target (issue 6): the clean build takes <= 5 minutes on the 2-core machine; the rebuild
re-executes no notebook (``execute_notebooks: cache``). The build is ``make book``'s: strict,
with ``ELASTOLAB_STATIC_BOOK=1`` (the explorers' static version). It goes into a temporary
folder, so the working ``_build`` (and its cache) is left alone. Run after ``make assets``::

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
TARGET_SECONDS = 300.0


def build(output: Path) -> tuple[float, int, str]:
    """(wall seconds, notebooks executed, log) of one strict build into ``output``."""
    start = time.perf_counter()
    result = subprocess.run(
        [str(JUPYTER_BOOK), "build", "-W", "-n", "--keep-going", "--path-output", str(output), "."],
        cwd=ROOT, capture_output=True, text=True, env={**os.environ, "PYTHONWARNINGS": "ignore", "ELASTOLAB_STATIC_BOOK": "1"},
    )
    seconds = time.perf_counter() - start
    log = result.stdout + result.stderr
    if result.returncode != 0:
        raise SystemExit(f"the book build failed (exit {result.returncode}):\n{log[-3000:]}")
    return seconds, len(re.findall(r"Executing notebook", log)), log


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="elastolab-book-") as folder:
        output = Path(folder)
        clean, executed, _ = build(output)
        for notebook in (ROOT / "chapters").glob("*.ipynb"):
            notebook.touch()  # make Sphinx re-read every chapter: only the cache may answer
        again, re_executed, _ = build(output)
    print(f"clean full build:       {clean:7.1f} s, {executed} notebooks executed "
          f"(target <= {TARGET_SECONDS:.0f} s: {'met' if clean <= TARGET_SECONDS else 'MISSED'})")
    print(f"rebuild, no code change: {again:7.1f} s, {re_executed} notebooks executed "
          f"(target 0: {'met' if re_executed == 0 else 'MISSED'})")
    print(f"CPU cores: {os.cpu_count()}, load average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
