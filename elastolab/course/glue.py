"""``glue``: hand a number the notebook computed to the book's text, in a light kernel.

Every number a chapter states is computed in its notebook and shown in the
text by myst-nb's ``{glue}`` role.  What the role reads is one display
output per glued value: the value's mime bundle, every key prefixed with
``application/papermill.record/`` (so that Jupyter does not show it), and
the value's name in the output's ``scrapbook`` metadata.  This module
writes that output with IPython alone.  myst-nb's own ``glue`` does the
same but imports nbformat, hence jsonschema, whose IRI format checker
(rfc3987-syntax) builds an Earley grammar at import: about 3 s in every
kernel that runs a chapter (``tests/test_glue.py`` checks the outputs are
the same).
"""

from __future__ import annotations

from typing import Any

from IPython import display as ipython_display
from IPython.core.formatters import format_display_data

__all__ = ["glue", "GLUE_PREFIX"]

GLUE_PREFIX = "application/papermill.record/"
"""Prefix of the mime types of a glued value that is stored but not shown."""


def glue(name: str, value: Any, display: bool = True) -> None:
    """Store the display form of ``value`` under ``name`` for ``{glue}`` in the book.

    Parameters
    ----------
    name : str
        The key the text refers to, unique in the notebook.
    value : object
        Anything IPython can display; what is stored is its mime bundle (text,
        HTML, image, ...), not the object.
    display : bool
        Also show the value in the notebook (default True, as in myst-nb).
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"name must be a non-empty str; got {name!r}")
    bundle, metadata = format_display_data(value)
    prefix = "" if display else GLUE_PREFIX
    metadata["scrapbook"] = {"name": name, "mime_prefix": prefix}
    ipython_display.display({prefix + mime: data for mime, data in bundle.items()}, raw=True,
                            metadata=metadata)
