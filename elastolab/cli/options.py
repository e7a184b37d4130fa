"""What the command line adds to the library's checks: option names in errors.

The library's errors name its parameters ("mass must be ..."); a user typed
``--design-mass``.  :func:`options` rewrites the one to the other.
"""

from __future__ import annotations

import contextlib

__all__ = ["options"]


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
