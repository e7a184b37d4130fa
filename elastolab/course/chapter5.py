"""Exercises of chapter 5, the classical toolbox."""

from __future__ import annotations

__all__ = ["EXERCISES"]

EXERCISES = ()
