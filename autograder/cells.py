"""Naming a notebook cell as its reader finds it: the section heading above it and its first line.

JupyterLab numbers no cells, and an index counted from 0 over Markdown and
code cells alike is not something a student can look up. Messages therefore
name a cell by the nearest Markdown heading above it and the first line of
its code: the cell under "Exercise 2 · `quat_conj(q)`" starting `def quat_conj(q)`.

:func:`visible_reference_calls` and :func:`demo_note` name, for a demo cell
that could not run because the reference is sealed, the ``artanim_ref``
function its visible code calls, not a function reached inside the package.
"""

from __future__ import annotations

import ast
import functools
import re
from pathlib import Path

MAX_HEADING_CHARS = 60
MAX_LINE_CHARS = 50


def _shortened(text: str, limit: int) -> str:
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _heading(markdown: str) -> str | None:
    """The last heading of a Markdown cell, without its ``#`` marks; ``None`` when it has none."""
    found = None
    for line in markdown.splitlines():
        match = re.match(r"^\s{0,3}#{1,6}\s+(.*?)\s*#*\s*$", line)
        if match and match.group(1):
            found = match.group(1)
    return found


def _source(cell) -> str:
    source = cell.get("source", "")
    return "".join(source) if isinstance(source, list) else str(source)


def cell_labels(nb) -> dict[int, str]:
    """Cell index -> how a reader finds that code cell, for every code cell of ``nb``.

    Examples
    --------
    >>> from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook
    >>> nb = new_notebook(cells=[new_markdown_cell("# Products\\n## Exercise 1"), new_code_cell(""),
    ...                          new_code_cell("\\n# compute\\nx = 1 / 0"), new_code_cell("y = 2")])
    >>> labels = cell_labels(nb)
    >>> labels[2]                                   # its first line of code, not a comment
    'the cell under "Exercise 1" starting `x = 1 / 0`'
    >>> labels[1], labels[3]
    ('the empty cell under "Exercise 1"', 'the cell under "Exercise 1" starting `y = 2`')
    """
    labels = {}
    heading = None
    for index, cell in enumerate(nb.get("cells", [])):
        kind = cell.get("cell_type")
        if kind == "markdown":
            heading = _heading(_source(cell)) or heading
            continue
        if kind != "code":
            continue
        lines = [line for line in _source(cell).splitlines() if line.strip()]
        first = next((line for line in lines if not line.lstrip().startswith("#")), lines[0] if lines else "")
        where = f' under "{_shortened(heading, MAX_HEADING_CHARS)}"' if heading else " at the top of the notebook"
        labels[index] = (f"the cell{where} starting `{_shortened(first, MAX_LINE_CHARS)}`" if first
                         else f"the empty cell{where}")
    return labels


def cell_labels_from(code: list[tuple[int, str]], headings: dict[int, str]) -> dict[int, str]:
    """:func:`cell_labels` from a notebook's outline: its code cells and its Markdown cells' heading lines
    (what :func:`autograder.intake.read_outline` returns)."""
    cells = {index: {"cell_type": "markdown", "source": text} for index, text in headings.items()}
    cells.update({index: {"cell_type": "code", "source": source} for index, source in code})
    last = max(cells, default=-1)
    return cell_labels({"cells": [cells.get(i, {"cell_type": "raw", "source": ""}) for i in range(last + 1)]})


def label_of(labels: dict[int, str], index: int) -> str:
    """The label of cell ``index``, or its position when the notebook gave none."""
    return labels.get(index, f"cell {index + 1} of the notebook")


# -- the reference functions a demo cell calls ------------------------------------------------------
def visible_reference_calls(source: str) -> list[str]:
    """Names of ``artanim_ref`` functions the code of a cell calls as written, in order of appearance.

    ``ref.slerp(...)``, ``artanim_ref.viz.plot_frames(...)`` and names imported
    with ``from artanim_ref... import`` count; what those functions call inside
    the package does not.

    Examples
    --------
    >>> visible_reference_calls("import artanim_ref as ref\\nfrom artanim_ref.viz import show\\n"
    ...                         "show(ref.slerp(a, b, 0.5), ref.viz.frames(c))")
    ['show', 'slerp', 'frames']
    """
    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return []
    modules = {"ref", "artanim_ref"}
    imported: dict[str, str] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "artanim_ref":
                    modules.add(alias.asname or "artanim_ref")
        elif isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "artanim_ref":
            for alias in node.names:
                imported[alias.asname or alias.name] = alias.name
    calls = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        if isinstance(func, ast.Name) and func.id in imported:
            calls.append((func.lineno, func.col_offset, imported[func.id]))
        elif isinstance(func, ast.Attribute):
            base = func.value
            while isinstance(base, ast.Attribute):
                base = base.value
            if isinstance(base, ast.Name) and base.id in modules:
                calls.append((func.lineno, func.col_offset, func.attr))
    return list(dict.fromkeys(name for _, _, name in sorted(calls)))


@functools.lru_cache(maxsize=1)
def _reference_uses() -> dict[str, set[str]]:
    """Every function or class of ``artanim_ref`` (its subpackages too): name -> names its body uses."""
    import artanim_ref

    uses: dict[str, set[str]] = {}
    for path in sorted(Path(artanim_ref.__file__).parent.rglob("*.py")):
        try:
            tree = ast.parse(path.read_text(encoding="utf-8"))
        except (OSError, SyntaxError, ValueError):
            continue
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                used = {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}
                used |= {n.attr for n in ast.walk(node) if isinstance(n, ast.Attribute)}
                uses.setdefault(node.name, set()).update(used - {node.name})
    return uses


def reaches(name: str, target: str) -> bool:
    """Whether the reference function ``name`` uses ``target``, directly or through others."""
    uses = _reference_uses()
    seen, todo = set(), [name]
    while todo:
        for used in uses.get(todo.pop(), ()):
            if used == target:
                return True
            if used in uses and used not in seen:
                seen.add(used)
                todo.append(used)
    return False


def demo_note(label: str, source: str, sealed: str) -> str:
    """Why one demo cell could not run: the reference function its code calls, and the sealed one behind it.

    ``sealed`` is the sealed function the cell reached ("" when the cell only
    used a name that such a cell defines).
    """
    if not sealed:
        return f"{label} (it uses a name that such a cell defines)"
    calls = visible_reference_calls(source)
    if sealed in calls:
        return f"{label} (it calls artanim_ref.{sealed})"
    callers = [name for name in calls if reaches(name, sealed)]
    if callers:
        return f"{label} (it calls artanim_ref.{callers[0]}, which uses the sealed artanim_ref.{sealed})"
    return f"{label} (it reaches the sealed artanim_ref.{sealed})"
