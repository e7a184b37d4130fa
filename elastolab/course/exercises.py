"""Numeric exercises: the learner's answer against the value the package computes.

The expected value is never written down: each :class:`Exercise` holds a
function that computes it with the package, so it stays true when the model
or the chapter changes.  A wrong answer gets a hint at the likely slip (a
unit, a factor 2 pi, a sign); no answer yet (``None``) gets no verdict at
all, so a chapter's empty answer cell prints nothing in the static book.
The course's exercises are in :mod:`elastolab.course.catalogue`.

Examples
--------
>>> item = Exercise("0.1", "the square root of two", "1", solve=lambda: 2 ** 0.5)
>>> item.check(1.4142).correct
True
>>> print(item.check(None))
None
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

from .. import _validation as check_input

__all__ = ["Exercise", "Feedback"]


@dataclass(frozen=True)
class Exercise:
    """One numeric exercise: what is asked, its unit, how to compute it, how close is right.

    An answer is right when ``|answer - expected| <= atol + rtol * |expected|``.
    """

    key: str
    asks: str
    unit: str
    solve: Callable[[], float]
    rtol: float = 0.01
    atol: float = 0.0
    hint: str = ""
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def expected(self) -> float:
        """The answer, computed by the package (once; later calls reuse it)."""
        if "value" not in self._cache:
            self._cache["value"] = float(self.solve())
        return self._cache["value"]

    def tolerance(self, expected: float) -> float:
        """Largest accepted distance from ``expected``."""
        return self.atol + self.rtol * abs(expected)

    def check(self, answer):
        """A :class:`Feedback` on ``answer`` (in :attr:`unit`); None while ``answer`` is None."""
        if answer is None:
            return None
        answer = check_input.finite("answer", answer, self.unit)
        expected = self.expected()
        tolerance = self.tolerance(expected)
        unit = "" if self.unit == "1" else f" {self.unit}"
        if abs(answer - expected) <= tolerance:
            return Feedback(self.key, True, f"Right: {answer:.4g}{unit} is {self.asks} "
                                            f"(the package computes {expected:.4g}{unit}).")
        lines = [f"Not quite: {answer:.4g}{unit} is not {self.asks}.",
                 _diagnose(answer, expected, tolerance)]
        if self.hint:
            lines.append("Hint: " + self.hint)
        return Feedback(self.key, False, "\n".join(lines))


@dataclass(frozen=True)
class Feedback:
    """The verdict on one answer. True in an ``if``/``assert`` when the answer is right."""

    key: str
    correct: bool
    message: str

    def __bool__(self) -> bool:
        return self.correct

    def __repr__(self) -> str:
        return ("\N{HEAVY CHECK MARK} " if self.correct else "\N{HEAVY BALLOT X} ") + self.message

    def _repr_markdown_(self) -> str:
        mark = "\N{HEAVY CHECK MARK}" if self.correct else "\N{HEAVY BALLOT X}"
        return f"**{mark} Exercise {self.key}.** " + self.message.replace("\n", "  \n")


# Likely slips: (factor between the answer and the right value, what it suggests).
_SLIPS = (
    (2.0 * math.pi, "it is 2\N{GREEK SMALL LETTER PI} times too large: rad/s instead of Hz?"),
    (1.0 / (2.0 * math.pi), "it is 2\N{GREEK SMALL LETTER PI} times too small: Hz where rad/s is asked?"),
    (100.0, "it is 100 times too large: a percentage where a fraction is asked?"),
    (0.01, "it is 100 times too small: a fraction where a percentage is asked?"),
    (1000.0, "it is 1000 times too large: g instead of kg, or mm instead of m?"),
    (0.001, "it is 1000 times too small: kg where g is asked, or m where mm is?"),
    (-1.0, "it has the wrong sign."),
)


def _diagnose(answer: float, expected: float, tolerance: float) -> str:
    for factor, slip in _SLIPS:
        if abs(answer - factor * expected) <= abs(factor) * tolerance:
            return "Close, but " + slip
    if expected != 0.0:
        off = (answer - expected) / abs(expected)
        return f"It is {abs(off):.0%} too {'high' if off > 0 else 'low'}."
    return f"It is {abs(answer):.3g} away from the right value."
