"""What the command line adds to the library's checks: option names in errors, safe output folders.

The library's errors name its parameters ("mass must be ..."); a user typed
``--design-mass``.  :func:`options` rewrites the one to the other.  Commands
that write files validate the output folder before any work
(:func:`check_output`) and write it atomically (:func:`atomic_directory`):
everything goes into a temporary folder beside it, renamed into place when
complete, so an interrupted or failed run leaves no half-written result.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

__all__ = ["options", "check_output", "atomic_directory"]


@contextlib.contextmanager
def options(names: dict):
    """Re-raise a ValueError about a library parameter as one about the option the user typed.

    ``names`` maps parameter names to options, e.g. ``{"mass": "--design-mass"}``.

    Examples
    --------
    >>> from elastolab import ElasticLoad
    >>> try:
    ...     with options({"mass": "--design-mass"}):
    ...         ElasticLoad(mass=-1.0)
    ... except ValueError as error:
    ...     print(error)
    --design-mass must be a finite number > 0 (kg); got -1.0
    """
    try:
        yield
    except ValueError as error:
        message = str(error)
        for parameter, option in names.items():
            if message.startswith(parameter + " "):
                raise ValueError(option + message[len(parameter):]) from None
        raise


def check_output(path: str, option: str = "--out", force: bool = False) -> Path:
    """The output folder ``path``, validated before any work is done.

    It must be a non-empty path whose parent folder exists and is writable;
    an existing ``path`` is refused unless ``force`` (then it is replaced
    when the new result is complete).
    """
    if not isinstance(path, str) or not path.strip():
        raise ValueError(f"{option} must name an output folder; got {path!r}")
    target = Path(path).expanduser()
    parent = target.resolve().parent
    if not parent.is_dir():
        raise ValueError(f"{option} must be inside an existing folder; {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK):
        raise ValueError(f"{option} must be inside a writable folder; {str(parent)!r} is not")
    if target.exists() and not target.is_dir():
        raise ValueError(f"{option} must be a folder; {path!r} is a file")
    if target.exists() and not force:
        raise ValueError(f"{option} must not exist yet (pass --force to replace it); got {path!r}")
    return target


@contextlib.contextmanager
def atomic_directory(target: Path):
    """Yield a fresh temporary folder beside ``target``; on success it replaces ``target``.

    On an exception (or Ctrl-C) the temporary folder is removed and ``target``
    is left as it was.

    Examples
    --------
    >>> import tempfile
    >>> base = Path(tempfile.mkdtemp())
    >>> with atomic_directory(base / "out") as folder:
    ...     _ = (folder / "a.txt").write_text("done")
    >>> sorted(p.name for p in (base / "out").iterdir())
    ['a.txt']
    """
    target = Path(target)
    work = Path(tempfile.mkdtemp(prefix=f".{target.name}-", dir=target.resolve().parent))
    try:
        yield work
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    if target.exists():
        old = target.with_name(f".{target.name}-replaced-{os.getpid()}")
        target.rename(old)
        work.rename(target)
        shutil.rmtree(old, ignore_errors=True)
    else:
        work.rename(target)
