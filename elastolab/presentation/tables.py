"""Result tables, shown as HTML in notebooks and the book, as Markdown in files.

The book renders Markdown outputs as CommonMark, which has no tables; an
HTML representation (preferred by Jupyter and myst-nb) renders everywhere.
"""

from __future__ import annotations

import html

from ..evaluation.comparison import PAPER_CLAIMS
from ..evaluation.effort import METHOD_SOURCES, method_lines
from ..evaluation.experiments import PAPER_METHODS
from ..evaluation.testbed import EFFECTS
from . import style

__all__ = ["Table", "comparison_table", "testbed_table", "effort_table", "cycle_time_table"]

_NOT_IN_PAPER = "not in the paper (the course's agent)"


class Table:
    """A header and rows of strings; ``str(table)`` is Markdown, notebooks show HTML.

    Examples
    --------
    >>> print(Table(["a", "b"], [["1", "x"]]))
    | a | b |
    |---|---|
    | 1 | x |
    """

    def __init__(self, header, rows):
        self.header = [str(cell) for cell in header]
        self.rows = [[str(cell) for cell in row] for row in rows]
        if any(len(row) != len(self.header) for row in self.rows):
            raise ValueError(f"rows must have {len(self.header)} cells each")

    def markdown(self) -> str:
        lines = ["| " + " | ".join(self.header) + " |", "|" + "---|" * len(self.header)]
        lines += ["| " + " | ".join(row) + " |" for row in self.rows]
        return "\n".join(lines)

    __str__ = markdown

    def _repr_markdown_(self) -> str:
        return self.markdown()

    def _repr_html_(self) -> str:
        def cell(text, tag):
            return f"<{tag}>{html.escape(text)}</{tag}>"

        head = "".join(cell(text, "th") for text in self.header)
        body = "".join("<tr>" + "".join(cell(text, "td") for text in row) + "</tr>" for row in self.rows)
        return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def comparison_table(numbers: dict) -> Table:
    """The paper's claims against the course's numbers: statement, paper (robot), testbed, ideal plant.

    ``numbers`` is :func:`elastolab.evaluation.comparison.comparison`'s result.
    """
    claims = PAPER_CLAIMS
    red, ideal = numbers["reduction"], numbers["reduction_ideal"]

    def pct(values, method):
        return f"{100 * values[method]:.1f} %" if method in values else "n/a (not available)"

    def grams(masses):
        return ", ".join(f"{1e3 * x:.0f}" for x in masses) + " g" if masses else "none"

    rows = [
        ("Reduction vs solid, T = 0.4 s, 281 g: FBC damping", claims["reduction_fbc_damping"],
         pct(red, "fbc_damping"), pct(ideal, "fbc_damping")),
        ("... FBC (damping neglected)", claims["reduction_fbc"], pct(red, "fbc"), pct(ideal, "fbc")),
        ("... Double DQN", claims["reduction_dqn"], pct(red, "dqn"), pct(ideal, "dqn")),
    ]
    if "dqn_markov" in red:
        rows.append(("... Double DQN, Markov state", _NOT_IN_PAPER, pct(red, "dqn_markov"),
                     pct(ideal, "dqn_markov")))
    rows += [
        ("FBC damping better than FBC?", claims["damping_gain"],
         f"by {numbers['damping_gain']:.3g} m/s² ({100 * numbers['damping_gain_fraction']:.0f} % "
         f"of FBC's residual); lower median at {numbers['damping_wins']} of "
         f"{numbers['motion_times']} motion times",
         f"by {100 * (ideal['fbc_damping'] - ideal['fbc']):.1f} points of reduction"),
        ("Best method at 98 g (designs for 281 g)", claims["winner_98g"],
         style.label(numbers["winner_98g"]), style.label(numbers["winner_98g_ideal"])),
    ]
    reduced, reduced_ideal = numbers.get("masses_reduced", {}), numbers.get("masses_reduced_ideal", {})
    for method in reduced:
        rows.append((f"Masses where {style.label(method)} beats solid (medians, designs for 281 g)",
                     claims["masses_reduced"] if method in PAPER_METHODS else _NOT_IN_PAPER,
                     grams(reduced[method]), grams(reduced_ideal.get(method, []))))
    return Table(["statement", "paper (robot)", "elastolab testbed", "elastolab ideal plant"], rows)


def testbed_table(testbed) -> Table:
    """A :class:`~elastolab.evaluation.testbed.Testbed`'s effects: Fig. 2 element, effect, assumed value."""
    rows = []
    for name, (unit, meaning, element) in EFFECTS.items():
        value = getattr(testbed, name)
        shown = "off" if value is None or value == 0 else f"{value:g} {'' if unit == '1' else unit}"
        rows.append([element, f"{meaning} ({name})", shown.strip()])
    return Table(["Fig. 2 element", "effect", "assumed value"], rows)


def effort_table(counted=None) -> Table:
    """Lines of code of every method and what was counted (see :mod:`elastolab.evaluation.effort`)."""
    counted = {m: method_lines(m) for m in METHOD_SOURCES} if counted is None else counted
    return Table(["method", "lines of code", "counted"],
                 [[m, c["lines"], ", ".join(c["sources"]) or "nothing yet"]
                  for m, c in counted.items()])


def cycle_time_table(rows) -> Table:
    """The shortest-motion-time table from :func:`elastolab.evaluation.cycle_time.cycle_times`."""
    return Table(["method", "shortest T (s)", "move ends (s)", "limited by", "peak TCP acc. (m/s²)",
                  "peak TCP vel. (m/s)", "residual (m/s²)"],
                 [[r["method"], f"{r['shortest_T']:.3f}", f"{r['move_ends']:.3f}", r["limited_by"],
                   f"{r['peak_acceleration']:.1f}", f"{r['peak_velocity']:.2f}",
                   "at round-off floor" if r["at_floor"] else f"{r['residual']:.3g}"] for r in rows])
