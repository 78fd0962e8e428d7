"""What a student notebook calls: ``check(fn)``, ``hint(fn)``, ``student_or_reference(fn)``
and ``from_notebook(stem, name)``.

All run in the student's own kernel, on the public cases
(:data:`autograder.exercise.PUBLIC_SEED`). They are feedback only: the grade
comes from the grader, which runs its own cases in a separate process.
"""

from __future__ import annotations

import ast
import contextlib
import html
import json
import os
import re
import signal
import threading
import types
from dataclasses import dataclass, field, replace
from pathlib import Path

from autograder.exercise import PUBLIC_SEED, Exercise
from autograder.formatting import MAX_DETAIL_CHARS, follow_on, short, short_args, short_text
from autograder.judge import CaseResult, call_with, judge

GRADING_ENV = "ARTANIM_GRADING"
"""Set to ``1`` in a grading kernel: checks are skipped there (the grader runs its own)."""


class _CallTimeout(BaseException):
    pass


@contextlib.contextmanager
def _time_limit(seconds: float):
    usable = (threading.current_thread() is threading.main_thread()
              and hasattr(signal, "setitimer"))
    if not usable:
        yield
        return

    def _raise(signum, frame):
        raise _CallTimeout

    previous = signal.signal(signal.SIGALRM, _raise)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@dataclass
class CheckResult:
    """Summary of ``check(fn)``.

    ``status`` is ``"passed"``, ``"failed"``, ``"not implemented"``,
    ``"skipped"`` (inside a grading run) or ``"unknown"`` (no such exercise).
    """

    name: str
    status: str
    passed: int = 0
    total: int = 0
    failure: CaseResult | None = None
    message: str = ""
    kind: str = "function"
    _shown: bool = field(default=False, repr=False, compare=False)

    def __bool__(self) -> bool:
        return self.status == "passed"

    def __repr__(self) -> str:
        return f"<check {self.name}: {self.status} {self.passed}/{self.total}>"

    def text(self) -> str:
        """Plain-text table."""
        head = f"{self.name}: {self.status}" + (f" ({self.passed}/{self.total} cases)" if self.total else "")
        lines = [head]
        if self.message:
            lines.append(f"  {self.message}")
        if self.failure is not None:
            for label, value in _failure_rows(self.failure, self.kind):
                lines.append(f"  {label:<10} {value}")
        return "\n".join(lines)

    def html(self) -> str:
        """HTML table."""
        colour = {"passed": "#1a7f37", "failed": "#cf222e"}.get(self.status, "#9a6700")
        count = f" &nbsp; {self.passed}/{self.total} cases" if self.total else ""
        rows = [f'<tr><th style="text-align:left">{html.escape(self.name)}</th>'
                f'<td style="text-align:left;color:{colour}"><b>{html.escape(self.status)}</b>{count}</td></tr>']
        if self.message:
            message = re.sub(r"`([^`]+)`", r"<code>\1</code>", html.escape(self.message))
            rows.append(f'<tr><td></td><td style="text-align:left">{message}</td></tr>')
        if self.failure is not None:
            for label, value in _failure_rows(self.failure, self.kind):
                rows.append(f'<tr><td style="text-align:left">{html.escape(label)}</td>'
                            f'<td style="text-align:left"><code>{html.escape(value)}</code></td></tr>')
        return '<table style="border-collapse:collapse">' + "".join(rows) + "</table>"

    def show(self) -> None:
        """Display the table (HTML in Jupyter, text elsewhere)."""
        self._shown = True
        try:
            from IPython import get_ipython
            from IPython.display import display
        except ImportError:
            print(self.text())
            return
        if get_ipython() is None:
            print(self.text())
            return
        display({"text/plain": self.text(), "text/html": self.html()}, raw=True)

    def _ipython_display_(self) -> None:
        # check() has already shown the table; do not show it a second time
        # when the summary is the cell's last expression.
        if not self._shown:
            self.show()


def _failure_rows(result: CaseResult, kind: str = "function") -> list[tuple[str, str]]:
    case = result.case
    if kind == "prediction":  # never print the right answer of a prediction
        rows = [("answered", short(result.received))] if result.outcome == "failed" else []
        if result.detail:
            rows.append(("problem", short_text(result.detail, MAX_DETAIL_CHARS)))
        if result.misconception is not None:
            rows.append(("hint", result.misconception.hint))
        return rows
    rows = [("case", case.name), ("input", short_args(case.args, case.kwargs))]
    if result.outcome == "failed":
        rows += [("expected", short(result.expected)), ("received", short(result.received))]
    if result.detail:
        rows.append(("problem", short_text(result.detail, MAX_DETAIL_CHARS)))
    if result.misconception is not None:
        rows.append(("hint", result.misconception.hint))
    return rows


def _exercise(name: str, assignment: str | None) -> Exercise | None:
    from autograder.suites import find_exercise
    try:
        return find_exercise(name, assignment)
    except KeyError:
        return None


def _assignment_of(exercise: Exercise) -> str | None:
    from autograder.suites import all_suites
    return next((s.assignment for s in all_suites().values() if any(e is exercise for e in s.exercises)), None)


def _run_case(exercise: Exercise, fn, case) -> CaseResult:
    try:
        with _time_limit(max(exercise.timeout, 1.0) * 4):
            received = call_with(fn, case)
    except NotImplementedError as exc:
        return CaseResult(case, "not_implemented", detail=str(exc))
    except _CallTimeout:
        return CaseResult(case, "timeout", detail=f"took longer than {max(exercise.timeout, 1.0) * 4:g} s")
    except Exception as exc:
        return CaseResult(case, "error", detail=f"{type(exc).__name__}: {exc}")
    return judge(exercise, case, received)


def _code_names(code: types.CodeType) -> set[str]:
    """Global names a code object reads, with those of the functions, lambdas and comprehensions inside it."""
    names = set(code.co_names)
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            names |= _code_names(const)
    return names


def own_exercise_functions(fn, assignment: str | None = None) -> list[tuple[Exercise, types.FunctionType]]:
    """The student's own exercise functions that ``fn`` uses, directly or through their own helpers.

    Reads the global names in ``fn``'s code (nested functions included),
    resolves them in ``fn``'s globals, and keeps the functions defined in the
    same namespace (the notebook) whose name is an exercise; a helper of the
    student's that is not an exercise is followed into. ``artanim_ref``'s
    functions, ``fn`` itself and anything imported are left out.
    """
    own_globals = getattr(fn, "__globals__", None)
    if own_globals is None or not hasattr(fn, "__code__"):
        return []
    found: dict[str, tuple[Exercise, types.FunctionType]] = {}
    seen = {id(fn)}
    todo = [fn]
    while todo:
        current = todo.pop()
        for name in sorted(_code_names(current.__code__)):
            obj = own_globals.get(name)
            if not isinstance(obj, types.FunctionType) or obj.__globals__ is not own_globals or id(obj) in seen:
                continue
            seen.add(id(obj))
            exercise = _exercise(name, assignment) or _exercise(name, None)
            if exercise is None:
                todo.append(obj)  # a helper of the student's: look at what it uses
            elif exercise.kind == "function" and name != fn.__name__:
                found.setdefault(name, (exercise, obj))
    return list(found.values())


def _passes_silently(exercise: Exercise, fn) -> str:
    """``"passed"``, ``"failed"`` or ``"not implemented"`` for ``fn`` on the public cases, showing nothing."""
    for case in exercise.make_cases(PUBLIC_SEED):
        outcome = _run_case(exercise, fn, case)
        if outcome.outcome == "not_implemented":
            return "not implemented"
        if not outcome.passed:
            return "failed"
    return "passed"


def _follow_on(fn, name: str, assignment: str | None) -> str:
    """The sentence naming the student's own exercise functions that ``fn`` uses and that fail."""
    failing, unwritten = [], []
    for exercise, used in own_exercise_functions(fn, assignment):
        status = _passes_silently(exercise, used)
        if status == "failed":
            failing.append(exercise.name)
        elif status == "not implemented":
            unwritten.append(exercise.name)
    return follow_on(name, failing, unwritten)


def check(fn, assignment: str | None = None) -> CheckResult:
    """Run the public cases of the exercise named ``fn.__name__`` and show a table.

    Never raises because of the student's function: a function that raises
    ``NotImplementedError`` is reported as "not implemented yet", any other
    exception as a failed case.

    Parameters
    ----------
    fn : callable
        The student's function; its name selects the exercise.
    assignment : str, optional
        Assignment to look the exercise up in, when several have that name.

    Returns
    -------
    CheckResult
        Status, number of cases passed, and the first failing case.
    """
    name = getattr(fn, "__name__", repr(fn))
    if os.environ.get(GRADING_ENV) == "1":
        return CheckResult(name, "skipped", message="checks are skipped while grading")
    exercise = _exercise(name, assignment)
    if exercise is None:
        result = CheckResult(name, "unknown", message=f"there is no exercise called {name!r}")
        result.show()
        return result
    prediction = exercise.kind == "prediction"
    exercise_assignment = assignment or _assignment_of(exercise)
    results = []
    for case in exercise.make_cases(PUBLIC_SEED):
        outcome = _run_case(exercise, fn, case)
        if outcome.outcome == "not_implemented" and not results:
            if prediction:
                print(f"{name}: not answered yet")
                return CheckResult(name, "not answered", 0, 0, kind="prediction", _shown=True)
            waiting = _follow_on(fn, name, exercise_assignment)
            print(f"{name}: not implemented yet" + (f" ({waiting})" if waiting else ""))
            return CheckResult(name, "not implemented", 0, 0, message=waiting, _shown=True)
        results.append(outcome)
    passed = sum(r.passed for r in results)
    failure = next((r for r in results if not r.passed), None)
    status = "passed" if failure is None else "failed"
    message = ""
    if failure is not None and not prediction:
        message = _follow_on(fn, name, exercise_assignment)
        if message and failure.misconception is not None:
            # the answer may match a known mistake only because of the broken helper
            failure = replace(failure, misconception=None)
    if failure is not None and exercise.hint:
        message += f" Stuck? hint({name}) shows a hint."
    if prediction:
        status = "right" if failure is None else "not right"
        passed = total = 0
        message = ("" if failure is None else "Think again, then run the next cell to see. ") + message
    else:
        total = len(results)
    result = CheckResult(name, status, passed, total, failure, message.strip(), kind=exercise.kind)
    result.show()
    return result


def hint(fn, assignment: str | None = None) -> None:
    """Show the hint of the exercise named ``fn.__name__`` (or ``fn`` itself, a string).

    The hint is the part of an exercise a student opens on purpose: the
    formula, or the idea that unlocks the derivation.
    """
    name = fn if isinstance(fn, str) else getattr(fn, "__name__", repr(fn))
    exercise = _exercise(name, assignment)
    if exercise is None:
        text = f"There is no exercise called {name!r}."
    elif not exercise.hint:
        text = f"{name} has no hint: reread the exercise text and run check({name})."
    else:
        text = exercise.hint
    try:
        from IPython import get_ipython
        from IPython.display import Markdown, display
    except ImportError:
        print(text)
        return
    if get_ipython() is None:
        print(text)
        return
    display(Markdown(f"**Hint for `{name}`**\n\n{text}"))


def student_or_reference(fn, assignment: str | None = None, *, origin: str = ""):
    """``fn`` when it passes all its public cases, else ``artanim_ref``'s function.

    Lets a demo run on the student's own code, falling back to the reference
    with a visible note when the student's function is not written yet or
    gives a wrong answer. ``origin`` (e.g. ``" (from 03_quaternions.ipynb)"``)
    is added to the note after the function's name.
    """
    import artanim_ref

    name = getattr(fn, "__name__", None)
    reference = getattr(artanim_ref, name, None) if name else None
    if reference is None:
        return fn
    exercise = _exercise(name, assignment)
    if exercise is None:
        return fn
    for case in exercise.cases(__import__("numpy").random.default_rng(PUBLIC_SEED)):
        outcome = _run_case(exercise, fn, case)
        if not outcome.passed:
            break
    else:
        return fn
    if outcome.outcome == "not_implemented":
        print(f"Your {name}{origin} is not written yet: this demo uses artanim_ref.{name}")
    else:
        print(f"Your {name}{origin} does not pass check({name}) yet (case {outcome.case.name!r}: "
              f"{outcome.outcome}): this demo uses artanim_ref.{name}")
    return reference


def _definitions(path: Path) -> list[ast.stmt]:
    """Imports, function and class definitions of a notebook's code cells (nothing else runs)."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    keep = []
    for cell in nb.get("cells", []):
        if cell.get("cell_type") != "code":
            continue
        source = cell.get("source", "")
        source = "".join(source) if isinstance(source, list) else str(source)
        lines = [line for line in source.splitlines() if not line.lstrip().startswith(("%", "!"))]
        try:
            tree = ast.parse("\n".join(lines))
        except SyntaxError:
            continue
        keep += [node for node in tree.body
                 if isinstance(node, (ast.Import, ast.ImportFrom, ast.FunctionDef, ast.ClassDef))]
    return keep


def from_notebook(stem: str, name: str, folder: str | os.PathLike | None = None):
    """The student's own ``name`` from their notebook ``stem``, when it passes its check.

    Later notebooks reuse what the student wrote earlier (their ``slerp`` of
    notebook 03 in notebook 04's demos). This reads ``<stem>.ipynb`` in
    ``folder`` (default: the working directory, which Jupyter sets to the
    notebook's folder), runs only its imports and its function and class
    definitions in a fresh namespace (no demo cell runs), and returns the
    function if it passes all its public cases. Otherwise it prints why and
    returns ``artanim_ref``'s function, as :func:`student_or_reference` does.

    Parameters
    ----------
    stem : str
        The notebook's name without ``.ipynb``, e.g. ``"03_quaternions"``
        (also the assignment whose suite checks the function).
    name : str
        The function's name, e.g. ``"slerp"``.
    folder : path, optional
        Where the notebook is.

    Returns
    -------
    callable
        The student's function or the reference.
    """
    import artanim_ref

    reference = getattr(artanim_ref, name)
    path = Path(folder if folder is not None else os.getcwd()) / f"{stem}.ipynb"
    origin = f" (from {stem}.ipynb)"
    try:
        nodes = _definitions(path)
    except (OSError, ValueError) as exc:
        reason = "is not here" if isinstance(exc, FileNotFoundError) else f"could not be read ({exc})"
        print(f"{stem}.ipynb {reason}: this demo uses artanim_ref.{name}")
        return reference
    namespace: dict = {"__name__": f"_artanim_from_{stem}"}
    for node in nodes:
        module = ast.Module(body=[node], type_ignores=[])
        try:
            exec(compile(module, str(path), "exec"), namespace)  # the student's own code, in their kernel
        except Exception:  # one bad import or definition must not hide the rest
            continue
    fn = namespace.get(name)
    if not callable(fn):
        print(f"{stem}.ipynb defines no {name}: this demo uses artanim_ref.{name}")
        return reference
    return student_or_reference(fn, stem, origin=origin)
