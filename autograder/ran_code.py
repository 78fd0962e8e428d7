"""The code that ran: the definition in the notebook of the function object the kernel called.

A notebook may define a function several times, and a definition that never
runs (``if False:``, a cell that raises before it, a decoy
``def quat_mul(): pass`` after the real one) says nothing about what was
graded. The kernel therefore reports, with every call, where the code of the
function it called was defined: the file name the kernel gave the cell (a
hash of the cell's code, as ``ipykernel`` names it), the first line, and a
digest of the bytecode. :func:`ran_definitions` finds that definition in the
cells the grader sent and checks that it compiles to the same bytecode; when
it does not (the code was built at run time, or its location was forged),
every definition of that name in the notebook is used instead, so nothing can
hide behind a decoy.

:func:`compared_code` gives each definition's code as the copy detector
compares it (docstring dropped, re-printed by ``ast.unparse``).
"""

from __future__ import annotations

import ast
import hashlib
from dataclasses import dataclass, field

MAX_CODE_CHARS = 20_000
"""Longest function compared for copies; a longer one is left out (and said so)."""


@dataclass
class RanCode:
    """What ran for one exercise: the definitions found, and whether they are the ones that ran."""

    nodes: list[ast.FunctionDef | ast.AsyncFunctionDef] = field(default_factory=list)
    located: bool = False
    """True when every call's code was found in a cell and its bytecode matched."""


def _cell_file_names(cells: list[tuple[int, str]]) -> dict[str, int]:
    """The base name ipykernel gives each cell's code file -> the cell's index (``{}`` without ipykernel)."""
    try:
        from ipykernel.compiler import get_tmp_hash_seed, murmur2_x86
    except ImportError:
        return {}
    return {f"{murmur2_x86(source, get_tmp_hash_seed())}.py": index for index, source in cells}


def _first_line(node: ast.AST) -> int:
    decorators = getattr(node, "decorator_list", [])
    return min([node.lineno, *(d.lineno for d in decorators)])


def _bytecode_digest(node: ast.FunctionDef | ast.AsyncFunctionDef) -> str | None:
    """The digest the kernel reports for the function ``node`` defines, compiled on its own."""
    try:
        module = compile(ast.Module(body=[node], type_ignores=[]), "<cell>", "exec")
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return None
    for const in module.co_consts:
        if hasattr(const, "co_code") and const.co_name == node.name:
            return hashlib.sha256(const.co_code).hexdigest()[:16]
    return None


def _definitions_in(tree: ast.Module, name: str) -> list:
    return [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.name == name]


def ran_definitions(name: str, cells: list[tuple[int, str]], trees: dict[int, ast.Module],
                    locations: list[dict]) -> RanCode:
    """The definitions of ``name`` that ran, from the kernel's ``code`` records of its calls.

    Parameters
    ----------
    name : str
        The exercise function.
    cells : list of (int, str)
        The code cells as sent to the kernel.
    trees : dict
        Cell index -> parsed AST (:attr:`autograder.analysis.Analysis.trees`).
    locations : list of dict
        The distinct ``{"file", "line", "bytecode"}`` records of the calls.
    """
    files = _cell_file_names(cells) if locations else {}
    found, located = [], bool(locations)
    for where in locations:
        index = files.get(str(where.get("file")))
        tree = trees.get(index) if index is not None else None
        match = None
        if tree is not None:
            match = next((n for n in _definitions_in(tree, name) if _first_line(n) == where.get("line")), None)
        if match is None or _bytecode_digest(match) != where.get("bytecode"):
            located = False
            continue
        if match not in found:
            found.append(match)
    if located:
        return RanCode(found, True)
    every = [n for index in sorted(trees) for n in _definitions_in(trees[index], name)]
    return RanCode(list(dict.fromkeys([*found, *every])), False)


def compared_code(node: ast.FunctionDef | ast.AsyncFunctionDef) -> str | None:
    """The function's code without its docstring, printed by ``ast.unparse``; ``None`` when it cannot be.

    ``None`` for a function nested too deeply to print (``ast.unparse``
    recurses) or longer than :data:`MAX_CODE_CHARS`.

    Examples
    --------
    >>> node = ast.parse('def f(x):\\n    "doc"\\n    return (x +\\n  1)  # one').body[0]
    >>> print(compared_code(node))
    def f(x):
        return x + 1
    """
    try:
        node = ast.parse(ast.unparse(node)).body[0]  # a copy
        body = node.body
        if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant) \
                and isinstance(body[0].value.value, str):
            node.body = body[1:] or [ast.Pass()]
        code = ast.unparse(node)
    except (RecursionError, MemoryError, ValueError, SyntaxError):
        return None
    return code if len(code) <= MAX_CODE_CHARS else None
