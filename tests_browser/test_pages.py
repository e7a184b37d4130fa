"""Every page of the built book, loaded in headless Chromium with no network.

Each page is loaded once, at desktop width in the light theme, and checked; then the same page
is turned to phone width (390 px) and the dark theme, as a reader's screen or setting turns it,
and checked again:

- no JavaScript error (console error or uncaught exception);
- no request leaves the machine (the browser cannot send them; the test lists them);
- every image loads (``naturalWidth > 0``); every figure outside a widget has a caption; figure
  text stays readable as shown (contrast), in both views;
- every math element is typeset by the local MathJax, without a TeX error;
- every ipywidget view is rendered with content (its initial state from the build);
- every 3D scene is an iframe that loads lazily, with a title and a figure caption; the first one
  of a page, scrolled to, signals drawn frames (``data-frames``, its ready signal), is not blank,
  plays (the animation time advances), and is drawn as its animation says: the robot moves during
  the move, and the camera's close-up of the load has the zoom the scene states;
- at phone width the page and its display equations fit the screen and the 3D scenes stack;
- at desktop width axe-core finds no critical or serious violation (every violation found is
  written to ``_build/axe/``; see ``axe.py``);
- a chapter page weighs at most 1.5 MB: its HTML, its own data and images (scripts and styles
  served once from the site root not counted);
- on a page with an explorer, after axe-core: every slider moves its readout, its text and its
  figure, chapter 2's case shows what the chapter says, and at phone width the explorers fit
  (``explorers.py``).

With ``ELASTOLAB_SCREENSHOTS=1`` a full-page screenshot of each view is saved under
``_build/screenshots/`` as well, to look at; a full-page image costs 2-4 s a chapter in
software rendering, so the checks themselves use only the figures' own pixels.
"""

from __future__ import annotations

import base64
import io
import statistics

import numpy as np
from PIL import Image
from playwright.sync_api import TimeoutError as PlaywrightTimeout

import explorers
from axe import check_axe
from conftest import AXE_URL, PHONE, SCENES, goto, hold_scenes, save_screenshot

# Every wait is on an explicit signal (the load event, MathJax's promise, rendered widgets, a scene's
# data-frames counter); this only bounds how long a wait may take before it counts as a failure
# (software WebGL on 2 cores shared with other work draws slowly).
LOAD_TIMEOUT_MS = 60_000
ADVANCE_TIMEOUT_MS = 15_000  # a playing scene shows a later animation time within this
# WCAG's minimum contrast for graphics. Measured as shown (scaled to the column, antialiased),
# labels drawn at 6:1 in the PNG measure about 3.5:1; the transparent mid-grey style the course
# first had measured 2.5-2.8:1 on the dark-mode image card, and fails.
MIN_CONTRAST = 3.0

PAGE_BUDGET = 1_500_000  # bytes per chapter page: its HTML, its own data and images
SHARED = ("_static/", "ipywidgets/", "mathjax/", "meshcat/", "explorer/", "a11y/", "searchindex.js",
          AXE_URL[1:])
"""Scripts and styles served once from the site root (and the test's axe-core): not counted in a
page's weight."""


def _open(context, base_url, page_path, sizes):
    """Open a page at desktop width in the light theme, collecting JavaScript errors (and into
    ``sizes`` the bytes of every response not under :data:`SHARED`), and wait until it is idle."""
    page = context.new_page()
    errors = []

    def record(response):
        local = response.url.removeprefix(base_url + "/").split("?")[0]
        if response.ok and not local.startswith(SHARED):
            try:
                sizes[local] = len(response.body())
            except Exception:  # a response without a body (a redirect)
                pass
    page.on("response", record)
    # A resource that answers with an HTTP error is logged as a console error ("Failed to load
    # resource: ... 404") with its address as the location: no listener on every response needed.
    page.on("console", lambda m: errors.append(f"console: {m.text} ({m.location.get('url', '')})")
            if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(f"exception: {e}"))
    page.emulate_media(color_scheme="light")
    goto(page, base_url, page_path, LOAD_TIMEOUT_MS)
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


def _ink_contrast(image: Image.Image) -> float:
    """Contrast of a figure's darkest ink (text, axes) against its background, as rendered.

    The background is the most common colour of the rendered image (the page showing through a
    transparent figure, the card the theme puts behind images in dark mode, or the figure's own
    face). Returns the WCAG contrast ratio against it that the strongest 0.2 % of the image's
    pixels (at least 50) reach: the labels and ticks, unless those are missing or faint.
    """
    rgb = np.asarray(image.convert("RGB")).reshape(-1, 3)
    packed = (rgb[:, 0].astype(np.int32) << 16) | (rgb[:, 1].astype(np.int32) << 8) | rgb[:, 2]
    colours, counts = np.unique(packed, return_counts=True)
    common = colours[np.argmax(counts)]
    background = np.array([common >> 16, (common >> 8) & 255, common & 255]) / 255.0
    lum, bg = _luminance(rgb / 255.0), float(_luminance(background))
    ratio = (np.maximum(lum, bg) + 0.05) / (np.minimum(lum, bg) + 0.05)
    k = max(50, int(0.002 * ratio.size))
    return float(np.partition(ratio, ratio.size - k)[ratio.size - k])


_IMAGES = """() => Promise.all([...document.querySelectorAll('img')].map(async (i) => {
    const style = getComputedStyle(i), r = i.getBoundingClientRect();
    if (style.visibility === 'hidden' || style.display === 'none' || r.width === 0 || r.height === 0) return null;
    i.loading = 'eager';  // a lazy image off screen loads now
    try { await i.decode(); } catch (e) { }
    const figure = !!i.closest('article') && i.naturalWidth > 100;  // figures, not icons
    const f = i.closest('figure'), c = f && f.querySelector('figcaption');
    return { src: i.currentSrc || i.src, loaded: i.complete && i.naturalWidth > 0, figure,
             needsCaption: figure && !i.closest('.widget-subarea'), caption: c ? c.innerText.trim() : '' };
})).then((all) => all.filter((x) => x))"""

_FIGURE = "i => !!i.closest('article') && i.naturalWidth > 100 && i.getBoundingClientRect().width > 0"


def _check_images(page) -> list[str]:
    """Every visible image loads; every figure outside a widget has a caption."""
    problems = []
    for image in page.evaluate(_IMAGES):
        if not image["loaded"]:
            problems.append(f"image does not load: {image['src'][:80]}")
        elif image["needsCaption"] and not image["caption"]:
            problems.append(f"figure without a caption: {image['src'][:80]}")
    return problems


def _check_contrast(page) -> list[str]:
    """Figure text stays readable as shown: each figure's pixels as the page draws them (its
    background showing through), scrolled to the middle of the screen, clear of the sticky
    header."""
    problems = []
    for image in page.locator("article img").all():
        box = image.evaluate(f"i => {{ if (!({_FIGURE})(i)) return null; i.scrollIntoView({{block: 'center'}});"
                             " const r = i.getBoundingClientRect(); return {x: r.left, y: r.top, width: r.width,"
                             " height: r.height}; }")
        if box is None:
            continue
        shown = page.screenshot(clip=box, animations="disabled", timeout=LOAD_TIMEOUT_MS)
        contrast = _ink_contrast(Image.open(io.BytesIO(shown)))
        if contrast < MIN_CONTRAST:
            problems.append(f"figure text/axes too faint as shown (contrast {contrast:.1f} < "
                            f"{MIN_CONTRAST}): {image.evaluate('i => i.currentSrc || i.src')[:80]}")
    return problems


def _canvas_pixels(element) -> np.ndarray:
    png = element.screenshot(timeout=LOAD_TIMEOUT_MS)
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)


def _changed(a: np.ndarray, b: np.ndarray) -> float:
    """Fraction of pixels that differ visibly between two screenshots of one element."""
    return float(np.mean(np.abs(a - b).max(axis=2) > 8))


def _next_frame(element, frames: int) -> int:
    """Wait (on the scene's ready signal) until it has drawn more than ``frames`` frames."""
    element.page.wait_for_function("([f, n]) => +f.dataset.frames > n", arg=[element.element_handle(), frames],
                                   polling=50, timeout=LOAD_TIMEOUT_MS)
    return int(element.get_attribute("data-frames"))


def _check_3d_views(page) -> list[str]:
    """Every scene: lazily loaded, titled and captioned.  The first one, loaded: drawn, playing, and
    drawn as its animation says (the robot moves, the camera closes in on the load)."""
    problems = []
    scenes = page.locator(SCENES)
    count = scenes.count()
    for i in range(count):
        element = scenes.nth(i)
        if element.get_attribute("loading") != "lazy":
            problems.append(f"3D scene {i}: iframe without loading=lazy")
        caption = element.evaluate("f => { const c = f.closest('figure')?.querySelector('figcaption');"
                                   " return c ? c.innerText.trim() : ''; }")
        if not caption:
            problems.append(f"3D scene {i}: no figure caption")
    if count == 0:
        return problems
    below = [i for i in range(count) if scenes.nth(i).evaluate(
        "f => f.getBoundingClientRect().top > 2 * window.innerHeight")]
    if below and scenes.nth(below[-1]).evaluate("f => !f.dataset.srcdoc"):
        problems.append(f"3D scene {below[-1]}: loaded although far below the viewport (not lazy)")
    hold_scenes(page, keep=0)
    element = scenes.first
    element.scroll_into_view_if_needed(timeout=LOAD_TIMEOUT_MS)
    try:
        frames = _next_frame(element, 0)
    except Exception:
        return problems + ["3D scene 0: never drew a frame (no data-frames ready signal)"]
    first = _canvas_pixels(element)
    flat = first.reshape(-1, 3)
    drawn = np.mean(np.abs(flat - np.median(flat, axis=0)).max(axis=1) > 8)
    if drawn < 0.01:
        problems.append(f"3D scene 0: canvas is blank ({drawn:.2%} of pixels drawn)")
    # the clip plays by itself: new frames at later animation times
    for _ in range(2):  # twice, so that a wrap to the clip's start counts as well
        time0 = element.get_attribute("data-time")
        try:
            page.wait_for_function("([f, t]) => f.dataset.time !== t", arg=[element.element_handle(), time0],
                                   polling=50, timeout=ADVANCE_TIMEOUT_MS)
        except PlaywrightTimeout:
            problems.append(f"3D scene 0: animation does not advance (time stays {time0} s for "
                            f"{ADVANCE_TIMEOUT_MS / 1000:g} s)")
            break
    frames = int(element.get_attribute("data-frames"))
    # drawn as the animation says: seek to the move, later in the move, and the close-up, and read
    # the canvas the viewer draws then
    frame = element.element_handle().content_frame()
    info = frame.evaluate("() => { viewer.animator.pause(); return window.elastolabScene.info; }")
    start, stop = info["move"]
    shots = {}
    for name, at in (("moving", start + 0.4 * (stop - start)), ("later", start + 0.7 * (stop - start)),
                     ("close-up", (info["closeup"] or [stop, stop])[1] + 0.05)):
        url = frame.evaluate(f"() => {{ viewer.animator.seek({at}); return viewer.capture_image(); }}")
        png = base64.b64decode(url.split(",", 1)[1])
        shots[name] = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)
    if _changed(shots["moving"], shots["later"]) < 0.002:
        problems.append("3D scene 0: the robot does not move between two times of its move")
    if info["closeup"]:
        zoom = frame.evaluate("() => viewer.scene_tree.find(['meshcat']).object.scale.x")
        if abs(zoom / info["zoom"] - 1) > 1e-3:
            problems.append(f"3D scene 0: close-up zoom {zoom:.3g}, expected {info['zoom']:.3g}")
        if _changed(shots["later"], shots["close-up"]) < 0.2:
            problems.append("3D scene 0: the close-up does not change the view")
    return problems


def _check_3d_layout(page) -> list[str]:
    """On a narrow screen the scenes stack: each as wide as the column, none past the screen's edge."""
    boxes = page.locator(SCENES).evaluate_all(
        "fs => fs.map(f => { const r = f.getBoundingClientRect(); return [r.left, r.right, r.top, r.bottom]; })")
    width = page.evaluate("() => document.documentElement.clientWidth")
    problems = [f"3D scene {i} reaches past the screen ({right:.0f} > {width} px)"
                for i, (left, right, top, bottom) in enumerate(boxes) if right > width + 0.5 or left < -0.5]
    problems += [f"3D scenes {i} and {i + 1} side by side on a {width} px screen (not stacked)"
                 for i in range(len(boxes) - 1) if boxes[i + 1][2] < boxes[i][3] - 0.5]
    return problems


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


def _check_phone_fit(page) -> list[str]:
    """At phone width no page is wider than the screen and no display equation is clipped: a
    display equation may be wider than the column, but then it must scroll inside its own box."""
    problems = []
    width = page.evaluate("() => document.documentElement.scrollWidth")
    if width > PHONE["width"] + 1:
        wide = page.evaluate("""w => [...document.querySelectorAll('article *')]
            .filter(e => e.getBoundingClientRect().right > w + 1 && getComputedStyle(e).position !== 'fixed')
            .slice(0, 3).map(e => e.tagName + '.' + e.className + ': ' + e.textContent.slice(0, 40))""",
                             PHONE["width"])
        problems.append(f"page is {width} px wide at {PHONE['width']} px: {wide}")
    return problems + [f"display equation clipped: {text!r}" for text in page.evaluate(_CLIPPED)]


def _offline(context, before: int) -> list[str]:
    return [f"request left the machine: {url}" for url in context.offline_requests[before:]]


def _check_weight(page_path, sizes) -> list[str]:
    """A chapter page, with every image it shows loaded, weighs at most :data:`PAGE_BUDGET`."""
    total, largest = sum(sizes.values()), sorted(sizes.items(), key=lambda kv: -kv[1])[:4]
    print(f"\n{page_path}: {total / 1e6:.3f} MB (" + ", ".join(f"{k} {v / 1e3:.0f} kB" for k, v in largest) + ")")
    if page_path.startswith("chapters/") and total > PAGE_BUDGET:
        return [f"page weighs {total} bytes > {PAGE_BUDGET}: {largest}"]
    return []


def _desktop_checks(page, base_url, page_path, sizes) -> list[str]:
    problems = _check_3d_views(page)  # first: then it pauses the one scene it loaded
    problems += _wait_for_math(page) + _check_widgets(page) + _check_images(page)
    problems += _check_contrast(page)
    problems += _check_weight(page_path, sizes)  # every image has loaded (_check_images)
    return problems + check_axe(page, page_path, base_url)


def _phone_dark_checks(page) -> list[str]:
    page.set_viewport_size(PHONE)
    page.emulate_media(color_scheme="dark")
    try:  # the theme follows the reader's setting (its "auto" mode), on its next frame
        page.wait_for_function("() => document.documentElement.dataset.theme === 'dark'", timeout=5_000)
    except PlaywrightTimeout:
        theme = page.evaluate("() => document.documentElement.dataset.theme")
        return [f"dark theme not applied (data-theme={theme!r})"]
    hold_scenes(page)
    problems = explorers.check_phone_fit(page)  # first: it waits for Plotly to redraw to the width
    problems += _check_3d_layout(page) + _check_images(page) + _check_phone_fit(page)
    return problems + _check_contrast(page)


def test_page(browser_context, base_url, page_path):
    """Desktop width, light theme: every check, the page's weight, axe-core, and the explorers'
    sliders; then phone width (390 px), dark theme: the page and its explorers fit the screen and
    its figures stay readable."""
    before, sizes = len(browser_context.offline_requests), {}
    page, errors = _open(browser_context, base_url, page_path, sizes=sizes)
    try:
        problems = _desktop_checks(page, base_url, page_path, sizes)
        save_screenshot(page, page_path)
        if page.locator(explorers.EXPLORER).count():
            redraws = explorers.check_sliders(page, page_path)
            print(f"\n{page_path}: {len(redraws)} slider changes, redraw median "
                  f"{statistics.median(redraws):.1f} ms, max {max(redraws):.1f} ms (Chromium, this machine)")
        problems += [f"at {PHONE['width']} px, dark: {problem}"
                     for problem in _phone_dark_checks(page)]
        save_screenshot(page, page_path, "phone-dark")
        problems += errors + _offline(browser_context, before)
    finally:
        page.close()
    assert not problems, f"{page_path}:\n  " + "\n  ".join(problems)


def test_the_book_has_explorers():
    # chapter 1 (mass, motion time, stiffness, damping) and chapter 2 (and the design mass)
    assert {"chapters/01_base_excited_mass.html", "chapters/02_differential_flatness.html"} <= set(
        explorers.explorer_pages())


def test_request_to_another_host_is_blocked(browser_context, base_url):
    """The guard itself: requests to another host, by name or by address, are recorded and fail."""
    before = len(browser_context.offline_requests)
    page = browser_context.new_page()
    try:
        page.goto(f"{base_url}/genindex.html", wait_until="load")
        outcomes = page.evaluate(
            "() => Promise.all(['https://cdn.jsdelivr.net/npm/requirejs', 'http://93.184.215.14/']"
            ".map((url) => fetch(url, {mode: 'no-cors'}).then(() => 'loaded', () => 'failed')))")
    finally:
        page.close()
    assert outcomes == ["failed", "failed"]
    recorded = browser_context.offline_requests[before:]
    assert any("cdn.jsdelivr.net" in url for url in recorded) and any("93.184.215.14" in url for url in recorded)
