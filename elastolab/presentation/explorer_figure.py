"""The explorers' figure as a plain Plotly figure dict: one definition for the live and the static explorer.

Three panels over one case: the object's acceleration y''(t) (sensor II) of
the drawn method and of solid, with the arrival time marked; the drawn
method's TCP correction u(t) - y_ref(t) in mm; and every method's residual
acceleration after arrival as a bar.  The live explorer hands the dict to
``plotly.graph_objects.FigureWidget``; the static explorer ships it with its
data, and the page's Plotly.js draws it.  Both then only put new numbers into
the traces listed in :data:`TRACES`.

Examples
--------
>>> fig = figure(["solid", "fbc"])
>>> [trace.get("name") for trace in fig["data"]][:2]
['solid', 'drawn method']
>>> fig["data"][TRACES["residuals"]]["x"]
['solid', 'FBC']
"""

from __future__ import annotations

from . import style

__all__ = ["TRACES", "figure", "bar_labels"]

TRACES = {"solid": 0, "acceleration": 1, "correction": 2, "residuals": 3}
"""Index of each trace in ``figure(...)["data"]``."""

_AXIS = {"gridcolor": "rgba(97,97,97,0.25)", "zerolinecolor": "rgba(97,97,97,0.5)", "linecolor": style.INK}
# Fixed margins, no automargin: Plotly then lays the figure out once per redraw (about 20 % faster).


def figure(methods) -> dict:
    """The empty explorer figure for ``methods`` (bars in this order, coloured per method)."""
    line = {"type": "scatter", "mode": "lines", "x": [], "y": [], "hoverinfo": "x+y"}
    data = [
        {**line, "name": "solid", "line": {"color": style.color("solid"), "width": 1.2},
         "xaxis": "x", "yaxis": "y"},
        {**line, "name": "drawn method", "line": {"color": style.color("fbc_damping"), "width": 1.8},
         "xaxis": "x", "yaxis": "y"},
        {**line, "name": "correction", "showlegend": False,
         "line": {"color": style.color("fbc_damping"), "width": 1.8}, "xaxis": "x2", "yaxis": "y2"},
        {"type": "bar", "x": [style.label(m) for m in methods], "y": [0.0] * len(methods),
         "text": [""] * len(methods), "textposition": "outside", "cliponaxis": False,
         "marker": {"color": [style.color(m) for m in methods]}, "showlegend": False,
         "hoverinfo": "x+y", "xaxis": "x3", "yaxis": "y3"},
    ]
    layout = {
        "height": 620,
        "margin": {"l": 62, "r": 10, "t": 36, "b": 42},
        "paper_bgcolor": "white",
        "plot_bgcolor": "white",
        "font": {"color": style.INK, "size": 12},
        "legend": {"orientation": "h", "x": 0, "y": 1.0, "yanchor": "bottom"},
        "xaxis": {**_AXIS, "anchor": "y", "domain": [0, 1], "showticklabels": False},
        "yaxis": {**_AXIS, "domain": [0.62, 1.0], "title": {"text": "y'' sensor II (m/s²)"}},
        "xaxis2": {**_AXIS, "anchor": "y2", "domain": [0, 1], "matches": "x",
                   "title": {"text": "time t (s)", "standoff": 2}},
        "yaxis2": {**_AXIS, "domain": [0.36, 0.56], "title": {"text": "u − y_ref (mm)"}},
        "xaxis3": {**_AXIS, "anchor": "y3", "domain": [0, 1], "type": "category"},
        "yaxis3": {**_AXIS, "domain": [0.0, 0.24], "rangemode": "tozero",
                   "title": {"text": "residual (m/s²)"}},
        "shapes": [_arrival("x", "y"), _arrival("x2", "y2")],
        "bargap": 0.35,
    }
    return {"data": data, "layout": layout}


def _arrival(xaxis: str, yaxis: str) -> dict:
    """A vertical dotted line at the arrival time T (its x is set with the case)."""
    return {"type": "line", "xref": xaxis, "yref": f"{yaxis} domain", "x0": 0, "x1": 0, "y0": 0, "y1": 1,
            "line": {"color": style.INK, "width": 1, "dash": "dot"}}


def bar_labels(residuals) -> list[str]:
    """The text over each bar: the residual in m/s^2 to 3 digits, or 'n/a' for a method that could not design.

    >>> bar_labels([12.94, 3.2e-11, None])
    ['12.9', '< 1e-6', 'n/a']
    """
    labels = []
    for value in residuals:
        if value is None:
            labels.append("n/a")
        elif value < 1e-6:
            labels.append("< 1e-6")
        else:
            labels.append(f"{value:.3g}")
    return labels
