"""axe-core in a loaded page: no critical or serious violation.

axe-core is the npm package pinned in package.json (``npm ci`` puts it in node_modules/). The site
does not hold it; the test server serves it at ``conftest.AXE_URL``, so that Chromium compiles it
once and keeps the compiled code for the next page. :func:`check_axe` runs it on a page that has
settled (math typeset, widgets and explorers drawn) and writes every violation found, of any
impact, to ``_build/axe/<page>.json``.
"""

from __future__ import annotations

import json

from conftest import AXE, AXE_URL, BUILD
BLOCKING = {"critical", "serious"}


def check_axe(page, page_path: str, base_url: str) -> list[str]:
    """The page's critical and serious axe-core violations, one line each."""
    assert AXE.is_file(), f"{AXE} missing: run `npm ci` (make assets does)"
    if page.locator(".elastolab-explorer").count():
        page.wait_for_function("() => [...document.querySelectorAll('.elastolab-explorer')]"
                               ".every(e => e.dataset.ready === 'true')")
    page.add_script_tag(url=base_url + AXE_URL)
    # iframes: false: the only frames are the 3D scenes, a canvas each, named by their iframe's
    # title (which axe checks here, in the page). Axe is loaded in the page only, so asking the
    # frames checks nothing and waits about a second a page for answers that never come.
    violations = page.evaluate("async () => (await axe.run(document, {resultTypes: ['violations'], iframes: false}))"
                               ".violations"
                               ".map(v => ({id: v.id, impact: v.impact, help: v.help,"
                               " nodes: v.nodes.map(n => n.target.join(' ')).slice(0, 5), count: v.nodes.length}))")
    report = BUILD / "axe" / (page_path.replace("/", "__").removesuffix(".html") + ".json")
    report.parent.mkdir(parents=True, exist_ok=True)
    report.write_text(json.dumps(violations, indent=1))
    return [f"axe {v['impact']} {v['id']} x{v['count']}: {v['help']} ({'; '.join(v['nodes'])})"
            for v in violations if v["impact"] in BLOCKING]
