"""The static explorers of the built book, with no kernel and no network: every labelled slider moves the figure.

Each page with an explorer is loaded once, at desktop width: every ``<input type="range">`` has
a label and a live readout; moving it with the keyboard changes the readout, the figure and the
text the page reads out; on chapter 2 the case the chapter asks for (98 g on the spring, designs
for 281 g) shows FBC above solid. Then the page is turned to phone width, and every explorer and
its figure fit the screen. The redraw times the page records are printed (the targets are shown
by ``benchmarks/explorer.py``, not asserted here). Page weights are checked with the other page
checks (``test_pages.py``).
"""

from __future__ import annotations

import re
import statistics

import pytest
from playwright.sync_api import TimeoutError as PlaywrightTimeout

from conftest import PHONE, SITE, hold_scenes, save_screenshot, site_pages


def explorer_pages() -> list[str]:
    return [p for p in site_pages() if 'class="elastolab-explorer"' in (SITE / p).read_text(encoding="utf-8")]


def _open(context, base_url, path):
    page = context.new_page()
    errors = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{base_url}/{path}", wait_until="load")
    hold_scenes(page)  # the explorers are tested here, not the 3D scenes
    page.wait_for_function("() => [...document.querySelectorAll('.elastolab-explorer')]"
                           ".every(e => e.dataset.ready === 'true' && e.querySelector('.main-svg'))")
    return page, errors


def _figure_state(explorer) -> str:
    """What the figure draws: the path data of its traces and the bar heights."""
    return explorer.evaluate("e => [...e.querySelectorAll('.elx-figure path.js-line, .elx-figure .bars path')]"
                             ".map(p => p.getAttribute('d')).join('|')")


def test_the_book_has_explorers():
    # chapter 1 (mass, motion time, stiffness, damping) and chapter 2 (and the design mass)
    assert {"chapters/01_base_excited_mass.html", "chapters/02_differential_flatness.html"} <= set(explorer_pages())


@pytest.mark.parametrize("path", explorer_pages())
def test_every_slider_moves_the_figure_and_the_explorer_fits_a_phone(browser_context, base_url, path):
    before_offline = len(browser_context.offline_requests)
    page, errors = _open(browser_context, base_url, path)
    try:
        if "02_" in path:  # first: it starts from the state the page was built with
            _fbc_overtakes_solid_at_98_g(page)
        redraws = _move_every_slider(page)
        _fits_a_phone(page, path)
    finally:
        page.close()
    print(f"\n{path}: {len(redraws)} slider changes, redraw median {statistics.median(redraws):.1f} ms, "
          f"max {max(redraws):.1f} ms (Chromium, this machine)")
    assert not errors, errors
    assert browser_context.offline_requests[before_offline:] == []


def _move_every_slider(page) -> list[float]:
    """Every slider, labelled with its unit, moves its readout, its aria-valuetext, the text read
    out and the figure; the redraw times (ms) the page records."""
    redraws = []
    for explorer in page.locator(".elastolab-explorer").all():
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
    explorer = page.locator(".elastolab-explorer").first
    assert explorer.locator("input[data-axis='design_mass']").get_attribute("aria-valuetext") == "281 g"
    assert _residuals(explorer)["FBC"] < _residuals(explorer)["solid"]
    _set_slider(page, explorer, "mass", "98 g")
    residuals = _residuals(explorer)
    assert residuals["FBC"] > residuals["solid"], residuals
    assert "lowest: solid" in explorer.locator(".elx-readout").inner_text()


_FITS = """([e, width]) => { const box = e.getBoundingClientRect(), figure = e.querySelector('.elx-figure .main-svg');
    return box.left >= 0 && box.right <= width + 1 && figure.getBoundingClientRect().width <= box.width + 1; }"""


def _fits_a_phone(page, path) -> None:
    """At phone width every explorer and its figure (which Plotly redraws to its box) fit the screen."""
    page.set_viewport_size(PHONE)
    for explorer in page.locator(".elastolab-explorer").all():
        explorer.scroll_into_view_if_needed()
        try:
            page.wait_for_function(_FITS, arg=[explorer.element_handle(), PHONE["width"]], timeout=10_000)
        except PlaywrightTimeout:
            box, figure = explorer.bounding_box(), explorer.locator(".elx-figure .main-svg").first.bounding_box()
            raise AssertionError(f"{path}: at {PHONE['width']} px an explorer spans {box['x']:.0f}.."
                                 f"{box['x'] + box['width']:.0f} px, its figure {figure['width']:.0f} px wide") from None
    save_screenshot(page, path, "phone-explorers")
