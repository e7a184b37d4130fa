"""Lines-of-code counting and the training-time reader behind chapter 4's effort table."""

import json

import pytest

from elastolab.evaluation import effort
from elastolab.presentation.tables import effort_table

SOURCE = '''"""Module docstring,
two lines."""

X = 1  # a comment


def f(a,
      b):
    """Docstring."""
    # only a comment

    return (a +
            b)
'''


def test_code_lines_skip_docstrings_comments_and_blanks():
    assert effort.code_lines(SOURCE) == 5  # X = 1, the def (2 lines), the return (2 lines)
    assert effort.code_lines("x = '''a\nb'''\n") == 2  # a multi-line string that is code


def test_every_method_counts_something():
    counts = {m: effort.method_lines(m) for m in effort.METHOD_SOURCES}
    assert counts["solid"]["lines"] < counts["fbc"]["lines"] < counts["fbc_damping"]["lines"]
    assert all(c["lines"] > 0 for c in counts.values())


def test_unknown_method_raises():
    with pytest.raises(ValueError, match="method"):
        effort.method_lines("pid")


def test_training_time_reads_the_shipped_config(tmp_path):
    assert effort.training_time(tmp_path) is None
    (tmp_path / "config.json").write_text(json.dumps({"training_wall_time_s": 12.5}))
    (tmp_path / "training_log.json").write_text(json.dumps([{}, {}, {}]))
    assert effort.training_time(tmp_path) == {"seconds": 12.5, "validations": 3}


def test_table_lists_every_method_as_html_and_markdown():
    table = effort_table()
    assert [row[0] for row in table.rows] == list(effort.METHOD_SOURCES)
    assert "<table>" in table._repr_html_() and "<td>elastolab.designs.registry.solid</td>" in table._repr_html_()
    assert str(table).startswith("| method | lines of code | counted |")
