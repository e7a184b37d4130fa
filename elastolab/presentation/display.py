"""Showing figures in notebooks and the book."""

from __future__ import annotations

from . import style

__all__ = ["as_image"]


def as_image(figure, dpi: int = 120):
    """The figure as an ``IPython.display.Image`` (PNG) for notebooks and ``glue``."""
    from IPython.display import Image

    return Image(data=style.png_bytes(figure, dpi=dpi), format="png")
