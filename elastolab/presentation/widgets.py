"""The explorer: sliders over the exact simulator, live in Jupyter and static in the built book.

One function, :func:`explorer`, builds the panel every chapter uses: sliders
for the plant mass and the motion time (and, if asked, the mass the design
believes, the stiffness and the damping), a menu of the method drawn, and a
figure (:mod:`.explorer_figure`) with the object's acceleration (what sensor
II measures), the TCP's correction of the reference and every method's
residual acceleration after arrival as a bar.

Computing and drawing are apart.  :class:`Explorer` holds the values and the
numbers (:mod:`.exploration`: designs through a bounded cache, residuals in
one batched call, the signals at the plotted samples only) and needs no
widget; its live panel, built when first shown, is ipywidgets controls and a
``plotly.graph_objects.FigureWidget`` whose traces get the new numbers in one
batched update per change, so the browser redraws the figure.  Displayed in a
notebook the explorer offers both the live panel and a placeholder that the
book build (``book/_ext/static_explorer.py``) turns into the static explorer
(:mod:`.static_explorer`), which works with no kernel.

Every typed value is checked against the control's safe range; a value
outside it is refused with a message in the panel (never a traceback) and
the control keeps its last good value.
"""

from __future__ import annotations

import html
import os

from . import explorer_figure, style
from .. import _validation as check
from ..designs.registry import METHODS
from ..model.load import ElasticLoad
from ..model.scenario import PAPER
from ..model.trajectory import rest_to_rest
from .exploration import (CONTROLS, Case, Control, DesignCache, Evaluation, evaluate, first_drawn,
                          signal_times, signals)
from .static_explorer import placeholder

__all__ = ["Control", "CONTROLS", "DESIGN_CACHE_SIZE", "STATIC_BOOK", "Explorer", "explorer"]

DESIGN_CACHE_SIZE = 64
"""Designs an explorer keeps (least recently used dropped first)."""

STATIC_BOOK = "ELASTOLAB_STATIC_BOOK"
"""Environment variable: "1" while the book is built (``make book``), where only the static explorer
is shown, so no live panel is made (its widget state would only add weight to the page)."""


class Explorer:
    """The explorer's values and numbers; :attr:`widget` is its live panel.  Build it with :func:`explorer`.

    Attributes
    ----------
    methods : list of str
        The methods compared, in the order of the bars.
    controls : list of str
        The controls it has, from :data:`CONTROLS`.
    selected : str
        The method whose signals are drawn.
    residuals : dict of str to float
        Residual acceleration of every method that could design the case, in m/s^2.
    traces : dict of str to ndarray
        The drawn signals: ``t`` (s), ``acceleration`` (sensor II, m/s^2) and
        ``correction`` (u - y_ref, mm) of the selected method, and
        ``solid_acceleration`` when solid is compared.
    message : str
        Why a value was refused, and which methods are missing or failed for this case.
    designs : DesignCache
        The designs made so far (bounded: :data:`DESIGN_CACHE_SIZE`).
    """

    def __init__(self, methods, controls, distance, window, missing=()):
        self.methods, self.controls = list(methods), list(controls)
        self.distance, self.window = distance, window
        self.values = {name: CONTROLS[name].default for name in self.controls}
        self.selected = first_drawn(self.methods)
        self.designs = DesignCache(DESIGN_CACHE_SIZE)
        self.missing = [f"not registered (yet): {', '.join(missing)}"] if missing else []
        self.refusal = ""
        self.evaluation = Evaluation()
        self.traces: dict = {}
        self._panel = None
        self.compute()

    # -- values -------------------------------------------------------------
    def value(self, name: str) -> float:
        """Current value of control ``name`` (its default if the explorer has no such control)."""
        return self.values.get(name, CONTROLS[name].default)

    @property
    def case(self) -> Case:
        """The case the controls set."""
        return Case(self.value("mass"), self.value("duration"),
                    self.value("design_mass") if "design_mass" in self.values else None,
                    self.value("stiffness"), self.value("damping"))

    @property
    def plant(self) -> ElasticLoad:
        """The load that is really there."""
        return self.case.plant

    @property
    def design_load(self) -> ElasticLoad:
        """What the designs believe: the plant, with the design mass if there is that control."""
        return self.case.design_load

    @property
    def residuals(self) -> dict:
        return self.evaluation.residuals

    @property
    def notes(self) -> list:
        """Methods not registered, and those that could not design this case, with why."""
        return self.missing + [f"{style.label(m)} not available here: {why}"
                               for m, why in self.evaluation.failures.items()]

    @property
    def message(self) -> str:
        return "\n".join(filter(None, [self.refusal, *self.notes]))

    def set(self, name: str, value) -> bool:
        """Set control ``name`` to ``value`` if it is in the safe range, recompute and redraw; else refuse it.

        Returns True if the value was taken.  A refused value leaves the
        control unchanged and explains itself in :attr:`message`.
        """
        try:
            check.choice("control", name, self.values)
            value = CONTROLS[name].checked(name, value)
        except ValueError as error:
            self.refusal = f"Refused: {error}"
            self._show()
            return False
        self.refusal = ""
        changed = value != self.values[name]
        self.values[name] = value
        if changed:
            self.compute()
        self._show()
        return True

    def select(self, method: str) -> bool:
        """Draw the signals of ``method`` (one of :attr:`methods`); False, with a message, otherwise."""
        try:
            check.choice("method", method, self.methods)
        except ValueError as error:
            self.refusal = f"Refused: {error}"
            self._show()
            return False
        self.refusal, self.selected = "", method
        self._simulate_drawn()
        self._show()
        return True

    # -- computing ----------------------------------------------------------
    def compute(self) -> None:
        """Every method's residual for the current case, then the drawn signals."""
        self.evaluation = evaluate(self.case, self.methods, self.designs, self.distance, self.window)
        self._simulate_drawn()

    def _simulate_drawn(self) -> None:
        """The selected method's signals (and solid's y''), at the plotted samples only."""
        case, profiles = self.case, self.evaluation.profiles
        drawn = self.selected if self.selected in profiles else "solid"
        shown = {m: profiles[m] for m in dict.fromkeys([drawn, "solid"]) if m in profiles}
        reference = rest_to_rest(self.distance, case.duration)
        t = signal_times(case.duration, self.window)
        drawn_signals = signals(shown, case.plant, reference, t)
        self.traces = {"t": t, "method": drawn,
                       "acceleration": drawn_signals["acceleration"][drawn],
                       "correction": drawn_signals["correction"][drawn]}
        if drawn != "solid" and "solid" in profiles:
            self.traces["solid_acceleration"] = drawn_signals["acceleration"]["solid"]

    def summary(self) -> str:
        """The current case and every method's residual, in one line."""
        case = self.case
        text = f"m = {1e3 * case.mass:.0f} g, T = {case.duration:.2f} s"
        if case.design_mass is not None:
            text += f", designed for {1e3 * case.design_mass:.0f} g"
        values = [self.residuals.get(m) for m in self.methods]
        labels = explorer_figure.bar_labels(values)
        return text + "; residual acceleration after arrival: " + ", ".join(
            f"{style.label(m)} {label}" + (" m/s^2" if v is not None else "")
            for m, v, label in zip(self.methods, values, labels))

    # -- the live panel -----------------------------------------------------
    @property
    def widget(self):
        """The live panel (ipywidgets and a Plotly FigureWidget), built on first use."""
        if self._panel is None:
            self._panel = _Panel(self)
        return self._panel.box

    @property
    def sliders(self) -> dict:
        """The panel's sliders by control name."""
        self.widget
        return self._panel.sliders

    @property
    def entries(self) -> dict:
        """The panel's typed-value boxes by control name."""
        self.widget
        return self._panel.entries

    @property
    def figure(self):
        """The panel's ``plotly.graph_objects.FigureWidget``."""
        self.widget
        return self._panel.figure

    def _show(self) -> None:
        if self._panel is not None:
            self._panel.show()

    def _repr_mimebundle_(self, include=None, exclude=None):
        """The static explorer's placeholder for the book, and the live panel unless the book is being built."""
        bundle = {}
        if os.environ.get(STATIC_BOOK) != "1":
            bundle.update(self.widget._repr_mimebundle_(include=include, exclude=exclude) or {})
        bundle["text/html"] = placeholder(self.methods, self.controls, self.distance, self.window)
        bundle["text/plain"] = self.summary()
        return bundle


class _Panel:
    """ipywidgets controls and a Plotly FigureWidget showing an :class:`Explorer`; one redraw per change."""

    def __init__(self, explorer: Explorer):
        import ipywidgets as widgets
        import plotly.graph_objects as go

        self.explorer = explorer
        self.sliders, self.entries, rows = {}, {}, []
        self._syncing = False
        for name in explorer.controls:
            spec, value = CONTROLS[name], explorer.value(name)
            description = f"{spec.label} ({spec.unit})"
            slider = widgets.FloatSlider(
                value=value, min=spec.low, max=spec.high, step=spec.step, description=description,
                readout=False, continuous_update=False, style={"description_width": "10em"},
                layout=widgets.Layout(width="auto", flex="1 1 14em"))
            entry = widgets.FloatText(value=value, description="value", style={"description_width": "3em"},
                                      layout=widgets.Layout(width="9em"))
            slider.observe(self._changed(name, slider), names="value")
            entry.observe(self._changed(name, entry), names="value")
            self.sliders[name], self.entries[name] = slider, entry
            rows.append(widgets.HBox([slider, entry], layout=widgets.Layout(flex_flow="row wrap")))
        self.menu = widgets.Dropdown(options=[(style.label(m), m) for m in explorer.methods],
                                     value=explorer.selected, description="method drawn",
                                     style={"description_width": "10em"})
        self.menu.observe(lambda change: explorer.select(change["new"]), names="value")
        self.message = widgets.HTML("")
        self.readout = widgets.HTML("")
        self.figure = go.FigureWidget(explorer_figure.figure(explorer.methods))
        self._styled = None  # the method whose name and colour the drawn traces carry
        self._arrivals = [shape.to_plotly_json() for shape in self.figure.layout.shapes]
        self.box = widgets.VBox(rows + [self.menu, self.message, self.readout, self.figure])
        self.show()

    def _changed(self, name, control):
        def changed(change):
            if self._syncing:
                return
            if not self.explorer.set(name, change["new"]):
                self._sync()  # put back the last good value
        return changed

    def _sync(self):
        self._syncing = True
        try:
            for name in self.sliders:
                self.sliders[name].value = self.entries[name].value = self.explorer.value(name)
            self.menu.value = self.explorer.selected
        finally:
            self._syncing = False

    def show(self):
        """Copy the explorer's values into the controls and its numbers into the figure (one update)."""
        from plotly.basedatatypes import Undefined  # "leave this trace's property as it is"

        self._sync()
        ex, traces, index = self.explorer, self.explorer.traces, explorer_figure.TRACES
        self.message.value = "<br>".join(html.escape(line) for line in ex.message.splitlines())
        self.readout.value = html.escape(ex.summary())
        drawn = traces["method"]
        values = [ex.residuals.get(m) for m in ex.methods]
        # One update message with the new data (no validation: the arrays are ours).
        solid = traces.get("solid_acceleration")
        changes = {  # trace -> new properties
            "solid": {"x": traces["t"] if solid is not None else [],
                      "y": solid if solid is not None else [], "visible": solid is not None},
            "acceleration": {"x": traces["t"], "y": traces["acceleration"]},
            "correction": {"x": traces["t"], "y": traces["correction"]},
            "residuals": {"y": [v or 0.0 for v in values], "text": explorer_figure.bar_labels(values)},
        }
        if drawn != self._styled:  # restyling costs as much as new data: only when it changes
            changes["acceleration"].update({"name": style.label(drawn), "line.color": style.color(drawn)})
            changes["correction"]["line.color"] = style.color(drawn)
            self._styled = drawn
        traces_changed = [index[name] for name in changes]
        keys = dict.fromkeys(k for properties in changes.values() for k in properties)
        restyle = {k: [properties.get(k, Undefined) for properties in changes.values()] for k in keys}
        # The arrival lines as whole shapes: one key (a path per end costs 3 ms to parse).
        relayout = {"shapes": [dict(shape, x0=ex.case.duration, x1=ex.case.duration)
                               for shape in self._arrivals]}
        self.figure.plotly_update(restyle, relayout, traces_changed)


def explorer(
    methods=None,
    controls=("mass", "duration"),
    design_mismatch: bool = False,
    stiffness_damping: bool = False,
    distance: float = PAPER.distance,
    window: float = PAPER.window,
) -> Explorer:
    """Build the explorer; display it in a notebook (the last line of a cell) for the live panel.

    Parameters
    ----------
    methods : sequence of str, optional
        Design methods to compare (default: every method in
        :data:`elastolab.designs.registry.METHODS`).  Names that are not
        registered are left out and named in the panel's message.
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
    >>> print(panel.message)
    Refused: mass must be in [0.05, 1] kg (the explorer's safe range); got -1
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
