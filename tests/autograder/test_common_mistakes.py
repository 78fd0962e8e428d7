"""Every row of a notebook's "Common mistakes" table is a mistake the checker names.

The pinned convention: the cell whose heading contains "Common mistakes" holds a
Markdown table; the first column of every body row is the exact ``name`` of a
``Misconception`` of an exercise in that notebook's suite (plain text). Each
misconception fires on one of its exercise's cases (test_misconceptions.py), so
a student who makes a listed mistake is told which one it is.
"""

import re
from pathlib import Path

import nbformat
import pytest

from autograder.suites import get_suite

REPO = Path(__file__).resolve().parents[2]
NOTEBOOKS = sorted((REPO / "solutions").glob("*.ipynb"))

NOT_YET_CONVERTED = {
}
"""Notebooks whose tables do not follow the convention yet on this branch (removed at merge)."""

_HEADING = re.compile(r"^#{1,6}\s.*common mistakes", re.IGNORECASE | re.MULTILINE)
_DELIMITER = re.compile(r"^\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")


def _cells_of(line: str) -> list[str]:
    """The cells of one table row; ``\\|`` is a literal bar (a name with a bar is written so)."""
    line = line.strip()
    if line.startswith("|"):
        line = line[1:]
    if line.endswith("|") and not line.endswith("\\|"):
        line = line[:-1]
    return [cell.strip().replace("\\|", "|") for cell in re.split(r"(?<!\\)\|", line)]


def table_rows(markdown: str) -> list[list[str]]:
    """Body rows of every GitHub-flavoured Markdown table in ``markdown`` (header and delimiter left out).

    >>> table_rows("| a | b |\\n| --- | --- |\\n| x | 1 |\\n| y \\\\| z | 2 |\\n\\ntext")
    [['x', '1'], ['y | z', '2']]
    """
    rows, lines = [], markdown.splitlines()
    i = 0
    while i < len(lines) - 1:
        if "|" in lines[i] and _DELIMITER.match(lines[i + 1].strip()):
            i += 2
            while i < len(lines) and lines[i].strip().startswith("|"):
                rows.append(_cells_of(lines[i]))
                i += 1
        else:
            i += 1
    return rows


def common_mistakes_rows(path: Path) -> tuple[int, list[list[str]]]:
    """How many "Common mistakes" cells the notebook has, and the body rows of their tables."""
    nb = nbformat.read(path, as_version=4)
    cells = [c.source for c in nb.cells if c.cell_type == "markdown" and _HEADING.search(c.source)]
    return len(cells), [row for source in cells for row in table_rows(source)]


def problems(path: Path, assignment: str) -> list[str]:
    """What breaks the convention in the notebook at ``path`` (empty when nothing does)."""
    suite = get_suite(assignment)
    names = {m.name for exercise in suite.exercises for m in exercise.misconceptions}
    count, rows = common_mistakes_rows(path)
    if count == 0:
        return [f"{path.name} has no markdown cell whose heading contains 'Common mistakes'"]
    if not rows:
        return [f"{path.name}: its 'Common mistakes' cell has no Markdown table"]
    unknown = [row[0] for row in rows if row[0] not in names]
    if unknown:
        return [f"{path.name}: these first-column entries are not the name of a misconception of suite "
                f"{suite.source}: {unknown}; its misconceptions are: {sorted(names)}"]
    return []


def _params():
    def marks(stem):
        return [pytest.mark.xfail(strict=False, reason=NOT_YET_CONVERTED[stem])] if stem in NOT_YET_CONVERTED else []
    return [pytest.param(path, id=path.stem, marks=marks(path.stem)) for path in NOTEBOOKS]


def test_the_course_has_notebooks():
    assert len(NOTEBOOKS) >= 7


def test_the_parser_reads_a_table_as_the_convention_writes_it():
    text = ("## 7 · Common mistakes\n\nIntro.\n\n| mistake | symptom |\n|:---|---:|\n"
            "| swing and twist in the wrong order (t ⊗ s) | the bone moves |\n"
            "| degrees for radians | $|q|$ tiny |\n\nAfter.\n\n| other | table |\n| --- | --- |\n| third | x |\n")
    assert [row[0] for row in table_rows(text)] == ["swing and twist in the wrong order (t ⊗ s)",
                                                     "degrees for radians", "third"]
    assert table_rows("no | table here\nat all") == []
    # a name with a bar is written with \\| in a table, as Markdown renders it
    escaped = "## Common mistakes\n\n| mistake | symptom |\n| --- | --- |\n| divided by \\|q\\| | too long |\n"
    assert [row[0] for row in table_rows(escaped)] == ["divided by |q|"]


def _write(path, *markdown):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell(m) for m in markdown]
    nbformat.write(nb, path)
    return path


def test_a_converted_table_passes_and_each_kind_of_break_is_reported(tmp_path):
    table = ("## Common mistakes\n\n| mistake | symptom |\n| --- | --- |\n"
             "| reversed product order | right pieces, wrong orientation |\n| {} | identity reads as 180° |\n")
    good = _write(tmp_path / "good.ipynb", "# Quaternions",
                  table.format("transposed matrix (the slide's row-vector form)"))
    assert problems(good, "03_quaternions") == []
    wrong = _write(tmp_path / "wrong.ipynb", table.format("`xyzw` order"))
    assert "['`xyzw` order']" in problems(wrong, "03_quaternions")[0]
    listed = _write(tmp_path / "listed.ipynb", "## Common mistakes\n\n- **degrees** for radians")
    assert "no Markdown table" in problems(listed, "03_quaternions")[0]
    none = _write(tmp_path / "none.ipynb", "## Summary\n\n| a | b |\n| --- | --- |\n| x | y |")
    assert "no markdown cell whose heading" in problems(none, "03_quaternions")[0]


@pytest.mark.parametrize("path", _params())
def test_common_mistakes_table_rows_are_misconceptions_of_the_suite(path):
    found = problems(path, path.stem)
    assert not found, found[0]
