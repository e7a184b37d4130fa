"""axe-core over every page of the built book, in Chromium: no critical or serious violation.

axe-core is the npm package pinned in package.json (``npm ci`` puts it in node_modules/; the site
does not serve it). Each page is checked once it has settled (math typeset, widgets and explorers
drawn); every violation found, of any impact, is written to ``_build/axe/<page>.json``.
"""

from __future__ import annotations

import json

from playwright.sync_api import TimeoutError as PlaywrightTimeout

from conftest import BUILD, ROOT

AXE = ROOT / "node_modules" / "axe-core" / "axe.min.js"
BLOCKING = {"critical", "serious"}


def _settle(page) -> None:
    try:
        page.wait_for_load_state("networkidle", timeout=10_000)
    except PlaywrightTimeout:
        pass
    if page.locator(".math").count():
        page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise")
        page.evaluate("() => MathJax.startup.promise")
    if page.locator(".elastolab-explorer").count():
        page.wait_for_function("() => [...document.querySelectorAll('.elastolab-explorer')]"
                               ".every(e => e.dataset.ready === 'true')")


def test_no_serious_violation(browser_context, base_url, page_path):
    assert AXE.is_file(), f"{AXE} missing: run `npm ci` (make assets does)"
    page = browser_context.new_page()
    try:
        page.goto(f"{base_url}/{page_path}", wait_until="load")
        _settle(page)
        page.add_script_tag(path=str(AXE))
        violations = page.evaluate("async () => (await axe.run(document, {resultTypes: ['violations']})).violations"
                                   ".map(v => ({id: v.id, impact: v.impact, help: v.help,"
                                   " nodes: v.nodes.map(n => n.target.join(' ')).slice(0, 5), count: v.nodes.length}))")
    finally:
        page.close()
    report = BUILD / "axe" / (page_path.replace("/", "__").removesuffix(".html") + ".json")
    report.parent.mkdir(parents=True, exist_ok=True)
    report.write_text(json.dumps(violations, indent=1))
    blocking = [v for v in violations if v["impact"] in BLOCKING]
    summary = "\n  ".join(f"{v['impact']} {v['id']} x{v['count']}: {v['help']} ({'; '.join(v['nodes'])})"
                          for v in blocking)
    assert not blocking, f"{page_path}:\n  {summary}"
