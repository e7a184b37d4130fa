"""axe-core in a loaded page: no critical or serious violation.

axe-core is the npm package pinned in package.json (``npm ci`` puts it in node_modules/; the site
does not serve it).  :func:`check_axe` runs it on a page that has settled (math typeset, widgets
and explorers drawn) and writes every violation found, of any impact, to
``_build/axe/<page>.json``.
"""

from __future__ import annotations

import json

from conftest import BUILD, ROOT

AXE = ROOT / "node_modules" / "axe-core" / "axe.min.js"
BLOCKING = {"critical", "serious"}


def check_axe(page, page_path: str) -> list[str]:
    """The page's critical and serious axe-core violations, one line each."""
    assert AXE.is_file(), f"{AXE} missing: run `npm ci` (make assets does)"
    if page.locator(".elastolab-explorer").count():
        page.wait_for_function("() => [...document.querySelectorAll('.elastolab-explorer')]"
                               ".every(e => e.dataset.ready === 'true')")
    page.add_script_tag(path=str(AXE))
    violations = page.evaluate("async () => (await axe.run(document, {resultTypes: ['violations']})).violations"
                               ".map(v => ({id: v.id, impact: v.impact, help: v.help,"
                               " nodes: v.nodes.map(n => n.target.join(' ')).slice(0, 5), count: v.nodes.length}))")
    report = BUILD / "axe" / (page_path.replace("/", "__").removesuffix(".html") + ".json")
    report.parent.mkdir(parents=True, exist_ok=True)
    report.write_text(json.dumps(violations, indent=1))
    return [f"axe {v['impact']} {v['id']} x{v['count']}: {v['help']} ({'; '.join(v['nodes'])})"
            for v in violations if v["impact"] in BLOCKING]
