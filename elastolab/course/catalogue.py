"""The course's numeric exercises, by the number the book shows ("Exercise 2.1": chapter 2, first).

Each chapter's exercises are in the module ``chapter<N>`` of this package;
each entry computes its answer with the package.  A chapter's answer cell is
``check("2.1", my_answer)``.

Examples
--------
>>> bool(check("1.1", 7.95))
True
>>> check("1.1", 49.97).message.splitlines()[0]
'Not quite: 49.97 Hz is not the natural frequency of the testbed.'
>>> check("1.1", None) is None        # no answer yet: no verdict
True
"""

from __future__ import annotations

from .. import _validation as check_input
from . import chapter1, chapter2, chapter3, chapter4, chapter5, chapter6
from .exercises import Feedback

__all__ = ["EXERCISES", "check"]

EXERCISES = {e.key: e for chapter in (chapter1, chapter2, chapter3, chapter4, chapter5, chapter6)
             for e in chapter.EXERCISES}
"""Every exercise of the course by its key."""


def check(key: str, answer) -> Feedback | None:
    """Say whether ``answer`` to exercise ``key`` is right, with a hint if it is not.

    Parameters
    ----------
    key : str
        Exercise number as shown in the book, e.g. "2.1".
    answer : float or None
        The learner's value, in the unit the exercise asks for; None (no answer
        yet) returns None, so an unanswered exercise shows nothing.

    Returns
    -------
    Feedback or None
        ``.correct`` and ``.message``; ``assert check(...)`` passes only for a right answer.
    """
    check_input.choice("key", key, EXERCISES)
    return EXERCISES[key].check(answer)
