"""Execute the chapters whose outputs the book's cache lacks, side by side, before the book build.

Jupyter Book 1 (``execute_notebooks: cache``) runs an outdated notebook while Sphinx reads it,
so the six chapters run one after another, on one core.  This script runs them first, one
per core, and stores each executed notebook in the build's jupyter-cache just as myst-nb does
when it executes one itself (the same jupyter-cache calls, the notebook's own folder as the
working directory, the timeout of ``_config.yml``).  The build then finds every chapter
cached.  Each kernel gets its share of the cores for its numpy and torch threads (one each
on two cores): two kernels that each spread over both cores are slower together than one
after the other.  A chapter that fails is not stored: the strict build runs it again and reports the
error as it always does.

Usage (``make book`` runs it)::

    python book/execute.py [--strict] [--source BOOK] [BUILD_FOLDER]
    # BUILD_FOLDER: default _build; the cache is BUILD_FOLDER/.jupyter_cache

``--strict`` (``make course-check``): run every chapter, cached or not, and exit with code 1 if
one fails, so that every chapter must run in the student's install, before the build or any tool
is there.  ``--source`` names another book's folder (its ``_config.yml`` and ``_toc.yml``; default:
this repository), as ``benchmarks/book_build.py --smoke`` uses it.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import nbformat
import yaml
from jupyter_cache import get_cache
from jupyter_cache.base import CacheBundleIn
from jupyter_cache.executors.utils import single_nb_execution

ROOT = Path(__file__).resolve().parent.parent
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def chapters(root: Path = ROOT) -> list[Path]:
    """The notebooks of ``root/_toc.yml``, in toc order."""
    toc = yaml.safe_load((root / "_toc.yml").read_text(encoding="utf-8"))
    files = [entry["file"] for part in toc["parts"] for entry in part["chapters"]]
    return [root / f"{name}.ipynb" for name in files if (root / f"{name}.ipynb").is_file()]


def _execute(path: Path, timeout: int):
    """(executed notebook or None, seconds, error text) of one chapter, run in its own folder."""
    notebook = nbformat.read(path, as_version=4)
    result = single_nb_execution(notebook, cwd=str(path.parent), timeout=timeout,
                                 allow_errors=False, meta_override=True)
    if result.err is not None:
        return None, result.time, result.exc_string
    return notebook, result.time, None


def main(build: Path, strict: bool = False, root: Path = ROOT) -> int:
    config = yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8"))
    timeout = int(config["execute"]["timeout"])
    cache = get_cache(str((build / ".jupyter_cache").resolve()))
    outdated = []
    for path in chapters(root):
        try:
            cache.match_cache_notebook(nbformat.read(path, as_version=4))
        except KeyError:
            outdated.append(path)
        else:
            if strict:  # a check: what an earlier run cached proves nothing about this install
                outdated.append(path)
    if not outdated:
        print("book/execute.py: every chapter is cached")
        return 0
    workers = min(len(outdated), os.cpu_count() or 1)
    threads = str(max(1, (os.cpu_count() or 1) // workers))
    for name in THREAD_VARIABLES:  # inherited by the pool's kernels
        os.environ.setdefault(name, threads)
    start, failed = time.perf_counter(), []
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        runs = [(path, pool.submit(_execute, path, timeout)) for path in outdated]
        for path, run in runs:
            name = path.relative_to(root)
            try:
                notebook, seconds, error = run.result()
            except Exception as crash:  # a kernel that died or did not start, a lost worker
                notebook, seconds, error = None, 0.0, f"{type(crash).__name__}: {crash}"
            if notebook is None:
                then = "" if strict else " (the build will run it again and report the error)"
                print(f"book/execute.py: {name} failed after {seconds:.1f} s{then}:\n{error}",
                      file=sys.stderr)
                failed.append(name)
                continue
            record = cache.add_nb_to_project(str(path))
            cache.cache_notebook_bundle(CacheBundleIn(notebook, record.uri,
                                                      data={"execution_seconds": seconds}),
                                        check_validity=False, overwrite=True)
            print(f"book/execute.py: executed {name} in {seconds:.1f} s")
    print(f"book/execute.py: {len(outdated)} chapters on {workers} processes in "
          f"{time.perf_counter() - start:.1f} s")
    return 1 if strict and failed else 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build", nargs="?", type=Path, default=ROOT / "_build",
                        help="build folder; the cache is BUILD/.jupyter_cache (default: _build)")
    parser.add_argument("--strict", action="store_true",
                        help="run every chapter, cached or not; exit 1 if one fails")
    parser.add_argument("--source", type=Path, default=ROOT,
                        help="the book's folder, with _config.yml and _toc.yml (default: this "
                             "repository)")
    arguments = parser.parse_args()
    sys.exit(main(arguments.build, arguments.strict, arguments.source.resolve()))
