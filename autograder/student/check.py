"""What a student notebook calls: ``check(fn)``, ``hint(fn)``, ``student_or_reference(fn)``
and ``from_notebook(stem, name)``.

All run in the student's own kernel, on the stored public cases
(:mod:`autograder.student.stored`): the reference's answers and each known
mistake's answers are data, so no reference function or suite runs here.
They are feedback only: the grade comes from the grader, which runs its own
cases in a separate process.

``check(fn)`` also gives the grader's verdict on reference use: a function
that reaches a reference implementation the grader seals (its own, or
another exercise's of the same assignment that the notebook does not allow)
is reported as "calls artanim_ref.<name>: this scores 0 when graded",
whatever route the call takes (see :mod:`autograder.student.reference_use`).

Under nbgrader (``NBGRADER_EXECUTION`` is ``autograde`` or ``validate``) a
check cell is nbgrader's test: it raises :class:`CheckFailed` (nbgrader: 0
points) when the function is missing, not written, passes no case or uses
the reference; with some cases passed its value is the points earned (nbgrader
reads a number as partial credit); all passed, full marks. Outside nbgrader a
check never raises, so "Run All" always runs to the end.
"""

from __future__ import annotations

import ast
import contextlib
import html
import io
import json
import os
import re
import signal
import threading
import types
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

from autograder.student import stored
from autograder.student.formatting import MAX_DETAIL_CHARS, follow_on, short, short_args, short_text
from autograder.student.judge import CaseResult, call_watching, call_with, judge, most_telling_first, with_diagnosis
from autograder.student.needs import provide
from autograder.student.reference_use import ReferenceWatch, install_audit_hook
from autograder.student.stored import CaseData, ExerciseData

GRADING_ENV = "ARTANIM_GRADING"
"""Set to ``1`` in a grading kernel: checks are skipped there (the grader runs its own)."""

NBGRADER_ENV = "NBGRADER_EXECUTION"
"""Set by nbgrader to ``autograde`` or ``validate`` while it runs a notebook."""

install_audit_hook()  # from the notebook's first cell on, exec-ed copies of the reference are seen


class CheckFailed(AssertionError):
    """Raised by ``check(fn)`` under nbgrader when the exercise earns no points."""


def under_nbgrader() -> bool:
    """True while nbgrader autogrades or validates the notebook."""
    return os.environ.get(NBGRADER_ENV) in ("autograde", "validate")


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
    ``"calls reference"`` (it would score 0 when graded), ``"skipped"``
    (inside a grading run) or ``"unknown"`` (no such exercise). ``points`` and
    ``max_points`` are what the grader would give on these cases.
    """

    name: str
    status: str
    passed: int = 0
    total: int = 0
    failure: CaseResult | None = None
    message: str = ""
    kind: str = "function"
    points: float = 0.0
    max_points: float = 0.0
    _shown: bool = field(default=False, repr=False, compare=False)

    def __bool__(self) -> bool:
        return self.status in ("passed", "right")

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


class _NbgraderPartialCredit(CheckResult):
    """A check result whose value, as nbgrader reads it, is the points earned."""

    _ipython_display_ = None  # IPython then shows repr() as the cell's result: nbgrader's partial credit

    def __repr__(self) -> str:
        return repr(float(self.points))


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


def _exercise(name: str, assignment: str | None) -> ExerciseData | None:
    return stored.find(name, assignment)


def _call_case(exercise: ExerciseData, fn, data: CaseData) -> CaseResult | tuple:
    """Call ``fn`` on one stored case under the time limit: ``(received, changed)``, or the CaseResult of a call
    that did not return (not implemented, too slow, raised)."""
    case = data.case
    quiet = under_nbgrader()  # nbgrader gives 0 to a test cell that writes to stderr
    limit = max(exercise.timeout, 1.0) * 4
    try:
        with contextlib.ExitStack() as stack:
            if quiet:
                stack.enter_context(warnings.catch_warnings())
                warnings.simplefilter("ignore")
                stack.enter_context(contextlib.redirect_stderr(io.StringIO()))
            stack.enter_context(_time_limit(limit))
            return call_watching(fn, case, exercise.parameters)
    except NotImplementedError as exc:
        return CaseResult(case, "not_implemented", detail=str(exc))
    except _CallTimeout:
        return CaseResult(case, "timeout", detail=f"took longer than {limit:g} s")
    except Exception as exc:
        return CaseResult(case, "error", detail=f"{type(exc).__name__}: {exc}")


def _judge_call(exercise: ExerciseData, data: CaseData, called: CaseResult | tuple) -> CaseResult:
    """The verdict on one call (see :func:`_call_case`).

    A case whose expected answer this edition does not hold (a prediction in
    a class handout) comes back ``"passed"`` with what was received, unless
    the comparator refuses the answer outright (not one of the choices).
    """
    if isinstance(called, CaseResult):
        return called
    received, changed = called
    if data.expected is None:
        refusal = getattr(exercise.compare, "refusal", None)
        problem = refusal(received) if refusal is not None else ""
        return CaseResult(data.case, "failed" if problem else "passed", None, received, problem)
    return judge(exercise, data, received, changed)


def _run_case(exercise: ExerciseData, fn, data: CaseData) -> CaseResult:
    """Call ``fn`` on one stored case and judge the answer."""
    return _judge_call(exercise, data, _call_case(exercise, fn, data))


def _code_names(code: types.CodeType) -> set[str]:
    """Global names a code object reads, with those of the functions, lambdas and comprehensions inside it."""
    names = set(code.co_names)
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            names |= _code_names(const)
    return names


def own_exercise_functions(fn, assignment: str | None = None) -> list[tuple[ExerciseData, types.FunctionType]]:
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
    found: dict[str, tuple[ExerciseData, types.FunctionType]] = {}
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


def passes_silently(exercise: ExerciseData, fn) -> str:
    """``"passed"``, ``"failed"`` or ``"not implemented"`` for ``fn`` on the public cases, showing nothing."""
    for data in exercise.cases:
        outcome = _run_case(exercise, fn, data)
        if outcome.outcome == "not_implemented":
            return "not implemented"
        if not outcome.passed:
            return "failed"
    return "passed"


def _follow_on(fn, name: str, assignment: str | None) -> str:
    """The sentence naming the student's own exercise functions that ``fn`` uses and that fail."""
    failing, unwritten = [], []
    for exercise, used in own_exercise_functions(fn, assignment):
        status = passes_silently(exercise, used)
        if status == "failed":
            failing.append(exercise.name)
        elif status == "not implemented":
            unwritten.append(exercise.name)
    return follow_on(name, failing, unwritten)


def check(fn, assignment: str | None = None) -> CheckResult:
    """Run the public cases of the exercise named ``fn.__name__`` and show a table.

    Outside nbgrader it never raises because of the student's function: a
    function that raises ``NotImplementedError`` is reported as "not
    implemented yet", any other exception as a failed case, a function that
    reaches a sealed reference function as "calls reference". Under nbgrader
    it raises :class:`CheckFailed` when the exercise would earn no points.

    Parameters
    ----------
    fn : callable
        The student's function; its name selects the exercise.
    assignment : str, optional
        Assignment to look the exercise up in, when several have that name.

    Returns
    -------
    CheckResult
        Status, number of cases passed, the first failing case, and the
        points the grader would give on these cases.

    Examples
    --------
    >>> import artanim_ref as ref
    >>> def quat_conj(q):
    ...     return ref.quat_conj(q)
    >>> check(quat_conj).status  # doctest: +ELLIPSIS
    quat_conj: calls reference...
    'calls reference'
    """
    name = getattr(fn, "__name__", repr(fn))
    if os.environ.get(GRADING_ENV) == "1":
        return CheckResult(name, "skipped", message="checks are skipped while grading")
    exercise = _exercise(name, assignment)
    if exercise is None:
        result = CheckResult(name, "unknown", message=f"there is no exercise called {name!r}")
        result.show()
        return _for_nbgrader(result)
    prediction = exercise.kind == "prediction"
    exercise_assignment = exercise.assignment
    results: list[CaseResult] = []
    found: list[str] = []
    forbidden = [] if prediction else list(exercise.forbidden or [exercise.name])
    calls = []
    # one watch for every call (not for the judging after it: a comparator may use the reference itself)
    with ReferenceWatch(forbidden) if forbidden else contextlib.nullcontext() as watch:
        for data in exercise.cases:
            called = _call_case(exercise, fn, data)
            if isinstance(called, CaseResult) and called.outcome == "not_implemented" and not calls:
                break
            calls.append((data, called))
    if watch is not None:
        found.extend(f for f in watch.found if f not in found)
    results = [_judge_call(exercise, data, called) for data, called in calls]
    if not results:
        if prediction:
            print(f"{name}: not answered yet")
            return _for_nbgrader(CheckResult(name, "not answered", 0, 0, kind="prediction",
                                             max_points=exercise.points, _shown=True))
        waiting = _follow_on(fn, name, exercise_assignment)
        print(f"{name}: not implemented yet" + (f" ({waiting})" if waiting else ""))
        return _for_nbgrader(CheckResult(name, "not implemented", 0, 0, message=waiting,
                                         max_points=exercise.points, _shown=True))
    if forbidden:
        scan = ReferenceWatch(forbidden)
        scan.scan(fn)  # copies of reference code the function reaches, even those it did not run
        found.extend(f for f in scan.found if f not in found)
    passed = sum(r.passed for r in results)
    if exercise.answers_known:
        results = with_diagnosis(exercise, results)   # a hint only for a mistake that explains every answer
    failure = next(iter(most_telling_first(results)), None)
    status = "passed" if failure is None else "failed"
    message = ""
    if failure is not None and not prediction:
        message = _follow_on(fn, name, exercise_assignment)
        if message and failure.misconception is not None:
            # the answer may match a known mistake only because of the broken helper
            failure = replace(failure, misconception=None)
    if failure is not None and exercise.hint:
        message += f" Stuck? hint({name}) shows a hint."
    points = round(float(exercise.points) * passed / len(results), 6) if results else 0.0
    total = len(results)
    if prediction and not exercise.answers_known:
        status = "not answered" if failure is not None else "recorded"
        passed = total = 0
        message = (f"answer recorded: {short(results[0].received)} — graded when you hand in" if failure is None
                   else "")
    elif prediction:
        status = "right" if failure is None else "not right"
        passed = total = 0
        message = ("" if failure is None else "Think again, then run the next cell to see. ") + message
    if status == "passed" and not found:
        provide(name, fn)  # in a class handout, the withheld artanim_ref.<name> now runs this function
    if found:
        result = CheckResult(name, "calls reference", passed, total, None,
                             "; ".join(found) + ": this scores 0 when graded", kind=exercise.kind,
                             max_points=exercise.points)
    else:
        result = CheckResult(name, status, passed, total, failure, message.strip(), kind=exercise.kind,
                             points=points, max_points=exercise.points)
    result.show()
    return _for_nbgrader(result)


def _for_nbgrader(result: CheckResult) -> CheckResult:
    """Outside nbgrader: ``result``. Under nbgrader: raise, or a value nbgrader reads as the points."""
    if not under_nbgrader() or result.status in ("passed", "right"):
        return result
    if result.status == "failed" and result.points > 0:
        partial = _NbgraderPartialCredit(**{k: v for k, v in vars(result).items()})
        return partial
    raise CheckFailed(result.text())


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
    if _sealed_here(name):
        return _written_or_reference(fn, exercise, reference)
    for data in exercise.cases:
        outcome = _run_case(exercise, fn, data)
        if not outcome.passed:
            break
    else:
        provide(name, fn)
        return fn
    withheld = getattr(reference, "__artanim_withheld__", False)
    fallback = (f"this demo needs it (artanim_ref.{name} is not in this handout)" if withheld
                else f"this demo uses artanim_ref.{name}")
    if outcome.outcome == "not_implemented":
        print(f"Your {name}{origin} is not written yet: {fallback}")
    else:
        print(f"Your {name}{origin} does not pass check({name}) yet (case {outcome.case.name!r}: "
              f"{outcome.outcome}): {fallback}")
    return reference


def _sealed_here(name: str) -> bool:
    """Whether ``artanim_ref.<name>`` is sealed in this kernel (its assignment is being graded).

    A class handout withholds functions too, but there they run the student's
    own once it passes (:mod:`autograder.student.needs`): that is not sealed.
    """
    try:
        from artanim_ref._sealed import DELEGATE, SEALED
    except ImportError:
        return False
    return name in SEALED and not DELEGATE


def _written_or_reference(fn, exercise: ExerciseData, reference):
    """While graded the oracle is sealed, so nothing can be checked here: ``fn`` unless it is not written yet.

    The grade never depends on this choice (the grader judges the function
    itself); it only lets the notebook's demos run on the student's code.
    """
    if not exercise.cases:
        return fn
    try:
        with _time_limit(max(exercise.timeout, 1.0) * 4):
            call_with(fn, exercise.cases[0].case)
    except NotImplementedError:
        return reference
    except (Exception, _CallTimeout):  # a wrong or slow function still drives the demo, as it is
        return fn
    return fn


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
