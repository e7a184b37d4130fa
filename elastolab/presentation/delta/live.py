"""Live 3D explorer: sliders for the mass and the motion time redraw the animated robots.

Every change builds a new offline scene (:func:`animate_moves`, about 0.2 s
a robot) and shows it in an output area; no meshcat server is involved.
In the static book (no kernel) the sliders cannot recompute: the scene
drawn when the book was built stays.
"""

from __future__ import annotations

import html
from typing import Sequence

from ...model.load import TESTBED, ElasticLoad
from .animation import MoveScene, animate_moves

__all__ = ["LiveExplorer", "live_explorer"]


class LiveExplorer:
    """Sliders (mass in kg, motion time T in s, whether the designs know the mass) and the scene.

    Attributes
    ----------
    mass, duration, designs_know_mass : ipywidgets controls
    output : ipywidgets.Output
        Where the current scene (or the reason it cannot be drawn) is shown.
    scene : MoveScene or None
        The scene for the current values; None if they were refused.
    message : str
        Empty, or the ValueError text for refused values.
    widget : ipywidgets.VBox
        Everything together; displaying the explorer displays it.
    """

    def __init__(self, methods: Sequence[str], load: ElasticLoad, duration: float, scene_options: dict):
        import ipywidgets as w

        self.methods = tuple(methods)
        self.load = load
        self.scene_options = scene_options
        style = {"description_width": "initial"}
        self.mass = w.FloatSlider(value=load.mass, min=0.05, max=1.0, step=0.01, readout_format=".3f",
                                  description="mass m (kg)", continuous_update=False, style=style)
        self.duration = w.FloatSlider(value=duration, min=0.2, max=1.0, step=0.05, readout_format=".2f",
                                      description="motion time T (s)", continuous_update=False, style=style)
        self.designs_know_mass = w.Checkbox(value=True, description="designs know the mass", style=style)
        self.output = w.Output()
        self.scene: MoveScene | None = None
        self.message = ""
        for control in (self.mass, self.duration, self.designs_know_mass):
            control.observe(self.redraw, names="value")
        self.widget = w.VBox([w.HBox([self.mass, self.duration, self.designs_know_mass]), self.output])
        self.redraw()

    def redraw(self, _change=None) -> None:
        """Rebuild the scene for the current slider values and show it."""
        plant = self.load.with_mass(self.mass.value)
        design_load = plant if self.designs_know_mass.value else self.load
        try:
            self.scene = animate_moves(self.methods, load=plant, duration=self.duration.value,
                                       design_load=design_load, **self.scene_options)
            self.message = ""
        except ValueError as error:
            self.scene, self.message = None, str(error)
        shown = self.scene.iframe() if self.scene else f"<p>Not drawn: {html.escape(self.message)}</p>"
        # set the output area's content directly: works live and in the widget state the book saves
        self.output.outputs = ({"output_type": "display_data", "metadata": {},
                                "data": {"text/html": shown, "text/plain": repr(self.scene)}},)

    def _ipython_display_(self):
        from IPython.display import display

        display(self.widget)


def live_explorer(methods: Sequence[str] = ("solid", "fbc_damping"), load: ElasticLoad = TESTBED,
                  duration: float = 0.4, **scene_options) -> LiveExplorer:
    """Robots side by side whose load mass and motion time follow sliders.

    With "designs know the mass" ticked, each method designs for the mass
    on the slider; unticked, it keeps designing for ``load`` while the
    plant's mass changes (the paper's Fig. 5 mismatch).

    Parameters
    ----------
    methods : sequence of str
        Design methods, one robot each.
    load : ElasticLoad
        Start values (and the design load when the box is unticked).
    duration : float
        Start value of the motion time T in s.
    **scene_options
        Passed to :func:`animate_moves` (``slow_motion``, ``camera``, ...).

    Examples
    --------
    >>> explorer = live_explorer(["solid"], after=0.3)
    >>> explorer.mass.value = 0.5          # the scene is rebuilt at once
    >>> explorer.scene.moves[0].tcp_profile.name, round(explorer.scene.caption.count("500 g"))
    ('solid', 1)
    """
    return LiveExplorer(methods, load, duration, scene_options)
