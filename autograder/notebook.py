"""What a student notebook calls: ``check(fn)`` and ``student_or_reference(fn)``.

Both run in the student's own kernel, on the public cases
(:data:`autograder.exercise.PUBLIC_SEED`). They are feedback only: the grade
comes from the grader, which runs its own cases in a separate process.
"""

from __future__ import annotations

import contextlib
import html
import os
import signal
import threading
from dataclasses import dataclass, field

from autograder.exercise import PUBLIC_SEED, Exercise
from autograder.formatting import short, short_args, short_text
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
            for label, value in _failure_rows(self.failure):
                lines.append(f"  {label:<10} {value}")
        return "\n".join(lines)

    def html(self) -> str:
        """HTML table."""
        colour = {"passed": "#1a7f37", "failed": "#cf222e"}.get(self.status, "#9a6700")
        count = f" &nbsp; {self.passed}/{self.total} cases" if self.total else ""
        rows = [f'<tr><th style="text-align:left">{html.escape(self.name)}</th>'
                f'<td style="text-align:left;color:{colour}"><b>{html.escape(self.status)}</b>{count}</td></tr>']
        if self.message:
            rows.append(f'<tr><td></td><td style="text-align:left">{html.escape(self.message)}</td></tr>')
        if self.failure is not None:
            for label, value in _failure_rows(self.failure):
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


def _failure_rows(result: CaseResult) -> list[tuple[str, str]]:
    case = result.case
    rows = [("case", case.name), ("input", short_args(case.args, case.kwargs))]
    if result.outcome == "failed":
        rows += [("expected", short(result.expected)), ("received", short(result.received))]
    if result.detail:
        rows.append(("problem", short_text(result.detail, 300)))
    if result.misconception is not None:
        rows.append(("hint", result.misconception.hint))
    return rows


def _exercise(name: str, assignment: str | None) -> Exercise | None:
    from autograder.suites import find_exercise
    try:
        return find_exercise(name, assignment)
    except KeyError:
        return None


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
    results = []
    for case in exercise.make_cases(PUBLIC_SEED):
        outcome = _run_case(exercise, fn, case)
        if outcome.outcome == "not_implemented" and not results:
            print(f"{name}: not implemented yet")
            return CheckResult(name, "not implemented", 0, 0, _shown=True)
        results.append(outcome)
    passed = sum(r.passed for r in results)
    failure = next((r for r in results if not r.passed), None)
    status = "passed" if failure is None else "failed"
    result = CheckResult(name, status, passed, len(results), failure)
    result.show()
    return result


def student_or_reference(fn, assignment: str | None = None):
    """``fn`` when it passes all its public cases, else ``artanim_ref``'s function.

    Lets a demo run on the student's own code, falling back to the reference
    with a visible note when the student's function is not written yet or
    gives a wrong answer.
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
        print(f"Your {name} is not written yet: this demo uses artanim_ref.{name}")
    else:
        print(f"Your {name} does not pass check({name}) yet (case {outcome.case.name!r}: "
              f"{outcome.outcome}): this demo uses artanim_ref.{name}")
    return reference
