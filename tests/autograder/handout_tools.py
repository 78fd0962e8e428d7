"""Helpers for the handout tests: a kernel that sees one handout only, and a scanner for withheld code.

The handout kernel is this environment's Python started with ``-S`` (no site
processing, so the editable install of the full course is not active) and
``PYTHONPATH=<handout>:<site-packages>``: it imports ``artanim_ref`` and
``autograder`` from the handout and nothing else of the course, as a
student's kernel would.
"""

from __future__ import annotations

import ast
import hashlib
import marshal
import os
import sys
import sysconfig
import types
from pathlib import Path

import nbformat
from jupyter_client import KernelManager
from jupyter_client.kernelspec import KernelSpec
from nbclient import NotebookClient

import artanim_ref
from autograder.seal import _definitions, withheld_plan

PACKAGE = Path(artanim_ref.__file__).parent


def handout_python(handout: Path | None) -> tuple[list[str], dict]:
    """``(argv prefix, environment)`` of a Python that sees the handout (``None``: the full course)."""
    env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "MPLBACKEND": "Agg", "HOME": os.environ.get("HOME", "/tmp"),
           "PYTHONDONTWRITEBYTECODE": ""}  # as a student's Python: bytecode is written, and scanned
    if handout is None:
        return [sys.executable], env
    env["PYTHONPATH"] = os.pathsep.join([str(handout), sysconfig.get_paths()["purelib"]])
    return [sys.executable, "-S"], env


def run_notebook(nb, handout: Path | None, cwd: Path, timeout: float = 900):
    """Execute ``nb`` (in place) in a kernel that sees ``handout``; errors are kept as outputs."""
    argv, env = handout_python(handout)
    km = KernelManager()
    km._kernel_spec = KernelSpec(argv=[*argv, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
                                 display_name="handout", language="python", env=env)
    NotebookClient(nb, km=km, timeout=timeout, allow_errors=True,
                   resources={"metadata": {"path": str(cwd)}}).execute()
    return nb


def outputs_text(cell) -> str:
    parts = []
    for out in cell.get("outputs", []):
        if out.output_type == "stream":
            parts.append(out.text)
        elif out.output_type == "error":
            parts.append(f"{out.ename}: {out.evalue}")
        else:
            parts.append(out.get("data", {}).get("text/plain", ""))
    return "".join(parts)


# -- withheld code, and where it might still be ---------------------------------------------
class _Canonical(ast.NodeTransformer):
    """Rename every local name (the function's, its arguments, its variables) by order of appearance."""

    def __init__(self):
        self.names: dict[str, str] = {}

    def _name(self, name: str) -> str:
        return self.names.setdefault(name, f"v{len(self.names)}")

    def visit_FunctionDef(self, node):
        node.name = self._name(node.name)
        if node.body and isinstance(node.body[0], ast.Expr) and isinstance(node.body[0].value, ast.Constant) \
                and isinstance(node.body[0].value.value, str):
            node.body = node.body[1:] or [ast.Pass()]
        node.decorator_list, node.returns = [], None
        self.generic_visit(node)
        return node

    visit_AsyncFunctionDef = visit_FunctionDef

    def visit_arg(self, node):
        node.arg, node.annotation = self._name(node.arg), None
        return node

    def visit_Name(self, node):
        node.id = self._name(node.id)
        return node


def normalized_ast(node: ast.AST) -> str:
    """The function's AST with its docstring dropped and every local name renamed (``v0``, ``v1``, ...)."""
    copy = ast.parse(ast.unparse(node)).body[0]
    return ast.dump(_Canonical().visit(copy), annotate_fields=False, include_attributes=False)


def code_shape(code: types.CodeType) -> str:
    """A digest of what a code object does, independent of the names it uses and of its lines."""
    consts = tuple(code_shape(c) if isinstance(c, types.CodeType) else repr(c) for c in code.co_consts
                   if not (isinstance(c, str) and len(c) > 40))  # docstrings and long messages may change
    return hashlib.sha256(repr((code.co_code, code.co_argcount, code.co_kwonlyargcount, consts)).encode()).hexdigest()


def _codes(code: types.CodeType):
    yield code
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            yield from _codes(const)


def withheld_code(names) -> dict[str, dict]:
    """For each withheld function (and the private helpers removed with them): its source, normalized AST
    and compiled code shape, from the full reference."""
    plan = withheld_plan(names, PACKAGE)
    defs = _definitions(PACKAGE)
    found = {}
    for name in [*plan["stubs"], *plan["removed"]]:
        path = defs[name][0]
        text = path.read_text(encoding="utf-8")
        node = next(n for n in ast.parse(text).body if getattr(n, "name", None) == name)
        body = node.body[1:] if ast.get_docstring(node) is not None and len(node.body) > 1 else node.body
        first, last = body[0], body[-1]
        lines = text.splitlines()[first.lineno - 1: last.end_lineno]
        module = compile(text, str(path), "exec")
        code = next(c for c in _codes(module) if c.co_name == name and c.co_firstlineno in
                    (node.lineno, *(d.lineno for d in node.decorator_list)))
        found[name] = {"body": "\n".join(lines).strip(), "ast": normalized_ast(node), "code": code_shape(code)}
    return found


def _python_nodes(text: str):
    try:
        tree = ast.parse(text)
    except (SyntaxError, ValueError):
        return
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield node


def _pyc_codes(raw: bytes):
    try:
        code = marshal.loads(raw[16:])
    except (ValueError, EOFError, TypeError):
        return
    if isinstance(code, types.CodeType):
        yield from _codes(code)


def scan_for_leaks(folders, withheld: dict[str, dict], forbidden_texts=()) -> list[str]:
    """Every place under ``folders`` that holds a withheld function (source, normalized AST or compiled
    code) or one of ``forbidden_texts``; one line each."""
    asts = {v["ast"]: k for k, v in withheld.items()}
    shapes = {v["code"]: k for k, v in withheld.items()}
    leaks = []
    for folder in folders:
        for path in sorted(Path(folder).rglob("*")):
            if not path.is_file():
                continue
            raw = path.read_bytes()
            text = raw.decode("utf-8", "replace")
            where = path.relative_to(folder)
            for name, info in withheld.items():
                if info["body"] and info["body"] in text:
                    leaks.append(f"{where}: the source of {name}")
            for forbidden in forbidden_texts:
                if forbidden in text:
                    leaks.append(f"{where}: {forbidden[:60]!r}")
            sources = []
            if path.suffix == ".py":
                sources = [text]
            elif path.suffix == ".ipynb":
                try:
                    nb = nbformat.reads(text, as_version=4)
                except Exception:
                    nb = None
                sources = [c.source for c in nb.cells if c.cell_type == "code"] if nb else []
            for source in sources:
                lines = [line for line in source.splitlines() if not line.lstrip().startswith("%")]
                for node in _python_nodes("\n".join(lines)):
                    name = asts.get(normalized_ast(node))
                    if name:
                        leaks.append(f"{where}: a function with the AST of {name} ({node.name})")
            codes = list(_pyc_codes(raw)) if path.suffix == ".pyc" else []
            if path.suffix == ".py":
                try:
                    codes = list(_codes(compile(text, str(path), "exec")))
                except (SyntaxError, ValueError):
                    codes = []
            for code in codes:
                name = shapes.get(code_shape(code))
                if name:
                    leaks.append(f"{where}: compiled code of {name} ({code.co_name})")
    return sorted(set(leaks))
