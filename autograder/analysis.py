"""Static reading of a submission: which exercise functions it defines, and how.

Works on the code of every cell (IPython magics translated first), so an
exercise is found wherever the student put it; as in Python, the last
definition wins. Also detects a function that calls the ``artanim_ref``
implementation of its own exercise.

Reading a cell can fail on code that Python itself cannot compile (an
expression of thousands of terms exhausts the parser's recursion): that cell
is then left out of the analysis (:attr:`Analysis.skipped`), never the
submission. The kernel still runs it, and the grade comes from what runs.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass, field


@dataclass
class Definition:
    """The last definition of one function: its cell and its AST."""

    name: str
    cell: int
    node: ast.FunctionDef | ast.AsyncFunctionDef

    @property
    def reads(self) -> set[str]:
        """Global names the function reads (nested functions, lambdas and comprehensions included).

        A name the function binds itself (a parameter, an assignment, an inner
        ``def``, an import) is local, not a global it reads.
        """
        loads, local = set(), set()
        for node in ast.walk(self.node):
            if node is not self.node and isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                local.add(node.name)
            if isinstance(node, ast.arg):
                local.add(node.arg)
            elif isinstance(node, ast.Name):
                (loads if isinstance(node.ctx, ast.Load) else local).add(node.id)
            elif isinstance(node, (ast.Import, ast.ImportFrom)):
                local.update((a.asname or a.name).split(".")[0] for a in node.names)
        return loads - local


@dataclass
class Analysis:
    definitions: dict[str, Definition] = field(default_factory=dict)
    syntax_errors: dict[int, str] = field(default_factory=dict)
    """Cells that do not parse: cell index -> ``"line N: message"``."""
    syntax_error_lines: dict[int, int] = field(default_factory=dict)
    """The line of each syntax error (1 for the first line of the cell)."""
    reference_aliases: dict[str, str] = field(default_factory=dict)
    """Local names bound to an ``artanim_ref`` function: alias -> function name."""
    trees: dict[int, ast.Module] = field(default_factory=dict)
    """Each parsed cell's AST (of the code the kernel runs, magics translated)."""
    skipped: dict[int, str] = field(default_factory=dict)
    """Cells the analysis could not read although they may run: cell index -> why."""


NEEDS_MAGIC = "%%needs"
"""The first line of a demo cell that needs the student's own functions (:mod:`autograder.student.needs`);
its body is ordinary code, read like any other cell."""


def _python_source(source: str) -> str:
    if source.lstrip().startswith(NEEDS_MAGIC):
        source = source.lstrip().split("\n", 1)[1] if "\n" in source.lstrip() else ""
    try:
        from IPython.core.inputtransformer2 import TransformerManager
    except ImportError:
        return source
    try:
        return TransformerManager().transform_cell(source)
    except Exception:
        return source


def analyze(cells: list[tuple[int, str]]) -> Analysis:
    """Read ``(cell index, source)`` pairs in notebook order."""
    result = Analysis()
    for index, source in cells:
        try:
            tree = ast.parse(_python_source(source))
        except SyntaxError as exc:
            result.syntax_errors[index] = f"line {exc.lineno}: {exc.msg}"
            result.syntax_error_lines[index] = exc.lineno or 1
            continue
        except (RecursionError, MemoryError, ValueError) as exc:
            result.skipped[index] = _why_unreadable(exc)
            continue
        result.trees[index] = tree
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                result.definitions[node.name] = Definition(node.name, index, node)
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("artanim_ref"):
                for alias in node.names:
                    result.reference_aliases[alias.asname or alias.name] = alias.name
            elif isinstance(node, ast.Assign) and isinstance(node.value, ast.Attribute):
                for target in node.targets:
                    if isinstance(target, ast.Name):
                        result.reference_aliases.setdefault(target.id, node.value.attr)
    return result


def _why_unreadable(exc: BaseException) -> str:
    if isinstance(exc, RecursionError):
        return "nested too deeply for Python's parser (RecursionError)"
    if isinstance(exc, MemoryError):
        return "too large for Python's parser (MemoryError)"
    return f"not readable as Python ({type(exc).__name__}: {str(exc)[:100]})"


def calls_own_reference(definition: Definition, aliases: dict[str, str]) -> bool:
    """True when the function's body refers to the reference function of the same name.

    Catches ``ref.quat_mul(...)``, ``artanim_ref.quaternion.quat_mul``,
    ``from artanim_ref import quat_mul as qm`` then ``qm(...)``, and
    ``getattr(ref, "quat_mul")``. A recursive call ``quat_mul(...)`` is fine.
    """
    name = definition.name
    for node in ast.walk(definition.node):
        if isinstance(node, ast.Attribute) and node.attr == name:
            return True
        if (isinstance(node, ast.Name) and node.id != name
                and aliases.get(node.id) == name):
            return True
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("artanim_ref"):
            if any(alias.name == name for alias in node.names):
                return True
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id == "getattr"
                and any(isinstance(a, ast.Constant) and a.value == name for a in node.args)):
            return True
    return False


def defined_names(analysis: Analysis) -> set[str]:
    return set(analysis.definitions)


def exercise_functions_used(analysis: Analysis, name: str, exercises: set[str]) -> list[str]:
    """The student's own exercise functions that the definition ``name`` uses, sorted.

    Followed through the student's helper functions (definitions that are not
    exercises); names bound to ``artanim_ref`` functions are not the
    student's and are left out, and so is ``name`` itself (recursion).

    Examples
    --------
    >>> a = analyze([(0, "def quat_conj(q):\\n    return q"),
    ...              (1, "def _c(q):\\n    return quat_conj(q)\\ndef quat_inv(q):\\n    return _c(q)")])
    >>> exercise_functions_used(a, "quat_inv", {"quat_conj", "quat_inv"})
    ['quat_conj']
    """
    start = analysis.definitions.get(name)
    if start is None:
        return []
    used, seen, todo = set(), {name}, [start]
    while todo:
        for read in todo.pop().reads:
            if read in seen or read in analysis.reference_aliases or read not in analysis.definitions:
                continue
            seen.add(read)
            if read in exercises:
                used.add(read)
            else:
                todo.append(analysis.definitions[read])
    return sorted(used)
