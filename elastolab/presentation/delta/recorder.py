"""An offline meshcat scene: meshcat's own commands, kept in a tree, written as one page.

``meshcat.Visualizer()`` starts a server process whose web server listens
on every network interface (0.0.0.0:7000) and, under nbval, outlives the
kernel.  The course never starts it.  :class:`SceneRecorder` offers the
part of the Visualizer interface the scenes use (``rec["a/b"]``,
``set_object``, ``set_transform``, ``set_property``, ``set_animation``,
``delete``), encodes each command exactly as the Visualizer would
(``command.lower()`` packed with msgpack) and keeps the latest command per
path in a tree, as meshcat's server does.  :meth:`SceneRecorder.html` then
writes the page that ``Visualizer.static_html()`` would return -- the
viewer, then every command replayed into it -- except that the 853 KB
viewer ``main.min.js`` is referenced by URL (one shared copy, see
:func:`install_viewer`) or inlined on request.

Animations are sent as three.js keyframe tracks with flat ``times`` and
``values`` arrays in float32 (:func:`keyframe_track`), about 4 bytes a
number instead of meshcat-python's 9-byte doubles inside per-key dicts.

Examples
--------
>>> scene = SceneRecorder()
>>> scene["box"].set_object(meshcat_geometry.Box([0.1, 0.2, 0.3]))
>>> page = scene.html(viewer="inline")
>>> page.startswith("<!DOCTYPE html>") and "MeshCat.Viewer" in page
True
"""

from __future__ import annotations

import base64
import html as html_escape
import json
import os
import shutil
import warnings
from pathlib import Path as FilePath

import numpy as np
import umsgpack

from ... import _validation as check

with warnings.catch_warnings():  # meshcat imports zmq.eventloop.ioloop, deprecated since pyzmq 17
    warnings.filterwarnings("ignore", "zmq.eventloop.ioloop is deprecated", DeprecationWarning)
    import meshcat
    import meshcat.geometry as meshcat_geometry
from meshcat.commands import Delete, SetObject, SetProperty, SetTransform
from meshcat.path import Path

__all__ = [
    "SceneRecorder",
    "keyframe_track",
    "install_viewer",
    "viewer_script_path",
    "VIEWER_SUBPATH",
    "meshcat_geometry",
]

VIEWER_SUBPATH = "meshcat/main.min.js"
"""Where the viewer lives below a site's root (the book copies it there)."""

_TRACK_TYPES = {"position": "vector3", "quaternion": "quaternion", "scale": "vector3"}


def viewer_script_path() -> FilePath:
    """The viewer bundle ``main.min.js`` inside the installed meshcat package."""
    return FilePath(meshcat.viewer_assets_path()) / "dist" / "main.min.js"


def install_viewer(destination) -> FilePath:
    """Copy meshcat's viewer (and its licence file) to ``destination/meshcat/``.

    The book lists ``book/_extra`` in ``html_extra_path``, so
    ``install_viewer("book/_extra")`` puts the one shared copy at the site
    root as ``meshcat/main.min.js``; chapter pages load it as
    ``../meshcat/main.min.js``.  The bundle is taken from the installed
    wheel at build time and never committed.

    Returns
    -------
    pathlib.Path
        The copied ``main.min.js``.
    """
    if not isinstance(destination, (str, os.PathLike)):
        raise ValueError(f"destination must be a folder path (str or os.PathLike); got {destination!r}")
    source = viewer_script_path()
    target = FilePath(destination) / VIEWER_SUBPATH
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(source, target)
    licence = source.with_name(source.name + ".LICENSE.txt")
    if licence.exists():
        shutil.copyfile(licence, target.with_name(licence.name))
    return target


def keyframe_track(prop: str, times, values) -> dict:
    """A three.js keyframe track of node property ``prop`` with float32 arrays.

    Parameters
    ----------
    prop : {"position", "quaternion", "scale"}
        The animated property; quaternions are (x, y, z, w).
    times : array_like, shape (K,)
        Key times in clip frames (seconds times the clip's ``fps``).
    values : array_like, shape (K, 3) or (K, 4)
    """
    check.choice("prop", prop, _TRACK_TYPES)
    times = check.real_array("times", times).astype(np.float32)
    values = check.real_array("values", values).astype(np.float32)
    width = 4 if prop == "quaternion" else 3
    if times.ndim != 1:
        raise ValueError(f"times must have shape (K,); got {times.shape}")
    if values.shape != (times.size, width):
        raise ValueError(f"values must have shape ({times.size}, {width}); got {values.shape}")
    return {
        "name": "." + prop,
        "type": _TRACK_TYPES[prop],
        "times": umsgpack.Ext(0x17, times.tobytes()),
        "values": umsgpack.Ext(0x17, values.tobytes()),
    }


class _Node(dict):
    """One path of the scene tree: its latest object, transform, properties, animation."""

    def __init__(self):
        super().__init__()
        self.reset()

    def reset(self) -> None:
        self.clear()
        self.object = None
        self.transform = None
        self.properties = []
        self.animation = None

    def find(self, entries) -> "_Node":
        node = self
        for name in entries:
            node = node.setdefault(name, _Node())
        return node

    def walk(self):
        yield self
        for child in self.values():
            yield from child.walk()


class SceneRecorder:
    """A meshcat scene recorded without a server; see the module docstring.

    ``recorder[path]`` returns a view on the same scene at ``path`` (relative
    to the current one, or absolute if it starts with ``/``), like
    ``meshcat.Visualizer.__getitem__``.
    """

    def __init__(self, _tree: _Node | None = None, _path: Path | None = None):
        self._tree = _Node() if _tree is None else _tree
        self.path = Path(("meshcat",)) if _path is None else _path

    def __getitem__(self, path: str) -> "SceneRecorder":
        return SceneRecorder(self._tree, self.path.append(path))

    # -- the Visualizer interface -----------------------------------------------
    def _record(self, command) -> None:
        data = command.lower()
        packed = umsgpack.packb(data)
        entries = [e for e in data["path"].split("/") if e]
        kind = data["type"]
        if kind == "delete":
            if entries:
                self._tree.find(entries[:-1]).pop(entries[-1], None)
            else:
                self._tree.reset()
            return
        node = self._tree.find(entries)
        if kind == "set_object":
            node.object, node.properties = packed, []
        elif kind == "set_transform":
            node.transform = packed
        elif kind == "set_property":
            node.properties.append(packed)

    def set_object(self, geometry, material=None) -> None:
        self._record(SetObject(geometry, material, self.path))

    def set_transform(self, matrix=np.eye(4)) -> None:
        self._record(SetTransform(np.asarray(matrix, dtype=float), self.path))

    def set_property(self, key: str, value) -> None:
        self._record(SetProperty(key, value, self.path))

    def delete(self) -> None:
        self._record(Delete(self.path))

    def set_animation(self, clips: dict, fps: float = 1.0, play: bool = True, repetitions: int = 1) -> None:
        """Animate nodes: ``clips`` maps a path (relative to this view) to a list of tracks.

        Each track comes from :func:`keyframe_track`, with times in clip
        frames; the viewer plays ``fps`` frames per second (``fps = 1`` and
        times in seconds is real time, ``fps = 0.25`` a 4x slow motion).
        """
        animations = [
            {
                "path": self.path.append(path).lower(),
                "clip": {"fps": float(fps), "name": "default", "tracks": tracks},
            }
            for path, tracks in clips.items()
        ]
        data = {
            "type": "set_animation",
            "path": "",
            "animations": animations,
            "options": {"play": bool(play), "repetitions": int(repetitions)},
        }
        self._tree.animation = umsgpack.packb(data)

    # -- output -----------------------------------------------------------------
    def commands(self) -> list[bytes]:
        """The packed commands in the order meshcat's server replays its tree
        (objects, properties, transforms), the animation last."""
        out = []
        for node in self._tree.walk():
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
        if self._tree.animation is not None:
            out.append(self._tree.animation)
        return out

    def html(self, viewer: str = "shared", legend: str = "", info: dict | None = None) -> str:
        """The scene as a standalone page, like ``Visualizer.static_html()``.

        Parameters
        ----------
        viewer : str
            ``"inline"`` embeds meshcat's ``main.min.js`` (853 KB, works
            anywhere); ``"shared"`` references ``../meshcat/main.min.js``, the
            book's one copy relative to a chapter page; any other string is
            used as the script URL.
        legend : str
            Plain text (lines split at newlines) in a collapsed "About this
            scene" box over the scene's bottom-left corner.
        info : dict, optional
            JSON-able facts about the scene, published to scripts and tests
            as ``window.elastolabScene.info``.

        Notes
        -----
        Besides replaying the commands, the page

        * starts its animation at the wall-clock time modulo the clip's
          length (again at its first frame), so that every scene of a page
          plays in step;
        * draws only while it is on screen (an IntersectionObserver);
        * counts the frames it draws: ``window.elastolabScene`` holds
          ``frames`` and the animation ``time`` (s) of the last one, and
          each frame posts them to the parent window as
          ``{elastolabScene: {frames, time}}`` (the ready signal: the host
          page of :mod:`~elastolab.presentation.delta.layout` puts it on the
          ``<iframe>`` as ``data-frames`` / ``data-time``, which the browser
          tests wait for).
        """
        if not isinstance(viewer, str):
            raise ValueError(f"viewer must be 'inline', 'shared' or a script URL; got {viewer!r}")
        if not isinstance(legend, str):
            raise ValueError(f"legend must be a str; got {legend!r}")
        if not isinstance(info, (dict, type(None))):
            raise ValueError(f"info must be a dict or None; got {info!r}")
        if viewer == "inline":
            script = "<script>" + viewer_script_path().read_text(encoding="utf-8") + "</script>"
        else:
            url = "../" + VIEWER_SUBPATH if viewer == "shared" else viewer
            script = f'<script src="{html_escape.escape(url)}" onerror="viewerMissing(this.src)"></script>'
        payload = json.dumps([base64.b64encode(c).decode("ascii") for c in self.commands()])
        lines = "<br>".join(html_escape.escape(line) for line in legend.splitlines())
        note = (f'<details id="legend"><summary>About this scene</summary><p>{lines}</p></details>'
                if lines else "")
        return _PAGE.format(script=script, commands=payload, legend=note,
                            info=json.dumps(info or {}).replace("</", "<\\/"))


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head><meta charset="utf-8"><title>3D scene</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#legend {{ position: absolute; left: 6px; bottom: 6px; max-width: calc(100% - 24px); font: 13px/1.35 sans-serif;
  color: #fff; background: rgba(0, 0, 0, 0.6); padding: 3px 8px; border-radius: 4px; }}
#legend summary {{ cursor: pointer; }}
#legend p {{ margin: 4px 0 2px; }}
</style></head>
<body>
<div id="meshcat-pane"></div>{legend}
<script>
function viewerMissing(src) {{
  document.getElementById("meshcat-pane").innerHTML = "<p style='font:14px sans-serif;padding:7em 1em 1em'>" +
    "The meshcat viewer was not found at " + src + ". In the book it is copied there at build time; " +
    "in Jupyter call <code>elastolab.presentation.delta.set_viewer('inline')</code> and run the cell again.</p>";
}}
</script>
{script}
<script>
if (typeof MeshCat !== "undefined") {{
  var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
  for (const text of {commands}) {{
    const bytes = Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
    viewer.handle_command_bytearray(bytes);
  }}
  (function () {{
    const animator = viewer.animator, draw = viewer.render.bind(viewer);
    const state = window.elastolabScene = {{ frames: 0, time: 0, visible: true, info: {info} }};
    const inStep = () => {{  // the wall clock modulo the clip: every scene of a page at the same time
      if (animator.duration > 0) {{ animator.seek((Date.now() / 1000) % animator.duration); animator.clock.getDelta(); }}
    }};
    inStep();
    new IntersectionObserver((entries) => {{
      state.visible = entries[entries.length - 1].isIntersecting;
      if (state.visible) viewer.set_dirty();
    }}).observe(document.getElementById("meshcat-pane"));
    viewer.render = function () {{
      if (!state.visible) return;  // off screen: keep the frame owed, draw it when seen again
      if (state.frames === 0) inStep();  // setting up took a while: step in again at the first frame
      draw();
      state.frames += 1;
      state.time = animator.time;
      if (window.parent !== window) {{
        window.parent.postMessage({{ elastolabScene: {{ frames: state.frames, time: animator.time }} }}, "*");
      }}
    }};
  }})();
}}
</script>
</body>
</html>
"""
