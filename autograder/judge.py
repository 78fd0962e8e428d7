"""Judging one answer: compare it with the reference and name a known mistake.

Used both by the grader (answers brought back from the student's kernel) and
by ``check(fn)`` in the student's own notebook, so both say the same thing.
"""

from __future__ import annotations

import copy
import inspect
from dataclasses import dataclass
from typing import Any

from autograder.compare import explain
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


def diagnose(exercise: Exercise, case: Case, received, expected=None) -> Misconception | None:
    """The first misconception whose wrong answer matches ``received`` where it differs from ``expected``.

    A misconception whose wrong answer equals the right one on this case
    (within the comparison's tolerance) says nothing about it, so it is not
    named there.
    """
    for mistake in exercise.misconceptions:
        try:
            wrong = call_with(mistake.wrong, case)
        except Exception:
            continue
        if expected is not None and _compare(exercise, expected, wrong, case).ok:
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
    return CaseResult(case, "failed", expected, received, where_different(exercise, expected, received, case,
                                                                          verdict.detail),
                      diagnose(exercise, case, received, expected))


def _parameter_names(fn) -> list[str] | None:
    try:
        return list(inspect.signature(fn).parameters)
    except (TypeError, ValueError):
        return None


def where_different(exercise: Exercise, expected, received, case: Case, detail: str = "") -> str:
    """``detail`` followed by where the answer differs (see :func:`autograder.compare.explain`).

    The columns of an exercise whose name contains ``jacobian`` are read as
    joints (or Euler angles), so a wrong column is named by its joint.
    """
    columns = "joint" if "jacobian" in exercise.name else None
    where = explain(exercise.compare, expected, received, case, columns=columns,
                    arg_names=_parameter_names(exercise.oracle))
    if not where:
        return detail
    return f"{detail}; {where}" if detail else where
