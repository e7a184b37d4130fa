"""In the built book an exercise that nobody has answered shows no verdict.

Each answer cell starts blank (``my_value = None``) and ``check(key, None)``
returns None, so the executed page holds neither a "Right" nor a "Not quite"
under any exercise.
"""

from __future__ import annotations

import re

import pytest

from conftest import SITE

CHAPTERS = sorted((SITE / "chapters").glob("*.html"))


def test_the_book_has_chapters():
    assert len(CHAPTERS) >= 5


@pytest.mark.parametrize("page", CHAPTERS, ids=lambda p: p.stem)
def test_a_blank_answer_prints_no_verdict(page):
    html = page.read_text()
    verdicts = re.findall(r"(?:Not quite|Right):[^<]{0,60}", html)
    assert not verdicts, f"{page.name} prints a verdict for a blank answer: {verdicts[:3]}"
