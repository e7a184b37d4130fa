"""Turn the explorers' placeholders into static explorers when the book is built.

A chapter's explorer displays, next to its live ipywidgets panel, a small
text/html placeholder that names its methods and controls
(:func:`elastolab.presentation.static_explorer.placeholder`); executing the
notebook (under nbval, or in Jupyter) costs nothing more.  Here, while Sphinx
writes a page, each placeholder becomes the static explorer: elastolab
computes its grid (:class:`~elastolab.presentation.static_explorer.StaticExplorer`),
and the page gets the explorer's script, Plotly.js and style, served from the
site root (``book/assets.py`` puts them in ``book/_extra/explorer/``).

The HTML of each explorer is kept in ``_build/.static-explorer/``, keyed by
its spec and a hash of the elastolab package, so a rebuild with an unchanged
package does not compute it again.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

from elastolab.presentation import static_explorer

PLACEHOLDER = re.compile(r'<div class="elastolab-static-explorer" data-spec="([^"]*)">.*?</div>', re.S)
ASSETS = ("explorer/plotly-basic.min.js", "explorer/static_explorer.js")
STYLE = "explorer/static_explorer.css"
_PACKAGE = {}  # the elastolab package hash of this build (set when the builder starts)


def _package_hash() -> str:
    import elastolab

    digest = hashlib.sha256()
    root = Path(elastolab.__file__).parent
    for path in sorted(root.rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts:
            digest.update(path.relative_to(root).as_posix().encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _explorer_html(app, attribute: str, element_id: str) -> str:
    cache = Path(app.outdir).parent / ".static-explorer"
    key = hashlib.sha256(f"{_PACKAGE['hash']}|{attribute}|{element_id}".encode()).hexdigest()[:24]
    path = cache / f"{key}.html"
    if path.is_file():
        return path.read_text(encoding="utf-8")
    text = static_explorer.render(static_explorer.spec_from_placeholder(attribute), element_id)
    cache.mkdir(parents=True, exist_ok=True)
    partial = path.with_suffix(".tmp")
    partial.write_text(text, encoding="utf-8")
    partial.replace(path)
    return text


def _page_context(app, pagename, templatename, context, doctree):
    body = context.get("body", "")
    if "elastolab-static-explorer" not in body:
        return
    count = iter(range(1, 1000))

    def replace(match):
        element_id = f"explorer-{pagename.replace('/', '-')}-{next(count)}"
        return _explorer_html(app, match.group(1), element_id)

    body = PLACEHOLDER.sub(replace, body)
    pathto = context["pathto"]
    scripts = "".join(f'<script src="{pathto(src, 1)}"></script>' for src in ASSETS)
    context["body"] = f'<link rel="stylesheet" href="{pathto(STYLE, 1)}">' + body + scripts


def _builder_inited(app):
    _PACKAGE["hash"] = _package_hash()


def setup(app):
    app.connect("builder-inited", _builder_inited)
    app.connect("html-page-context", _page_context)
    return {"parallel_read_safe": True, "parallel_write_safe": False}
