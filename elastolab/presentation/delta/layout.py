"""How 3D scenes sit in a page: one figure per scene, side by side where they fit, stacked where not.

Each scene page (:meth:`SceneRecorder.html`) goes into an ``<iframe>``,
which keeps the viewer's globals away from the host page (require.js on
widget pages breaks a bare MeshCat).  The iframe is sandboxed
(``sandbox="allow-scripts allow-downloads"``): the scene gets an origin of
its own, so Chromium runs it in a process of its own, and a scene that
loads or draws (software WebGL can take a core) does not hold up the page
or the other scenes.  Its ready signal reaches the page as a message (see
:meth:`~.recorder.SceneRecorder.html`); the page's script copies it onto
the iframe as ``data-frames`` and ``data-time``.  The figures share a wrapping flex
row: two or more side by side on a desktop column, one under the other on
a phone (each at least :data:`MIN_WIDTH` pixels wide).

Chromium does not lazy-load ``srcdoc`` iframes (``loading="lazy"`` only
defers a ``src`` URL), so with ``lazy=True`` (the book) the scene is kept in
a ``data-srcdoc`` attribute and a few lines of script copy it into
``srcdoc`` when the figure comes within :data:`LOAD_MARGIN` of the
viewport; the attribute ``loading="lazy"`` is set as well.  Until then the
figure shows a light placeholder.  With ``lazy=False`` (live Jupyter, where
output scripts may not run) the scene is in ``srcdoc`` at once.

Examples
--------
>>> block = figures(["<p>one</p>", "<p>two</p>"], ["first", "second"], ["3D scene 1", "3D scene 2"])
>>> block.count("<iframe"), block.count('loading="lazy"'), "flex-wrap: wrap" in block
(2, 2, True)
"""

from __future__ import annotations

import html
from typing import Sequence

__all__ = ["figures", "MIN_WIDTH", "LOAD_MARGIN"]

MIN_WIDTH = 300
"""px: narrowest a scene is drawn; narrower columns stack the scenes."""

LOAD_MARGIN = "300px"
"""How close to the viewport a lazy scene starts loading (CSS margin)."""

_LAZY_SCRIPT = """<script>
(function (block) {
  const load = (frame) => { if (frame.dataset.srcdoc) { frame.srcdoc = frame.dataset.srcdoc; delete frame.dataset.srcdoc; } };
  const frames = block.querySelectorAll("iframe[data-srcdoc]");
  const start = () => {
    if (!("IntersectionObserver" in window)) { frames.forEach(load); return; }
    const observer = new IntersectionObserver((entries) => entries.forEach((entry) => {
      if (entry.isIntersecting) { load(entry.target); observer.unobserve(entry.target); }
    }), { rootMargin: "%s" });
    frames.forEach((frame) => observer.observe(frame));
  };
  window.addEventListener("message", (event) => {  // each scene's ready signal, on its iframe
    const signal = event.data && event.data.elastolabScene;
    if (!signal) return;
    block.querySelectorAll("iframe").forEach((frame) => {
      if (frame.contentWindow === event.source) { frame.dataset.frames = signal.frames; frame.dataset.time = signal.time; }
    });
  });
  // after the page itself has loaded: text, figures and math first, then the 3D scenes
  if (document.readyState === "complete") start(); else window.addEventListener("load", start);
})(document.currentScript.parentElement);
</script>""" % LOAD_MARGIN


def _attribute(text: str) -> str:
    return text.replace("&", "&amp;").replace('"', "&quot;")


def figures(pages: Sequence[str], captions: Sequence[str], titles: Sequence[str], caption: str = "",
            height: int = 420, lazy: bool = True) -> str:
    """HTML of the scenes ``pages`` as figures in a wrapping flex row.

    Parameters
    ----------
    pages : sequence of str
        Standalone scene pages, one per figure.
    captions : sequence of str
        Plain-text caption of each figure (shown above its scene).
    titles : sequence of str
        Accessible name of each iframe.
    caption : str
        Plain text under the whole row (what every scene shares).
    height : int
        Height of each scene in pixels.
    lazy : bool
        Load each scene only when it nears the viewport (see the module docstring).
    """
    if not len(pages) == len(captions) == len(titles) >= 1:
        raise ValueError(f"pages, captions and titles must be equally long and non-empty; got "
                         f"{len(pages)}, {len(captions)}, {len(titles)}")
    items = []
    for page, text, title in zip(pages, captions, titles):
        source = f'data-srcdoc="{_attribute(page)}"' if lazy else f'srcdoc="{_attribute(page)}"'
        items.append(
            f'<figure class="elastolab-meshcat" style="flex: 1 1 {MIN_WIDTH}px; min-width: 0; margin: 0">'
            f'<figcaption style="font-size: 0.9em; margin: 0 0 0.2em; color: inherit">{html.escape(text)}</figcaption>'
            f'<div style="height: {int(height)}px; resize: vertical; overflow: hidden; '
            f'background: linear-gradient(#eef1f4, #c4cad1)">'
            f'<iframe {source} loading="lazy" sandbox="allow-scripts allow-downloads" title="{_attribute(title)}" '
            f'style="width: 100%; height: 100%; border: none; display: block"></iframe></div></figure>'
        )
    note = f'<p style="font-size: 0.9em; margin: 0.4em 0 0">{html.escape(caption)}</p>' if caption else ""
    script = _LAZY_SCRIPT if lazy else ""
    return (f'<div class="elastolab-scenes"><div style="display: flex; flex-wrap: wrap; gap: 0.8em">'
            f'{"".join(items)}</div>{note}{script}</div>')
