"""Build the student notebooks (``notebooks/``) from the sources (``solutions/``).

In every code cell, each region between a ``### BEGIN SOLUTION`` line and a
``### END SOLUTION`` line (markers included) becomes one line::

    raise NotImplementedError("<fn>: write your solution here")

at the marker's indentation, where ``<fn>`` is the function the region sits
in. Outputs and execution counts are cleared; metadata is kept. The bytes
written depend only on the source, so ``release --check`` can tell whether
``notebooks/`` is up to date.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import nbformat

BEGIN = "### BEGIN SOLUTION"
END = "### END SOLUTION"
_DEF = re.compile(r"^(\s*)(?:async\s+)?def\s+([A-Za-z_]\w*)\s*\(")


def stub_source(source: str) -> str:
    """Replace every solution region of one cell's source by a ``raise`` stub."""
    lines = source.split("\n")
    out: list[str] = []
    inside = False
    for number, line in enumerate(lines, start=1):
        stripped = line.strip()
        if stripped == BEGIN:
            if inside:
                raise ValueError(f"line {number}: {BEGIN} inside another solution region")
            inside = True
            indent = line[: len(line) - len(line.lstrip())]
            name = _enclosing_function(out, len(indent)) or "this exercise"
            out.append(f'{indent}raise NotImplementedError("{name}: write your solution here")')
        elif stripped == END:
            if not inside:
                raise ValueError(f"line {number}: {END} without {BEGIN}")
            inside = False
        elif not inside:
            out.append(line)
    if inside:
        raise ValueError(f"{BEGIN} is never closed by {END}")
    return "\n".join(out)


def _enclosing_function(lines_before: list[str], indent: int) -> str | None:
    for line in reversed(lines_before):
        match = _DEF.match(line)
        if match and len(match.group(1)) < indent:
            return match.group(2)
    return None


def release_notebook(nb: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """The student version of one solution notebook (a new object)."""
    import nbformat  # here, not at the top: its schema validator takes seconds to import, and the grader
    # imports this module (through autograder.handout) without writing a notebook

    nb = nbformat.from_dict(nb)
    for index, cell in enumerate(nb.cells):
        if "id" not in cell and nb.nbformat_minor >= 5:
            digest = hashlib.sha1(f"{index}:{cell.source}".encode()).hexdigest()
            cell["id"] = digest[:8]
        if cell.cell_type != "code":
            continue
        try:
            cell.source = stub_source(cell.source)
        except ValueError as exc:
            raise ValueError(f"cell {index}: {exc}") from exc
        cell.outputs = []
        cell.execution_count = None
    return nb


def notebook_bytes(nb: nbformat.NotebookNode) -> bytes:
    """Deterministic serialization: nbformat's JSON layout and a final newline."""
    import nbformat

    text = nbformat.writes(nb, version=4)
    if not text.endswith("\n"):
        text += "\n"
    return text.encode("utf-8")


def render(solution: Path) -> bytes:
    """Bytes of the student notebook for one solution file."""
    import nbformat

    nb = nbformat.read(solution, as_version=4)
    return notebook_bytes(release_notebook(nb))


@dataclass
class ReleaseReport:
    written: list[Path]
    stale: list[str]


def release(solutions: Path, notebooks: Path, check: bool = False) -> ReleaseReport:
    """Write (or, with ``check``, only compare) ``notebooks/*.ipynb``.

    Returns the files written and, in check mode, a description of every
    file that is missing, different, or has no source.
    """
    written: list[Path] = []
    stale: list[str] = []
    sources = sorted(solutions.glob("*.ipynb"))
    for source in sources:
        target = notebooks / source.name
        data = render(source)
        current = target.read_bytes() if target.exists() else None
        if current == data:
            continue
        if check:
            stale.append(f"{target}: {'missing' if current is None else 'out of date'}")
            continue
        notebooks.mkdir(parents=True, exist_ok=True)
        tmp = target.with_suffix(".ipynb.tmp")
        tmp.write_bytes(data)
        tmp.replace(target)
        written.append(target)
    if check:
        names = {s.name for s in sources}
        for extra in sorted(notebooks.glob("*.ipynb")):
            if extra.name not in names:
                stale.append(f"{extra}: no source {solutions / extra.name}")
    return ReleaseReport(written, stale)
