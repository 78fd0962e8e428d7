"""The sealed reference: which ``artanim_ref`` functions a graded kernel must not reach.

While assignment X is graded, the student's kernel sees a copy of
``artanim_ref`` in which X's exercise functions are stubs that raise
:class:`SealedReferenceError`; their code, and that of the private helpers
only they use, is in no file of the copy. A function the notebook text allows
(declared per exercise as ``Exercise.allowed_reference``) keeps working. When
that function is itself an exercise of X, its exercise is graded in a second
kernel under the *strict* seal, where every exercise of X is sealed
(:func:`allowed_exercises`).
"""

from __future__ import annotations

import ast
import functools
import hashlib
import os
import re
import shutil
import tempfile
import types
from pathlib import Path

from autograder.exercise import Exercise


def sealed_names(suite, strict: bool = False) -> list[str]:
    """Names sealed while ``suite`` is graded: its exercises, less those any exercise allows.

    A function one exercise allows must work in the kernel where that exercise
    is graded, so it is not sealed there. Its own exercise is graded in a
    second kernel, with the ``strict`` seal, where every exercise of the suite
    is sealed (:func:`allowed_exercises`).

    Examples
    --------
    >>> from autograder.suites import get_suite
    >>> suite = get_suite("07_closed_chains_ik")
    >>> "dls_ik" in sealed_names(suite), "planar_jacobian" in sealed_names(suite)
    (True, False)
    >>> "planar_jacobian" in sealed_names(suite, strict=True)
    True
    """
    if strict:
        return [ex.name for ex in suite.exercises]
    allowed = {name for ex in suite.exercises for name in ex.allowed_reference}
    return [ex.name for ex in suite.exercises if ex.name not in allowed]


def allowed_exercises(suite) -> list[str]:
    """The exercises another exercise of ``suite`` allows: they are graded under the strict seal.

    Examples
    --------
    >>> from autograder.suites import get_suite
    >>> allowed_exercises(get_suite("07_closed_chains_ik"))
    ['two_link_ik', 'planar_jacobian']
    >>> allowed_exercises(get_suite("03_quaternions"))
    []
    """
    return sorted(set(sealed_names(suite, strict=True)) - set(sealed_names(suite)),
                  key=[ex.name for ex in suite.exercises].index)


def forbidden_names(exercise: Exercise, suite) -> list[str]:
    """Reference functions ``exercise`` must not use: its own, the sealed ones, and the public
    functions that use a sealed one internally (they fail in the sealed kernel too), less what it allows.

    Examples
    --------
    >>> from autograder.suites import get_suite
    >>> suite = get_suite("03_quaternions")
    >>> sorted(forbidden_names(suite.exercise("quat_conj"), suite))[:2]
    ['axis_angle_to_quat', 'matrix_to_quat']
    >>> "matrix_to_euler" in forbidden_names(suite.exercise("matrix_to_quat"), suite)   # it uses matrix_to_quat
    True
    """
    sealed = sealed_names(suite)
    names = dict.fromkeys([exercise.name, *sealed, *_users_of(tuple(sealed))])
    return [n for n in names if n == exercise.name or n not in exercise.allowed_reference]


@functools.lru_cache(maxsize=32)
def _users_of(sealed: tuple[str, ...]) -> list[str]:
    """The public reference functions, not in ``sealed``, whose code reaches one of ``sealed``."""
    import artanim_ref

    defs = _definitions(_package_dir())
    return sorted(n for n in defs if not n.startswith("_") and n not in sealed
                  and isinstance(getattr(artanim_ref, n, None), types.FunctionType) and _reach(n, defs) & set(sealed))


# -- the sealed copy ------------------------------------------------------------
_SEALED_MODULE = '''"""The functions this copy of artanim_ref withholds ({title}), and the error they raise.

Each withheld function is a placeholder made by :func:`withheld`: none of the
reference's code, docstring or signature is in this copy.{delegation}
"""


class SealedReferenceError(RuntimeError):
    """This reference function is withheld in this copy of artanim_ref."""


SEALED = frozenset({names!r})
"""The functions withheld in this copy."""

DELEGATE = {delegate!r}
"""Whether a withheld function runs the student's own once ``check()`` passes it (a class handout)."""

ASSIGNMENT = {assignment!r}
"""The assignment this copy was written for (the handout's, or the one being graded)."""

_REASONS = {reasons!r}
_provided = {{}}


def provide(name, fn):
    """Let ``artanim_ref.<name>`` run ``fn``, the student's function that passes its check (handouts only)."""
    if DELEGATE and name in SEALED and callable(fn):
        _provided[name] = fn


def provided(name):
    """The student's function that ``artanim_ref.<name>`` runs, or ``None``."""
    return _provided.get(name)


def reason(name):
    """Why ``artanim_ref.<name>`` is withheld."""
    return _REASONS[name]


def withheld(name, module):
    """The placeholder of the withheld function ``name`` of ``module``."""

    def placeholder(*args, **kwargs):
        own = _provided.get(name)
        if own is None:
            raise SealedReferenceError(_REASONS[name])
        return own(*args, **kwargs)

    placeholder.__name__ = placeholder.__qualname__ = name
    placeholder.__module__ = module
    placeholder.__doc__ = _REASONS[name]
    placeholder.__artanim_withheld__ = True
    return placeholder
'''

SEALED_ERROR_NAME = "SealedReferenceError"
"""How the error appears in a kernel's error text (``SealedReferenceError: artanim_ref.X is sealed ...``)."""

_PLACEHOLDER_FACTORY = "_artanim_withheld"


def _package_dir() -> Path:
    import artanim_ref
    return Path(artanim_ref.__file__).parent


def _definitions(package: Path) -> dict[str, tuple[Path, set[str]]]:
    """Every top-level function or class of the package: name -> (file, names its body uses)."""
    found = {}
    for path in sorted(package.glob("*.py")):
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                used = {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}
                used |= {n.attr for n in ast.walk(node) if isinstance(n, ast.Attribute)}
                found[node.name] = (path, used - {node.name})
    return found


def _reach(name: str, defs: dict) -> set[str]:
    seen: set[str] = set()
    todo = [name]
    while todo:
        for used in defs.get(todo.pop(), (None, set()))[1]:
            if used in defs and used not in seen:
                seen.add(used)
                todo.append(used)
    return seen


def withheld_plan(names, package: Path | None = None) -> dict[str, list[str]]:
    """What a copy of ``artanim_ref`` that withholds ``names`` changes: ``{"stubs": [...], "removed": [...]}``.

    ``stubs`` are the withheld public functions (each becomes a placeholder
    that holds none of its code); ``removed`` the private helpers (``_name``)
    that only withheld functions use, whose code then appears nowhere in the
    copy.
    """
    package = package or _package_dir()
    defs = _definitions(package)
    stubs = [n for n in dict.fromkeys(names) if n in defs and not n.startswith("_")]
    keep = {n for n in defs if n not in stubs}
    users: dict[str, set[str]] = {n: set() for n in defs}
    for name, (_, used) in defs.items():
        for u in used & set(defs):
            users[u].add(name)
    removed: set[str] = set()
    changed = True
    while changed:  # a private helper goes when every user of it is withheld or removed
        changed = False
        for name in sorted(keep - removed):
            if name.startswith("_") and users[name] and users[name] <= set(stubs) | removed:
                removed.add(name)
                changed = True
    return {"stubs": stubs, "removed": sorted(removed)}


def seal_plan(suite, package: Path | None = None, strict: bool = False) -> dict[str, list[str]]:
    """What the sealed copy for ``suite`` changes: ``{"stubs": [...], "removed": [...]}`` (see :func:`withheld_plan`).

    With ``strict``, every exercise of the suite is sealed and nothing is allowed.

    Raises
    ------
    ValueError
        When a function some exercise allows uses a sealed one internally: it
        could not work in the sealed copy (allow the sealed one too, or write
        the allowed one without it).
    """
    package = package or _package_dir()
    defs = _definitions(package)
    plan = withheld_plan(sealed_names(suite, strict), package)
    allowed = set() if strict else {n for ex in suite.exercises for n in ex.allowed_reference}
    for name in sorted(allowed):
        blocked = sorted(_reach(name, defs) & set(plan["stubs"]))
        if blocked:
            raise ValueError(f"{suite.assignment}: artanim_ref.{name} is allowed but uses the sealed "
                             f"{', '.join(blocked)}; allow those too, or write {name} without them")
    return plan


class _Withholder(ast.NodeTransformer):
    """Replaces each withheld function of a module by its placeholder and drops the removed helpers."""

    def __init__(self, stubs: set[str], removed: set[str], module: str):
        self.stubs, self.removed, self.module = stubs, removed, module

    def visit_Module(self, node):
        body, changed = [], False
        for child in node.body:
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                if child.name in self.removed:
                    changed = True
                    continue
                if child.name in self.stubs and not isinstance(child, ast.ClassDef):
                    changed = True
                    child = ast.parse(f"{child.name} = {_PLACEHOLDER_FACTORY}({child.name!r}, "
                                      f"{self.module!r})").body[0]
            body.append(child)
        if changed:
            first = 0
            while first < len(body) and (
                    (isinstance(body[first], ast.Expr) and isinstance(body[first].value, ast.Constant)
                     and isinstance(body[first].value.value, str) and first == 0)
                    or (isinstance(body[first], ast.ImportFrom) and body[first].module == "__future__")):
                first += 1
            body.insert(first, ast.parse(
                f"from artanim_ref._sealed import withheld as {_PLACEHOLDER_FACTORY}").body[0])
        node.body = body
        return node


def write_reference_copy(dest: Path, reasons: dict[str, str], *, delegate: bool = False,
                         title: str = "", assignment: str = "") -> Path:
    """Write a copy of ``artanim_ref`` into ``dest`` in which every function of ``reasons`` is withheld.

    Each withheld function becomes a placeholder that raises
    ``SealedReferenceError(reasons[name])`` (with ``delegate``, it runs the
    student's own function once ``check()`` has passed it: a class handout);
    its implementation, docstring and signature, and the private helpers only
    withheld functions use, are in no file of the copy, and no ``.pyc`` is
    written. Returns ``dest/artanim_ref``.
    """
    package = _package_dir()
    plan = withheld_plan(reasons, package)
    stubs, removed = set(plan["stubs"]), set(plan["removed"])
    target = Path(dest) / "artanim_ref"
    if target.exists():
        shutil.rmtree(target)
    shutil.copytree(package, target, ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "_sealed.py"))
    for path in sorted(target.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))}
        if names & (stubs | removed):
            module = "artanim_ref" if path.stem == "__init__" else f"artanim_ref.{path.stem}"
            tree = _Withholder(stubs, removed, module).visit(tree)
            path.write_text(ast.unparse(ast.fix_missing_locations(tree)) + "\n", encoding="utf-8")
    delegation = (" Once ``check(fn)`` passes the student's function of the same name, the placeholder runs it "
                  "(:func:`provide`)." if delegate else "")
    (target / "_sealed.py").write_text(_SEALED_MODULE.format(
        title=title or "withheld", delegation=delegation, names=sorted(stubs), delegate=bool(delegate),
        assignment=assignment,
        reasons={n: reasons[n] for n in sorted(stubs)}), encoding="utf-8")
    for path in [target, *target.rglob("*")]:
        os.chmod(path, 0o755 if path.is_dir() else 0o644)
    return target


def write_sealed_reference(assignment: str, dest: Path, strict: bool = False) -> Path:
    """Write a copy of ``artanim_ref`` for grading ``assignment``; returns ``dest/artanim_ref``.

    In the copy, the assignment's exercise functions (less those the suite
    allows, unless ``strict``) raise ``SealedReferenceError("artanim_ref.<name> is sealed while
    <assignment> is graded")``; nothing of their implementation, nor the private helpers
    only they use, is in any file (see :func:`write_reference_copy`); the
    rest of the package (and ``artanim_ref.viz``) is unchanged.

    Examples
    --------
    >>> import subprocess, sys, tempfile
    >>> folder = tempfile.mkdtemp()
    >>> _ = write_sealed_reference("03_quaternions", Path(folder))
    >>> code = "import artanim_ref as r; r.quat_mul([1., 0, 0, 0], [1., 0, 0, 0])"
    >>> out = subprocess.run([sys.executable, "-c", code], env={"PYTHONPATH": folder},
    ...                      cwd=folder, capture_output=True, text=True)
    >>> out.stderr.strip().splitlines()[-1]
    'artanim_ref._sealed.SealedReferenceError: artanim_ref.quat_mul is sealed while 03_quaternions is graded'
    """
    from autograder.suites import get_suite

    plan = seal_plan(get_suite(assignment), strict=strict)
    reasons = {n: f"artanim_ref.{n} is sealed while {assignment} is graded" for n in plan["stubs"]}
    return write_reference_copy(dest, reasons, title=f"sealed while {assignment} is graded", assignment=assignment)


def write_kernel_reference(assignment: str, dest: Path, strict: bool = True) -> Path:
    """Write the ``artanim_ref`` of a grading kernel of ``assignment`` into ``dest``; returns ``dest/artanim_ref``.

    Deny by default (:func:`autograder.kernel_reference.plan`): the assignment's
    exercises are sealed, and every function the assignment's notebook does
    not use (nor the exercise allows, in the ``strict=False`` kernel that
    grades the exercises allowed to use reference functions) is a placeholder
    that says it "is not available while <assignment> is graded".
    """
    from autograder.kernel_reference import plan

    withheld = plan(assignment, allowing=not strict)
    reasons = {**withheld["unavailable"], **withheld["sealed"]}
    return write_reference_copy(dest, reasons, title=f"the {'strict ' if strict else ''}grading kernel of "
                                                     f"{assignment}: sealed and not available functions",
                                assignment=assignment)


def sealed_overlays(assignment: str, cache: Path | None = None, strict: bool = False) -> list[tuple[Path, Path]]:
    """Read-only mounts that seal the reference in a grading kernel: ``[(sealed copy, real package)]``.

    The sealed copy is written once per assignment, package version and
    version of this module (a changed sealer writes a new copy) under
    ``cache`` (default: a folder in the system's temporary directory, private
    to the grader's uid except for reading), and mounted over the real
    ``artanim_ref`` folder, so every import path, ``__file__`` and file read
    in the kernel reaches the sealed copy only.
    """
    package = _package_dir()
    digest = hashlib.sha256(Path(__file__).read_bytes())
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes())
    from autograder.suites import get_suite
    suite = get_suite(assignment)
    digest.update(repr([(e.name, e.allowed_reference) for e in suite.exercises]).encode())
    root = Path(cache) if cache else Path(tempfile.gettempdir()) / f"artanim-sealed-{os.getuid()}"
    folder = root / f"{assignment}{'-strict' if strict else ''}-{digest.hexdigest()[:16]}"
    if not (folder / "artanim_ref" / "_sealed.py").is_file():
        root.mkdir(mode=0o755, parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(dir=root))
        write_sealed_reference(assignment, staging, strict)
        os.chmod(staging, 0o755)
        try:
            os.rename(staging, folder)
        except OSError:  # another grader wrote it meanwhile
            shutil.rmtree(staging, ignore_errors=True)
    return [(folder / "artanim_ref", package)]


def sealed_call(records: list[dict]) -> str | None:
    """The first ``SealedReferenceError`` message in a kernel's call records, if any."""
    for record in records:
        error = str(record.get("error", ""))
        if SEALED_ERROR_NAME in error:
            return error[error.index(SEALED_ERROR_NAME):][:300]
    return None


def sealed_name(message: str | None) -> str | None:
    """The function a :func:`sealed_call` message names (``"quat_mul"``), or ``None``.

    Examples
    --------
    >>> sealed_name("SealedReferenceError: artanim_ref.quat_mul is sealed while 03_quaternions is graded")
    'quat_mul'
    """
    found = re.search(r"artanim_ref\.(\w+) is (?:sealed|not available) while", message or "")
    return found.group(1) if found else None


def stored_names(source: str) -> set[str]:
    """The names a cell's code would bind (assignments, functions, classes, imports); empty if it does not parse.

    IPython's magic lines (``%%needs slerp``, ``%matplotlib widget``) are left out.
    """
    source = "\n".join(line for line in source.splitlines() if not line.lstrip().startswith("%"))
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return set()
    names = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
    names |= {(a.asname or a.name).split(".")[0] for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))
              for a in n.names}
    return names | {n.name for n in ast.walk(tree)
                    if isinstance(n, (ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef))}


def sealed_cells(problems: dict[int, tuple[str, str]], sources: dict[int, str], assignment: str) -> dict[int, str]:
    """The cells that failed only because the reference is sealed while ``assignment`` is graded.

    A demo cell that calls a sealed reference function raises
    ``SealedReferenceError`` in the grading kernel (the function's code is not
    there); a later cell that then misses a name only such a cell defines
    raises ``NameError``. Neither says anything about the student's work.

    Parameters
    ----------
    problems : dict
        ``{cell index: (status, message)}`` of the cells that did not run cleanly.
    sources : dict
        ``{cell index: source}`` of the notebook's code cells.
    assignment : str

    Returns
    -------
    dict
        ``{cell index: sealed function name}`` (``""`` for a NameError that follows one).

    Examples
    --------
    >>> problems = {4: ("error", "cell 4 raised SealedReferenceError: artanim_ref.bezier is sealed while "
    ...                          "04_keyframes is graded"),
    ...             5: ("error", "cell 5 raised NameError: name 'curve' is not defined"),
    ...             6: ("error", "cell 6 raised NameError: name 'typo' is not defined")}
    >>> sources = {4: "curve = ref.bezier(points, s)", 5: "plot(curve)", 6: "typo"}
    >>> sealed_cells(problems, sources, "04_keyframes")
    {4: 'bezier', 5: ''}
    """
    withheld = re.compile(rf"raised {SEALED_ERROR_NAME}: artanim_ref\.\w+ is (?:sealed|not available) while "
                          rf"{re.escape(assignment)} is graded( \([^)]*\))?$")
    lost: set[str] = set()
    found = {}
    for index in sorted(problems):
        status, message = problems[index]
        missing = re.search(r"raised NameError: name '(\w+)' is not defined$", message)
        if status == "error" and withheld.search(message):
            found[index] = sealed_name(message) or ""
        elif status == "error" and missing and missing.group(1) in lost:
            found[index] = ""
        else:
            continue
        lost |= stored_names(sources.get(index, ""))
    return found


def is_strict_copy(folder: Path, assignment: str) -> bool:
    """Whether ``folder/artanim_ref`` is the strict sealed copy for ``assignment`` (every exercise sealed).

    Read from the copy's ``_sealed.py`` (its ``SEALED`` names), never imported.

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = write_sealed_reference("07_closed_chains_ik", folder, strict=True)
    >>> is_strict_copy(folder, "07_closed_chains_ik"), is_strict_copy(folder, "06_procedural")
    (True, False)
    """
    from autograder.suites import get_suite

    try:
        tree = ast.parse((Path(folder) / "artanim_ref" / "_sealed.py").read_text(encoding="utf-8"))
        value = next(node.value for node in tree.body if isinstance(node, ast.Assign)
                     and [getattr(t, "id", None) for t in node.targets] == ["SEALED"])
        names = set(ast.literal_eval(value.args[0]))
    except (OSError, SyntaxError, ValueError, StopIteration, AttributeError, IndexError):
        return False
    return names == set(seal_plan(get_suite(assignment), strict=True)["stubs"])
