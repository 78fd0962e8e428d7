"""Judging one answer: compare it with the expected one, say where it differs, name a known mistake.

Works on data only (:class:`autograder.student.stored.ExerciseData`): the
expected answer and each known mistake's answer come with the case, from
the stored cases in a student's kernel or computed by the grader from the
suite when grading. ``check(fn)`` and the grader run this same code, so both
say the same thing.
"""

from __future__ import annotations

import copy
import inspect
from dataclasses import dataclass
from typing import Any

from autograder.student.case import Case, Comparison
from autograder.student.compare import explain
from autograder.student.stored import CaseData, ExerciseData, MisconceptionHint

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
    misconception: MisconceptionHint | None = None

    @property
    def passed(self) -> bool:
        return self.outcome == "passed"


def call_with(fn, case: Case):
    """Call ``fn`` on private copies of the case's arguments."""
    return fn(*copy.deepcopy(case.args), **copy.deepcopy(case.kwargs))


def compare_safely(exercise: ExerciseData, expected, received, case: Case) -> Comparison:
    """``exercise.compare(expected, received, case)``; a comparator that raises counts as a failed comparison."""
    try:
        return exercise.compare(expected, received, case)
    except Exception as exc:  # comparators should not raise; never let one crash grading
        return Comparison(False, f"the answer could not be compared ({type(exc).__name__}: {exc})")


def diagnose(exercise: ExerciseData, data: CaseData, received) -> MisconceptionHint | None:
    """The first known mistake whose answer matches ``received`` where it differs from the expected one.

    A mistake whose answer equals the right one on this case (within the
    comparison's tolerance), or that raised on it, says nothing about it, so
    it is not named there.
    """
    expected = data.expected
    for mistake, wrong in zip(exercise.misconceptions, data.wrong, strict=False):
        if wrong.error is not None:
            continue
        if expected is not None and expected.error is None and compare_safely(
                exercise, expected.value, wrong.value, data.case).ok:
            continue
        if compare_safely(exercise, wrong.value, received, data.case).ok:
            return mistake
    return None


def judge(exercise: ExerciseData, data: CaseData, received) -> CaseResult:
    """Compare ``received`` with the case's expected answer; diagnose it when it fails."""
    case = data.case
    if data.expected is None:
        raise ValueError(f"{exercise.name}: the expected answer of case {case.name!r} is not known here")
    if data.expected.error is not None:
        raise ValueError(f"{exercise.name}: the reference raised on case {case.name!r}: {data.expected.error}")
    expected = data.expected.value
    verdict = compare_safely(exercise, expected, received, case)
    if verdict.ok:
        return CaseResult(case, "passed", expected, received)
    return CaseResult(case, "failed", expected, received,
                      where_different(exercise, expected, received, case, verdict.detail),
                      diagnose(exercise, data, received))


def parameter_names(fn) -> tuple[str, ...]:
    """The names of ``fn``'s parameters (``()`` when Python cannot tell)."""
    try:
        return tuple(inspect.signature(fn).parameters)
    except (TypeError, ValueError):
        return ()


def where_different(exercise: ExerciseData, expected, received, case: Case, detail: str = "") -> str:
    """``detail`` followed by where the answer differs (see :func:`autograder.student.compare.explain`).

    The columns of an exercise whose name contains ``jacobian`` are read as
    joints (or Euler angles), so a wrong column is named by its joint.
    """
    columns = "joint" if "jacobian" in exercise.name else None
    where = explain(exercise.compare, expected, received, case, columns=columns,
                    arg_names=list(exercise.parameters) or None)
    if not where:
        return detail
    return f"{detail}; {where}" if detail else where
