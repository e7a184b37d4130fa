"""Fixtures for the browser suite: the built site on a local server, and a headless Chromium.

The suite checks the book the way a reader meets it. It needs the built book
(``make book`` writes ``_build/html``) and Debian's ``/usr/bin/chromium``; Playwright only drives
that browser (no browser is downloaded). Every request that would leave 127.0.0.1 is recorded
and fails, so the pages are tested with no network whether or not the machine has one: Chromium
sends everything but loopback to a proxy address where nothing listens and resolves no host
name but localhost. (Blocking in the browser rather than routing every request through
Playwright keeps page loads fast: a routed request waits for the Python process.)
"""

from __future__ import annotations

import functools
import http.server
import os
import re
import shutil
import tempfile
import threading
from pathlib import Path
from urllib.parse import urljoin, urlsplit

import pytest

ROOT = Path(__file__).resolve().parent.parent
BUILD = Path(os.environ.get("ELASTOLAB_BUILD", ROOT / "_build"))  # the book's _build folder
SITE = BUILD / "html"
SCREENSHOTS = BUILD / "screenshots"  # written only with ELASTOLAB_SCREENSHOTS=1 (see save_screenshot)
CHROMIUM = os.environ.get("ELASTOLAB_CHROMIUM", "/usr/bin/chromium")
AXE = ROOT / "node_modules" / "axe-core" / "axe.min.js"  # from npm ci, not in the site
AXE_URL = "/_test/axe.min.js"  # where the test server serves AXE

# Folders of the site that hold assets (scripts, fonts, images), not pages.
ASSET_DIRS = {"_static", "_images", "_sources", "ipywidgets", "mathjax", "meshcat"}

CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    # nothing leaves the machine: all but loopback goes to a dead proxy, no other name resolves
    "--proxy-server=http://127.0.0.1:9",
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost, EXCLUDE 127.0.0.1",
]

SCENES = "iframe[title^='3D scene']"

DESKTOP = {"width": 1280, "height": 900}
PHONE = {"width": 390, "height": 844}


def site_pages() -> list[str]:
    """Every HTML page of the built book, as a path relative to the site root."""
    if not (SITE / "index.html").is_file():
        raise pytest.UsageError(f"{SITE} has no built book: run `make book` first")
    return sorted(
        path.relative_to(SITE).as_posix()
        for path in SITE.rglob("*.html")
        if not ASSET_DIRS.intersection(path.relative_to(SITE).parts[:-1])
    )


def pytest_generate_tests(metafunc):
    if "page_path" in metafunc.fixturenames:
        metafunc.parametrize("page_path", site_pages())


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    """Serves the built site (and axe-core at AXE_URL); the site does not change during a run,
    so the browser may keep what it fetched instead of asking again on every page (each question
    is a round trip to a Python thread)."""

    def translate_path(self, path):
        return str(AXE) if path.split("?")[0] == AXE_URL else super().translate_path(path)

    def end_headers(self):
        self.send_header("Cache-Control", "max-age=3600")
        super().end_headers()

    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass


@pytest.fixture(scope="session")
def base_url():
    """Address of the built site, served from 127.0.0.1 on a free port."""
    handler = functools.partial(_QuietHandler, directory=str(SITE))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="session")
def browser_context():
    """A Chromium context with a fresh profile; requests off 127.0.0.1 are recorded (and fail)."""
    if not Path(CHROMIUM).exists():
        pytest.fail(f"{CHROMIUM} not found: install Debian's chromium (apt-get install -y chromium)")
    from playwright.sync_api import sync_playwright

    profile = tempfile.mkdtemp(prefix="elastolab-chromium-")
    with sync_playwright() as playwright:
        context = playwright.chromium.launch_persistent_context(
            profile,
            executable_path=CHROMIUM,
            headless=True,
            args=CHROMIUM_FLAGS,
            viewport=DESKTOP,
        )
        # A bound on any wait, not a delay: the tests wait on explicit signals (see test_pages.py).
        context.set_default_timeout(60_000)
        context.offline_requests = []
        # Such a request can only fail (see CHROMIUM_FLAGS): listening to failures alone keeps the
        # many local requests from each costing a message to this process.
        context.on("requestfailed", lambda request: None if is_local(request.url)
                   else context.offline_requests.append(request.url))
        yield context
        context.close()
    shutil.rmtree(profile, ignore_errors=True)


def is_local(url: str) -> bool:
    """True for addresses that do not leave the machine."""
    parts = urlsplit(url)
    if parts.scheme in {"data", "about", "blob", "javascript"}:
        return True
    return parts.scheme in {"http", "https", "ws", "wss"} and parts.hostname in {"127.0.0.1", "localhost"}


def pytest_configure(config):
    """Empty ``_build/screenshots`` once a run: in the only process, or in pytest-xdist's
    controller when the suite runs in parallel (``-n 2``), never in its workers."""
    if not hasattr(config, "workerinput"):
        shutil.rmtree(SCREENSHOTS, ignore_errors=True)


def pytest_collection_modifyitems(items):
    """The chapters first: they take several times as long as the other pages, and two workers
    finish together only when the long tests do not come last."""
    items.sort(key=lambda item: "chapters/" not in item.nodeid)


def save_screenshot(page, page_path: str, view: str = "") -> None:
    """With ``ELASTOLAB_SCREENSHOTS=1``, a full-page PNG of the page as it is now, to look at:
    ``_build/screenshots/[view/]<page>.png``. (Not a check; 2-4 s a chapter in software
    rendering, so off by default.)"""
    if os.environ.get("ELASTOLAB_SCREENSHOTS") != "1":
        return
    path = SCREENSHOTS / view / (page_path.replace("/", "__").removesuffix(".html") + ".png")
    path.parent.mkdir(parents=True, exist_ok=True)
    # Back to the top with nothing focused, or the sticky header and the focused "skip to main
    # content" link are drawn in the middle of the full-page image.
    page.evaluate("() => { document.activeElement && document.activeElement.blur(); window.scrollTo(0, 0); }")
    page.wait_for_function("() => scrollY === 0 && new Promise((done) => requestAnimationFrame(() => done(true)))")
    page.screenshot(path=str(path), full_page=True)


def goto(page, base_url, page_path, timeout=60_000) -> None:
    """Load ``page_path``; for a redirect page (index.html -> book/intro.html) the page it leads to."""
    page.goto(f"{base_url}/{page_path}", wait_until="load", timeout=timeout)
    redirect = re.search(r'http-equiv="Refresh" content="0; url=([^"]+)"', (SITE / page_path).read_text())
    if redirect:  # the checks are for the page it leads to
        page.wait_for_url(urljoin(f"{base_url}/{page_path}", redirect.group(1)), wait_until="load",
                          timeout=timeout)


def hold_scenes(page, keep=None) -> None:
    """Stop every 3D scene but ``keep`` (index) from using the CPU for the rest of the test.

    Each scene runs in a process of its own (a sandboxed iframe), but software WebGL can take a
    core, and the machine has two.  Scenes not loaded yet never load (their lazy ``data-srcdoc``
    is dropped: the screenshot shows the placeholder); loaded ones are swapped for an empty copy
    of their iframe (not navigated away: Playwright's driver trips over a cross-process frame
    navigating back).  Either way the iframe, its title and its caption stay in the page.
    """
    page.evaluate(
        """([selector, keep]) => document.querySelectorAll(selector).forEach((f, i) => {
              if (i === keep) return;
              delete f.dataset.srcdoc;
              if (f.hasAttribute("srcdoc")) {
                  const held = f.cloneNode(false);
                  held.removeAttribute("srcdoc");
                  f.replaceWith(held);
              }
          })""",
        [SCENES, -1 if keep is None else keep])
