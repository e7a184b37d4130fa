"""Every page of the built book, loaded in headless Chromium with no network.

For each page (desktop width, light theme, then phone width, dark theme):

- no JavaScript error (console error or uncaught exception);
- no request leaves the machine (the context aborts them; the test lists them);
- every image loads (``naturalWidth > 0``); every figure outside a widget has a caption; figure
  text stays readable as shown (contrast);
- every math element is typeset by the local MathJax, without a TeX error;
- every ipywidget view is rendered with content (its initial state from the build);
- every meshcat iframe draws a non-blank canvas, and its animation advances;
- a full-page screenshot is saved under ``_build/screenshots/``.
"""

from __future__ import annotations

import io

import numpy as np
from PIL import Image
from playwright.sync_api import TimeoutError as PlaywrightTimeout

from conftest import PHONE

# Pages with several animated meshcat scenes keep a software-rendered WebGL busy on the page's
# own thread (srcdoc iframes share it): element queries can wait that long on 2 loaded cores.
LOAD_TIMEOUT_MS = 120_000
ANIMATION_CHECKS = 6  # screenshots 0.7 s apart until the 3D scene shows a new frame
# WCAG's minimum contrast for graphics. Measured as shown (scaled to the column, antialiased),
# labels drawn at 6:1 in the PNG measure about 3.5:1; the transparent mid-grey style the course
# first had measured 2.5-2.8:1 on the dark-mode image card, and fails.
MIN_CONTRAST = 3.0


def _screenshot_name(page_path: str) -> str:
    return page_path.replace("/", "__").removesuffix(".html") + ".png"


def _open(context, base_url, page_path, viewport=None, color_scheme="light"):
    """Open a page, collecting JavaScript errors, and wait until it is idle."""
    page = context.new_page()
    errors = []
    page.on("console", lambda m: errors.append(f"console: {m.text}") if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(f"exception: {e}"))
    page.on("response", lambda r: errors.append(f"HTTP {r.status}: {r.url}") if r.status >= 400 else None)
    if viewport:
        page.set_viewport_size(viewport)
    page.emulate_media(color_scheme=color_scheme)
    page.goto(f"{base_url}/{page_path}", wait_until="load", timeout=LOAD_TIMEOUT_MS)
    try:  # a settling heuristic only: the checks below wait for what they need themselves
        page.wait_for_load_state("networkidle", timeout=10_000)
    except PlaywrightTimeout:
        pass
    return page, errors


def _wait_for_math(page) -> list[str]:
    if page.locator(".math").count() == 0:
        return []
    page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise",
                           timeout=LOAD_TIMEOUT_MS)
    page.evaluate("() => MathJax.startup.promise")
    missing = page.evaluate(
        "() => [...document.querySelectorAll('.math')]"
        ".filter(e => !e.querySelector('mjx-container')).map(e => e.textContent.slice(0, 60))"
    )
    broken = page.evaluate(  # TeX errors are drawn in the page (yellow boxes), not logged
        "() => [...document.querySelectorAll('mjx-merror')].map(e => e.getAttribute('data-mjx-error') || e.textContent)"
    )
    return [f"math not typeset: {text!r}" for text in missing] + [f"TeX error: {text}" for text in broken]


def _check_widgets(page) -> list[str]:
    views = page.locator('script[type="application/vnd.jupyter.widget-view+json"]').count()
    if views == 0:
        return []
    try:
        page.wait_for_function(
            """n => [...document.querySelectorAll('script[type="application/vnd.jupyter.widget-view+json"]')]
                   .filter(s => { const a = s.previousElementSibling;
                                  return a && a.classList.contains('widget-subarea')
                                         && a.getBoundingClientRect().height > 0
                                         && a.innerText.trim().length + a.querySelectorAll('img,canvas,svg').length > 0; })
                   .length === n""",
            arg=views,
            timeout=LOAD_TIMEOUT_MS,
        )
    except Exception:
        rendered = page.locator(".widget-subarea").count()
        return [f"{views} widget views in the page, {rendered} rendered with content"]
    return []


def _luminance(rgb: np.ndarray) -> np.ndarray:
    """WCAG relative luminance of sRGB colours in 0..1."""
    linear = np.where(rgb <= 0.03928, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    return linear @ np.array([0.2126, 0.7152, 0.0722])


def _ink_contrast(png: bytes) -> float:
    """Contrast of a figure's darkest ink (text, axes) against its background, as rendered.

    The background is the most common colour of the rendered image (the page showing through a
    transparent figure, the card the theme puts behind images in dark mode, or the figure's own
    face). Returns the WCAG contrast ratio against it that the strongest 0.2 % of the image's
    pixels (at least 50) reach: the labels and ticks, unless those are missing or faint.
    """
    rgb = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).reshape(-1, 3)
    colours, counts = np.unique(rgb, axis=0, return_counts=True)
    background = colours[np.argmax(counts)] / 255.0
    lum, bg = _luminance(rgb / 255.0), float(_luminance(background))
    ratio = np.sort((np.maximum(lum, bg) + 0.05) / (np.minimum(lum, bg) + 0.05))
    return float(ratio[-max(50, int(0.002 * ratio.size))])


def _check_images(page) -> list[str]:
    problems = []
    images = page.locator("img")
    for i in range(images.count()):
        image = images.nth(i)
        if not image.is_visible():
            continue
        image.scroll_into_view_if_needed(timeout=LOAD_TIMEOUT_MS)
        src = image.evaluate("i => i.currentSrc || i.src")
        try:
            image.evaluate("i => i.decode()")
        except Exception:
            pass
        if not image.evaluate("i => i.complete && i.naturalWidth > 0"):
            problems.append(f"image does not load: {src[:80]}")
            continue
        is_figure = "i => !!i.closest('article') && i.naturalWidth > 100"  # figures, not icons
        if image.evaluate(is_figure + " && !i.closest('.widget-subarea')"):
            caption = image.evaluate("i => { const f = i.closest('figure'); const c = f && f.querySelector('figcaption');"
                                     " return c ? c.innerText.trim() : ''; }")
            if not caption:
                problems.append(f"figure without a caption: {src[:80]}")
        if image.evaluate(is_figure):
            contrast = _ink_contrast(image.screenshot(timeout=LOAD_TIMEOUT_MS))
            if contrast < MIN_CONTRAST:
                problems.append(f"figure text/axes too faint as shown (contrast {contrast:.1f} < "
                                f"{MIN_CONTRAST}): {src[:80]}")
    return problems


def _canvas_pixels(iframe) -> np.ndarray:
    png = iframe.screenshot(timeout=LOAD_TIMEOUT_MS)
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)


def _check_3d_views(page) -> list[str]:
    problems = []
    frames = page.locator("iframe")
    for i in range(frames.count()):
        element = frames.nth(i)
        element.scroll_into_view_if_needed(timeout=LOAD_TIMEOUT_MS)
        frame = element.element_handle().content_frame()
        if frame is None:
            problems.append(f"iframe {i} has no document")
            continue
        frame.wait_for_load_state("load", timeout=LOAD_TIMEOUT_MS)
        if not frame.evaluate("() => !!(window.MeshCat || document.querySelector('script[src*=\"meshcat\"]'))"):
            continue
        try:
            frame.wait_for_selector("canvas", timeout=LOAD_TIMEOUT_MS)
        except Exception:
            problems.append(f"meshcat iframe {i}: no canvas")
            continue
        page.wait_for_timeout(1000)
        first = _canvas_pixels(element)
        flat = first.reshape(-1, 3)
        background = np.median(flat, axis=0)
        drawn = np.mean(np.abs(flat - background).max(axis=1) > 8)
        if drawn < 0.01:
            problems.append(f"meshcat iframe {i}: canvas is blank ({drawn:.2%} of pixels drawn)")
        # Software WebGL on a busy machine may draw a four-robot scene at under 1 frame/s:
        # the animation must show a new frame within ANIMATION_CHECKS * 0.7 s.
        for _ in range(ANIMATION_CHECKS):
            page.wait_for_timeout(700)
            if np.any(np.abs(first - _canvas_pixels(element)).max(axis=2) > 8):
                break
        else:
            problems.append(f"meshcat iframe {i}: animation does not advance "
                            f"(no new frame in {ANIMATION_CHECKS * 0.7:.1f} s)")
    return problems


def _save_screenshot(page, path) -> None:
    # Back to the top with nothing focused, or the sticky header and the focused "skip to main
    # content" link are drawn in the middle of the full-page image.
    page.evaluate("() => { document.activeElement && document.activeElement.blur(); window.scrollTo(0, 0); }")
    page.wait_for_timeout(300)
    page.screenshot(path=str(path), full_page=True)


def _offline(context, before: int) -> list[str]:
    return [f"request left the machine: {url}" for url in context.offline_requests[before:]]


def test_page(browser_context, base_url, screenshot_dir, page_path):
    """Desktop width, light theme: every check, and a full-page screenshot."""
    before = len(browser_context.offline_requests)
    page, errors = _open(browser_context, base_url, page_path)
    try:
        problems = (_wait_for_math(page) + _check_widgets(page) + _check_images(page)
                    + _check_3d_views(page))
        _save_screenshot(page, screenshot_dir / _screenshot_name(page_path))
        problems += errors + _offline(browser_context, before)
    finally:
        page.close()
    assert not problems, f"{page_path}:\n  " + "\n  ".join(problems)


def test_page_phone_dark(browser_context, base_url, screenshot_dir, page_path):
    """Phone width (390 px), dark theme: the page works and its figures stay readable."""
    before = len(browser_context.offline_requests)
    page, errors = _open(browser_context, base_url, page_path, viewport=PHONE, color_scheme="dark")
    try:
        theme = page.evaluate("() => document.documentElement.dataset.theme")
        problems = [] if theme == "dark" else [f"dark theme not applied (data-theme={theme!r})"]
        problems += _wait_for_math(page) + _check_widgets(page) + _check_images(page)
        _save_screenshot(page, screenshot_dir / "phone-dark" / _screenshot_name(page_path))
        problems += errors + _offline(browser_context, before)
    finally:
        page.close()
    assert not problems, f"{page_path}:\n  " + "\n  ".join(problems)


def test_request_to_another_host_is_aborted(browser_context, base_url):
    """The guard itself: a request to another host is aborted and recorded."""
    before = len(browser_context.offline_requests)
    page = browser_context.new_page()
    try:
        page.goto(f"{base_url}/genindex.html", wait_until="load")
        page.evaluate("() => fetch('https://cdn.jsdelivr.net/npm/requirejs').catch(() => null)")
        page.wait_for_timeout(200)
    finally:
        page.close()
    assert any("cdn.jsdelivr.net" in url for url in browser_context.offline_requests[before:])
