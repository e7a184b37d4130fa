"""The course layer: exercise checkers and the helpers the chapter notebooks use.

>>> from elastolab.course import check
>>> bool(check("1.1", 7.95))
True
"""

from .catalogue import EXERCISES, check

__all__ = ["EXERCISES", "check"]
