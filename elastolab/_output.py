"""Output folders that are checked before any work and written atomically.

Commands that write results (``compare``, ``train``, a checkpoint's
:func:`~elastolab.designs.dqn.agent.save`) validate the folder first
(:func:`check_output`), then write everything into a temporary folder beside
it that replaces the target only when complete (:func:`atomic_directory`):
an interrupted or failed run leaves no half-written result behind.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

__all__ = ["check_output", "atomic_directory"]


def check_output(path, option: str = "directory", force: bool = False) -> Path:
    """The output folder ``path``, validated before any work is done; else ValueError.

    It must be a non-empty path whose parent folder exists and is writable; an
    existing ``path`` is refused unless ``force`` (and then only a folder),
    which replaces it when the new result is complete.  ``option`` names the
    parameter in the message (``--out`` on the command line).

    Examples
    --------
    >>> check_output("", "--out")
    Traceback (most recent call last):
    ...
    ValueError: --out must name a folder; got ''
    """
    if not isinstance(path, (str, os.PathLike)) or not str(path).strip():
        raise ValueError(f"{option} must name a folder; got {path!r}")
    target = Path(path).expanduser().absolute()
    parent = target.parent
    if not parent.is_dir():
        raise ValueError(f"{option} must be inside an existing folder; {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"{option} must be inside a writable folder; {str(parent)!r} is not writable")
    try:  # the permission bits can say yes where the file system says no (/proc, a read-only mount)
        os.rmdir(tempfile.mkdtemp(prefix=f".{target.name}.probe.", dir=parent))
    except OSError as error:
        raise ValueError(f"{option} must be inside a writable folder; {str(parent)!r} is not writable "
                         f"({error.strerror})") from None
    if target.exists() and not target.is_dir():
        raise ValueError(f"{option} must be a folder; {str(path)!r} exists as a file")
    if target.exists() and not force:
        raise ValueError(f"{option} must not exist yet (pass --force to replace it); "
                         f"{str(path)!r} already exists")
    return target


@contextlib.contextmanager
def atomic_directory(target: Path):
    """Yield a fresh temporary folder beside ``target``; on success it replaces ``target``.

    On an exception (or Ctrl-C) the temporary folder is removed and ``target``
    is left as it was.

    Examples
    --------
    >>> base = Path(tempfile.mkdtemp())
    >>> with atomic_directory(base / "out") as folder:
    ...     _ = (folder / "a.txt").write_text("done")
    >>> sorted(p.name for p in (base / "out").iterdir())
    ['a.txt']
    """
    target = Path(target).absolute()
    work = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    work.chmod(0o755)  # mkdtemp's 0o700 would hide the result from other users
    try:
        yield work
        if target.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=target.parent))
            os.rename(target, old / target.name)
            os.rename(work, target)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(work, target)
    finally:
        shutil.rmtree(work, ignore_errors=True)
