"""The course's glue writes exactly the output myst-nb's glue writes (myst-nb is the oracle)."""

import IPython.display
import pytest
from myst_nb.ext import glue as myst_glue

from elastolab.course.glue import glue


class _Html:
    def _repr_html_(self):
        return "<b>0.93</b>"

    def __repr__(self):
        return "0.93"


def _captured(monkeypatch, call):
    shown = []

    def fake_display(*objects, **options):
        shown.append((objects, options))

    monkeypatch.setattr(IPython.display, "display", fake_display)
    monkeypatch.setattr(myst_glue, "ipy_display", fake_display)
    call()
    return shown


@pytest.mark.parametrize("value", [0.8512, 12, "dqn_markov", _Html()])
@pytest.mark.parametrize("display", [False, True])
def test_same_output_as_myst_nb(monkeypatch, value, display):
    ours = _captured(monkeypatch, lambda: glue("ch3_value", value, display=display))
    theirs = _captured(monkeypatch, lambda: myst_glue.glue("ch3_value", value, display=display))
    assert ours == theirs and len(ours) == 1
    bundle = ours[0][0][0]
    assert ("text/plain" in bundle) == display  # hidden unless display


def test_extracted_by_myst_nb_as_the_value(monkeypatch):
    """The output, put into a notebook cell, is what myst-nb's reader finds under the name."""
    from nbformat.v4 import new_code_cell, new_output

    ((bundle,), options), = _captured(monkeypatch, lambda: glue("x", 0.25, display=False))
    cell = new_code_cell(outputs=[new_output("display_data", data=bundle,
                                             metadata=options["metadata"])])
    (key, output), = myst_glue.extract_glue_data_cell(cell)
    assert key == "x" and output["data"]["text/plain"] == "0.25"


def test_bad_name():
    with pytest.raises(ValueError, match="name"):
        glue("", 1.0)
