"""Implementation effort of each method, measured on this package's own source.

The paper's conclusion weighs the methods by implementation effort: the
flatness-based control took far less time to program than the Double DQN
with its hyperparameter tuning and training.  The course measures its own
effort the same way: lines of code (docstrings, comments and blank lines
not counted) of what implements each method, and the training time stored
with the shipped agent.  The shared base -- load model, trajectories, exact
simulator, metric -- serves every method and is not counted.
"""

from __future__ import annotations

import ast
import inspect
import io
import json
import tokenize
from pathlib import Path

from ..designs.registry import solid
from ..designs.flatness import derivative_combination, fbc, fbc_damping, flat_output_trajectory, tcp_from_flat_output

__all__ = ["code_lines", "METHOD_SOURCES", "method_lines", "training_time"]

_PACKAGE = Path(__file__).resolve().parent.parent

METHOD_SOURCES = {
    "solid": [solid],
    "fbc": [fbc, derivative_combination],
    "fbc_damping": [fbc_damping, flat_output_trajectory, tcp_from_flat_output, derivative_combination],
    "dqn": ["designs/dqn/dynamics.py", "designs/dqn/env.py", "designs/dqn/vector_env.py",
            "designs/dqn/config.py", "designs/dqn/network.py", "designs/dqn/policy.py",
            "designs/dqn/training.py", "designs/dqn/validation.py", "designs/dqn/smoothing.py",
            "designs/dqn/agent.py", "cli/train.py"],
}
"""What implements each method: functions, or module files under ``elastolab/``.
The Double DQN's teaching extras (exercises, the overestimation demo, the linear-feedback
yardstick, the replay-buffer ablation) are not counted."""


def code_lines(source: str) -> int:
    """Number of lines of ``source`` that hold code: no blank, comment-only or docstring lines.

    Examples
    --------
    >>> code_lines('def f(x):\\n    \"\"\"Doc.\"\"\"\\n    # note\\n\\n    return x\\n')
    2
    """
    tree = ast.parse(source)
    docstrings = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
                    and isinstance(body[0].value.value, str):
                docstrings.update(range(body[0].lineno, body[0].end_lineno + 1))
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant) \
                and isinstance(node.value.value, str):  # attribute docstrings
            docstrings.update(range(node.lineno, node.end_lineno + 1))
    skip = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT,
            tokenize.ENDMARKER}
    lines = set()
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type not in skip:
            lines.update(range(token.start[0], token.end[0] + 1))
    return len(lines - docstrings)


def method_lines(method: str) -> dict:
    """{"lines": code lines, "sources": names} of what implements ``method`` (see :data:`METHOD_SOURCES`).

    Files that do not exist (a method not yet written) are left out and listed under "missing".
    """
    if method not in METHOD_SOURCES:
        raise ValueError(f"method must be one of {', '.join(map(repr, METHOD_SOURCES))}; got {method!r}")
    total, sources, missing = 0, [], []
    for item in METHOD_SOURCES[method]:
        if callable(item):
            total += code_lines(inspect.cleandoc("\n" + inspect.getsource(item)) + "\n")
            sources.append(f"{item.__module__}.{item.__name__}")
        elif (_PACKAGE / item).is_file():
            total += code_lines((_PACKAGE / item).read_text())
            sources.append(f"elastolab/{item}")
        else:
            missing.append(f"elastolab/{item}")
    return {"lines": total, "sources": sources, "missing": missing}


def training_time(directory=None):
    """Training wall time of the shipped Double DQN in s, from its ``config.json``; None if absent.

    Returns
    -------
    dict or None
        ``{"seconds": ..., "validations": entries in training_log.json (or None)}``.
    """
    directory = _PACKAGE / "data" / "dqn" / "agent" if directory is None else Path(directory)
    config = directory / "config.json"
    if not config.is_file():
        return None
    info = json.loads(config.read_text())
    seconds = info.get("training_wall_time_s")
    if seconds is None:
        return None
    log = directory / "training_log.json"
    entries = len(json.loads(log.read_text())) if log.is_file() else None
    return {"seconds": float(seconds), "validations": entries}
