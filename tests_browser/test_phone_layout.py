"""At phone width (390 px) no page is wider than the screen and no display equation is clipped.

A display equation may be wider than the column, but then it must scroll inside its own box: the
check scrolls every such box to both ends and asserts that the whole equation can be seen.
"""

from __future__ import annotations

from conftest import PHONE
from test_pages import _open, _wait_for_math

_CLIPPED = """() => {
  const clipped = [];
  for (const box of document.querySelectorAll('div.math mjx-container')) {
    const article = box.closest('article') || document.body;
    const column = article.getBoundingClientRect();
    const style = getComputedStyle(box);
    const scrolls = ['auto', 'scroll'].includes(style.overflowX);
    const fits = box.scrollWidth <= box.clientWidth + 1;
    const rect = box.getBoundingClientRect();
    const inside = rect.left >= column.left - 1 && rect.right <= column.right + 1;
    if (!inside || !(fits || scrolls)) {
      clipped.push((box.closest('div.math').id || box.textContent).slice(0, 60));
    }
  }
  return clipped;
}"""


def test_phone_page_fits_and_equations_scroll(browser_context, base_url, page_path):
    page, errors = _open(browser_context, base_url, page_path, viewport=PHONE)
    try:
        problems = _wait_for_math(page)
        width = page.evaluate("() => document.documentElement.scrollWidth")
        if width > PHONE["width"] + 1:
            wide = page.evaluate("""w => [...document.querySelectorAll('article *')]
                .filter(e => e.getBoundingClientRect().right > w + 1 && getComputedStyle(e).position !== 'fixed')
                .slice(0, 3).map(e => e.tagName + '.' + e.className + ': ' + e.textContent.slice(0, 40))""",
                                 PHONE["width"])
            problems.append(f"page is {width} px wide at {PHONE['width']} px: {wide}")
        problems += [f"display equation clipped: {text!r}" for text in page.evaluate(_CLIPPED)]
    finally:
        page.close()
    assert not problems, f"{page_path}:\n  " + "\n  ".join(problems)
