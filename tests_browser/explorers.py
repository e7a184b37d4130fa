"""The static explorers of a built page, with no kernel and no network (``test_pages.py`` runs
these on every page that has one, in the same page load as its other checks).

- :func:`check_sliders`, at desktop width: every ``<input type="range">`` has a label and a live
  readout; moving it with the keyboard changes the readout, the figure and the text the page
  reads out; on chapter 2 the case the chapter asks for (98 g on the spring, designs for 281 g)
  shows FBC above solid. It returns the redraw times the page records (printed by the test; the
  targets are shown by ``benchmarks/explorer.py``, not asserted).
- :func:`check_phone_fit`, at phone width: every explorer and its figure fit the screen.
"""

from __future__ import annotations

import re

from playwright.sync_api import TimeoutError as PlaywrightTimeout

from conftest import PHONE, SITE, site_pages

EXPLORER = ".elastolab-explorer"


def explorer_pages() -> list[str]:
    return [p for p in site_pages() if 'class="elastolab-explorer"' in (SITE / p).read_text(encoding="utf-8")]


def _figure_state(explorer) -> str:
    """What the figure draws: the path data of its traces and the bar heights."""
    return explorer.evaluate("e => [...e.querySelectorAll('.elx-figure path.js-line, .elx-figure .bars path')]"
                             ".map(p => p.getAttribute('d')).join('|')")


def check_sliders(page, path) -> list[float]:
    """Every slider moves what it should (asserted); chapter 2's case; the redraw times (ms)."""
    page.wait_for_function(f"() => [...document.querySelectorAll('{EXPLORER}')]"
                           ".every(e => e.dataset.ready === 'true' && e.querySelector('.main-svg'))")
    if "02_" in path:  # first: it starts from the state the page was built with
        _fbc_overtakes_solid_at_98_g(page)
    return _move_every_slider(page)


def _move_every_slider(page) -> list[float]:
    """Every slider, labelled with its unit, moves its readout, its aria-valuetext, the text read
    out and the figure; the redraw times (ms) the page records."""
    redraws = []
    for explorer in page.locator(EXPLORER).all():
        explorer.scroll_into_view_if_needed()
        sliders = explorer.locator("input[type=range]")
        assert sliders.count() >= 2
        for i in range(sliders.count()):
            slider = sliders.nth(i)
            ident = slider.get_attribute("id")
            label = explorer.locator(f"label[for='{ident}']")
            assert re.search(r"\((g|s)\)$", label.inner_text()), label.inner_text()  # quantity and unit
            readout = explorer.locator(f"output[for='{ident}']")
            figure, text, value = _figure_state(explorer), explorer.locator(".elx-readout").inner_text(), \
                readout.inner_text()
            revision = explorer.get_attribute("data-revision")
            slider.focus()
            slider.press("End" if slider.input_value() != slider.get_attribute("max") else "Home")
            page.wait_for_function("([e, r]) => e.dataset.revision !== r",
                                   arg=[explorer.element_handle(), revision], timeout=10_000)
            assert readout.inner_text() != value, f"{ident}: the readout did not change"
            assert slider.get_attribute("aria-valuetext") == readout.inner_text()
            assert explorer.locator(".elx-readout").inner_text() != text
            assert _figure_state(explorer) != figure, f"{ident}: the figure did not change"
            redraws.append(float(explorer.get_attribute("data-redraw-ms")))
            slider.press("Home" if slider.input_value() == slider.get_attribute("max") else "End")
        menu = explorer.locator("select")
        assert explorer.locator(f"label[for='{menu.get_attribute('id')}']").count() == 1
    return redraws


def _set_slider(page, explorer, axis, shown):
    """Step the slider of ``axis`` to the node whose readout is ``shown`` (e.g. '98 g')."""
    slider = explorer.locator(f"input[data-axis='{axis}']")
    slider.focus()
    slider.press("Home")
    for _ in range(int(slider.get_attribute("max")) + 1):
        if slider.get_attribute("aria-valuetext") == shown:
            return
        slider.press("ArrowRight")
    raise AssertionError(f"{axis}: no position shows {shown!r}")


def _residuals(explorer) -> dict:
    text = explorer.locator(".elx-readout").inner_text()
    return {name: float(value) for name, value in re.findall(r"(solid|FBC damping|FBC) ([\d.e+-]+) m/s²", text)}


def _fbc_overtakes_solid_at_98_g(page) -> None:
    """Chapter 2 asks: plant 98 g, designs for 281 g, and watch FBC overtake solid."""
    explorer = page.locator(EXPLORER).first
    assert explorer.locator("input[data-axis='design_mass']").get_attribute("aria-valuetext") == "281 g"
    assert _residuals(explorer)["FBC"] < _residuals(explorer)["solid"]
    _set_slider(page, explorer, "mass", "98 g")
    residuals = _residuals(explorer)
    assert residuals["FBC"] > residuals["solid"], residuals
    assert "lowest: solid" in explorer.locator(".elx-readout").inner_text()


_FITS = """([e, width]) => { const box = e.getBoundingClientRect(), figure = e.querySelector('.elx-figure .main-svg');
    return box.left >= 0 && box.right <= width + 1 && figure.getBoundingClientRect().width <= box.width + 1; }"""


def check_phone_fit(page) -> list[str]:
    """At phone width (the page already turned to it) every explorer and its figure, which Plotly
    redraws to its box, fit the screen."""
    problems = []
    for explorer in page.locator(EXPLORER).all():
        explorer.scroll_into_view_if_needed()
        try:
            page.wait_for_function(_FITS, arg=[explorer.element_handle(), PHONE["width"]], timeout=10_000)
        except PlaywrightTimeout:
            box, figure = explorer.bounding_box(), explorer.locator(".elx-figure .main-svg").first.bounding_box()
            problems.append(f"an explorer spans {box['x']:.0f}..{box['x'] + box['width']:.0f} px, its figure "
                            f"{figure['width']:.0f} px wide")
    return problems
