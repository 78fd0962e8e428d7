"""Static reading of a submission: which exercise functions it defines, and how.

Works on the code of every cell (IPython magics translated first), so an
exercise is found wherever the student put it; as in Python, the last
definition wins. Also detects a function that calls the ``artanim_ref``
implementation of its own exercise.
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


@dataclass
class Analysis:
    definitions: dict[str, Definition] = field(default_factory=dict)
    syntax_errors: dict[int, str] = field(default_factory=dict)
    reference_aliases: dict[str, str] = field(default_factory=dict)
    """Local names bound to an ``artanim_ref`` function: alias -> function name."""


def _python_source(source: str) -> str:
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
            continue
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
