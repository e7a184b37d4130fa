"""The explorer of the built book: every slider position computed when the book is built, drawn with no kernel.

The live explorer (:mod:`.widgets`) needs a Python kernel; a reader of the
static book has none.  This module computes, with the same functions
(:mod:`.exploration`), every case a slider of the static page can reach, and
writes them into the page with the figure (:mod:`.explorer_figure`).  The
page's script (``book/static_explorer.js``) only looks numbers up and hands
them to Plotly.js: no physics runs in the browser.

The grid
    The sliders step through the nodes below (no interpolation: what a slider
    shows is elastolab's number for that node).  Plant mass: 25 masses from
    50 g to 1 kg, the paper's 98-450 g among them; motion time: 25 times from
    0.2 to 2 s (multiples of the Double DQN's 10 ms control step); design mass:
    13 of the plant masses.  Residuals are stored for every node as float32
    (elastolab's value rounded to 24 bits, relative error < 6e-8).
The signals
    The drawn signals (y''(t) and u(t) - y_ref(t)) are stored for a coarser
    subset of the nodes, chosen so that they fit :data:`SIGNAL_BUDGET`; a
    slider position between them shows the nearest stored case, and the
    page says which.  Each signal is quantised to int8 with its own scale
    (two scales for y'': during the motion and after arrival), an error of at
    most 1/254 of that part's largest value.

Examples
--------
>>> from elastolab import TESTBED, residual_acceleration, rest_to_rest
>>> explorer = StaticExplorer(["solid", "fbc_damping"], ["mass", "duration"])
>>> explorer.shape
(25, 25)
>>> i, j = explorer.node_index("mass", 0.098), explorer.node_index("duration", 0.4)
>>> float(explorer.residuals["solid"][i, j]) == float(np.float32(
...     residual_acceleration(rest_to_rest(0.55, 0.4), TESTBED.with_mass(0.098))))
True
"""

from __future__ import annotations

import base64
import html
import itertools
import json
import math

import numpy as np

from . import explorer_figure, style
from .. import _validation as check
from ..evaluation.metrics import residual_acceleration
from ..model.scenario import PAPER
from ..model.trajectory import rest_to_rest
from ..designs.registry import METHODS
from .exploration import CONTROLS, MOTION_SAMPLES, Case, DesignCache, first_drawn, signal_times, signals

__all__ = ["NODES", "STATIC_CONTROLS", "SIGNAL_BUDGET", "StaticExplorer", "placeholder", "render",
           "spec_from_placeholder"]

_MASS_G = (50, 60, 70, 85, 98, 110, 125, 140, 150, 175, 200, 225, 250, 265, 281, 315, 350, 400, 450,
           525, 600, 700, 800, 900, 1000)
_DURATION_CS = tuple(range(20, 85, 5)) + tuple(range(90, 210, 10))

NODES = {
    "mass": tuple(g / 1000 for g in _MASS_G),
    "duration": tuple(cs / 100 for cs in _DURATION_CS),
    "design_mass": tuple(g / 1000 for g in _MASS_G[::2]),
}
"""The values each static slider steps through, in SI units (kg, s)."""

STATIC_CONTROLS = tuple(NODES)
"""The controls the static explorer offers; the others (stiffness, damping) stay at their default."""

SIGNAL_BUDGET = 160_000
"""Bytes of the stored signals of one explorer (before base64), the page-weight budget's share."""

_DISPLAY = {"mass": ("g", 1000.0, "{:.0f}"), "design_mass": ("g", 1000.0, "{:.0f}"),
            "duration": ("s", 1.0, "{:.2f}")}
_KEPT = {"mass": (PAPER.plant_masses[0], PAPER.load.mass, PAPER.plant_masses[-1]),
         "design_mass": (PAPER.load.mass,), "duration": (PAPER.duration,)}
"""Nodes whose signals are always stored: the paper's lightest, identified and heaviest mass, its T."""
_CHUNK = 2000  # (profile, plant) pairs per batched residual call (bounds memory)


def _b64(array: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(array).tobytes()).decode("ascii")


def _quantised(values: np.ndarray, parts) -> tuple[np.ndarray, np.ndarray]:
    """int8 codes and one float32 scale per part (a slice of the last axis): value = code / 127 * scale."""
    codes = np.empty(values.shape, dtype=np.int8)
    scales = np.empty(values.shape[:-1] + (len(parts),), dtype=np.float32)
    for k, part in enumerate(parts):
        peak = np.max(np.abs(values[..., part]), axis=-1)
        scale = np.where(peak > 0, peak, 1.0).astype(np.float32)
        scales[..., k] = scale
        codes[..., part] = np.rint(127.0 * values[..., part] / scale[..., None])
    return codes, scales


class StaticExplorer:
    """The precomputed explorer: residuals on the whole grid, signals on a subset; :meth:`html` writes it.

    Parameters
    ----------
    methods : sequence of str
        Registered methods, in the order of the bars.
    controls : sequence of str
        The live explorer's controls; those in :data:`STATIC_CONTROLS` become
        sliders, the rest are named as live-only.
    distance, window : float
        Travel (m) and observation window after arrival (s).
    signal_budget : int
        Bytes the stored signals may take (default :data:`SIGNAL_BUDGET`).
    nodes : dict of str to sequence of float, optional
        Other nodes for some axes (increasing, inside the control's range); default :data:`NODES`.

    Attributes
    ----------
    axes : list of str
        The sliders, in the order of the grid's dimensions.
    shape : tuple of int
        Nodes per slider.
    residuals : dict of str to ndarray (float32)
        Each method's residual after arrival in m/s^2 over the dimensions
        :attr:`dims` names for it (NaN where the method refuses the case).
    dims : dict of str to tuple of str
        The axes each method's residual depends on: the plant mass and the
        motion time, and the design mass if the explorer has that slider and
        the method's design changes with it (solid's does not).
    signal_nodes : dict of str to ndarray of int
        The node indices of each axis whose signals are stored.
    failures : dict of str to str
        For each method that refuses some cases, why (one example).
    """

    def __init__(self, methods, controls, distance: float = PAPER.distance, window: float = PAPER.window,
                 signal_budget: int = SIGNAL_BUDGET, nodes=None):
        self.methods = [check.choice("method", m, METHODS) for m in methods]
        if not self.methods:
            raise ValueError("methods must name at least one registered method; got none")
        controls = [check.choice("controls", c, CONTROLS) for c in controls]
        self.axes = [c for c in STATIC_CONTROLS if c in controls or c == "duration"]
        if "mass" not in self.axes:
            self.axes.insert(0, "mass")
        self.live_only = [c for c in controls if c not in STATIC_CONTROLS]
        self.distance = check.finite("distance", distance, "m")
        self.window = check.positive("window", window, "s")
        self.signal_budget = check.integer_at_least("signal_budget", signal_budget, 1)
        self.nodes = {a: _checked_nodes(a, (nodes or {}).get(a, NODES[a])) for a in NODES}
        self.shape = tuple(len(self.nodes[a]) for a in self.axes)
        self._designs = DesignCache(size=4096)
        self.failures: dict = {}
        self.dims = {m: self._dims_of(m) for m in self.methods}
        self.signal_nodes = self._signal_nodes()
        self.residuals = {m: self._residual_grid(m) for m in self.methods}
        self.signals = {m: self._signal_grid(m) for m in self.methods}

    # -- grid ---------------------------------------------------------------
    @property
    def mismatch(self) -> bool:
        """True if the designs believe the design-mass slider, not the plant."""
        return "design_mass" in self.axes

    def node_index(self, axis: str, value: float) -> int:
        """Index of the node of ``axis`` at ``value``; ValueError if the grid has no such node."""
        nodes = np.asarray(self.nodes[axis])
        i = int(np.argmin(np.abs(nodes - value)))
        if not math.isclose(nodes[i], value, rel_tol=1e-9):
            raise ValueError(f"{axis} must be one of the grid's nodes {self.nodes[axis]}; got {value!r}")
        return i

    def _case(self, values: dict) -> Case:
        return Case(mass=values.get("mass", CONTROLS["mass"].default),
                    duration=values["duration"], design_mass=values.get("design_mass"))

    def _design_axes(self) -> list[str]:
        """The axes the design load and reference depend on."""
        return ["duration", "design_mass"] if self.mismatch else ["mass", "duration"]

    def _dims_of(self, method: str) -> tuple:
        """Axes the method's residual depends on: the design mass only if the design changes with it."""
        if not self.mismatch:
            return tuple(self.axes)
        low, high = (PAPER.load.with_mass(self.nodes["design_mass"][i]) for i in (0, -1))
        try:
            a, b = (self._designs(method, self.distance, PAPER.duration, load) for load in (low, high))
        except ValueError:
            return tuple(self.axes)
        same = np.array_equal(a.breakpoints, b.breakpoints) and np.array_equal(a.coefficients, b.coefficients)
        return tuple(x for x in self.axes if not (same and x == "design_mass"))

    def _residual_grid(self, method: str) -> np.ndarray:
        dims = self.dims[method]
        shape = tuple(len(self.nodes[a]) for a in dims)
        grid = np.full(shape, np.nan, dtype=np.float32)
        design_dims = [a for a in self._design_axes() if a in dims] or ["duration"]
        plant_dims = [a for a in dims if a not in design_dims]
        pairs, where = [], []
        for design_index in itertools.product(*(range(len(self.nodes[a])) for a in design_dims)):
            values = {a: self.nodes[a][i] for a, i in zip(design_dims, design_index)}
            case = self._case(values)
            try:
                profile = self._designs(method, self.distance, case.duration, case.design_load)
            except ValueError as error:
                self.failures.setdefault(method, str(error))
                continue
            for plant_index in itertools.product(*(range(len(self.nodes[a])) for a in plant_dims)):
                index = dict(zip(design_dims, design_index)) | dict(zip(plant_dims, plant_index))
                plant = case.with_values(mass=self.nodes["mass"][index["mass"]]).plant
                pairs.append((profile, plant))
                where.append(tuple(index[a] for a in dims))
        for start in range(0, len(pairs), _CHUNK):
            chunk = pairs[start:start + _CHUNK]
            values = residual_acceleration([p for p, _ in chunk], [q for _, q in chunk], window=self.window)
            for index, value in zip(where[start:start + _CHUNK], np.atleast_1d(values)):
                grid[index] = value
        return grid

    # -- signals ------------------------------------------------------------
    def _signal_nodes(self) -> dict:
        """A subset of each axis's nodes (the paper's values kept) whose signals fit the budget."""
        samples = len(signal_times(1.0, self.window))
        strides = {a: 1 for a in self.axes}

        def subset(axis):
            n = len(self.nodes[axis])
            keep = set(range(0, n, strides[axis])) | {n - 1}
            keep |= {int(np.argmin(np.abs(np.asarray(self.nodes[axis]) - v))) for v in _KEPT[axis]}
            return np.array(sorted(keep))

        def size():
            n = {a: len(subset(a)) for a in self.axes}
            total = 0
            for method in self.methods:
                total += math.prod(n[a] for a in self.dims[method]) * (samples + 8)
                total += math.prod(n[a] for a in self._correction_dims(method)) * (samples + 4)
            return total

        while size() > self.signal_budget:
            axis = max(self.axes, key=lambda a: len(subset(a)))
            if strides[axis] >= len(self.nodes[axis]):
                raise ValueError(f"signal_budget must be >= {size()} bytes for these methods (the signals "
                                 f"of the paper's cases alone); got {self.signal_budget}")
            strides[axis] *= 2
        return {a: subset(a) for a in self.axes}

    def _correction_dims(self, method: str) -> tuple:
        """u - y_ref depends on the design axes only."""
        return tuple(a for a in self.dims[method] if a in self._design_axes())

    def _signal_grid(self, method: str) -> dict:
        dims, cdims = self.dims[method], self._correction_dims(method)
        nodes = self.signal_nodes
        samples = len(signal_times(1.0, self.window))
        acceleration = np.zeros(tuple(len(nodes[a]) for a in dims) + (samples,))
        correction = np.zeros(tuple(len(nodes[a]) for a in cdims) + (samples,))
        for index in itertools.product(*(range(len(nodes[a])) for a in dims)):
            values = {a: self.nodes[a][nodes[a][i]] for a, i in zip(dims, index)}
            values.setdefault("duration", PAPER.duration)
            case = self._case(values)
            try:
                profile = self._designs(method, self.distance, case.duration, case.design_load)
            except ValueError:
                continue  # left at zero; the residual (NaN) says n/a
            t = signal_times(case.duration, self.window)
            drawn = signals({method: profile}, case.plant, rest_to_rest(self.distance, case.duration), t)
            acceleration[index] = drawn["acceleration"][method]
            correction[tuple(i for a, i in zip(dims, index) if a in cdims)] = drawn["correction"][method]
        acc_codes, acc_scales = _quantised(acceleration, [slice(0, MOTION_SAMPLES), slice(MOTION_SAMPLES, samples)])
        cor_codes, cor_scales = _quantised(correction, [slice(0, samples)])
        return {"dims": dims, "acceleration": (acc_codes, acc_scales),
                "correction_dims": cdims, "correction": (cor_codes, cor_scales)}

    # -- page ---------------------------------------------------------------
    def data(self) -> dict:
        """Everything the page's script needs, as JSON-ready values."""
        nodes = self.signal_nodes
        stored = {a: np.asarray(self.nodes[a])[nodes[a]] for a in self.axes}
        nearest = {a: [int(np.argmin(np.abs(stored[a] - v))) for v in self.nodes[a]] for a in self.axes}
        durations = [self.nodes["duration"][i] for i in nodes["duration"]]
        return {
            "axes": [self._axis(a) for a in self.axes],
            "methods": [{"name": m, "label": style.label(m), "color": style.color(m)} for m in self.methods],
            "selected": first_drawn(self.methods),
            "residuals": {m: {"dims": list(self.dims[m]), "data": _b64(self.residuals[m])}
                          for m in self.methods},
            "signals": {
                "nodes": {a: nodes[a].tolist() for a in self.axes},
                "nearest": nearest,
                "t": [_b64(signal_times(T, self.window).astype(np.float32)) for T in durations],
                "samples": len(signal_times(1.0, self.window)),
                "motion": MOTION_SAMPLES,
                "methods": {m: {"dims": list(s["dims"]), "acceleration": _b64(s["acceleration"][0]),
                                "acceleration_scale": _b64(s["acceleration"][1]),
                                "correction_dims": list(s["correction_dims"]),
                                "correction": _b64(s["correction"][0]),
                                "correction_scale": _b64(s["correction"][1])}
                            for m, s in self.signals.items()},
            },
            "figure": explorer_figure.figure(self.methods),
            "failures": {style.label(m): why for m, why in self.failures.items()},
            "live_only": [CONTROLS[c].label for c in self.live_only],
        }

    def _axis(self, axis: str) -> dict:
        unit, factor, fmt = _DISPLAY[axis]
        default = CONTROLS[axis].default
        return {"name": axis, "label": CONTROLS[axis].label.replace("design mass", "design mass m_d"),
                "unit": unit, "values": [fmt.format(factor * v) for v in self.nodes[axis]],
                "value": int(np.argmin(np.abs(np.asarray(self.nodes[axis]) - default)))}

    def html(self, element_id: str) -> str:
        """The explorer's HTML: labelled range inputs, readout, figure container and its data."""
        data = self.data()
        ident = html.escape(element_id, quote=True)
        controls = []
        for axis in data["axes"]:
            control_id = f"{ident}-{axis['name']}"
            value = axis["values"][axis["value"]]
            controls.append(
                f'<div class="elx-control"><label for="{control_id}">{html.escape(axis["label"])} '
                f'({axis["unit"]})</label><input type="range" id="{control_id}" data-axis="{axis["name"]}" '
                f'min="0" max="{len(axis["values"]) - 1}" step="1" value="{axis["value"]}" '
                f'aria-valuetext="{value} {axis["unit"]}"><output for="{control_id}" '
                f'id="{control_id}-value">{value} {axis["unit"]}</output></div>')
        options = "".join(
            f'<option value="{m["name"]}"{" selected" if m["name"] == data["selected"] else ""}>'
            f'{html.escape(m["label"])}</option>' for m in data["methods"])
        controls.append(f'<div class="elx-control"><label for="{ident}-method">method drawn</label>'
                        f'<select id="{ident}-method" data-axis="method">{options}</select></div>')
        payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
        return (
            f'<div class="elastolab-explorer" id="{ident}">'
            f'<div class="elx-controls">{"".join(controls)}</div>'
            f'<p class="elx-readout" aria-live="polite"></p>'
            f'<div class="elx-figure" role="img" aria-label="explorer figure"></div>'
            f'<p class="elx-note">{html.escape(self.note())}</p>'
            f'<script type="application/json" class="elx-data">{payload}</script></div>'
        )

    def note(self) -> str:
        """What the static page shows and where it comes from."""
        names = {"mass": "plant masses", "duration": "motion times", "design_mass": "design masses"}
        grid = " × ".join(f"{len(self.nodes[a])} {names[a]}" for a in self.axes)
        stored = " × ".join(str(len(self.signal_nodes[a])) for a in self.axes)
        text = (f"Computed by elastolab when the book was built, for every slider position ({grid}); "
                f"the signals are stored for {stored} of them, and the nearest is drawn. ")
        if self.live_only:
            text += "Live in Jupyter also: " + ", ".join(CONTROLS[c].label for c in self.live_only) + ". "
        return text + "Run the notebook for any value in between."


def _checked_nodes(axis: str, values) -> tuple:
    """``values`` as a tuple of floats, increasing and inside the control's safe range, or ValueError."""
    spec = CONTROLS[axis]
    values = tuple(spec.checked(f"nodes[{axis!r}]", v) for v in values)
    if len(values) < 2 or any(b <= a for a, b in zip(values, values[1:])):
        raise ValueError(f"nodes[{axis!r}] must be at least 2 increasing values in "
                         f"[{spec.low:g}, {spec.high:g}] {spec.unit}; got {values!r}")
    return values


# -- the notebook/book hand-over ------------------------------------------------
_MARK = "elastolab-static-explorer"


def placeholder(methods, controls, distance: float, window: float) -> str:
    """What a notebook displays as text/html: the spec the book build turns into the static explorer."""
    spec = {"methods": list(methods), "controls": list(controls), "distance": distance, "window": window}
    return (f'<div class="{_MARK}" data-spec="{html.escape(json.dumps(spec), quote=True)}">'
            "<p>The static explorer is drawn here when the book is built.</p></div>")


def spec_from_placeholder(attribute: str) -> dict:
    """The spec in a placeholder's (HTML-escaped) ``data-spec`` attribute."""
    return json.loads(html.unescape(attribute))


def render(spec: dict, element_id: str) -> str:
    """The static explorer's HTML for a placeholder's spec."""
    return StaticExplorer(spec["methods"], spec["controls"], spec["distance"], spec["window"]).html(element_id)
