"""Copy the JavaScript the built book needs into ``book/_extra/`` (served from the site root).

The built book must work with no network: the ipywidgets manager, require.js, MathJax, Plotly.js
and the meshcat viewer are served from the site itself instead of a CDN. Nothing here is committed:
``npm ci`` fetches the pinned npm packages (``package.json``/``package-lock.json``) into
``node_modules/``, the meshcat viewer comes from the installed meshcat wheel, and this script
copies them into ``book/_extra/``, which ``_config.yml`` names in ``html_extra_path``.

Layout of the site root after the build::

    ipywidgets/offline.js      book/widgets_offline.js (this project's set-up for the two below)
    ipywidgets/require.js      npm requirejs
    ipywidgets/embed-amd.js    npm @jupyter-widgets/html-manager (with its font files)
    chapters/@jupyter-widgets/ the same font files, where icon widgets on chapter pages ask
    mathjax/tex-mml-chtml.js   npm mathjax (es5 build, with fonts and lazily loaded parts)
    explorer/plotly-basic.min.js  npm plotly.js-basic-dist-min (the static explorers' plots)
    explorer/static_explorer.js   book/static_explorer.js and .css (this project's)
    a11y/a11y.js               book/a11y.js (this project's repairs of the theme's markup, every page)
    meshcat/main.min.js        meshcat-python wheel (elastolab.presentation.delta.install_viewer)

Usage: ``python book/assets.py`` (the Makefile's ``assets`` step).
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from elastolab.presentation.delta import install_viewer

ROOT = Path(__file__).resolve().parent.parent
NODE_MODULES = ROOT / "node_modules"
EXTRA = ROOT / "book" / "_extra"


FONT_SUFFIXES = {".woff", ".woff2", ".ttf", ".eot", ".svg"}


def _copy_ipywidgets(dest: Path, chapter_fonts: Path) -> None:
    dest.mkdir(parents=True, exist_ok=True)
    chapter_fonts.mkdir(parents=True, exist_ok=True)
    shutil.copy2(ROOT / "book" / "widgets_offline.js", dest / "offline.js")
    shutil.copy2(NODE_MODULES / "requirejs" / "require.js", dest / "require.js")
    dist = NODE_MODULES / "@jupyter-widgets" / "html-manager" / "dist"
    # embed-amd.js loads its icon fonts relative to its own address: keep them next to it.
    # Widgets with icons (toggle buttons) were seen requesting them relative to the page
    # instead (chapters/@jupyter-widgets/<font>): serve a copy there too.
    for path in dist.iterdir():
        if path.name == "embed-amd.js" or path.suffix in FONT_SUFFIXES:
            shutil.copy2(path, dest / path.name)
        if path.suffix in FONT_SUFFIXES:
            shutil.copy2(path, chapter_fonts / path.name)


def _copy_mathjax(dest: Path) -> None:
    es5 = NODE_MODULES / "mathjax" / "es5"
    # The book uses the combined TeX/MathML-to-CHTML component; the rest of it is loaded lazily
    # (TeX extensions, fonts, menu, accessibility), so those folders come along.
    unused = shutil.ignore_patterns("*-full*.js", "*svg*.js", "node-main.js", "svg")
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(es5, dest, ignore=unused)


def _copy_explorer(dest: Path) -> None:
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy2(NODE_MODULES / "plotly.js-basic-dist-min" / "plotly-basic.min.js", dest / "plotly-basic.min.js")
    for name in ("static_explorer.js", "static_explorer.css"):
        shutil.copy2(ROOT / "book" / name, dest / name)


def _copy_a11y(dest: Path) -> None:
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy2(ROOT / "book" / "a11y.js", dest / "a11y.js")


def _write_favicon_ico(dest: Path) -> None:
    """/favicon.ico, drawn like book/favicon.svg: the page that redirects to the intro (index.html)
    links no icon, so browsers ask for /favicon.ico (a 404 in the console without it)."""
    from PIL import Image, ImageDraw  # Pillow comes with matplotlib

    icon = Image.new("RGBA", (32, 32), (0, 0, 0, 0))
    draw = ImageDraw.Draw(icon)
    draw.rounded_rectangle((6, 1, 26, 5), radius=1, fill="#555555")
    draw.line([(16, 5), (16, 8), (10, 10), (22, 13), (10, 16), (22, 19), (16, 21), (16, 23)],
              fill="#0072b2", width=2, joint="curve")
    draw.rounded_rectangle((8, 23, 24, 31), radius=2, fill="#e69f00")
    icon.save(dest, format="ICO", sizes=[(32, 32)])


def main() -> int:
    if not NODE_MODULES.is_dir():
        print("node_modules/ is missing: run `npm ci` first (the Makefile does).", file=sys.stderr)
        return 1
    _copy_ipywidgets(EXTRA / "ipywidgets", EXTRA / "chapters" / "@jupyter-widgets")
    _copy_mathjax(EXTRA / "mathjax")
    _copy_explorer(EXTRA / "explorer")
    _copy_a11y(EXTRA / "a11y")
    _write_favicon_ico(EXTRA / "favicon.ico")
    install_viewer(EXTRA)  # meshcat/main.min.js from the meshcat wheel
    print(f"book assets copied into {EXTRA.relative_to(ROOT)}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
