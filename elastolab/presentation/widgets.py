"""The mass / motion-time explorer: sliders over the exact simulator (ipywidgets).

One function, :func:`explorer`, builds the panel every chapter uses: sliders
for the plant mass and the motion time (and, if asked, the mass the design
believes, the stiffness and the damping), a method selector, and a figure
with the TCP and object trajectories, the object's acceleration (what
sensor II measures) and the residual acceleration of every method as a bar.

The plant is the ideal model of eq. (7), solved exactly, so an update takes
milliseconds for the physics plus the time to draw the figure.  The figure
is stored in an ``ipywidgets.Output`` as a PNG, so an executed notebook keeps
the initial state in its widget state and the static book shows it.

Every typed value is checked against the control's safe range; a value
outside it is refused with a message in the panel (never a traceback) and
the control keeps its last good value.
"""

from __future__ import annotations

import base64
import math
from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np

from . import style
from .. import _validation as check
from ..designs.registry import METHODS, design
from ..model.load import TESTBED, ElasticLoad
from ..evaluation.metrics import residual_acceleration
from ..model.simulator import simulate
from ..model.trajectory import rest_to_rest

__all__ = ["Control", "CONTROLS", "Explorer", "explorer"]


@dataclass(frozen=True)
class Control:
    """A slider's quantity, unit and safe range [low, high]."""

    label: str
    unit: str
    low: float
    high: float
    default: float
    step: float

    def checked(self, name: str, value) -> float:
        """``value`` as float, or ValueError naming ``name``, the value and the range."""
        value = check.finite(name, value, self.unit)
        if not self.low <= value <= self.high:
            raise ValueError(
                f"{name} must be in [{self.low:g}, {self.high:g}] {self.unit} "
                f"(the explorer's safe range); got {value:g}"
            )
        return value


CONTROLS = {
    "mass": Control("plant mass m", "kg", 0.05, 1.0, TESTBED.mass, 0.001),
    "duration": Control("motion time T", "s", 0.2, 2.0, 0.4, 0.01),
    "design_mass": Control("design mass", "kg", 0.05, 1.0, TESTBED.mass, 0.001),
    "stiffness": Control("stiffness c", "N/m", 100.0, 3000.0, TESTBED.stiffness, 1.0),
    "damping": Control("damping d", "N s/m", 0.0, 2.0, TESTBED.damping, 0.005),
}
"""The explorer's controls.  The mass range holds the paper's 98-450 g; the
motion time starts at 0.2 s, half the fastest motion of the paper."""


class Explorer:
    """The explorer panel; build it with :func:`explorer`.

    Attributes
    ----------
    widget : ipywidgets.VBox
        The panel to display.
    sliders : dict of str to ipywidgets.FloatSlider
        One slider per control ("mass", "duration", "design_mass",
        "stiffness", "damping"), limited to the safe range.
    entries : dict of str to ipywidgets.FloatText
        A typed value next to each slider; checked, then copied to the slider.
    method : ipywidgets.Dropdown
        The method whose trajectories are drawn.
    residuals : dict of str to float
        Residual acceleration of every method after arrival, in m/s^2.
    traces : dict of str to ndarray
        The drawn signals of the selected method: ``t`` (s), ``reference``,
        ``tcp_position`` and ``object_position`` (m), ``acceleration``
        (sensor II, m/s^2).
    message : ipywidgets.HTML
        Why a value was refused, or which methods are missing or failed for
        this case (:attr:`notes`); empty when all is well.
    output : ipywidgets.Output
        The figure, as a PNG display output.
    """

    def __init__(self, methods, controls, distance, window, missing=()):
        self.methods = methods
        self.distance, self.window = distance, window
        self.sliders, self.entries = {}, {}
        rows = []
        for name in controls:
            spec = CONTROLS[name]
            slider = widgets.FloatSlider(
                value=spec.default, min=spec.low, max=spec.high, step=spec.step,
                description=f"{spec.label} ({spec.unit})", readout=False,
                continuous_update=False, style={"description_width": "9em"},
                layout=widgets.Layout(width="auto", flex="1 1 12em"),
            )
            entry = widgets.FloatText(value=spec.default, layout=widgets.Layout(width="7em"))
            slider.observe(self._slider_moved, names="value")
            entry.observe(self._value_typed, names="value")
            self.sliders[name], self.entries[name] = slider, entry
            rows.append(widgets.HBox([slider, entry], layout=widgets.Layout(flex_flow="row wrap")))
        self.method = widgets.Dropdown(
            options=[(style.label(m), m) for m in methods], value=_first_design(methods),
            description="method", style={"description_width": "9em"},
        )
        self.method.observe(lambda change: self.update(), names="value")
        self.message = widgets.HTML("")
        self.missing = [f"not registered (yet): {', '.join(missing)}"] if missing else []
        self.notes = list(self.missing)
        self._refusal = ""
        self.output = widgets.Output()
        self.residuals: dict = {}
        self.traces: dict = {}
        self._designs: dict = {}
        self._figure, self._artists = self._build_figure()
        self.widget = widgets.VBox(rows + [self.method, self.message, self.output])
        self.update()

    # -- values -------------------------------------------------------------
    def value(self, name: str) -> float:
        """Current value of control ``name`` (its default if it has no slider)."""
        slider = self.sliders.get(name)
        return float(slider.value) if slider is not None else CONTROLS[name].default

    @property
    def plant(self) -> ElasticLoad:
        """The load that is really there."""
        return ElasticLoad(self.value("mass"), self.value("stiffness"), self.value("damping"))

    @property
    def design_load(self) -> ElasticLoad:
        """What the designs believe: the plant, with the design mass if there is that slider."""
        mass = self.value("design_mass") if "design_mass" in self.sliders else self.value("mass")
        return self.plant.with_mass(mass)

    def set(self, name: str, value) -> bool:
        """Set control ``name`` to ``value`` if it is in the safe range; else refuse it.

        Returns True if the value was taken.  A refused value leaves the
        control unchanged and explains itself in :attr:`message`.
        """
        try:
            check.choice("control", name, self.sliders)
            value = CONTROLS[name].checked(name, value)
        except ValueError as error:
            self._refusal = f"<b>Refused:</b> {error}"
            self._show_message()
            if name in self.entries:
                self.entries[name].value = self.sliders[name].value
            return False
        self._refusal = ""
        self.entries[name].value = value
        if value == self.sliders[name].value:
            self._show_message()
        self.sliders[name].value = value  # triggers an update if it changed
        return True

    def _show_message(self):
        self.message.value = "<br>".join(filter(None, [self._refusal, *self.notes]))

    def _slider_moved(self, change):
        name = next(n for n, s in self.sliders.items() if s is change["owner"])
        self._refusal = ""
        self.entries[name].value = change["new"]
        self.update()

    def _value_typed(self, change):
        name = next(n for n, e in self.entries.items() if e is change["owner"])
        if change["new"] != self.sliders[name].value:
            self.set(name, change["new"])

    # -- computation ----------------------------------------------------------
    def _design(self, method, reference, load):
        key = (method, reference.duration, self.distance, load)
        if key not in self._designs:
            self._designs[key] = design(method, reference, load)
        return self._designs[key]

    def update(self) -> None:
        """Recompute every method's residual and redraw the figure."""
        reference = rest_to_rest(self.distance, self.value("duration"))
        plant, load = self.plant, self.design_load
        profiles, failures = {}, []
        for method in self.methods:
            try:
                profiles[method] = self._design(method, reference, load)
            except Exception as error:  # a registered design may refuse a case: say so, go on
                failures.append(f"{style.label(method)} not available here: {error}")
        values = residual_acceleration(list(profiles.values()), plant, window=self.window)
        self.residuals = dict(zip(profiles, map(float, values)))
        self.notes = self.missing + failures
        self._show_message()
        selected = self.method.value if self.method.value in profiles else "solid"
        u = profiles.get(selected, reference)
        t = reference.sample_times(after=self.window, step=1e-3)
        response = simulate(u, plant, t)
        self.traces = {
            "t": t,
            "reference": reference(t),
            "tcp_position": response.tcp_position,
            "object_position": response.position,
            "acceleration": response.acceleration,
        }
        if selected != "solid" and "solid" in profiles:
            self.traces["solid_acceleration"] = simulate(profiles["solid"], plant, t).acceleration
        png = self._redraw(selected, reference.duration)
        self.output.outputs = (
            {
                "output_type": "display_data",
                "data": {
                    "image/png": base64.b64encode(png).decode("ascii"),
                    "text/plain": self._summary(),
                },
                "metadata": {},
            },
        )

    def _summary(self) -> str:
        return "residual acceleration after arrival: " + ", ".join(
            f"{style.label(m)} {r:.3g} m/s^2" for m, r in self.residuals.items()
        )

    @style.styled
    def _build_figure(self):
        """Create the figure and its artists once; :meth:`_redraw` only changes their data.

        Fixed margins instead of a layout engine keep a redraw cheap.
        """
        figure, (top, middle, bottom) = style.new_figure(6.0, 7.0, layout=None, nrows=3)
        figure.subplots_adjust(left=0.13, right=0.96, top=0.96, bottom=0.09, hspace=0.5)
        artists = {"top": top, "middle": middle, "bottom": bottom}
        artists["reference"], = top.plot([], [], "--", color=style.INK, lw=1, label="reference")
        artists["tcp"], = top.plot([], [], lw=1.5, label="TCP u")
        artists["object"], = top.plot([], [], color="#009e73", lw=1, label="object y")
        top.set(ylabel="position (m)")
        artists["solid"], = middle.plot([], [], color=style.color("solid"), lw=0.8, label="solid")
        artists["selected"], = middle.plot([], [], lw=1.2, label="selected")
        middle.set(xlabel="time (s)", ylabel="sensor II (m/s²)")
        artists["spans"] = [ax.axvspan(0, 1, color=style.INK, alpha=0.10, lw=0) for ax in (top, middle)]
        artists["I"] = middle.text(0, 0.97, "I", transform=middle.get_xaxis_transform(), ha="center",
                                   va="top")
        artists["II"] = middle.text(0, 0.97, "II", transform=middle.get_xaxis_transform(),
                                    ha="center", va="top")
        artists["bars"] = bottom.bar([style.label(m) for m in self.methods], np.zeros(len(self.methods)),
                                     color=[style.color(m) for m in self.methods])
        artists["bar_labels"] = []
        bottom.set(ylabel="residual (m/s²)")
        style.mark_simulated(figure, "simulated: ideal model, eq. (7)")
        return figure, artists

    @style.styled
    def _redraw(self, selected, duration):
        """Put the current traces and residuals into the figure; return it as PNG bytes."""
        a, tr, end = self._artists, self.traces, duration + self.window
        a["reference"].set_data(tr["t"], tr["reference"])
        a["tcp"].set_data(tr["t"], tr["tcp_position"])
        a["tcp"].set_color(style.color(selected))
        a["object"].set_data(tr["t"], tr["object_position"])
        solid = tr.get("solid_acceleration")
        a["solid"].set_data(tr["t"] if solid is not None else [], solid if solid is not None else [])
        a["selected"].set_data(tr["t"], tr["acceleration"])
        a["selected"].set_color(style.color(selected))
        a["selected"].set_label(style.label(selected))
        for ax in (a["top"], a["middle"]):
            ax.legend(loc="lower right", fontsize=8)
        for span in a["spans"]:
            span.set_x(0.0)
            span.set_width(duration)
        a["I"].set_x(0.5 * duration)
        a["II"].set_x(duration + 0.5 * self.window)
        for ax in (a["top"], a["middle"]):
            ax.relim()
            ax.autoscale_view()
            ax.set_xlim(0, end)
        a["top"].set_title(f"{style.label(selected)}: trajectories")
        values = [self.residuals.get(m, 0.0) for m in self.methods]
        for bar, value in zip(a["bars"], values):
            bar.set_height(value)
        for text in a["bar_labels"]:
            text.remove()
        a["bar_labels"] = a["bottom"].bar_label(
            a["bars"], labels=[f"{self.residuals[m]:.2g}" if m in self.residuals else "n/a"
                               for m in self.methods], fontsize=8)
        a["bottom"].set_ylim(0, 1.2 * max(max(values), 1e-9))
        m, md = self.plant.mass, self.design_load.mass
        a["bottom"].set_title(
            f"max |y''| after arrival, T = {duration:g} s, m = {1e3 * m:.0f} g"
            + (f", designed for {1e3 * md:.0f} g" if not math.isclose(m, md) else ""),
            fontsize=9,
        )
        return style.png_bytes(self._figure)


def _first_design(methods) -> str:
    """The method shown first: FBC damping if there, else the first that is not solid."""
    if "fbc_damping" in methods:
        return "fbc_damping"
    return next((m for m in methods if m != "solid"), methods[0])


def explorer(
    methods=None,
    controls=("mass", "duration"),
    design_mismatch: bool = False,
    stiffness_damping: bool = False,
    distance: float = 0.55,
    window: float = 1.0,
) -> Explorer:
    """Build the explorer panel; display ``explorer(...).widget`` in a notebook.

    Parameters
    ----------
    methods : sequence of str, optional
        Design methods to compare (default: every method in
        :data:`elastolab.design.METHODS`, so "dqn" appears once it is
        registered).  Names that are not registered are left out and named
        in the panel's message.
    controls : sequence of str, optional
        Sliders to show, from :data:`CONTROLS`; default plant mass and motion time.
    design_mismatch : bool, optional
        Add the "design_mass" slider: the designs believe that mass while the
        plant carries the "mass" slider's (the paper's Fig. 5 situation).
    stiffness_damping : bool, optional
        Add the plant's stiffness and damping sliders (the designs know them).
    distance : float, optional
        Travel of the linear move in m (default 0.55, as in the paper).
    window : float, optional
        Observation window after arrival in s, > 0 (default 1).

    Examples
    --------
    >>> panel = explorer(methods=("solid", "fbc_damping"))
    >>> panel.set("mass", 0.098)
    True
    >>> panel.set("mass", -1.0)
    False
    >>> print(panel.message.value)
    <b>Refused:</b> mass must be in [0.05, 1] kg (the explorer's safe range); got -1
    """
    window = check.positive("window", window, "s")
    distance = check.finite("distance", distance, "m")
    names = list(controls)
    if design_mismatch:
        names.append("design_mass")
    if stiffness_damping:
        names += ["stiffness", "damping"]
    for name in names:
        check.choice("controls", name, CONTROLS)
    names = list(dict.fromkeys(names))
    requested = list(METHODS) if methods is None else [str(m) for m in methods]
    available = [m for m in requested if m in METHODS]
    if not available:
        raise ValueError(f"methods must name at least one of {', '.join(METHODS)}; got {requested!r}")
    missing = [m for m in requested if m not in METHODS]
    return Explorer(available, names, distance, window, missing)
