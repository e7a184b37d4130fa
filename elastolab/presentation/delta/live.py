"""Live 3D explorer: sliders for the plant mass, the design mass and the motion time redraw the robots.

The sliders are the 2D explorer's controls (:data:`elastolab.presentation.widgets.CONTROLS`):
the same quantities, units, ranges and steps.  Every change builds new
offline scenes (:func:`~.animation.animate_moves`, a fraction of a second a
robot) and shows them in an output area; no meshcat server is involved.

A slider needs a kernel to recompute.  In the static book it would drag
without effect, so there the explorer shows no sliders but a note saying
how to run it (the scenes of the same move are drawn elsewhere on the
page).  Which of the two a display shows follows the viewer mode
(:func:`~.animation.set_viewer`): ``"shared"``, the book build's, gives the
note; ``"inline"`` (live Jupyter) or a viewer URL give the sliders.
"""

from __future__ import annotations

import html
from typing import Sequence

from ...model.load import TESTBED, ElasticLoad
from ..widgets import CONTROLS
from .animation import MoveScene, _checked_options, animate_moves, resolve_viewer

__all__ = ["LiveExplorer", "live_explorer", "LIVE_CONTROLS"]

LIVE_CONTROLS = ("mass", "design_mass", "duration")
"""The controls of :data:`CONTROLS` the 3D explorer offers."""


class LiveExplorer:
    """The robots for the current control values, and (displayed live) the sliders that change them.

    Build it with :func:`live_explorer`.

    Attributes
    ----------
    values : dict of str to float
        Current plant mass (kg), design mass (kg) and motion time (s).
    scene : MoveScene or None
        The scenes for ``values``; None if the last change was refused.
    message : str
        Empty, or the reason the last change was refused.
    """

    def __init__(self, methods: Sequence[str], load: ElasticLoad, values: dict, scene_options: dict):
        self.methods = methods  # checked by animate_moves
        self.load = load
        self.scene_options = scene_options
        self.values = dict(values)
        self.scene: MoveScene | None = None
        self.message = ""
        self._sliders = None
        self._output = None
        self._redraw()

    def set(self, **values) -> None:
        """Change some of ``mass``, ``design_mass``, ``duration`` and redraw.

        A value outside its control's range is refused with a ValueError
        naming it and the range; nothing changes then.
        """
        unknown = set(values) - set(LIVE_CONTROLS)
        if unknown:
            raise ValueError(f"set() takes {', '.join(LIVE_CONTROLS)}; got {', '.join(sorted(unknown))}")
        self.values.update({name: CONTROLS[name].checked(name, value) for name, value in values.items()})
        self._redraw()

    def _redraw(self) -> None:
        plant = self.load.with_mass(self.values["mass"])
        try:
            self.scene = animate_moves(self.methods, load=plant, duration=self.values["duration"],
                                       design_load=self.load.with_mass(self.values["design_mass"]),
                                       **self.scene_options)
            self.message = ""
        except ValueError as error:  # e.g. a move that leaves the workspace
            self.scene, self.message = None, str(error)
        if self._output is not None:
            shown = self.scene.html() if self.scene else f"<p>Not drawn: {html.escape(self.message)}</p>"
            self._output.outputs = ({"output_type": "display_data", "metadata": {},
                                     "data": {"text/html": shown, "text/plain": repr(self.scene)}},)

    @property
    def widget(self):
        """The sliders and the scenes (ipywidgets.VBox), built on first use."""
        if self._sliders is None:
            import ipywidgets as w

            self._sliders = {}
            for name in LIVE_CONTROLS:
                spec = CONTROLS[name]
                slider = w.FloatSlider(value=self.values[name], min=spec.low, max=spec.high, step=spec.step,
                                       description=f"{spec.label} ({spec.unit})", continuous_update=False,
                                       readout_format=".3f", style={"description_width": "initial"},
                                       layout=w.Layout(width="auto", flex="1 1 16em"))
                slider.observe(lambda change, name=name: self.set(**{name: change["new"]}), names="value")
                self._sliders[name] = slider
            self._output = w.Output()
            self._box = w.VBox([w.HBox(list(self._sliders.values()), layout=w.Layout(flex_flow="row wrap")),
                                self._output])
            self._redraw()
        return self._box

    def static_note(self) -> str:
        """HTML shown instead of dead sliders where no kernel runs (the built book)."""
        ranges = ", ".join(f"{CONTROLS[n].label} {CONTROLS[n].low:g}–{CONTROLS[n].high:g} {CONTROLS[n].unit}"
                           for n in LIVE_CONTROLS)
        return (
            '<div class="elastolab-live-note" style="border-left: 4px solid #0072b2; padding: 0.4em 0.8em; '
            'margin: 0.5em 0"><p style="margin: 0"><strong>Live 3D explorer (needs a running kernel).</strong> '
            f"Open this chapter in Jupyter and run the cell: sliders ({html.escape(ranges)}) then redraw "
            "the robots. The built book has no kernel to recompute them, so it shows no sliders here.</p></div>"
        )

    def _repr_mimebundle_(self, include=None, exclude=None):
        if resolve_viewer() == "shared":  # the built book: no kernel behind the page
            return {"text/html": self.static_note(), "text/plain": "Live 3D explorer (needs a running kernel)"}
        return self.widget._repr_mimebundle_(include=include, exclude=exclude)

    def __repr__(self) -> str:
        values = ", ".join(f"{name}={value:g}" for name, value in self.values.items())
        return f"LiveExplorer({', '.join(self.methods)}; {values})"


def live_explorer(methods: Sequence[str] = ("solid", "fbc_damping"), load: ElasticLoad = TESTBED,
                  duration: float = CONTROLS["duration"].default, design_mass: float | None = None,
                  **scene_options) -> LiveExplorer:
    """Robots whose plant mass, design mass and motion time follow sliders.

    Each method designs for ``design_mass`` while the robot carries the
    plant mass on its slider: set them apart to see the paper's Fig. 5
    mismatch.

    Parameters
    ----------
    methods : sequence of str
        Design methods, one robot each.
    load : ElasticLoad
        The load; its mass is the plant mass's start value.
    duration : float
        Start value of the motion time T in s.
    design_mass : float, optional
        Start value of the mass the designs assume, in kg (default: the load's).
    **scene_options
        Passed to :func:`~.animation.animate_moves` (``after``, ``view``, ...).

    Raises
    ------
    ValueError
        If a start value lies outside its control's range (the message
        names the parameter and the range), or for a bad method or option.

    Examples
    --------
    >>> explorer = live_explorer(["solid"], after=0.3)
    >>> explorer.set(mass=0.5)          # the scene is rebuilt at once
    >>> explorer.scene.moves[0].tcp_profile.name, "mass 500 g" in explorer.scene.caption
    ('solid', True)
    >>> live_explorer(duration=5)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: duration must be in [0.2, 2] s (the explorer's safe range); got 5
    """
    if not isinstance(load, ElasticLoad):
        raise ValueError(f"load must be an ElasticLoad; got {load!r}")
    values = {"mass": load.mass, "design_mass": load.mass if design_mass is None else design_mass,
              "duration": duration}
    names = {"mass": "load.mass", "design_mass": "design_mass", "duration": "duration"}  # as the caller typed
    values = {name: CONTROLS[name].checked(names[name], value) for name, value in values.items()}
    explorer = LiveExplorer(methods, load, values, _checked_options(scene_options))
    if explorer.scene is None:  # the start values must draw
        raise ValueError(explorer.message)
    return explorer
