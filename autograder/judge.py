"""Judging one answer: compare it with the reference and name a known mistake.

Used both by the grader (answers brought back from the student's kernel) and
by ``check(fn)`` in the student's own notebook, so both say the same thing.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

from autograder.exercise import Case, Comparison, Exercise, Misconception

OUTCOMES = ("passed", "failed", "error", "timeout", "not_implemented", "not_run")


@dataclass
class CaseResult:
    """What happened to one case.

    ``outcome`` is one of :data:`OUTCOMES`; ``detail`` explains a failure
    (comparator message, exception text); ``misconception`` is the known
    mistake the received answer matches, if any.
    """

    case: Case
    outcome: str
    expected: Any = None
    received: Any = None
    detail: str = ""
    misconception: Misconception | None = None

    @property
    def passed(self) -> bool:
        return self.outcome == "passed"


def call_with(fn, case: Case):
    """Call ``fn`` on private copies of the case's arguments."""
    return fn(*copy.deepcopy(case.args), **copy.deepcopy(case.kwargs))


def expected_for(exercise: Exercise, case: Case) -> Any:
    """The reference answer for ``case``."""
    return call_with(exercise.oracle, case)


def _compare(exercise: Exercise, expected, received, case: Case) -> Comparison:
    try:
        return exercise.compare(expected, received, case)
    except Exception as exc:  # comparators should not raise; never let one crash grading
        return Comparison(False, f"the answer could not be compared ({type(exc).__name__}: {exc})")


def diagnose(exercise: Exercise, case: Case, received) -> Misconception | None:
    """The first misconception whose wrong answer matches ``received``."""
    for mistake in exercise.misconceptions:
        try:
            wrong = call_with(mistake.wrong, case)
        except Exception:
            continue
        if _compare(exercise, wrong, received, case).ok:
            return mistake
    return None


def judge(exercise: Exercise, case: Case, received, expected=None) -> CaseResult:
    """Compare ``received`` with the reference answer; diagnose it when it fails."""
    if expected is None:
        expected = expected_for(exercise, case)
    verdict = _compare(exercise, expected, received, case)
    if verdict.ok:
        return CaseResult(case, "passed", expected, received)
    return CaseResult(case, "failed", expected, received, verdict.detail,
                      diagnose(exercise, case, received))
